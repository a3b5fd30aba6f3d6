//! The `Dfa` type: explicit states, transitions labelled by BDD guards over an [`Alphabet`].
//!
//! Invariants (checked by [`Dfa::validate`], which every test and debug build calls):
//! - the DFA is complete and deterministic: the guards leaving a state are pairwise disjoint,
//!   none is `false`, and their union is `true`;
//! - at most one edge per (state, target) pair (guards to the same target are merged);
//! - every state id on an edge is a state of the DFA.
//!
//! A `Dfa` produced by translation or minimization also keeps the shared transition diagram it
//! was built from (the crate-internal `diagram` module): `step`, [`Dfa::successors`] and
//! [`Dfa::num_edges`] are answered from it, and a state's guards are extracted the first time
//! [`Dfa::edges`] asks for them (so a DFA with millions of edges costs only its diagram until
//! its guards are needed). Editing the edges builds every guard and drops the diagram.
//!
//! The state reached after reading a prefix is accepting iff the prefix is in the language; the
//! initial state stands for the empty word. Queries that need graph algorithms (distances,
//! reachability, sinks) run on the target graph and never look at individual letters, so their
//! cost follows the number of states and edges, not 2^fluents.

pub(crate) mod bdd_util;
pub(crate) mod diagram;
mod queries;

use std::sync::{Arc, OnceLock};

use biodivine_lib_bdd::Bdd;

use crate::alphabet::Alphabet;
use diagram::Backing;

pub use queries::Distances;

/// A state of a [`Dfa`].
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct StateId(pub u32);

impl StateId {
    /// The index as a `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One transition: every letter satisfying `guard` leads to `target`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    /// The letters of this transition.
    pub guard: Bdd,
    /// Where they lead.
    pub target: StateId,
}

/// A violated [`Dfa`] invariant.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InvalidDfa {
    /// Two guards of one state overlap.
    #[error("state {0}: guards of the edges to {1} and {2} overlap")]
    Overlap(u32, u32, u32),
    /// The guards of a state do not cover every letter.
    #[error("state {0}: guards do not cover every letter")]
    Incomplete(u32),
    /// A guard is `false`.
    #[error("state {0}: an edge has guard false")]
    EmptyGuard(u32),
    /// Two edges of one state go to the same target.
    #[error("state {0}: two edges go to {1}")]
    DuplicateTarget(u32, u32),
    /// An edge or the initial state names a state that does not exist.
    #[error("state {0} does not exist")]
    NoSuchState(u32),
    /// The DFA has no state.
    #[error("a DFA needs at least one state")]
    NoStates,
}

/// A complete deterministic finite automaton over an alphabet of fluents.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// // "some a has been read": state 0 waits, state 1 accepts forever.
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let a = ab.literal(ab.fluent("a").unwrap(), true);
/// let mut dfa = Dfa::new(ab.clone(), 2, StateId(0));
/// dfa.add_edge(StateId(0), a.not(), StateId(0));
/// dfa.add_edge(StateId(0), a.clone(), StateId(1));
/// dfa.add_edge(StateId(1), ab.tt(), StateId(1));
/// dfa.set_accepting(StateId(1), true);
/// dfa.validate().unwrap();
/// assert!(dfa.accepts(&[vec![false], vec![true]]));
/// assert!(!dfa.accepts(&[vec![false]]));
/// ```
#[derive(Clone, Debug)]
pub struct Dfa {
    alphabet: Arc<Alphabet>,
    initial: StateId,
    accepting: Vec<bool>,
    /// Each state's edges; built on first use from `diagram` when the DFA has one.
    edges: Vec<OnceLock<Vec<Edge>>>,
    /// The shared transition diagram this DFA was built from (translations and minimizations),
    /// dropped as soon as edges are edited.
    diagram: Option<Arc<Backing>>,
    names: Option<Vec<String>>,
}

impl Dfa {
    /// A DFA with `states` states, none accepting and no edges yet (not valid until every state
    /// has a complete set of edges).
    pub fn new(alphabet: Arc<Alphabet>, states: usize, initial: StateId) -> Self {
        Dfa {
            alphabet,
            initial,
            accepting: vec![false; states],
            edges: (0..states).map(|_| OnceLock::from(Vec::new())).collect(),
            diagram: None,
            names: None,
        }
    }

