//! The BDD manager that the progression runs of a translation share, its node table, and the
//! move of a run to a larger one.
//!
//! One manager for all the runs of a translation, and for the translations of one
//! [`crate::translate::Translator`] while its table is the small one, because creating one
//! starts its worker and garbage-collection threads (about 0.15 ms, measured), which the
//! compositional strategy would otherwise pay once per temporal part and a user translating
//! many small formulas once per formula. Its variables are the fluents, then each run's block
//! (`first` flag, memory, obligations); a translation claims them afresh from the first, so the
//! manager has as many variables as the largest translation claimed, not the sum
//! ([`Workspace::reuse`] collects the last translation's nodes first, so that node counts and
//! results do not depend on it). When the node table is full, the run copies its states out of
//! the manager, makes one with a larger table, rebuilds them there with its block right after
//! the fluents, and goes on; a workspace whose table grew is not kept after its translation.
//!
//! The tables keyed by node ids that a run fills (its memos, the state index, the closed
//! literals' nodes) are kept here, emptied, for the next run: their slots reach the manager's
//! largest node id, which grows with every run of a translation, so tables made anew per run
//! would cost each of the compositional strategy's parts the size of all the parts before it
//! (breakout_r2 n = 1,280: 1,280 parts, ten thousand nodes, and a quarter of its time in making,
//! zeroing and freeing tables that each part filled with a few dozen entries).
//!
//! Invariants: a variable's level is its index (the manager never reorders); after a move the
//! states keep their numbers and the obligations their indices; the kept tables are empty.
//!
//! Costs: a move copies every state's function once (a pass over their nodes); the tables grow
//! 2^16 → 2^28 → ×4, so moves are rare, each no larger than half the memory budget affords at
//! [`NODE_BYTES`] a node (the node and the memos indexed by it): a table that is full at that
//! size ends the run with the budget's error, before the allocator is asked for more.

use oxidd::bdd::{BDDFunction as Dd, BDDManagerRef};
use oxidd::util::Ref as DdRef;
use oxidd::{BooleanFunction, Function, HasLevel, InnerNode, Manager, ManagerRef, Node as DdNode};
use oxidd_core::LevelView;
use rustc_hash::FxHashMap;

use super::cut::States;
use super::kernel::{DdEdge, Mgr, node_id};
use super::node_map::{NodeIndex, NodeMap};
use super::progression::Progress;
use super::{Fail, Memos, Res};
use crate::alphabet::Alphabet;
use crate::budget::{MemoryBudget, OutOfMemory};
use crate::translate::TranslateError;

/// Node tables: a small one first, then a large one when it fills, then 4× larger. oxidd
/// allocates a table of 2 MiB or more (2^17 nodes of 16 bytes) on transparent huge pages, whose
/// first touch zeroes 2 MiB: a manager with such a table is 0.2–0.3 ms slower to make and use
/// than one just under the threshold, most of a small translation. A run
/// that fills the small table moves its states to the large one ([`move_to_larger`]). The
/// large table is only reserved (4 GiB of address space; pages are touched as nodes are made):
/// a second move, of 2^26 nodes, would cost nth_last n = 24 about 50 s (135 s against 86 s).
pub(super) const SMALL_NODES: usize = 1 << 16;

pub(super) const LARGE_NODES: usize = 1 << 28;

pub(super) const GROWTH: usize = 4;

pub(super) const MAX_NODES: usize = 1 << 31;

/// The BDD manager that the progression runs of a translation share, with the functions of
/// the variables claimed so far (the fluents first, then each run's block); see the module
/// documentation for why it is shared and kept.
pub(crate) struct Workspace {
    pub(super) fluents: usize,
    /// Node table size of the next manager, and the largest allowed.
    pub(super) nodes: usize,
    pub(super) max_nodes: usize,
    /// What the node table may take, counted at [`NODE_BYTES`] a node.
    pub(super) budget: MemoryBudget,
    pub(super) manager: Option<BDDManagerRef>,
    /// The function of each claimed variable, by level (the manager never reorders).
    pub(super) var: Vec<Dd>,
    /// Empty tables for the next run (see the module documentation).
    pub(super) spare: Spare,
}

