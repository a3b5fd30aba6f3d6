//! Graphviz DOT output.
//!
//! Layout: left to right, one circle per state labelled with its number (doublecircle when
//! accepting), the state's name (when the DFA has names) as its tooltip, an invisible `init`
//! node with an arrow to the initial state, and one edge per (state, target) labelled with the
//! guard as a compact Boolean formula ([`Alphabet::guard_to_string`]). Strings are escaped for
//! DOT's double-quoted strings, where a backslash starts an escape sequence.
//!
//! [`Alphabet::guard_to_string`]: crate::alphabet::Alphabet::guard_to_string

use std::fmt::Write;

use crate::automaton::Dfa;

/// The DFA as a Graphviz `digraph`.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::new(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// let dot = bolt::export::to_dot(&d);
/// assert!(dot.contains("0 -> 0 [label=\"true\"];"));
/// ```
pub fn to_dot(dfa: &Dfa) -> String {
    let ab = dfa.alphabet();
    let mut out = String::new();
    out.push_str("digraph \"dfa\" {\n  rankdir=LR;\n  node [shape=circle];\n");
    out.push_str("  init [label=\"\", shape=point, style=invis];\n");
    let _ = writeln!(out, "  init -> {};", dfa.initial().0);
    for s in dfa.states() {
        let _ = write!(out, "  {} [label=\"{}\"", s.0, s.0);
        if dfa.is_accepting(s) {
            out.push_str(", shape=doublecircle");
        }
        if let Some(name) = dfa.state_name(s) {
            let _ = write!(out, ", tooltip=\"{}\"", escape(name));
        }
        out.push_str("];\n");
    }
    for s in dfa.states() {
        for e in dfa.edges(s) {
            let _ = writeln!(
                out,
                "  {} -> {} [label=\"{}\"];",
                s.0,
                e.target.0,
                escape(&ab.guard_to_string(&e.guard))
            );
        }
    }
    out.push_str("}\n");
    out
}

fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}
