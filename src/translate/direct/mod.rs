//! Direct translation by formula progression, symbolic over all letters at once.
//!
//! A state is a Boolean function over *obligations* — "formula ψ holds at the next position" —
//! plus the *memory* of past subformulas (their values at the previous position) and a `first`
//! flag. It is a BDD over variables laid out as `[fluents | first | memory | obligations]`, so a
//! state is kept up to propositional equivalence of its obligations.
//!
//! One step from state `S`: every obligation variable of `S` is replaced by the progression
//! `δ(ψ)` of its formula (a BDD over the fluents and the next obligations), the memory is updated
//! to the values the past subformulas take now, and the resulting BDD `T` is cut at the fluent
//! level: each distinct sub-diagram below the fluents is a successor state, and the part above
//! becomes the state's transition diagram. The alphabet's letters are never enumerated.
//!
//! The parts, one idea per file:
//! - [`progression`]: `δ` and the end-of-trace value of a formula, acceptance of a state;
//! - [`entailment`]: the syntactic proof that one formula implies another at the positions
//!   with a letter;
//! - [`implications`]: the obligations, the implications between them, closed literals and the
//!   order of the obligations' variables;
//! - [`absorb`]: unfolding a fixpoint without walking the obligations its literal absorbs;
//! - [`past`]: the memory of past subformulas and the transitions of states that carry it;
//! - [`kernel`]: the operations on oxidd's nodes that progression needs beyond oxidd's own
//!   (composition, an if-then-else above its arguments, restriction);
//! - [`cut`]: a transition cut into the shared diagram, and the states found;
//! - [`workspace`]: the BDD manager, its node table and the move to a larger one;
//! - [`node_map`]: memos keyed by node ids;
//! - this file: the driver, which expands the states breadth first.
//!
//! Invariants: state 0 is the initial state; a state's number is the order in which a cut first
//! met it, so two runs give the same automaton; every BDD of a run lives in the workspace's one
//! manager, and the memos keyed by node ids are cleared whenever the nodes keying them may die
//! (a move to a larger table, new implications, and, with past, every state).
//!
//! Costs: without past, a node's composition and acceptance are the same in every state and are
//! memoized for the whole run, so a new state usually costs the few nodes it does not share with
//! the states found before; with past, progressions read the memory and are recomputed per
//! state. biodivine's owned BDDs, used everywhere else, cost O(size) per operation and per
//! comparison, which would make this loop quadratic on formulas with many states: the reason
//! progression runs on oxidd (shared nodes, O(1) equality).

// A `Dd` hashes and compares by its manager and node; the interior mutability clippy sees is
// the node's reference count, which neither reads.
#![allow(clippy::mutable_key_type)]

mod absorb;
mod cut;
mod entailment;
mod implications;
mod kernel;
mod node_map;
mod past;
mod progression;
#[cfg(test)]
mod test_util;
mod workspace;

pub(crate) use workspace::Workspace;

use oxidd::bdd::BDDFunction as Dd;
use oxidd::{BooleanFunction, Function, Manager, ManagerRef};
use rustc_hash::FxHashMap;
use std::sync::Arc;

use self::cut::{Cuts, States};
use self::implications::Kind;
use self::kernel::node_id;
use self::node_map::NodeMap;
use self::past::{expand, memory_of};
use self::progression::Progress;
use self::workspace::move_to_larger;
use crate::alphabet::Alphabet;
use crate::automaton::diagram::SharedDfa;
use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Atom, Formula, Node};
use crate::translate::{TranslateConfig, TranslateError};

/// Why a run stopped early.
#[derive(Debug)]
enum Fail {
    /// The manager's node table is full: the run moves to a larger one (during set-up, it
    /// starts again in one).
    Full,
    Error(TranslateError),
}

impl From<oxidd::error::OutOfMemory> for Fail {
    fn from(_: oxidd::error::OutOfMemory) -> Self {
        Fail::Full
    }
}

type Res<T> = Result<T, Fail>;

/// Figures of one construction, for scaling studies.
pub(crate) struct Construction {
    pub peak_bdd_nodes: usize,
    pub obligations: usize,
    /// The constructed DFA is minimal already (so the translation does not minimize it again).
    pub minimal: bool,
    /// How many times progression moved its states to a larger node table.
    pub moves: usize,
}

