//! Hand-built DFAs: explicit guards per edge, checked and folded into the shared diagram.
//!
//! A [`DfaBuilder`] collects states, acceptance, names and edges with BDD guards (as a user
//! writes them down); [`DfaBuilder::build`] checks that each state's guards are pairwise
//! disjoint and cover every letter, then folds them into one hash-consed [`Diagram`] (one
//! if-then-else per edge, memoized) and returns a [`Dfa`] with the same state numbers. The
//! guards are not kept: [`Dfa::edges`] reads them back off the diagram when asked.
//!
//! Cost of `build`: O(e²) BDD conjunctions per state of e edges for the disjointness check, plus
//! the folding, O(guard nodes × diagram nodes) per edge at worst and linear for cubes.

use std::sync::Arc;

use biodivine_lib_bdd::Bdd;
use rustc_hash::FxHashMap;

use super::diagram::{Diagram, Ref};
use super::{Dfa, Edge, InvalidDfa, StateId};
use crate::alphabet::Alphabet;

/// A DFA under construction; see the module documentation.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, InvalidDfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let a = ab.literal(ab.fluent("a").unwrap(), true);
/// let mut b = Dfa::builder(ab.clone(), 2, StateId(0));
/// b.add_edge(StateId(0), a.clone(), StateId(1));
/// b.add_edge(StateId(1), ab.tt(), StateId(1));
/// // State 0 has no edge for `!a` yet.
/// assert_eq!(b.clone().build().unwrap_err(), InvalidDfa::Incomplete(0));
/// b.add_edge(StateId(0), a.not(), StateId(0));
/// let dfa = b.build().unwrap();
/// assert_eq!(dfa.num_edges(), 3);
/// ```
#[derive(Clone, Debug)]
pub struct DfaBuilder {
    alphabet: Arc<Alphabet>,
    initial: StateId,
    accepting: Vec<bool>,
    edges: Vec<Vec<Edge>>,
    names: Option<Vec<String>>,
    /// The first edit that named a state that does not exist, reported by `build`.
    error: Option<InvalidDfa>,
}

impl DfaBuilder {
    pub(super) fn new(alphabet: Arc<Alphabet>, states: usize, initial: StateId) -> DfaBuilder {
        DfaBuilder {
            alphabet,
            initial,
            accepting: vec![false; states],
            edges: vec![Vec::new(); states],
            names: None,
            error: None,
        }
    }

    fn check(&mut self, s: StateId) -> bool {
        let ok = s.index() < self.accepting.len();
        if !ok && self.error.is_none() {
            self.error = Some(InvalidDfa::NoSuchState(s.0));
        }
        ok
    }

    /// Add a state and return its id.
    pub fn add_state(&mut self, accepting: bool) -> StateId {
        self.accepting.push(accepting);
        self.edges.push(Vec::new());
        StateId(self.accepting.len() as u32 - 1)
    }

    /// Add an edge; a guard to a target that already has an edge is or-ed into it, and a
    /// `false` guard adds nothing.
    pub fn add_edge(&mut self, from: StateId, guard: Bdd, to: StateId) -> &mut Self {
        if guard.is_false() || !self.check(from) {
            return self;
        }
        let out = &mut self.edges[from.index()];
        if let Some(e) = out.iter_mut().find(|e| e.target == to) {
            e.guard = e.guard.or(&guard);
        } else {
            out.push(Edge { guard, target: to });
        }
        self
    }

    /// Replace all edges of a state (checked by `build` like any others).
    pub fn set_edges(&mut self, from: StateId, edges: Vec<Edge>) -> &mut Self {
        if self.check(from) {
            self.edges[from.index()] = edges;
        }
        self
    }

    /// Mark a state accepting or not.
    pub fn set_accepting(&mut self, s: StateId, accepting: bool) -> &mut Self {
        if self.check(s) {
            self.accepting[s.index()] = accepting;
        }
        self
    }

    /// Set the initial state.
    pub fn set_initial(&mut self, s: StateId) -> &mut Self {
        self.initial = s;
        self
    }

    /// Attach names to the states (for example the formula each state stands for).
    pub fn set_state_names(&mut self, names: Vec<String>) -> &mut Self {
        self.names = Some(names);
        self
    }

    /// Check the guards and fold them into the DFA's diagram, keeping the state numbers.
    ///
    /// Errors: no state, a state id out of range, a guard `false` or over another alphabet,
    /// two edges of one state to one target (possible through `set_edges`), overlapping
    /// guards, guards that leave some letter of a state without an edge.
    pub fn build(self) -> Result<Dfa, InvalidDfa> {
        if let Some(e) = self.error {
            return Err(e);
        }
        let n = self.accepting.len();
        if n == 0 {
            return Err(InvalidDfa::NoStates);
        }
        if self.initial.index() >= n {
            return Err(InvalidDfa::NoSuchState(self.initial.0));
        }
        for (s, out) in self.edges.iter().enumerate() {
            check_state(s as u32, out, n, &self.alphabet)?;
        }
        let mut diagram = Diagram::default();
        let mut memo = FxHashMap::default();
        let mut roots = Vec::with_capacity(n);
        for out in &self.edges {
            // Guards are disjoint and complete: start from the last target and overwrite the
            // letters of each other edge.
            let last = out.last().map_or(Ref::leaf(0), |e| Ref::leaf(e.target.0));
            let mut root = last;
            for e in out.iter().rev().skip(1) {
                memo.clear();
                let leaf = Ref::leaf(e.target.0);
                root = diagram.ite(&e.guard, e.guard.root_pointer(), leaf, root, &mut memo);
            }
            roots.push(root);
        }
        // Nodes that later edges overwrote are dropped.
        let diagram = diagram.reachable_from(&mut roots);
        Ok(Dfa::from_parts(
            self.alphabet,
            diagram,
            roots,
            self.accepting,
            self.initial,
            self.names,
        ))
    }
}

