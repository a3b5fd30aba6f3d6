//! Hanoi Omega-Automata (HOA v1) output, read with the finite-word convention.
//!
//! HOA describes ω-automata; for a DFA over finite words bolt uses the convention of Spot's
//! finite-word automata: state-based acceptance with one set, `Acceptance: 1 Inf(0)`
//! (`acc-name: Buchi`), and a *finite* word is accepted iff its run ends in a state marked `{0}`.
//! The output says so in its `name:` header, and `tool: "bolt"` identifies the writer.
//!
//! `AP:` lists the fluents in alphabet order, so fluent `i` is atomic proposition `i`. Each
//! (state, target) pair is one edge whose label is the guard's disjunction of cubes in HOA label
//! syntax (`[0&!1 | 2]`, `[t]` for `true`). States are numbered as stored; a DFA with state
//! names prints them as HOA state names. Properties: `trans-labels explicit-labels state-acc
//! deterministic complete` (true of every valid DFA).

use std::fmt::Write;

use super::cubes;
use crate::automaton::Dfa;

/// The `name:` header, which states the finite-word reading of the automaton.
const NAME: &str = "DFA over finite words: a word is accepted iff its run ends in a state of set 0";

/// The DFA in HOA v1.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::new(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// d.set_accepting(StateId(0), true);
/// let hoa = bolt::export::to_hoa(&d);
/// assert!(hoa.contains("State: 0 {0}\n[t] 0\n"));
/// ```
pub fn to_hoa(dfa: &Dfa) -> String {
    let ab = dfa.alphabet();
    let mut out = String::new();
    out.push_str("HOA: v1\n");
    out.push_str("tool: \"bolt\"\n");
    let _ = writeln!(out, "name: \"{NAME}\"");
    let _ = writeln!(out, "States: {}", dfa.num_states());
    let _ = writeln!(out, "Start: {}", dfa.initial().0);
    let _ = write!(out, "AP: {}", ab.len());
    for name in ab.names() {
        let _ = write!(out, " \"{}\"", escape(name));
    }
    out.push('\n');
    out.push_str("acc-name: Buchi\nAcceptance: 1 Inf(0)\n");
    out.push_str("properties: trans-labels explicit-labels state-acc deterministic complete\n");
    out.push_str("--BODY--\n");
    for s in dfa.states() {
        let _ = write!(out, "State: {}", s.0);
        if let Some(name) = dfa.state_name(s) {
            let _ = write!(out, " \"{}\"", escape(name));
        }
        if dfa.is_accepting(s) {
            out.push_str(" {0}");
        }
        out.push('\n');
        for e in dfa.edges(s) {
            let _ = writeln!(out, "[{}] {}", label(&e.guard), e.target.0);
        }
    }
    out.push_str("--END--\n");
    out
}

/// A guard in HOA label syntax: cubes joined by `|`, literals by `&`.
fn label(guard: &biodivine_lib_bdd::Bdd) -> String {
    let cs = cubes(guard);
    if cs.is_empty() {
        return "f".into();
    }
    cs.iter()
        .map(|cube| {
            if cube.is_empty() {
                return "t".into();
            }
            cube.iter()
                .map(|&(f, v)| {
                    if v {
                        f.0.to_string()
                    } else {
                        format!("!{}", f.0)
                    }
                })
                .collect::<Vec<_>>()
                .join("&")
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

fn escape(text: &str) -> String {
    text.replace('\\', "\\\\").replace('"', "\\\"")
}
