//! The `Dfa` type: explicit states whose transition function is one shared multi-terminal
//! decision diagram over an [`Alphabet`].
//!
//! Each state has a root in one hash-consed table of decision nodes (the crate-internal
//! `diagram` module); a node tests a fluent, and the leaves are target states. This is the only
//! representation of transitions: translations and minimizations produce it directly,
//! hand-built DFAs get it from a [`DfaBuilder`] (which checks and folds explicit guards), and
//! every query, product, export and compiled stepping form reads it.
//!
//! Invariants (checked by [`Dfa::validate`], which tests and debug builds call):
//! - the DFA has a state, the initial state exists, and every leaf names a state;
//! - the diagram is reduced (no node with equal children), shared (no two equal nodes), ordered
//!   (variables increase along every path, and every variable is a fluent of the alphabet), and
//!   stored children first;
//! - hence the DFA is complete and deterministic: every letter leads from every state along one
//!   path to one target.
//!
//! Costs: [`Dfa::step`] walks one root-to-leaf path (no BDD operation, no allocation);
//! [`Dfa::successors`] walks one state's part of the diagram; [`Dfa::num_edges`] is computed once
//! from the diagram without listing edges. Per-edge BDD guards ([`Dfa::edges`]) are an on-demand
//! view, built per state on first use and costly for DFAs with many edges (one biodivine BDD
//! each); nothing in the library asks for them.
//!
//! The state reached after reading a prefix is accepting iff the prefix is in the language; the
//! initial state stands for the empty word. Queries that need graph algorithms (distances,
//! reachability, sinks) run on the diagram and never look at individual letters, so their
//! cost follows the number of nodes and states, not 2^fluents.

pub(crate) mod backing;
pub(crate) mod bdd_util;
mod builder;
pub(crate) mod diagram;
mod guards;
mod isop;
pub(crate) mod labels;
mod queries;
mod unique;

use std::sync::{Arc, OnceLock};

use biodivine_lib_bdd::Bdd;
use rustc_hash::{FxHashMap, FxHashSet};

use crate::alphabet::Alphabet;
use backing::Backing;
use diagram::{Diagram, Ref};

pub use builder::DfaBuilder;
pub use queries::Distances;