/// The guards of state `s` are over the alphabet, not false, to distinct existing targets,
/// pairwise disjoint and complete.
fn check_state(s: u32, out: &[Edge], n: usize, alphabet: &Alphabet) -> Result<(), InvalidDfa> {
    let mut union = alphabet.ff();
    for (i, e) in out.iter().enumerate() {
        if e.target.index() >= n {
            return Err(InvalidDfa::NoSuchState(e.target.0));
        }
        if e.guard.num_vars() as usize != alphabet.len() {
            return Err(InvalidDfa::ForeignGuard(s));
        }
        if e.guard.is_false() {
            return Err(InvalidDfa::EmptyGuard(s));
        }
        for f in &out[..i] {
            if f.target == e.target {
                return Err(InvalidDfa::DuplicateTarget(s, e.target.0));
            }
            if !f.guard.and(&e.guard).is_false() {
                return Err(InvalidDfa::Overlap(s, f.target.0, e.target.0));
            }
        }
        union = union.or(&e.guard);
    }
    if union.is_true() {
        Ok(())
    } else {
        Err(InvalidDfa::Incomplete(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alphabet::FluentId;

    fn ab() -> Arc<Alphabet> {
        Arc::new(Alphabet::new(["a", "b", "c"]).unwrap())
    }

    /// State 0 has four targets picked by a and b (a) or c (!a).
    fn sample() -> DfaBuilder {
        let ab = ab();
        let lit = |i: u16, v: bool| ab.literal(FluentId(i), v);
        let mut d = Dfa::builder(ab.clone(), 4, StateId(0));
        d.add_edge(StateId(0), lit(0, true).and(&lit(1, true)), StateId(1));
        d.add_edge(StateId(0), lit(0, true).and(&lit(1, false)), StateId(2));
        d.add_edge(StateId(0), lit(0, false).and(&lit(2, true)), StateId(3));
        d.add_edge(StateId(0), lit(0, false).and(&lit(2, false)), StateId(0));
        for s in 1..4 {
            d.add_edge(StateId(s), ab.tt(), StateId(s));
        }
        d.set_accepting(StateId(2), true);
        d
    }

    #[test]
    fn built_dfa_keeps_ids_and_every_transition() {
        let b = sample();
        let edges = b.edges.clone();
        let d = b.build().unwrap();
        d.validate().unwrap();
        // 0's diagram: a, then b on one side and c on the other: three nodes.
        assert_eq!(d.diagram_nodes(), 3);
        assert!(d.is_accepting(StateId(2)));
        for s in d.states() {
            for bits in 0..8u32 {
                let letter: Vec<bool> = (0..3).map(|i| bits >> i & 1 == 1).collect();
                let want = edges[s.index()]
                    .iter()
                    .find(|e| crate::alphabet::eval_bdd(&e.guard, &letter))
                    .map(|e| e.target);
                assert_eq!(Some(d.step(s, &letter)), want);
            }
        }
        // The guards read back are the functions given, canonical, one per target.
        for s in d.states() {
            let mut given = edges[s.index()].clone();
            let mut back = d.edges(s).to_vec();
            given.sort_by_key(|e| e.target);
            back.sort_by_key(|e| e.target);
            assert_eq!(given.len(), back.len());
            for (x, y) in given.iter().zip(&back) {
                assert_eq!(x.target, y.target);
                assert!(x.guard.iff(&y.guard).is_true());
                assert_eq!(y.guard, crate::automaton::bdd_util::canonical(&y.guard));
            }
        }
    }

    #[test]
    fn build_reports_each_broken_invariant() {
        let ab = ab();
        let a = ab.literal(FluentId(0), true);
        let b = ab.literal(FluentId(1), true);
        let other = Alphabet::new(["x"]).unwrap();
        let cases: Vec<(DfaBuilder, InvalidDfa)> = vec![
            (
                Dfa::builder(ab.clone(), 0, StateId(0)),
                InvalidDfa::NoStates,
            ),
            (
                Dfa::builder(ab.clone(), 1, StateId(1)),
                InvalidDfa::NoSuchState(1),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
                    d.add_edge(StateId(0), ab.tt(), StateId(4));
                    d
                },
                InvalidDfa::NoSuchState(4),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
                    d.add_edge(StateId(3), ab.tt(), StateId(0));
                    d
                },
                InvalidDfa::NoSuchState(3),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
                    d.add_edge(StateId(0), a.clone(), StateId(0));
                    d.add_edge(StateId(0), a.or(&b), StateId(1));
                    d
                },
                InvalidDfa::Overlap(0, 0, 1),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
                    d.add_edge(StateId(0), a.clone(), StateId(0));
                    d
                },
                InvalidDfa::Incomplete(0),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
                    d.set_edges(
                        StateId(0),
                        vec![
                            Edge {
                                guard: a.clone(),
                                target: StateId(0),
                            },
                            Edge {
                                guard: a.not(),
                                target: StateId(0),
                            },
                        ],
                    );
                    d
                },
                InvalidDfa::DuplicateTarget(0, 0),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
                    d.set_edges(
                        StateId(0),
                        vec![Edge {
                            guard: ab.ff(),
                            target: StateId(0),
                        }],
                    );
                    d
                },
                InvalidDfa::EmptyGuard(0),
            ),
            (
                {
                    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
                    d.add_edge(StateId(0), other.tt(), StateId(0));
                    d
                },
                InvalidDfa::ForeignGuard(0),
            ),
        ];
        for (builder, want) in cases {
            assert_eq!(builder.build().unwrap_err(), want);
        }
    }
}
