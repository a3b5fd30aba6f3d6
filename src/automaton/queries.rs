//! Graph queries on a [`Dfa`]: sinks, distances to acceptance, emptiness, shortest witnesses.
//!
//! All of them work on the graph of targets (petgraph), so their cost is O(states + edges) and
//! never depends on the number of letters; a witness letter is picked from a guard in O(guard).

use std::collections::VecDeque;

use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::{Bfs, Reversed};

use super::{Dfa, StateId};

/// Shortest number of letters from each state to an accepting state (`None`: acceptance is
/// unreachable, the state is a rejecting sink region).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Distances(pub Vec<Option<u32>>);

impl Distances {
    /// The distance of one state.
    pub fn of(&self, s: StateId) -> Option<u32> {
        self.0[s.index()]
    }
}

impl Dfa {
    fn target_graph(&self) -> DiGraph<(), ()> {
        let mut g = DiGraph::with_capacity(self.num_states(), self.num_edges());
        for _ in 0..self.num_states() {
            g.add_node(());
        }
        for s in self.states() {
            for e in self.edges(s) {
                g.add_edge(
                    NodeIndex::new(s.index()),
                    NodeIndex::new(e.target.index()),
                    (),
                );
            }
        }
        g
    }

    /// Shortest distance (in letters) from every state to acceptance, by a breadth-first search
    /// backwards from the accepting states.
    ///
    /// ```
    /// # use std::sync::Arc;
    /// # use bolt::{alphabet::Alphabet, automaton::{Dfa, StateId}};
    /// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    /// let mut d = Dfa::new(ab.clone(), 2, StateId(0));
    /// d.add_edge(StateId(0), ab.tt(), StateId(1));
    /// d.add_edge(StateId(1), ab.tt(), StateId(1));
    /// d.set_accepting(StateId(1), true);
    /// assert_eq!(d.distances_to_acceptance().0, vec![Some(1), Some(0)]);
    /// ```
    pub fn distances_to_acceptance(&self) -> Distances {
        let g = self.target_graph();
        let rev = Reversed(&g);
        let mut dist: Vec<Option<u32>> = vec![None; self.num_states()];
        let mut queue = VecDeque::new();
        for s in self.states() {
            if self.is_accepting(s) {
                dist[s.index()] = Some(0);
                queue.push_back(s.index());
            }
        }
        while let Some(u) = queue.pop_front() {
            let du = dist[u].unwrap_or(0);
            for v in petgraph::visit::IntoNeighbors::neighbors(rev, NodeIndex::new(u)) {
                if dist[v.index()].is_none() {
                    dist[v.index()] = Some(du + 1);
                    queue.push_back(v.index());
                }
            }
        }
        Distances(dist)
    }

    /// States from which no accepting state is reachable (rejecting sinks, in the broad sense
    /// of a region that can never accept again).
    pub fn rejecting_sinks(&self) -> Vec<StateId> {
        let d = self.distances_to_acceptance();
        self.states().filter(|&s| d.of(s).is_none()).collect()
    }

    /// States from which every continuation is accepted (no rejecting state is reachable).
    pub fn accepting_sinks(&self) -> Vec<StateId> {
        let g = self.target_graph();
        let mut bad = vec![false; self.num_states()];
        let rev = Reversed(&g);
        for s in self.states().filter(|&s| !self.is_accepting(s)) {
            if bad[s.index()] {
                continue;
            }
            let mut bfs = Bfs::new(rev, NodeIndex::new(s.index()));
            while let Some(v) = bfs.next(rev) {
                bad[v.index()] = true;
            }
        }
        self.states().filter(|&s| !bad[s.index()]).collect()
    }

    /// True when the DFA accepts no word at all.
    pub fn is_empty(&self) -> bool {
        self.distances_to_acceptance().of(self.initial()).is_none()
    }

    /// A shortest accepted word (one valuation per letter), or `None` when the language is empty.
    ///
    /// ```
    /// # use std::sync::Arc;
    /// # use bolt::{alphabet::Alphabet, automaton::{Dfa, StateId}};
    /// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    /// let a = ab.literal(ab.fluent("a").unwrap(), true);
    /// let mut d = Dfa::new(ab.clone(), 2, StateId(0));
    /// d.add_edge(StateId(0), a.not(), StateId(0));
    /// d.add_edge(StateId(0), a, StateId(1));
    /// d.add_edge(StateId(1), ab.tt(), StateId(1));
    /// d.set_accepting(StateId(1), true);
    /// assert_eq!(d.shortest_accepted_word(), Some(vec![vec![true]]));
    /// ```
    pub fn shortest_accepted_word(&self) -> Option<Vec<Vec<bool>>> {
        let d = self.distances_to_acceptance();
        let mut s = self.initial();
        let mut word = Vec::new();
        let mut left = d.of(s)?;
        while left > 0 {
            let e = self
                .edges(s)
                .iter()
                .find(|e| d.of(e.target) == Some(left - 1))?;
            word.push(self.alphabet().some_letter(&e.guard)?);
            s = e.target;
            left -= 1;
        }
        Some(word)
    }

    /// The complement: same transitions, acceptance flipped (valid because DFAs are complete).
    pub fn complement(&self) -> Dfa {
        let mut c = self.clone();
        for s in self.states() {
            c.set_accepting(s, !self.is_accepting(s));
        }
        c
    }
}