/// The node visits the statistics spend at most counting edges (about half a second): past
/// them, `edges` is reported as unknown rather than counted.
pub const EDGE_COUNT_WORK: usize = 1 << 27;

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
    /// A guard of the state is a BDD over another number of variables than the alphabet has.
    #[error("state {0}: a guard is not over the DFA's alphabet")]
    ForeignGuard(u32),
    /// A node of the transition diagram breaks an invariant.
    #[error("transition diagram node {node}: {problem}")]
    Diagram {
        /// The node's index.
        node: u32,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The root of a state is not a node of the diagram.
    #[error("state {0}: its root is not a node of the transition diagram")]
    BadRoot(u32),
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
/// let mut b = Dfa::builder(ab.clone(), 2, StateId(0));
/// b.add_edge(StateId(0), a.not(), StateId(0));
/// b.add_edge(StateId(0), a.clone(), StateId(1));
/// b.add_edge(StateId(1), ab.tt(), StateId(1));
/// b.set_accepting(StateId(1), true);
/// let dfa = b.build().unwrap();
/// assert!(dfa.accepts(&[vec![false], vec![true]]));
/// assert!(!dfa.accepts(&[vec![false]]));
/// assert_eq!(dfa.successors(StateId(0)), vec![StateId(0), StateId(1)]);
/// ```
#[derive(Clone, Debug)]
pub struct Dfa {
    alphabet: Arc<Alphabet>,
    initial: StateId,
    accepting: Vec<bool>,
    transitions: Arc<Backing>,
    /// Each state's edges, built on first use (the outer table too).
    guards: OnceLock<Box<[OnceLock<Vec<Edge>>]>>,
    names: Option<Vec<String>>,
}

impl Dfa {
    /// A builder for a DFA with `states` states (none accepting, no edges yet) and the given
    /// initial state; see [`DfaBuilder`].
    pub fn builder(alphabet: Arc<Alphabet>, states: usize, initial: StateId) -> DfaBuilder {
        DfaBuilder::new(alphabet, states, initial)
    }

    /// A DFA over a diagram whose leaves are state ids; the caller guarantees the invariants.
    pub(crate) fn from_parts(
        alphabet: Arc<Alphabet>,
        diagram: Diagram,
        roots: Vec<Ref>,
        accepting: Vec<bool>,
        initial: StateId,
        names: Option<Vec<String>>,
    ) -> Dfa {
        debug_assert_eq!(roots.len(), accepting.len());
        let backing = Backing::new(diagram, roots, alphabet.len() as u16);
        let dfa = Dfa {
            alphabet,
            initial,
            accepting,
            transitions: Arc::new(backing),
            guards: OnceLock::new(),
            names,
        };
        debug_assert_eq!(dfa.validate(), Ok(()));
        dfa
    }

    /// Mark a state accepting or not (the transitions stay as they are).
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

    /// True when every state has a name.
    pub fn has_state_names(&self) -> bool {
        self.names
            .as_ref()
            .is_some_and(|n| n.len() >= self.num_states())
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

    /// Per state, whether it is accepting.
    pub(crate) fn acceptance(&self) -> &[bool] {
        &self.accepting
    }

    /// Number of accepting states.
    pub fn num_accepting(&self) -> usize {
        self.accepting.iter().filter(|&&a| a).count()
    }

    /// The edges leaving `s`, one per target with its guard as a biodivine BDD, targets in the
    /// order of [`Dfa::successors`].
    ///
    /// An on-demand view: the guards of a state are read off the diagram the first time they
    /// are asked for (O(nodes that reach each target) and one BDD allocation per edge) and kept.
    /// For a DFA with millions of edges, asking for every state's guards costs far more than the
    /// translation did; the exports, statistics and stepping forms never do.
    pub fn edges(&self, s: StateId) -> &[Edge] {
        let table = self.guards.get_or_init(|| {
            (0..self.num_states())
                .map(|_| OnceLock::new())
                .collect::<Vec<_>>()
                .into_boxed_slice()
        });
        table[s.index()].get_or_init(|| self.transitions.edges(s, &self.alphabet))
    }

    /// How many states' guards have been built from this DFA's diagram so far (by
    /// [`Dfa::edges`]; clones share the count). Lets a caller check that some work built none.
    pub fn guards_built(&self) -> usize {
        self.transitions.guards_built()
    }

    /// The distinct targets of `s`, in the order a walk of its diagram meets them (false
    /// branches first). O(nodes of the state's diagram).
    pub fn successors(&self, s: StateId) -> Vec<StateId> {
        self.transitions.targets(s)
    }

    /// Total number of edges (distinct targets summed over states), computed from the diagram
    /// once and kept; no edge is listed. Cost: the smaller of the states' diagram sizes summed
    /// and nodes × states / 64, which for DFAs with astronomically many edges (conj_f past
    /// n = 16: 3^n) is far more than the translation; see [`Dfa::num_edges_within`].
    pub fn num_edges(&self) -> usize {
        self.transitions.num_edges()
    }

    /// [`Dfa::num_edges`] when counting takes at most `work` node visits (or was done before),
    /// else `None`. [`EDGE_COUNT_WORK`] is what the statistics allow.
    pub fn num_edges_within(&self, work: usize) -> Option<usize> {
        self.transitions.num_edges_within(work)
    }

    /// Nodes of the shared transition diagram (the measure MONA and Spot report for their
    /// shared multi-terminal BDDs; leaves not counted).
    pub fn diagram_nodes(&self) -> usize {
        self.transitions.nodes()
    }

    /// The shared transition diagram.
    pub(crate) fn backing(&self) -> &Backing {
        &self.transitions
    }

    /// The successor of `s` on a letter (one bool per fluent, in alphabet order; fluents past
    /// the letter's end read as false).
    #[inline]
    pub fn step(&self, s: StateId, letter: &[bool]) -> StateId {
        self.transitions.step(s, letter)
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

    /// Check the invariants listed in the module documentation. O(nodes + states).
    pub fn validate(&self) -> Result<(), InvalidDfa> {
        let n = self.num_states();
        if n == 0 {
            return Err(InvalidDfa::NoStates);
        }
        if self.initial.index() >= n {
            return Err(InvalidDfa::NoSuchState(self.initial.0));
        }
        let b = &self.transitions;
        let nodes = b.diagram.nodes();
        let fault = |node: usize, problem| InvalidDfa::Diagram {
            node: node as u32,
            problem,
        };
        let mut seen = FxHashSet::default();
        for (i, node) in nodes.iter().enumerate() {
            if node.var as usize >= self.alphabet.len() {
                return Err(fault(i, "tests a variable that is not a fluent"));
            }
            if node.lo == node.hi {
                return Err(fault(i, "both children are equal"));
            }
            for c in [node.lo, node.hi] {
                match c.target() {
                    Some(t) if t as usize >= n => return Err(InvalidDfa::NoSuchState(t)),
                    Some(_) => {}
                    None if c.index() >= i => {
                        return Err(fault(i, "a child is not stored before it"));
                    }
                    None if nodes[c.index()].var <= node.var => {
                        return Err(fault(i, "a child does not test a later variable"));
                    }
                    None => {}
                }
            }
            if !seen.insert((node.var, node.lo, node.hi)) {
                return Err(fault(i, "repeats an earlier node"));
            }
        }
        if b.roots.len() != n {
            return Err(InvalidDfa::BadRoot(b.roots.len().min(n) as u32));
        }
        for (s, r) in b.roots.iter().enumerate() {
            let ok = match r.target() {
                Some(t) => (t as usize) < n,
                None => r.index() < nodes.len(),
            };
            if !ok {
                return Err(InvalidDfa::BadRoot(s as u32));
            }
        }
        Ok(())
    }

    /// Keep only the states reachable from the initial state, renumbered breadth-first from
    /// the initial state (each state's targets in [`Dfa::successors`] order), so printed
    /// artefacts are stable. O(nodes + states).
    pub fn reachable_part(&self) -> Dfa {
        let b = &self.transitions;
        let (order, _, used) = diagram::bfs_numbering(&b.diagram, &b.roots, self.initial.0);
        let identity = order.len() == self.num_states()
            && order.iter().enumerate().all(|(i, &s)| s as usize == i)
            && used.iter().all(|&u| u);
        if identity {
            return self.clone();
        }
        diagram::SharedDfa::from_dfa(self).into_dfa(&self.alphabet)
    }

    /// The states reachable from the initial state, in breadth-first order (each state's
    /// targets in [`Dfa::successors`] order). O(nodes + states).
    pub fn bfs_order(&self) -> Vec<StateId> {
        let b = &self.transitions;
        diagram::bfs_numbering(&b.diagram, &b.roots, self.initial.0)
            .0
            .into_iter()
            .map(StateId)
            .collect()
    }
}

/// Two DFAs are equal when they have the same fluents in the same order, the same initial
/// state, the same accepting states, the same state names (or both none), and every state has
/// the same successor on every letter. Diagrams are reduced and ordered, so the last is a
/// structural comparison of the two diagrams: O(nodes).
impl PartialEq for Dfa {
    fn eq(&self, other: &Dfa) -> bool {
        if !self.alphabet.same_as(&other.alphabet)
            || self.initial != other.initial
            || self.accepting != other.accepting
            || self.has_state_names() != other.has_state_names()
        {
            return false;
        }
        let names_equal = self
            .states()
            .all(|s| !self.has_state_names() || self.state_name(s) == other.state_name(s));
        if !names_equal {
            return false;
        }
        let (x, y) = (self.backing(), other.backing());
        let mut same: FxHashMap<Ref, Ref> = FxHashMap::default();
        let mut stack: Vec<(Ref, Ref)> = x
            .roots
            .iter()
            .copied()
            .zip(y.roots.iter().copied())
            .collect();
        while let Some((a, b)) = stack.pop() {
            match (a.target(), b.target()) {
                (Some(s), Some(t)) if s == t => continue,
                (None, None) => {}
                _ => return false,
            }
            match same.get(&a) {
                Some(&known) if known == b => continue,
                Some(_) => return false,
                None => {
                    same.insert(a, b);
                }
            }
            let (na, nb) = (x.diagram.node(a), y.diagram.node(b));
            if na.var != nb.var {
                return false;
            }
            stack.push((na.lo, nb.lo));
            stack.push((na.hi, nb.hi));
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{Dialect, parse_formula};
    use crate::translate::{TranslateConfig, translate};

    fn translated(text: &str) -> Dfa {
        let mut arena = crate::syntax::Arena::new();
        let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
        translate(&arena, f, &TranslateConfig::default()).unwrap()
    }

    fn letters(n: usize) -> Vec<Vec<bool>> {
        (0..1u32 << n)
            .map(|bits| (0..n).map(|i| bits >> i & 1 == 1).collect())
            .collect()
    }

    /// The guards built on demand agree with the diagram's `step` and `successors` on every
    /// letter, and are counted.
    #[test]
    fn guards_agree_with_the_diagram() {
        let d = translated("G(a -> F b) & (c U (a & X[!] b)) & F(c & !a)");
        d.validate().unwrap();
        let n = d.alphabet().len();
        assert_eq!(d.guards_built(), 0);
        let edges: usize = d.states().map(|s| d.successors(s).len()).sum();
        assert_eq!(d.num_edges(), edges);
        assert_eq!(d.guards_built(), 0, "counting edges builds no guard");
        for s in d.states() {
            let targets: Vec<StateId> = d.edges(s).iter().map(|e| e.target).collect();
            assert_eq!(targets, d.successors(s));
            for l in letters(n) {
                let by_guard = d
                    .edges(s)
                    .iter()
                    .find(|e| crate::alphabet::eval_bdd(&e.guard, &l))
                    .map(|e| e.target);
                assert_eq!(by_guard, Some(d.step(s, &l)));
            }
        }
        assert_eq!(d.guards_built(), d.num_states());
    }

    /// Equality compares transition functions, not node numbers: a DFA rebuilt from its own
    /// guards is equal to it, and changing one target or one acceptance makes it differ.
    #[test]
    fn equality_is_by_function() {
        let d = translated("(a U b) & F(c & X[!] a)");
        let rebuild = |retarget: Option<StateId>| {
            let mut b = Dfa::builder(d.alphabet().clone(), d.num_states(), d.initial());
            for s in d.states() {
                let mut edges = d.edges(s).to_vec();
                if let (Some(t), true) = (retarget, s == d.initial()) {
                    edges = vec![Edge {
                        guard: d.alphabet().tt(),
                        target: t,
                    }];
                }
                b.set_edges(s, edges);
                b.set_accepting(s, d.is_accepting(s));
            }
            b.build().unwrap()
        };
        assert_eq!(rebuild(None), d);
        assert_ne!(rebuild(Some(d.initial())), d);
        let mut flipped = d.clone();
        flipped.set_accepting(StateId(0), !d.is_accepting(StateId(0)));
        assert_ne!(flipped, d);
    }

    /// Moving the initial state leaves unreachable states; the reachable part drops them and
    /// their nodes, and keeps the language.
    #[test]
    fn reachable_part_drops_unreachable_states_and_nodes() {
        let d = translated("G(a -> F b) & F(c & X[!] a)");
        for s in d.states() {
            let mut moved = d.clone();
            moved.set_initial(s);
            let r = moved.reachable_part();
            r.validate().unwrap();
            assert_eq!(r.num_states(), moved.bfs_order().len());
            assert!(r.diagram_nodes() <= d.diagram_nodes());
            assert!(crate::product::equivalent(&r, &moved).unwrap().is_none());
        }
        assert_eq!(d.reachable_part(), d);
    }
}