/// The tables keyed by node ids of one run, empty between runs: the memos of the expansion,
/// the state index, the nodes of the closed literals and the restrictions of progressions.
#[derive(Default)]
pub(super) struct Spare {
    pub(super) memos: Memos,
    pub(super) index: NodeIndex,
    pub(super) closed_of: NodeIndex,
    pub(super) restricted: [NodeMap<Dd>; 2],
}

impl Progress<'_> {
    /// Give the run's tables back to the workspace, emptied (each clear costs what the run set
    /// in it), for its next run.
    pub(super) fn keep_tables(&mut self, mut memos: Memos, mut index: NodeIndex) {
        memos.clear();
        index.clear();
        let mut closed_of = std::mem::take(&mut self.closed_of);
        closed_of.clear();
        let mut restricted = std::mem::take(&mut self.restricted);
        restricted.iter_mut().for_each(NodeMap::clear);
        self.ws.spare = Spare {
            memos,
            index,
            closed_of,
            restricted,
        };
    }
}

impl Workspace {
    /// A workspace for translations over `alphabet` whose node table stays within `budget`
    /// (no manager is made until one is needed).
    pub(crate) fn new(alphabet: &Alphabet, budget: MemoryBudget) -> Workspace {
        let mut ws = Workspace::with_nodes(alphabet, SMALL_NODES, MAX_NODES);
        ws.nodes = initial_nodes(budget);
        ws.budget = budget;
        ws
    }

    pub(super) fn with_nodes(alphabet: &Alphabet, nodes: usize, max_nodes: usize) -> Workspace {
        Workspace {
            fluents: alphabet.len(),
            nodes,
            max_nodes,
            budget: MemoryBudget::UNLIMITED,
            manager: None,
            var: Vec::new(),
            spare: Spare::default(),
        }
    }

    /// The manager, made with the fluent variables if there is none.
    pub(super) fn manager(&mut self) -> Res<BDDManagerRef> {
        if self.manager.is_none() {
            self.manager = Some(oxidd::bdd::new_manager(self.nodes, 1 << 12, 1));
            self.var.clear();
            self.add_vars(self.fluents)?;
        }
        Ok(self.manager.clone().expect("made above"))
    }

    /// The manager's constants `tt` and `ff`, the node id of `tt` and the manager's node count
    /// (`approx_num_inner_nodes`, one counter: the exact count locks every level), making the
    /// manager if there is none. No handle on the manager is kept: after a move the full one
    /// must be freed.
    pub(super) fn constants(&mut self) -> Res<(Dd, Dd, u32, usize)> {
        let (tt, ff, nodes) = self
            .manager()?
            .with_manager_shared(|m| (Dd::t(m), Dd::f(m), m.approx_num_inner_nodes()));
        let tt_id = tt.with_manager_shared(|_, e| node_id(e));
        Ok((tt, ff, tt_id, nodes))
    }

    /// Claim the `n` variables after those claimed so far: the manager's own where it has
    /// them (left by an earlier translation, see [`Workspace::reuse`]), new ones at the
    /// bottom of the order where it has not.
    pub(super) fn add_vars(&mut self, n: usize) -> Res<()> {
        let manager = self
            .manager
            .as_ref()
            .expect("variables are added to a manager");
        let first = self.var.len() as u32;
        let end = first + n as u32;
        let fresh = manager.with_manager_exclusive(|m| {
            let missing = end.saturating_sub(m.num_vars());
            m.add_vars(missing);
            oxidd::util::AllocResult::from_iter((first..end).map(|v| Dd::var(m, v)))
        })?;
        self.var.extend::<Vec<Dd>>(fresh);
        Ok(())
    }

    /// Whether to keep this workspace after its translation: its node table is still the one
    /// it started with (a grown one is freed at once, not held between translations).
    pub(crate) fn worth_keeping(&self) -> bool {
        self.nodes == initial_nodes(self.budget) && self.max_nodes == MAX_NODES
    }

    /// Make this workspace ready for another translation, over `alphabet` within `budget`, as
    /// if new: the functions of the last one are collected, the manager keeps its variables
    /// (their roles are claimed afresh, the fluents first) and its threads. `false`, and the
    /// workspace is to be dropped, when its node table is not the one a new workspace would
    /// start with (it grew, or the budget differs): a large table is not kept alive between
    /// translations.
    pub(crate) fn reuse(&mut self, alphabet: &Alphabet, budget: MemoryBudget) -> bool {
        if self.nodes != initial_nodes(budget) || !self.worth_keeping() {
            return false;
        }
        self.budget = budget;
        self.fluents = alphabet.len();
        self.var.clear();
        let Some(manager) = &self.manager else {
            return true;
        };
        manager.with_manager_shared(|m| m.gc());
        self.add_vars(self.fluents).is_ok()
    }

