//! Q-tables over learner states × actions: dense when small, hashed when large.
//!
//! A dense table is one `Vec<f32>` of states × actions entries (row-major by state), used when
//! that product is at most [`crate::agent::LearnerConfig::dense_limit`]. Otherwise rows are
//! allocated on first write in a hash map from state to row; a row never written reads as the
//! initial value everywhere. Visit counts (for 1/N step sizes) are kept beside the values only
//! when asked for. Reads are O(actions); a hashed write costs one FxHashMap lookup.

use rustc_hash::FxHashMap;

use crate::bolt::AgentState;
use crate::env::ActionId;

#[derive(Clone, Debug)]
enum Store {
    Dense,
    Hashed(FxHashMap<u64, u32>),
}

/// A table of action values with optional visit counts.
///
/// ```
/// use bolt::agent::QTable;
/// use bolt::bolt::AgentState;
/// use bolt::env::ActionId;
/// let mut q = QTable::new(10, 2, 0.0, true, 1_000);
/// q.update(AgentState(3), ActionId(1), 5.0, None); // step 1/N = 1: jumps to the target
/// q.update(AgentState(3), ActionId(1), 1.0, None); // step 1/2
/// assert_eq!(q.get(AgentState(3), ActionId(1)), 3.0);
/// assert_eq!(q.greedy(AgentState(3)), ActionId(1));
/// ```
#[derive(Clone, Debug)]
pub struct QTable {
    actions: usize,
    init: f32,
    store: Store,
    values: Vec<f32>,
    counts: Option<Vec<u32>>,
}

impl QTable {
    /// A table for `states` × `actions`, every value `init`; dense when the product is at most
    /// `dense_limit`; visit counts kept when `counts`.
    pub fn new(states: u64, actions: usize, init: f64, counts: bool, dense_limit: u64) -> Self {
        let entries = states
            .checked_mul(actions as u64)
            .filter(|&e| e <= dense_limit);
        let init = init as f32;
        match entries {
            Some(e) => QTable {
                actions,
                init,
                store: Store::Dense,
                values: vec![init; e as usize],
                counts: counts.then(|| vec![0; e as usize]),
            },
            None => QTable {
                actions,
                init,
                store: Store::Hashed(FxHashMap::default()),
                values: Vec::new(),
                counts: counts.then(Vec::new),
            },
        }
    }

    /// True when the table is hashed.
    pub fn is_hashed(&self) -> bool {
        matches!(self.store, Store::Hashed(_))
    }

    /// Number of actions.
    pub fn num_actions(&self) -> usize {
        self.actions
    }

    /// Bytes held by values, counts and (for hashed tables) the index, approximately.
    pub fn memory_bytes(&self) -> usize {
        let vals = self.values.capacity() * 4;
        let counts = self.counts.as_ref().map_or(0, |c| c.capacity() * 4);
        let index = match &self.store {
            Store::Dense => 0,
            Store::Hashed(m) => m.capacity() * (8 + 4 + 1),
        };
        vals + counts + index
    }

    fn row_start(&self, s: AgentState) -> Option<usize> {
        match &self.store {
            Store::Dense => Some(s.0 as usize * self.actions),
            Store::Hashed(m) => m.get(&s.0).map(|&r| r as usize * self.actions),
        }
    }

    fn row_start_mut(&mut self, s: AgentState) -> usize {
        match &mut self.store {
            Store::Dense => s.0 as usize * self.actions,
            Store::Hashed(m) => {
                let next = (self.values.len() / self.actions) as u32;
                let r = *m.entry(s.0).or_insert_with(|| {
                    self.values
                        .extend(std::iter::repeat_n(self.init, self.actions));
                    if let Some(c) = &mut self.counts {
                        c.extend(std::iter::repeat_n(0, self.actions));
                    }
                    next
                });
                r as usize * self.actions
            }
        }
    }

    /// The values of a state's actions, or `None` for a hashed row never written (all `init`).
    pub fn row(&self, s: AgentState) -> Option<&[f32]> {
        self.row_start(s).map(|i| &self.values[i..i + self.actions])
    }

