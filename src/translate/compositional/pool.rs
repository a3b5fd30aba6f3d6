//! The parts of a conjunction or disjunction waiting to be combined, and the choice of the
//! next two.
//!
//! The rule (see `Parts::fold`): take the smallest part, and combine it with the smallest part
//! that reads one of its fluents, or with the smallest overall when none does; sizes are
//! compared as (states, diagram nodes), ties broken by the order in which parts entered (the
//! operands in input order, then the products as made).
//!
//! Invariants: `by_size` holds exactly the parts not taken; `readers[v]` lists every part not
//! taken that reads fluent `v` (and, until the next look, parts taken since).
//!
//! Costs: a choice is a few ordered-set operations and a look at the parts reading the
//! fluents of the smallest part, which reads few. A pass over the whole pool per choice, and
//! over each part's fluents as a bit set, would make the choice quadratic in the number of
//! operands (1,280 conjuncts of breakout_r2 over 2,560 fluents: two fifths of its time).

use std::collections::BTreeSet;

/// A part's size: states, then diagram nodes.
type Size = (usize, usize);

/// A part waiting, with its size and the fluents it reads.
struct Waiting<T> {
    part: T,
    size: Size,
    support: Vec<u32>,
}

/// Parts `T` by size, with the fluents each reads (sorted variable indices).
pub(super) struct Pool<T> {
    /// Each part by the order it entered, until taken.
    parts: Vec<Option<Waiting<T>>>,
    by_size: BTreeSet<(Size, usize)>,
    readers: Vec<Vec<usize>>,
}

impl<T> Pool<T> {
    /// An empty pool over `fluents` fluents.
    pub(super) fn new(fluents: usize) -> Self {
        Pool {
            parts: Vec::new(),
            by_size: BTreeSet::new(),
            readers: vec![Vec::new(); fluents],
        }
    }

    /// Add a part of `size` (states, diagram nodes) that reads `support` (sorted, each fluent
    /// below the pool's count).
    pub(super) fn push(&mut self, part: T, size: Size, support: Vec<u32>) {
        let id = self.parts.len();
        for &v in &support {
            self.readers[v as usize].push(id);
        }
        self.by_size.insert((size, id));
        self.parts.push(Some(Waiting {
            part,
            size,
            support,
        }));
    }

    /// Take the smallest part, with its fluents.
    pub(super) fn take_smallest(&mut self) -> Option<(T, Vec<u32>)> {
        let (_, id) = self.by_size.pop_first()?;
        self.take(id)
    }

    /// Take the smallest part that reads one of `support`'s fluents, or the smallest part when
    /// none does.
    pub(super) fn take_partner(&mut self, support: &[u32]) -> Option<(T, Vec<u32>)> {
        let mut best: Option<(Size, usize)> = None;
        for &v in support {
            let parts = &self.parts;
            let list = &mut self.readers[v as usize];
            list.retain(|&id| parts[id].is_some());
            for &id in list.iter() {
                let key = (parts[id].as_ref().expect("kept above").size, id);
                best = Some(best.map_or(key, |b| b.min(key)));
            }
        }
        match best {
            Some(key) => {
                self.by_size.remove(&key);
                self.take(key.1)
            }
            None => self.take_smallest(),
        }
    }

    fn take(&mut self, id: usize) -> Option<(T, Vec<u32>)> {
        self.parts[id].take().map(|w| (w.part, w.support))
    }
}

/// The fluents of two sorted lists, sorted.
pub(super) fn union(a: &[u32], b: &[u32]) -> Vec<u32> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let (x, y) = (a[i], b[j]);
        out.push(x.min(y));
        i += usize::from(x <= y);
        j += usize::from(y <= x);
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The pool chooses what the rule says, checked by a pass over every part (the rule written
    /// directly), on random sizes and fluents with many ties, combining as the fold does.
    #[test]
    fn the_pool_chooses_as_a_scan_of_every_part_does() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        for round in 0..200 {
            let fluents = 1 + round % 40;
            let count = 1 + rng.random_range(0..30);
            let mut pool = Pool::new(fluents);
            // The direct rule's pool: (label, size, fluents), in the order parts entered.
            let mut scan: Vec<(usize, (usize, usize), Vec<u32>)> = Vec::new();
            for label in 0..count {
                let size = (rng.random_range(1..4), rng.random_range(0..4));
                let mut support: Vec<u32> = (0..fluents as u32)
                    .filter(|_| rng.random_range(0..8) == 0)
                    .collect();
                support.dedup();
                pool.push(label, size, support.clone());
                scan.push((label, size, support));
            }
            let mut next_label = count;
            loop {
                let smallest = |s: &Vec<(usize, (usize, usize), Vec<u32>)>| {
                    (0..s.len()).min_by_key(|&i| s[i].1)
                };
                let Some(x) = smallest(&scan) else {
                    assert!(pool.take_smallest().is_none());
                    break;
                };
                let (lx, _, sx) = scan.remove(x);
                let (px, psx) = pool.take_smallest().expect("as many parts as the scan");
                assert_eq!((px, &psx), (lx, &sx), "round {round}");
                let y = (0..scan.len())
                    .filter(|&i| scan[i].2.iter().any(|v| sx.contains(v)))
                    .min_by_key(|&i| scan[i].1)
                    .or_else(|| smallest(&scan));
                let Some(y) = y else {
                    assert!(pool.take_partner(&psx).is_none());
                    break;
                };
                let (ly, _, sy) = scan.remove(y);
                let (py, psy) = pool.take_partner(&psx).expect("a partner");
                assert_eq!((py, &psy), (ly, &sy), "round {round}");
                let size = (rng.random_range(1..6), rng.random_range(0..6));
                let support = union(&sx, &sy);
                let mut direct: Vec<u32> = sx.iter().chain(&sy).copied().collect();
                direct.sort_unstable();
                direct.dedup();
                assert_eq!(support, direct);
                pool.push(next_label, size, support.clone());
                scan.push((next_label, size, support));
                next_label += 1;
            }
        }
    }
}