/// The DFA of `f` (read at its last position when `at_last`, as a pure-past formula is), before
/// minimization, built by progression in `ws`, which earlier runs of the same translation may
/// have used; a node table too small for the run grows (up to the workspace's limit, then
/// [`TranslateError::OutOfNodes`]).
pub(crate) fn translate_direct(
    ws: &mut Workspace,
    arena: &mut Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
    at_last: bool,
) -> Result<(SharedDfa, Construction), TranslateError> {
    debug_assert_eq!(ws.fluents, alphabet.len());
    // A pure-past formula speaks of the last position: π ⊨ φ iff π, 0 ⊨ F(last ∧ φ). The
    // compositional strategy reads pure-past parts of a future formula at position 0 instead.
    let root = if at_last {
        let last = arena.intern(Node::Last);
        let body = arena.and2(last, f);
        arena.eventually(body)
    } else {
        f
    };
    let mut fluent_var = FxHashMap::default();
    for a in arena.atoms(root) {
        let name = arena.atom_name(a);
        let id = alphabet
            .fluent(name)
            .ok_or_else(|| TranslateError::UnknownFluent(name.to_owned()))?;
        fluent_var.insert(a, id.index());
    }
    let memory = memory_of(arena, root)?;
    let run = Run {
        root,
        fluent_var: &fluent_var,
        memory: &memory,
        has_past: arena.has_past(root),
        config,
    };
    // A table too small for the set-up itself (before any state is expanded) starts the run again.
    loop {
        match run.run(ws, arena) {
            Err(Fail::Full) => ws.grow()?,
            Err(Fail::Error(e)) => return Err(e),
            Ok(done) => return Ok(done),
        }
    }
}

/// What one run of progression needs besides the arena and the workspace.
struct Run<'a> {
    root: Formula,
    fluent_var: &'a FxHashMap<Atom, usize>,
    memory: &'a [Formula],
    has_past: bool,
    config: &'a TranslateConfig,
}

impl Run<'_> {
    fn run(&self, ws: &mut Workspace, arena: &mut Arena) -> Res<(SharedDfa, Construction)> {
        let (mut p, nodes_before) =
            Progress::new(arena, ws, self.fluent_var, self.memory, self.has_past)?;
        let first_var = p.first_var;

        // State 0 is the initial state, kept apart from every other state because it alone
        // decides the empty trace (a later state with the same obligations may accept where it
        // must not), unless its acceptance is that of its function (`States::initial_indexed`).
        // Without past, a formula's value at the end is a constant, so "the root holds here" is the
        // strong or weak obligation of the root by that value — the very variable that a later
        // state holding the root again has (`F φ` re-entering `F φ`), which makes the two
        // states one function; with past, end values read the memory, and the root is plain.
        let root_kind = match (self.has_past, p.at_end(self.root)) {
            (true, _) => Kind::Plain,
            (false, true) => Kind::Weak,
            (false, false) => Kind::Strong,
        };
        p.register(self.root, root_kind)?;
        p.discover(self.root)?;
        p.seal()?;
        let root_obligation = p.obligation(self.root, root_kind)?;
        let mut memos = std::mem::take(&mut p.ws.spare.memos);
        let accepts_at_end = p.accepting(&root_obligation, &mut memos.accepted);
        // With past, acceptance reads the memory, here that of the first position.
        memos.accepted.clear();
        let initial_accepting = match self.config.empty_trace {
            EmptyTrace::Exclude => false,
            EmptyTrace::Include => accepts_at_end,
        };
        let mut initial_state = root_obligation;
        if self.has_past {
            initial_state = initial_state.and(&p.ws.var[first_var])?;
            for i in 0..self.memory.len() {
                initial_state = initial_state.and(&p.ws.var[first_var + 1 + i].not()?)?;
            }
        }

        let initial_indexed = accepts_at_end == initial_accepting;
        let mut index = std::mem::take(&mut p.ws.spare.index);
        if initial_indexed {
            index.insert(initial_state.with_manager_shared(|_, e| node_id(e)), 0);
        }
        let mut states = States {
            function: vec![initial_state],
            index,
            initial_indexed,
            max: self.config.max_states,
            budget: self.config.max_memory,
        };
        let mut out = SharedDfa::default();
        let mut nodes_before = nodes_before;
        let mut moves = 0;
        let mut next = 0;
        let mut done = 0;
        while next < states.function.len() {
            let step = if p.has_past {
                done = out.diagram.len();
                let step = expand(
                    &mut p,
                    &mut states,
                    &mut out,
                    &mut memos,
                    next,
                    initial_accepting,
                );
                step.and_then(|()| states.within_budget(&out, p.ws.table_bytes()))
                    .map(|()| next += 1)
            } else {
                let at = (&mut next, &mut done);
                expand_all(
                    &mut p,
                    &mut states,
                    &mut out,
                    &mut memos,
                    at,
                    initial_accepting,
                )
            };
            match step {
                Ok(()) => {}
                Err(Fail::Full) => {
                    // The state is expanded again in the larger table, with the states found so
                    // far (those its partial cut found included: it finds them again, with the
                    // same numbers) and none of the diagram nodes its partial cut made.
                    out.diagram.truncate(done);
                    memos.clear();
                    nodes_before = move_to_larger(&mut p, &mut states)?;
                    moves += 1;
                }
                Err(e) => return Err(e),
            }
        }
        let nodes_after =
            p.ws.manager()?
                .with_manager_shared(|m| m.approx_num_inner_nodes());
        p.keep_tables(memos, states.index);
        Ok((
            out,
            Construction {
                peak_bdd_nodes: nodes_after.saturating_sub(nodes_before),
                obligations: p.obligations.len(),
                minimal: false,
                moves,
            },
        ))
    }
}

