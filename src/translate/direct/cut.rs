//! The cut of a transition into the shared diagram, and the states found.
//!
//! A transition is a BDD over the fluents and the next obligations; the part above the fluents
//! becomes diagram nodes, and each distinct sub-function below them is a successor state, a leaf.
//! Without past, a state's last composition (that of its root obligation) is cut as it is made
//! ([`cut_ite`]), so the part of the transition above the fluents, needed only to be cut, is
//! never built.
//!
//! Invariants: a state is numbered when a cut first meets its function, children `then` before
//! `else`; the state index is keyed by the nodes of the functions it holds; the memos of the
//! cut are keyed by nodes that the compositions keep alive and cleared with them.
//!
//! Costs: one diagram node per node above the fluents not met before in any transition of the
//! run (without past), one lookup per leaf.

use oxidd::bdd::BDDFunction as Dd;
use oxidd::util::Ref as DdRef;
use oxidd::{BooleanFunction, Function, HasLevel, Manager, Node as DdNode};

use oxidd_core::util::Own;

use super::kernel::{DdEdge, ITE_ABOVE_DEPTH, Mgr, Stop, compose, ite_above, level, node_id};
use super::node_map::{NodeIndex, NodeMap, TripleMap};
use super::progression::Progress;
use super::{Fail, Memos, Res};
use crate::automaton::diagram::{Diagram, Ref, SharedDfa};
use crate::budget::MemoryBudget;
use crate::translate::TranslateError;

/// The states found so far, by their function; state 0 (the initial state) is kept apart from
/// the index, which is keyed by the node of each function (kept alive by `function`).
pub(super) struct States {
    pub(super) function: Vec<Dd>,
    pub(super) index: NodeIndex,
    /// Whether `index` holds the initial state's function, so that a later state with that
    /// function is the initial state itself: when the initial state's acceptance is that of its
    /// function (it differs only when the empty trace is excluded and the function accepts at
    /// the end). Kept apart otherwise, such a later state was a second copy of the initial
    /// state, and the constructed DFA one state short of minimal (nth_last: 2^(n+1) + 1 states,
    /// and minimization rebuilt its whole diagram through a unique table to merge the two).
    pub(super) initial_indexed: bool,
    pub(super) max: usize,
    pub(super) budget: MemoryBudget,
}

/// The bytes a state is counted for: its function's handle, its root and acceptance in the
/// output, and the slack of their vectors' doubling.
const STATE_BYTES: u64 = 48;

/// The bytes a transition-diagram node is counted for: the node (12 bytes), its unique-table
/// slot (8 bytes at most 7/8 full) and the slack of the vector's doubling.
const DIAGRAM_NODE_BYTES: u64 = 40;

impl States {
    /// `Ok` while the node table (`table_bytes`), the states and the diagram `out` fit the
    /// memory budget. Called once per state expanded: a few multiplications.
    pub(super) fn within_budget(&self, out: &SharedDfa, table_bytes: u64) -> Res<()> {
        let states = (self.function.len() as u64).saturating_mul(STATE_BYTES);
        let diagram = (out.diagram.len() as u64).saturating_mul(DIAGRAM_NODE_BYTES);
        let needed = table_bytes.saturating_add(states).saturating_add(diagram);
        self.budget
            .admit("the construction (node table, states, diagram)", needed)
            .map_err(|e| Fail::Error(e.into()))
    }

    /// Room for one more state's function: when the vector is full it doubles, reserved
    /// fallibly, so that the allocator's refusal is the budget's error.
    fn make_room(&mut self) -> Res<()> {
        let len = self.function.len();
        if len < self.function.capacity() {
            return Ok(());
        }
        let what = "the state table";
        self.budget
            .reserve(&mut self.function, len.max(64), 0, what)
            .map_err(|e| Fail::Error(e.into()))
    }