    /// Drop the full manager so that the next one is larger: as large as the growth rule says,
    /// but no larger than half the memory budget affords ([`NODE_BYTES`] a node); an error when the
    /// table is at the node limit or the budget affords no larger one.
    pub(super) fn grow(&mut self) -> Result<(), TranslateError> {
        self.manager = None;
        self.var.clear();
        if self.nodes >= self.max_nodes {
            return Err(TranslateError::OutOfNodes(self.nodes));
        }
        // The small table grows to the large one, any other (a large one, or one the budget
        // made smaller) four times.
        let wanted = if self.nodes <= SMALL_NODES {
            LARGE_NODES
        } else {
            self.nodes.saturating_mul(GROWTH)
        }
        .min(self.max_nodes);
        let next = wanted.min(affordable_nodes(self.budget));
        if next <= self.nodes {
            // The table may take half the budget, so a table of `wanted` nodes needs twice
            // its bytes: more than the budget, since `wanted` is past what half of it affords.
            return Err(OutOfMemory {
                what: "the BDD node table with as much again for its states",
                needed: (wanted as u64).saturating_mul(2 * NODE_BYTES),
                budget: self.budget,
            }
            .into());
        }
        self.nodes = next;
        Ok(())
    }

    /// The bytes the node table and the memos indexed by its nodes may take.
    pub(super) fn table_bytes(&self) -> u64 {
        (self.nodes as u64).saturating_mul(NODE_BYTES)
    }
}

/// The bytes a node of the table is counted for: the node itself (16 bytes) and the memos of
/// progression indexed by its id (compositions, acceptance, cuts, the state index), up to 48.
pub(super) const NODE_BYTES: u64 = 64;

/// The node table a new workspace starts with under `budget`.
fn initial_nodes(budget: MemoryBudget) -> usize {
    SMALL_NODES.min(affordable_nodes(budget))
}

/// The most nodes whose table half of `budget` affords (the other half is for the states and
/// the transition diagram), at least 16, the smallest table oxidd is given.
fn affordable_nodes(budget: MemoryBudget) -> usize {
    usize::try_from(budget.bytes() / 2 / NODE_BYTES)
        .unwrap_or(usize::MAX)
        .max(16)
}

/// State functions outside any manager: nodes children first, each `(level, then, else)` with
/// children as indices into `nodes` or the constants [`P_TRUE`] and [`P_FALSE`].
pub(super) struct Portable {
    pub(super) nodes: Vec<(u32, u32, u32)>,
    pub(super) roots: Vec<u32>,
}

pub(super) const P_TRUE: u32 = u32::MAX;

pub(super) const P_FALSE: u32 = u32::MAX - 1;

impl Portable {
    pub(super) fn export(functions: &[Dd], tt_id: u32) -> Portable {
        let mut out = Portable {
            nodes: Vec::new(),
            roots: Vec::with_capacity(functions.len()),
        };
        let Some(first) = functions.first() else {
            return out;
        };
        let mut index: FxHashMap<u32, u32> = FxHashMap::default();
        first.with_manager_shared(|m, _| {
            for f in functions {
                let root = out.node(m, f.as_edge(m), tt_id, &mut index);
                out.roots.push(root);
            }
        });
        out
    }