    /// A DFA whose transitions are the diagram of `backing` (its leaves are state ids), with
    /// guards extracted per state when first asked for.
    pub(crate) fn from_backing(
        alphabet: Arc<Alphabet>,
        backing: Backing,
        accepting: Vec<bool>,
        initial: StateId,
    ) -> Self {
        Dfa {
            alphabet,
            initial,
            edges: (0..accepting.len()).map(|_| OnceLock::new()).collect(),
            accepting,
            diagram: Some(Arc::new(backing)),
            names: None,
        }
    }

    /// Build every state's edges and drop the diagram, before an edit of the edges.
    fn detach(&mut self) {
        if self.diagram.is_some() {
            for s in 0..self.num_states() {
                self.edges(StateId(s as u32));
            }
            self.diagram = None;
        }
    }

    /// Edges of `s`, mutable (the diagram is dropped).
    fn edges_mut(&mut self, s: StateId) -> &mut Vec<Edge> {
        self.detach();
        let cell = &mut self.edges[s.index()];
        if cell.get().is_none() {
            *cell = OnceLock::from(Vec::new());
        }
        cell.get_mut().expect("initialized just above")
    }

    /// Add a state and return its id.
    pub fn add_state(&mut self, accepting: bool) -> StateId {
        self.detach();
        self.accepting.push(accepting);
        self.edges.push(OnceLock::from(Vec::new()));
        StateId(self.accepting.len() as u32 - 1)
    }

    /// Add an edge; a guard to a target that already has an edge is merged into it.
    pub fn add_edge(&mut self, from: StateId, guard: Bdd, to: StateId) {
        if guard.is_false() {
            return;
        }
        let out = self.edges_mut(from);
        if let Some(e) = out.iter_mut().find(|e| e.target == to) {
            e.guard = e.guard.or(&guard);
        } else {
            out.push(Edge { guard, target: to });
        }
    }

    /// Replace all edges of a state.
    pub fn set_edges(&mut self, from: StateId, edges: Vec<Edge>) {
        *self.edges_mut(from) = edges;
    }

    /// Mark a state accepting or not.
    pub fn set_accepting(&mut self, s: StateId, accepting: bool) {
        self.accepting[s.index()] = accepting;
    }

    /// Set the initial state.
    pub fn set_initial(&mut self, s: StateId) {
        self.initial = s;
    }

    /// Attach names to the states (for example the formula each state stands for).
    pub fn set_state_names(&mut self, names: Vec<String>) {
        self.names = Some(names);
    }

    /// The name of a state, when the DFA has names.
    pub fn state_name(&self, s: StateId) -> Option<&str> {
        self.names
            .as_ref()
            .and_then(|n| n.get(s.index()))
            .map(String::as_str)
    }

    /// The alphabet.
    pub fn alphabet(&self) -> &Arc<Alphabet> {
        &self.alphabet
    }

    /// The initial state.
    pub fn initial(&self) -> StateId {
        self.initial
    }

    /// Number of states (sinks included).
    pub fn num_states(&self) -> usize {
        self.accepting.len()
    }