    /// The leaf of the state whose function is `e`, added if new.
    pub(super) fn leaf<'id>(&mut self, m: &Mgr<'id>, e: DdRef<'_, DdEdge<'id>>) -> Res<Ref> {
        if let Some(id) = self.index.get(node_id(e)) {
            return Ok(Ref::leaf(id));
        }
        if self.function.len() >= self.max {
            return Err(Fail::Error(TranslateError::TooManyStates(self.max)));
        }
        self.make_room()?;
        let id = self.function.len() as u32;
        self.function.push(Dd::from_edge_ref(m, e));
        self.index.insert(node_id(e), id);
        Ok(Ref::leaf(id))
    }

    /// [`States::leaf`] for a function just made, owned: kept as the new state's function, or
    /// given back to the manager (a borrowed edge would be counted again for a new state, and
    /// the owned one released besides).
    pub(super) fn leaf_owned<'id>(&mut self, m: &Mgr<'id>, e: Own<DdEdge<'id>>) -> Res<Ref> {
        let known = self.index.get(node_id(e.borrowed()));
        if known.is_some() || self.function.len() >= self.max {
            m.drop_edge(e);
            return match known {
                Some(id) => Ok(Ref::leaf(id)),
                None => Err(Fail::Error(TranslateError::TooManyStates(self.max))),
            };
        }
        if let Err(full) = self.make_room() {
            m.drop_edge(e);
            return Err(full);
        }
        let id = self.function.len() as u32;
        self.index.insert(node_id(e.borrowed()), id);
        self.function.push(Dd::from_edge(m, e));
        Ok(Ref::leaf(id))
    }
}

/// The diagram of `e` above the fluent variables (`var < k`), into `out`; each distinct
/// sub-function below them is a successor, a leaf of `states`. `top` memoizes the nodes of this
/// transition.
pub(super) fn cut<'id>(
    m: &Mgr<'id>,
    e: DdRef<'_, DdEdge<'id>>,
    k: usize,
    out: &mut Diagram,
    top: &mut NodeMap<Ref>,
    states: &mut States,
) -> Res<Ref> {
    match m.get_node(e) {
        DdNode::Inner(node) if (node.level() as usize) < k => {
            if let Some(&r) = top.get(node_id(e)) {
                return Ok(r);
            }
            let (hi, lo) = Dd::cofactors_node((), node);
            let h = cut(m, hi, k, out, top, states)?;
            let l = cut(m, lo, k, out, top, states)?;
            let r = out.mk(node.level() as u16, l, h);
            top.insert(node_id(e), r);
            Ok(r)
        }
        _ => states.leaf(m, e),
    }
}

/// The diagram of `ite(f, g, h)` above the fluent variables, as [`cut`] gives it, without
/// making that function's nodes above the fluents (which are only ever cut: a state's
/// transition is its last composition, `ite(δ(ψ), H, L)` for the obligation ψ at its root).
/// Below the fluents each distinct `ite` of the cofactors is a successor, made and added to
/// `states`. `cuts.triples` keys the triples met, by node ids that the compositions keep
/// alive, the root's included: states that differ only in obligations that die at the next
/// letter share their transition (in nth_last, half of the states: with or without `last`
/// pending); without the root in the memo nth_last n = 20 takes 3.2 s instead of 2.5 s.
#[allow(clippy::too_many_arguments)]
pub(super) fn cut_ite<'a, 'id>(
    m: &'a Mgr<'id>,
    [f, g, h]: [DdRef<'a, DdEdge<'id>>; 3],
    k: usize,
    tt: u32,
    out: &mut Diagram,
    cuts: &mut Cuts,
    states: &mut States,
) -> Res<Ref> {
    let id = node_id(f);
    if id == tt || g == h {
        return cut(m, g, k, out, &mut cuts.top, states);
    }
    if level(m, f) == u32::MAX {
        // `f` is false.
        return cut(m, h, k, out, &mut cuts.top, states);
    }
    let v = level(m, f).min(level(m, g)).min(level(m, h));
    if v as usize >= k {
        return states.leaf_owned(m, ite_above(m, [f, g, h], tt, ITE_ABOVE_DEPTH)?);
    }
    let key = Cuts::key([id, node_id(g), node_id(h)], level(m, h) == u32::MAX);
    if let Some(&r) = cuts.triples(key).get(key.1) {
        return Ok(r);
    }
    let split = |e: DdRef<'a, DdEdge<'id>>| -> (DdRef<'a, DdEdge<'id>>, DdRef<'a, DdEdge<'id>>) {
        match m.get_node(e) {
            DdNode::Inner(node) if node.level() == v => {
                let (hi, lo) = Dd::cofactors_node((), node);
                (hi, lo)
            }
            _ => (e, e),
        }
    };
    let ((f1, f0), (g1, g0), (h1, h0)) = (split(f), split(g), split(h));
    let hi = cut_ite(m, [f1, g1, h1], k, tt, out, cuts, states)?;
    let lo = cut_ite(m, [f0, g0, h0], k, tt, out, cuts, states)?;
    let r = out.mk(v as u16, lo, hi);
    cuts.triples(key).insert_new(key.1, r);
    Ok(r)
}