    pub(super) fn node<'id>(
        &mut self,
        m: &Mgr<'id>,
        e: DdRef<'_, DdEdge<'id>>,
        tt_id: u32,
        index: &mut FxHashMap<u32, u32>,
    ) -> u32 {
        let id = node_id(e);
        if let Some(&i) = index.get(&id) {
            return i;
        }
        let i = match m.get_node(e) {
            DdNode::Terminal(_) if id == tt_id => P_TRUE,
            DdNode::Terminal(_) => P_FALSE,
            DdNode::Inner(node) => {
                let (hi, lo) = Dd::cofactors_node((), node);
                let (h, l) = (
                    self.node(m, hi, tt_id, index),
                    self.node(m, lo, tt_id, index),
                );
                self.nodes.push((node.level(), h, l));
                self.nodes.len() as u32 - 1
            }
        };
        index.insert(id, i);
        i
    }

    /// The functions again, each node at level `level(l)` for its old level `l`, made directly
    /// in the new manager's unique table (its children are made first and lie below it, as
    /// they did), under one lock.
    pub(super) fn import(&self, tt: &Dd, ff: &Dd, level: impl Fn(u32) -> u32) -> Res<Vec<Dd>> {
        tt.with_manager_shared(|m, _| {
            let mut built: Vec<Dd> = Vec::with_capacity(self.nodes.len());
            for &(l, h, e) in &self.nodes {
                let child = |i: u32| match i {
                    P_TRUE => tt.as_edge(m),
                    P_FALSE => ff.as_edge(m),
                    i => built[i as usize].as_edge(m),
                };
                let level = level(l);
                let node = <Mgr<'_> as Manager>::InnerNode::new(
                    level,
                    [m.clone_edge(child(h)), m.clone_edge(child(e))],
                );
                let f = m.level(level).get_or_insert(node)?;
                built.push(Dd::from_edge(m, f));
            }
            let get = |i: u32| match i {
                P_TRUE => tt.clone(),
                P_FALSE => ff.clone(),
                i => built[i as usize].clone(),
            };
            Ok(self.roots.iter().map(|&r| get(r)).collect())
        })
    }
}

/// Move the run to a manager with a larger node table, keeping every state found and every
/// obligation: the states' functions are copied out of the full manager and rebuilt in the new
/// one, with the run's block of variables first after the fluents. Returns the new manager's
/// node count before the states were rebuilt (the base of the run's node statistic).
pub(super) fn move_to_larger(p: &mut Progress<'_>, states: &mut States) -> Res<usize> {
    let portable = Portable::export(&states.function, p.tt_id);
    states.function.clear();
    states.index.clear();
    p.forget_progressions();
    let old_first = p.first_var as u32;
    loop {
        p.ws.grow().map_err(Fail::Error)?;
        match rebuild(p, &portable, old_first) {
            Ok((functions, before)) => {
                let first = if states.initial_indexed { 0 } else { 1 };
                for (i, f) in functions.iter().enumerate().skip(first) {
                    let id = f.with_manager_shared(|_, e| node_id(e));
                    states.index.insert(id, i as u32);
                }
                states.function = functions;
                return Ok(before);
            }
            Err(Fail::Full) => continue,
            Err(e) => return Err(e),
        }
    }
}