    /// Every state id.
    pub fn states(&self) -> impl Iterator<Item = StateId> + '_ {
        (0..self.num_states() as u32).map(StateId)
    }

    /// Is `s` accepting?
    pub fn is_accepting(&self, s: StateId) -> bool {
        self.accepting[s.index()]
    }

    /// Number of accepting states.
    pub fn num_accepting(&self) -> usize {
        self.accepting.iter().filter(|&&a| a).count()
    }

    /// The edges leaving `s` (for a translated DFA, built from its diagram on first use).
    pub fn edges(&self, s: StateId) -> &[Edge] {
        self.edges[s.index()].get_or_init(|| match &self.diagram {
            Some(b) => b.edges(s, &self.alphabet),
            None => Vec::new(),
        })
    }

    /// The distinct targets of `s`, in edge order (without building guards when the DFA has a
    /// diagram).
    pub fn successors(&self, s: StateId) -> Vec<StateId> {
        match (&self.diagram, self.edges[s.index()].get()) {
            (Some(b), None) => b.targets(s),
            _ => self.edges(s).iter().map(|e| e.target).collect(),
        }
    }

    /// Total number of edges.
    pub fn num_edges(&self) -> usize {
        self.states().map(|s| self.successors(s).len()).sum()
    }

    /// Total number of BDD nodes over all guards (terminals counted per guard, as biodivine does).
    /// Builds every guard.
    pub fn bdd_nodes(&self) -> usize {
        self.states()
            .flat_map(|s| self.edges(s))
            .map(|e| e.guard.size())
            .sum()
    }

    /// Nodes of the shared transition diagram the DFA was built from, when it has one (the
    /// measure MONA and Spot report for their shared multi-terminal BDDs).
    pub fn diagram_nodes(&self) -> Option<usize> {
        self.diagram.as_ref().map(|b| b.nodes())
    }

    /// The shared transition diagram, when the DFA still has one.
    pub(crate) fn backing(&self) -> Option<&Backing> {
        self.diagram.as_deref()
    }

    /// The successor of `s` on a letter (one bool per fluent, in alphabet order).
    pub fn step(&self, s: StateId, letter: &[bool]) -> StateId {
        if let (Some(b), None) = (&self.diagram, self.edges[s.index()].get()) {
            return b.step(s, letter);
        }
        for e in self.edges(s) {
            if crate::alphabet::eval_bdd(&e.guard, letter) {
                return e.target;
            }
        }
        // Unreachable on a valid DFA; staying put keeps `step` total on invalid ones.
        s
    }

    /// The state reached from the initial state on a word.
    pub fn run<L: AsRef<[bool]>>(&self, word: &[L]) -> StateId {
        word.iter()
            .fold(self.initial, |s, l| self.step(s, l.as_ref()))
    }

    /// Is the word in the language?
    pub fn accepts<L: AsRef<[bool]>>(&self, word: &[L]) -> bool {
        self.is_accepting(self.run(word))
    }

    /// Check the invariants listed in the module documentation.
    pub fn validate(&self) -> Result<(), InvalidDfa> {
        let n = self.num_states();
        if n == 0 {
            return Err(InvalidDfa::NoStates);
        }
        if self.initial.index() >= n {
            return Err(InvalidDfa::NoSuchState(self.initial.0));
        }
        for s in self.states() {
            let out = self.edges(s);
            let mut union = self.alphabet.ff();
            for (i, e) in out.iter().enumerate() {
                if e.target.index() >= n {
                    return Err(InvalidDfa::NoSuchState(e.target.0));
                }
                if e.guard.is_false() {
                    return Err(InvalidDfa::EmptyGuard(s.0));
                }
                for f in &out[..i] {
                    if f.target == e.target {
                        return Err(InvalidDfa::DuplicateTarget(s.0, e.target.0));
                    }
                    if !f.guard.and(&e.guard).is_false() {
                        return Err(InvalidDfa::Overlap(s.0, f.target.0, e.target.0));
                    }
                }
                union = union.or(&e.guard);
            }
            if !union.is_true() {
                return Err(InvalidDfa::Incomplete(s.0));
            }
        }
        Ok(())
    }

    /// Keep only the states reachable from the initial state, renumbered breadth-first from
    /// the initial state (edges in their stored order), so printed artefacts are stable.
    pub fn reachable_part(&self) -> Dfa {
        let order = self.bfs_order();
        if order.len() == self.num_states() && order.iter().enumerate().all(|(i, s)| s.index() == i)
        {
            return self.clone();
        }
        let mut new_id = vec![u32::MAX; self.num_states()];
        for (i, s) in order.iter().enumerate() {
            new_id[s.index()] = i as u32;
        }
        let mut out = Dfa::new(self.alphabet.clone(), order.len(), StateId(0));
        for (i, &s) in order.iter().enumerate() {
            out.accepting[i] = self.is_accepting(s);
            out.edges[i] = OnceLock::from(
                self.edges(s)
                    .iter()
                    .map(|e| Edge {
                        guard: e.guard.clone(),
                        target: StateId(new_id[e.target.index()]),
                    })
                    .collect::<Vec<_>>(),
            );
        }
        if let Some(names) = &self.names {
            out.names = Some(order.iter().map(|s| names[s.index()].clone()).collect());
        }
        out
    }

    /// The states reachable from the initial state, in breadth-first order.
    pub fn bfs_order(&self) -> Vec<StateId> {
        let mut seen = vec![false; self.num_states()];
        let mut order = vec![self.initial];
        seen[self.initial.index()] = true;
        let mut head = 0;
        while head < order.len() {
            let s = order[head];
            head += 1;
            for t in self.successors(s) {
                if !seen[t.index()] {
                    seen[t.index()] = true;
                    order.push(t);
                }
            }
        }
        order
    }
}