    /// Q(s, a).
    pub fn get(&self, s: AgentState, a: ActionId) -> f64 {
        f64::from(self.row(s).map_or(self.init, |r| r[a.index()]))
    }

    /// max_a Q(s, a).
    pub fn max(&self, s: AgentState) -> f64 {
        f64::from(self.row(s).map_or(self.init, |r| {
            r.iter().copied().fold(f32::NEG_INFINITY, f32::max)
        }))
    }

    /// The lowest-numbered action of largest value (deterministic greedy choice).
    pub fn greedy(&self, s: AgentState) -> ActionId {
        let Some(r) = self.row(s) else {
            return ActionId(0);
        };
        let mut best = 0;
        for (i, &v) in r.iter().enumerate() {
            if v > r[best] {
                best = i;
            }
        }
        ActionId(best as u32)
    }

    /// Updates of all of `s`'s actions so far (0 when counts are not kept).
    pub fn visits(&self, s: AgentState) -> u64 {
        match (self.row_start(s), &self.counts) {
            (Some(i), Some(c)) => c[i..i + self.actions].iter().map(|&n| u64::from(n)).sum(),
            _ => 0,
        }
    }

    /// Move Q(s, a) toward `target` by `alpha`, or by 1/N(s, a) when `alpha` is `None` (which
    /// needs counts; without them it uses step 1). Counts, when kept, count every update.
    pub fn update(&mut self, s: AgentState, a: ActionId, target: f64, alpha: Option<f64>) {
        let i = self.row_start_mut(s) + a.index();
        if let Some(c) = &mut self.counts {
            c[i] = c[i].saturating_add(1);
        }
        let step = match (alpha, &self.counts) {
            (Some(al), _) => al,
            (None, Some(c)) => 1.0 / f64::from(c[i]),
            (None, None) => 1.0,
        };
        let q = f64::from(self.values[i]);
        self.values[i] = (q + step * (target - q)) as f32;
    }

    /// Every state whose row was written (dense tables: rows with a value other than `init`),
    /// in increasing order, with its greedy action.
    pub fn greedy_actions(&self) -> Vec<(AgentState, ActionId)> {
        let mut out: Vec<(AgentState, ActionId)> = match &self.store {
            Store::Dense => (0..self.values.len() / self.actions.max(1))
                .map(|r| AgentState(r as u64))
                .filter(|&s| {
                    self.row(s)
                        .is_some_and(|row| row.iter().any(|&v| v != self.init))
                })
                .map(|s| (s, self.greedy(s)))
                .collect(),
            Store::Hashed(m) => m
                .keys()
                .map(|&k| (AgentState(k), self.greedy(AgentState(k))))
                .collect(),
        };
        out.sort_unstable();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_and_hashed_agree() {
        let mut d = QTable::new(50, 3, 0.5, true, 1_000);
        let mut h = QTable::new(50, 3, 0.5, true, 10);
        assert!(!d.is_hashed() && h.is_hashed());
        for (k, (s, a, t)) in [(7, 2, 1.0), (7, 2, 3.0), (49, 0, -1.0), (7, 1, 9.0)]
            .into_iter()
            .enumerate()
        {
            d.update(
                AgentState(s),
                ActionId(a),
                t,
                if k == 3 { Some(0.5) } else { None },
            );
            h.update(
                AgentState(s),
                ActionId(a),
                t,
                if k == 3 { Some(0.5) } else { None },
            );
        }
        for s in 0..50 {
            for a in 0..3 {
                assert_eq!(
                    d.get(AgentState(s), ActionId(a)),
                    h.get(AgentState(s), ActionId(a))
                );
            }
        }
        // 7,2: 1/1 step to 1.0 then 1/2 step to 2.0; 7,1: halfway from 0.5 to 9.0 = 4.75.
        assert_eq!(d.get(AgentState(7), ActionId(2)), 2.0);
        assert_eq!(d.get(AgentState(7), ActionId(1)), 4.75);
        assert_eq!(d.greedy_actions(), h.greedy_actions());
        assert_eq!(
            h.greedy_actions(),
            vec![(AgentState(7), ActionId(1)), (AgentState(49), ActionId(1))]
        );
    }
}