/// The cut of transitions into diagram nodes: per node above the fluents ([`cut`]) and per
/// triple of [`cut_ite`].
///
/// A [`TripleMap`] is dense on the else-branch `h`, which tells most triples apart unless `h`
/// is a constant: then it is shared by most triples that have it (every triple of the
/// counter's `G` part below its first fluents is `ite(f, g, false)`), and they go to a second
/// map keyed `(f, h, g)`, dense on the then-branch instead. Without it those triples all went
/// to the overflow hash map: a fifth of the counter's translation.
#[derive(Default)]
pub(super) struct Cuts {
    pub(super) top: NodeMap<Ref>,
    triples: TripleMap<Ref>,
    constant_else: TripleMap<Ref>,
}

/// A triple as its map keys it: whether it goes to [`Cuts::constant_else`], and the key.
type CutKey = (bool, (u32, u32, u32));

impl Cuts {
    /// The key of `ite(f, g, h)` (node ids), `h` a constant or not.
    fn key([f, g, h]: [u32; 3], constant_h: bool) -> CutKey {
        if constant_h {
            (true, (f, h, g))
        } else {
            (false, (f, g, h))
        }
    }

    /// The map of a key.
    fn triples(&mut self, (constant_h, _): CutKey) -> &mut TripleMap<Ref> {
        if constant_h {
            &mut self.constant_else
        } else {
            &mut self.triples
        }
    }

    /// Forget every cut (the nodes keying them may die).
    pub(super) fn clear(&mut self) {
        self.top.clear();
        self.triples.clear();
        self.constant_else.clear();
    }
}

impl<'a> Progress<'a> {
    /// Without past: the diagram of a state's transition, into `out`, under the manager's lock;
    /// `Ok(Err(i))` when the progression of obligation `i` is missing (the caller computes it
    /// outside the lock and calls again). The obligations below the root are composed by
    /// [`compose`], memoized for the whole run (progressions are the same in every state;
    /// `memos.cuts` is keyed by nodes that memo keeps alive, so they are cleared with it); the
    /// root's own composition `ite(δ(ψ), H, L)` is cut as it is made ([`cut_ite`]), so that its
    /// nodes above the fluents — one or more per state, garbage as soon as the state is
    /// expanded — are never made.
    pub(super) fn cut_transition_in<'id>(
        &self,
        m: &Mgr<'id>,
        e: DdRef<'_, DdEdge<'id>>,
        memos: &mut Memos,
        out: &mut Diagram,
        states: &mut States,
    ) -> Res<Result<Ref, usize>> {
        let (k, ob, tt) = (self.ws.fluents, self.obligation_base(), self.tt_id);
        let replacement = &self.replacement;
        let known = (&replacement[..], &self.closed_of);
        let composed =
            |memos: &mut Memos, e| match compose(m, e, &mut memos.composed, known, (ob, tt)) {
                Ok(()) => Ok(Ok(())),
                Err(Stop::Need(i)) => Ok(Err(i)),
                Err(Stop::Full) => Err(Fail::Full),
            };
        let fresh = |id| !memos.composed.contains(id) && self.closed_of.get(id).is_none();
        let node = match m.get_node(e) {
            DdNode::Inner(node) if fresh(node_id(e)) => node,
            _ => {
                // A constant, a closed literal (composed to its progression), or the function
                // of a node composed for an earlier state.
                if let Err(i) = composed(memos, e)? {
                    return Ok(Err(i));
                }
                let t = memos.composed[node_id(e)].as_edge(m);
                return cut(m, t, k, out, &mut memos.cuts.top, states).map(Ok);
            }
        };
        let i = node.level() as usize - ob;
        let Some(r) = replacement.get(i).and_then(Option::as_ref) else {
            return Ok(Err(i));
        };
        let (hi, lo) = Dd::cofactors_node((), node);
        for child in [hi, lo] {
            if let Err(i) = composed(memos, child)? {
                return Ok(Err(i));
            }
        }
        // Borrowed from the memo, not cloned (a clone costs two atomic counts).
        let composed = &memos.composed;
        let args = [r, &composed[node_id(hi)], &composed[node_id(lo)]].map(|d| d.as_edge(m));
        cut_ite(m, args, k, tt, out, &mut memos.cuts, states).map(Ok)
    }
}