/// The memos of one run, valid for one manager: compositions, acceptance per node, and the
/// cut of transitions into diagram nodes (kept across states as long as the compositions whose
/// nodes key it: a sub-function below some fluents met again in another state's transition is
/// the same part of the diagram, and for states with many successors, such as the subsets of
/// `F a1 & … & F an`, most of a transition's cut is met again).
#[derive(Default)]
struct Memos {
    composed: NodeMap<Dd>,
    accepted: NodeMap<bool>,
    cuts: Cuts,
}

impl Memos {
    /// Empty every memo, at the cost of what it holds (see [`node_map`]).
    fn clear(&mut self) {
        self.forget_compositions();
        self.accepted.clear();
    }

    fn forget_compositions(&mut self) {
        self.composed.clear();
        self.cuts.clear();
    }
}

/// Without past: expand the states from `*next` on, as [`expand`] does, under one lock of the
/// manager for as many states as it can (each lock, and each handle on a function cloned and
/// dropped outside it, costs atomic counts: a tenth of nth_last's time); it is left
/// only to compute a missing progression. `*next` is the state being expanded and `*done` the
/// diagram's length before it, for the caller to resume after a full node table.
fn expand_all(
    p: &mut Progress<'_>,
    states: &mut States,
    out: &mut SharedDfa,
    memos: &mut Memos,
    (next, done): (&mut usize, &mut usize),
    initial_accepting: bool,
) -> Res<()> {
    loop {
        p.refresh_if_implied(memos);
        let table_bytes = p.ws.table_bytes();
        let handle = p.tt.clone();
        let step = handle.with_manager_shared(|m, _| -> Res<Option<usize>> {
            while *next < states.function.len() {
                *done = out.diagram.len();
                let own = m.clone_edge(states.function[*next].as_edge(m));
                let e = own.borrowed();
                let accepting = if *next == 0 {
                    initial_accepting
                } else {
                    p.accepting_in(m, e, &mut memos.accepted)
                };
                let root = p.cut_transition_in(m, e, memos, &mut out.diagram, states);
                m.drop_edge(own);
                match root? {
                    Ok(root) => {
                        out.accepting.push(accepting);
                        out.roots.push(root);
                        *next += 1;
                        states.within_budget(out, table_bytes)?;
                    }
                    Err(i) => return Ok(Some(i)),
                }
            }
            Ok(None)
        })?;
        match step {
            None => return Ok(()),
            Some(i) => p.progress_obligation(i)?,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::{Algorithm, minimize_shared};
    use crate::translate::direct::test_util::{fresh, parsed};

    /// A later state with the initial state's function is the initial state itself exactly
    /// when their acceptance agrees; the constructed DFAs here are then minimal as built (state
    /// counts: 2^(n+1) for `F(p ∧ X^n last)`; `G a` keeps its initial state apart only when
    /// the empty trace is excluded, since the state reached on `a` accepts it).
    #[test]
    fn the_initial_state_is_kept_apart_only_when_its_acceptance_differs() {
        let cases = [
            ("F(p & X[!] X[!] last)", EmptyTrace::Exclude, 8),
            ("F(p & X[!] X[!] last)", EmptyTrace::Include, 8),
            ("G a", EmptyTrace::Exclude, 3),
            ("G a", EmptyTrace::Include, 2),
            // Initial o_U (again on a ∧ ¬b), o_c, o_U ∨ o_c, and the two sinks.
            ("a U (b & X[!] c)", EmptyTrace::Include, 5),
        ];
        for (text, empty_trace, states) in cases {
            let (mut arena, f, alphabet, _) = parsed(text);
            let config = TranslateConfig {
                empty_trace,
                ..TranslateConfig::default()
            };
            let (raw, _) = fresh(&mut arena, f, &alphabet, &config);
            assert_eq!(raw.num_states(), states, "{text} {empty_trace:?}");
            let minimal = minimize_shared(raw, Algorithm::Moore);
            assert_eq!(minimal.num_states(), states, "{text} {empty_trace:?}");
        }
    }
}
