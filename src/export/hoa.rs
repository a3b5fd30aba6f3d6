//! Hanoi Omega-Automata (HOA v1) output, read with the finite-word convention.
//!
//! HOA describes ω-automata; for a DFA over finite words bolt uses the convention of Spot's
//! finite-word automata: state-based acceptance with one set, `Acceptance: 1 Inf(0)`
//! (`acc-name: Buchi`), and a *finite* word is accepted iff its run ends in a state marked `{0}`.
//! The output says so in its `name:` header, and `tool: "bolt"` identifies the writer.
//!
//! `AP:` lists the fluents in alphabet order, so fluent `i` is atomic proposition `i`. Each
//! (state, target) pair is one edge whose label is a disjunction of cubes read off the
//! transition diagram, in HOA label syntax (`[0&!1 | 2]`, `[t]` for `true`). States are
//! numbered as stored; a DFA with state names prints them as HOA state names. Properties:
//! `trans-labels explicit-labels state-acc deterministic complete` (true of every valid DFA).
//!
//! Several automata (a spec document's formulas) are written as a stream of HOA automata, one
//! after the other, each with the formula's name first in its `name:`, as the format allows.

use std::io::{self, Write};

use super::text::{LabelStyle, push_num, quoted};
use crate::automaton::Dfa;
use crate::automaton::labels::Labeller;

/// The finite-word reading of the automaton, stated in its `name:` header.
const READING: &str =
    "DFA over finite words: a word is accepted iff its run ends in a state of set 0";

/// The DFA in HOA v1, as a string (see [`write_hoa`]).
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// d.set_accepting(StateId(0), true);
/// let hoa = bolt::export::to_hoa(&d.build().unwrap());
/// assert!(hoa.contains("State: 0 {0}\n[t] 0\n"));
/// ```
pub fn to_hoa(dfa: &Dfa) -> String {
    let mut out = Vec::new();
    write_hoa(&mut out, dfa).expect("writing to a Vec does not fail");
    super::into_string(out)
}

/// Write the DFA in HOA v1 to `w`, in one pass over its diagram.
pub fn write_hoa<W: Write + ?Sized>(w: &mut W, dfa: &Dfa) -> io::Result<()> {
    write_hoa_named(w, dfa, None)
}

/// [`write_hoa`] with the automaton's name (for example its formula's, in a stream of several
/// automata) before the finite-word reading in the `name:` header.
pub fn write_hoa_named<W: Write + ?Sized>(
    w: &mut W,
    dfa: &Dfa,
    name: Option<&str>,
) -> io::Result<()> {
    let ab = dfa.alphabet();
    let mut head = String::new();
    head.push_str("HOA: v1\ntool: \"bolt\"\nname: ");
    let title = match name {
        Some(n) => format!("{n}: {READING}"),
        None => READING.to_owned(),
    };
    head.push_str(&quoted(&title, false));
    head.push_str(&format!(
        "\nStates: {}\nStart: {}\nAP: {}",
        dfa.num_states(),
        dfa.initial().0,
        ab.len()
    ));
    for f in ab.names() {
        head.push(' ');
        head.push_str(&quoted(f, false));
    }
    head.push_str("\nacc-name: Buchi\nAcceptance: 1 Inf(0)\n");
    head.push_str("properties: trans-labels explicit-labels state-acc deterministic complete\n");
    head.push_str("--BODY--\n");
    w.write_all(head.as_bytes())?;
    let style = LabelStyle::new(
        ab.len(),
        |v, value| {
            if value {
                v.to_string()
            } else {
                format!("!{v}")
            }
        },
        "&",
        " | ",
        "t",
    );
    let b = dfa.backing();
    let mut labeller = Labeller::new(b.diagram.len());
    let mut buf = Vec::new();
    for s in dfa.states() {
        buf.clear();
        buf.extend_from_slice(b"State: ");
        push_num(&mut buf, s.0);
        if let Some(name) = dfa.state_name(s) {
            buf.push(b' ');
            buf.extend_from_slice(quoted(name, false).as_bytes());
        }
        if dfa.is_accepting(s) {
            buf.extend_from_slice(b" {0}");
        }
        buf.push(b'\n');
        labeller.state(&b.diagram, b.roots[s.index()], |t, cubes| {
            buf.push(b'[');
            style.push(&mut buf, &cubes);
            buf.extend_from_slice(b"] ");
            push_num(&mut buf, t);
            buf.push(b'\n');
            Ok::<(), io::Error>(())
        })?;
        w.write_all(&buf)?;
    }
    w.write_all(b"--END--\n")
}
