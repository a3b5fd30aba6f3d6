//! Past operators: the memory of past subformulas, and the states that carry it.
//!
//! Past operators are evaluated where they stand, from the values their subformulas took at the
//! previous position; those values are the memory, one variable each, set by every transition,
//! beside the `first` flag (whether the position is the first). A past operator may not contain a
//! future one (`Y F a` is rejected with [`TranslateError::FutureUnderPast`]).
//!
//! Invariants: along the top chain of a state's BDD lie the `first` flag and the memory, fixed
//! for the state; below them, its function over obligations.
//!
//! Costs: progressions read the memory, which differs from state to state, so a state with past
//! computes its progressions and compositions afresh (without past they are shared by all
//! states).

use oxidd::bdd::BDDFunction as Dd;
use oxidd::{BooleanFunction, Function};

use super::cut::{States, cut};
use super::kernel::{Stop, compose, node_id, split};
use super::progression::Progress;
use super::{Fail, Memos, Res};
use crate::automaton::diagram::SharedDfa;
use crate::syntax::{Arena, Formula, Node};
use crate::translate::TranslateError;

/// Collect the past subformulas whose previous value must be remembered, and check that no
/// past operator contains a future one.
pub(super) fn memory_of(arena: &Arena, f: Formula) -> Result<Vec<Formula>, TranslateError> {
    let mut out = Vec::new();
    let mut seen = rustc_hash::FxHashSet::default();
    for g in arena.subformulas(f) {
        let remembered = match arena.node(g) {
            Node::Yesterday(a) | Node::WeakYesterday(a) => Some(*a),
            Node::Since(..) | Node::Once(_) | Node::Historically(_) => Some(g),
            _ => None,
        };
        if let Some(m) = remembered {
            if arena.has_future(g) {
                return Err(TranslateError::FutureUnderPast);
            }
            if seen.insert(m) {
                out.push(m);
            }
        }
    }
    Ok(out)
}

/// With past: expand state `next`: its acceptance, its transition and the transition's
/// diagram, pushed to `out` only once all three are known (a full node table leaves `out` as it
/// was, but for diagram nodes, which the caller truncates).
pub(super) fn expand(
    p: &mut Progress<'_>,
    states: &mut States,
    out: &mut SharedDfa,
    memos: &mut Memos,
    next: usize,
    initial_accepting: bool,
) -> Res<()> {
    let obligations = p.load_state(states.function[next].clone());
    // End-of-trace values of plain obligations read the memory.
    memos.accepted.clear();
    let accepting = if next == 0 {
        initial_accepting
    } else {
        p.accepting(&obligations, &mut memos.accepted)
    };
    let t = p.transition(&obligations, memos)?;
    let k = p.ws.fluents;
    let root =
        t.with_manager_shared(|m, e| cut(m, e, k, &mut out.diagram, &mut memos.cuts.top, states))?;
    out.accepting.push(accepting);
    out.roots.push(root);
    Ok(())
}

impl<'a> Progress<'a> {
    pub(super) fn remembered(&self, f: Formula) -> bool {
        self.memory_index.get(&f).is_some_and(|&i| self.mem[i])
    }

    /// With past: read `first` and the memory off a state (they are fixed along its top chain)
    /// and return the rest: the function over obligations.
    pub(super) fn load_state(&mut self, s: Dd) -> Dd {
        self.first = true;
        self.mem.iter_mut().for_each(|m| *m = false);
        let ob = self.obligation_base();
        let mut p = s;
        while let Some((var, hi, lo)) = split(&p) {
            if var >= ob {
                break;
            }
            let value = lo == self.ff;
            if var == self.first_var {
                self.first = value;
            } else {
                let base = self.memory_base();
                self.mem[var - base] = value;
            }
            p = if value { hi } else { lo };
        }
        p
    }

    /// With past: the transition BDD `T` of a loaded state, obligations composed with their
    /// progressions and conjoined with the memory update. Progressions read the memory, which
    /// differs from state to state, so nothing composed for another state is reused (without
    /// past, [`Progress::cut_transition_in`] keeps compositions across states instead).
    pub(super) fn transition(&mut self, obligations: &Dd, memos: &mut Memos) -> Res<Dd> {
        self.forget_progressions();
        memos.forget_compositions();
        loop {
            self.refresh_if_implied(memos);
            let (ob, tt) = (self.obligation_base(), self.tt_id);
            let known = (&self.replacement[..], &self.closed_of);
            let memo = &mut memos.composed;
            let composed = obligations.with_manager_shared(|m, e| {
                compose(m, e, memo, known, (ob, tt))?;
                Ok(memo[node_id(e)].clone())
            });
            let mut t = match composed {
                Ok(t) => t,
                Err(Stop::Full) => return Err(Fail::Full),
                Err(Stop::Need(i)) => {
                    self.progress_obligation(i)?;
                    continue;
                }
            };
            if t != self.ff {
                t = t.and(&self.ws.var[self.first_var].not()?)?;
                for i in 0..self.memory.len() {
                    let now = self.delta(self.memory[i])?;
                    t = t.and(&self.ws.var[self.memory_base() + i].equiv(&now)?)?;
                }
            }
            if !self.implications_changed {
                return Ok(t);
            }
        }
    }
}
