//! Size statistics of a DFA, printed as one JSON object per line (easy to collect into CSV or
//! JSON Lines in scaling studies). Read off the transition diagram: no edge is listed and no
//! guard built.

use std::fmt;

use serde::Serialize;

use crate::automaton::Dfa;

/// Sizes of a DFA and the time it took to build.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stats {
    /// Number of states, sinks included.
    pub states: usize,
    /// Number of accepting states.
    pub accepting: usize,
    /// Number of edges (one per state and target), counted on the diagram
    /// ([`Dfa::num_edges_within`]); `None` (JSON `null`) when counting would visit more than
    /// [`EDGE_COUNT_WORK`](crate::automaton::EDGE_COUNT_WORK) nodes, as for conj_f past n = 16.
    pub edges: Option<usize>,
    /// Inner nodes of the shared transition diagram ([`Dfa::diagram_nodes`]).
    pub diagram_nodes: usize,
    /// Number of fluents of the alphabet.
    pub fluents: usize,
    /// Seconds spent building the DFA, as measured by the caller.
    pub seconds: f64,
}

/// The statistics of `dfa`, with the build time the caller measured. Cost: counting edges
/// (at most [`EDGE_COUNT_WORK`](crate::automaton::EDGE_COUNT_WORK) node visits), never listing
/// them.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// let d = d.build().unwrap();
/// let s = bolt::export::stats(&d, 0.5);
/// assert_eq!(s.to_string(), r#"{"states":1,"accepting":0,"edges":1,"diagram_nodes":0,"fluents":1,"seconds":0.5}"#);
/// ```
pub fn stats(dfa: &Dfa, seconds: f64) -> Stats {
    Stats {
        states: dfa.num_states(),
        accepting: dfa.num_accepting(),
        edges: dfa.num_edges_within(crate::automaton::EDGE_COUNT_WORK),
        diagram_nodes: dfa.diagram_nodes(),
        fluents: dfa.alphabet().len(),
        seconds,
    }
}

impl fmt::Display for Stats {
    /// One JSON object on one line (no trailing newline). A non-finite `seconds` prints as
    /// `null`, as serde_json does.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = serde_json::to_string(self).map_err(|_| fmt::Error)?;
        f.write_str(&text)
    }
}