/// The states of `portable` in the workspace's new manager, with the run's block (which began
/// at `old_first`) right after the fluents; and the manager's node count before them.
pub(super) fn rebuild(
    p: &mut Progress<'_>,
    portable: &Portable,
    old_first: u32,
) -> Res<(Vec<Dd>, usize)> {
    let (tt, ff, tt_id, before) = p.ws.constants()?;
    (p.tt, p.ff, p.tt_id) = (tt, ff, tt_id);
    p.first_var = p.ws.var.len();
    p.ws.add_vars(1 + p.memory.len() + p.obligations.len())?;
    p.close()?;
    let (fluents, first) = (p.ws.fluents as u32, p.first_var as u32);
    let level = |l: u32| {
        if l < fluents {
            l
        } else {
            l - old_first + first
        }
    };
    Ok((portable.import(&p.tt, &p.ff, level)?, before))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::{Algorithm, minimize_shared};
    use crate::translate::TranslateConfig;
    use crate::translate::direct::test_util::{fresh, nth_last, parsed, run};
    use crate::translate::direct::translate_direct;

    #[test]
    fn a_full_node_table_is_retried_larger_with_the_same_result() {
        let (_, _, alphabet) = nth_last(0);
        let roomy = run(&mut Workspace::new(&alphabet, MemoryBudget::UNLIMITED), 7).unwrap();
        let mut tight = Workspace::with_nodes(&alphabet, 16, 1 << 20);
        let retried = run(&mut tight, 7).unwrap();
        assert!(
            tight.nodes > 16,
            "the first table was too small and had to grow"
        );
        // The state {F(p ∧ X^7 last)} reached later is the initial state itself.
        assert_eq!(retried.num_states(), 1 << 8);
        assert_eq!(retried.roots, roomy.roots);
        assert_eq!(retried.accepting, roomy.accepting);
        assert_eq!(retried.diagram.nodes(), roomy.diagram.nodes());
    }

    /// Tables big enough to start a run but not to finish it make progression move its states
    /// to a larger table mid-run (not start over); the result must be the very diagram, state
    /// numbering and acceptance of a roomy run, with past operators and LDLf too (their states
    /// hold the `first` flag and memory, whose variables move with them), and after another
    /// run in the same workspace (the moved variables then change levels).
    #[test]
    fn moving_to_a_larger_table_mid_run_changes_nothing() {
        let formulas = [
            "F(p & X[!] X[!] X[!] X[!] X[!] X[!] X[!] last)",
            "G(a -> O b) & F(c & Y a)",
            "<(a ; b)* ; c>tt | G(a -> F b)",
        ];
        let mut moves = 0;
        for text in formulas {
            let (mut arena, f, alphabet, names) = parsed(text);
            let config = TranslateConfig::default();
            let (roomy, _) = fresh(&mut arena.clone(), f, &alphabet, &config);
            // A run before it in the same workspace (as in the compositional strategy) puts its
            // variables after that run's block, and a move puts them right after the fluents.
            let earlier = arena.atom_formula(&names[0]);
            let earlier = arena.eventually(earlier);
            for first in [24, 32, 48, 64, 96, 128, 192, 256] {
                let mut ws = Workspace::with_nodes(&alphabet, first, 1 << 20);
                translate_direct(
                    &mut ws,
                    &mut arena.clone(),
                    earlier,
                    &alphabet,
                    &config,
                    false,
                )
                .unwrap();
                let (tight, c) =
                    translate_direct(&mut ws, &mut arena.clone(), f, &alphabet, &config, false)
                        .unwrap();
                moves += c.moves;
                assert_eq!(tight.roots, roomy.roots, "{text}, first table {first}");
                assert_eq!(
                    tight.accepting, roomy.accepting,
                    "{text}, first table {first}"
                );
                assert_eq!(tight.diagram.nodes(), roomy.diagram.nodes(), "{text}");
            }
        }
        assert!(moves > 5, "the tight tables moved mid-run ({moves} moves)");
    }

    #[test]
    fn a_node_table_that_cannot_grow_enough_is_a_typed_error() {
        let (_, _, alphabet) = nth_last(0);
        let mut ws = Workspace::with_nodes(&alphabet, 16, 64);
        assert!(matches!(
            run(&mut ws, 9),
            Err(TranslateError::OutOfNodes(64))
        ));
    }

    /// A table that half the budget cannot make larger ends the run with the budget's error
    /// (neither the node limit's nor a retry at the same size); a budget that suffices changes
    /// nothing.
    #[test]
    fn a_node_table_past_the_budget_is_the_budget_error() {
        let (_, _, alphabet) = nth_last(0);
        let mut ws = Workspace::new(&alphabet, MemoryBudget::of_bytes(1 << 20));
        match run(&mut ws, 12) {
            Err(TranslateError::OutOfMemory(e)) => {
                assert!(e.needed > 1 << 20, "{e}");
                assert!(ws.nodes <= (1 << 20) / 2 / NODE_BYTES as usize);
            }
            other => panic!("{:?}", other.map(|d| d.num_states())),
        }
        let roomy = run(&mut Workspace::new(&alphabet, MemoryBudget::UNLIMITED), 9).unwrap();
        let budgeted = run(
            &mut Workspace::new(&alphabet, MemoryBudget::of_bytes(1 << 30)),
            9,
        );
        let budgeted = budgeted.unwrap();
        assert_eq!(budgeted.roots, roomy.roots);
        assert_eq!(budgeted.diagram.nodes(), roomy.diagram.nodes());
    }

    #[test]
    fn runs_sharing_a_workspace_equal_runs_in_fresh_ones() {
        let (_, _, alphabet) = nth_last(0);
        let mut shared = Workspace::new(&alphabet, MemoryBudget::UNLIMITED);
        for n in [3, 1, 4] {
            let a = run(&mut shared, n).unwrap();
            let b = run(&mut Workspace::new(&alphabet, MemoryBudget::UNLIMITED), n).unwrap();
            let (a, b) = (
                minimize_shared(a, Algorithm::Moore),
                minimize_shared(b, Algorithm::Moore),
            );
            assert_eq!(a.num_states(), 1 << (n + 1));
            assert_eq!((a.roots, a.accepting), (b.roots, b.accepting));
        }
    }
}
