//! Hopcroft's algorithm on shared diagrams: a worklist of splitter blocks, each split of a block
//! adding all its parts but the largest.
//!
//! Processing a splitter `C` computes ψ_p = [δ(p, ·) ∈ C] for the predecessors `p` of `C`
//! ([`Splitter`]) and splits every block they touch into its states of equal ψ (the states
//! not reached have ψ = false and stay where they are). A block is split in several parts at
//! once, because ψ compares every letter at once.
//!
//! *Why the largest part may be skipped*: [δ(p, ℓ) ∈ B ∖ C] = [δ(p, ℓ) ∈ B] ∧ ¬[δ(p, ℓ) ∈ C]
//! letter by letter, so a partition stable under `B` and under parts `C1 … Ck` of `B` is
//! stable under `B ∖ (C1 ∪ … ∪ Ck)`. The partition is stable under the set of all states (ψ =
//! true everywhere), so the worklist starts with every initial block but the largest (after
//! Moore rounds, with all but the largest of the parts of each class the last round split: the
//! partition is stable under the classes before that round); when a
//! block splits, its parts join the worklist if the block was queued (the queued id keeps one
//! part, the others are added), and otherwise all parts but the largest do. Result: the coarsest
//! partition refining the initial one that is stable under every block, which for an initial
//! partition coarser than language equivalence but finer than acceptance (as any Moore round
//! gives) is language equivalence itself.
//!
//! Cost: a state is in a processed splitter O(log n) times (each time it is queued again its
//! block is at most half of the one it was processed in), and processing `C` costs the
//! ancestors of its leaves and its predecessors. So for `n` states, with anc(t) the diagram
//! nodes from which leaf `t` can be reached and pred(t) the states with a transition to `t`,
//! the total is O(log n · Σ_t (|anc(t)| + |pred(t)|)) steps and as many hash-consed nodes, plus
//! O(nodes + n) to build the [`super::inverse::Inverse`]. Σ_t |anc(t)| is the sum over
//! diagram nodes of the number of distinct leaves below each: about the node count when states
//! have few targets each (chains, cycles, counters), but up to nodes × targets per state when a
//! state's diagram reaches thousands of targets (a conjunction of k eventualities: 2^k), where
//! one Moore round over the whole table is cheaper (see [`super::Algorithm`]).

use super::partition::Partition;
use super::splitter::Splitter;
use crate::automaton::diagram::{Ref, SharedDfa};

const NONE: u32 = u32::MAX;

/// The coarsest stable refinement of the partition `class` (dense ids below `count`), as
/// dense class ids. `coarser`, when given, is a partition that `class` refines and is stable
/// under (the one before a Moore round, whose result is `class`): then only the classes that
/// split a class of `coarser` start the worklist, all but the largest of each.
pub(super) fn refine(
    dfa: &SharedDfa,
    class: &[u32],
    count: usize,
    coarser: Option<&[u32]>,
) -> Vec<u32> {
    let mut part = Partition::from_classes(class, count);
    let mut splitter = Splitter::new(dfa);
    let mut work = Worklist::default();
    // Without `coarser`, the partition is stable under the set of all states, one coarser
    // class.
    let outer = |b: u32| coarser.map_or(0, |c| c[part.members(b)[0] as usize]) as usize;
    let mut largest: Vec<Option<u32>> = Vec::new();
    for b in 0..count as u32 {
        let o = outer(b);
        if o >= largest.len() {
            largest.resize(o + 1, None);
        }
        if largest[o].is_none_or(|l| part.size(l) < part.size(b)) {
            largest[o] = Some(b);
        }
    }
    for b in 0..count as u32 {
        if largest[outer(b)] != Some(b) {
            work.push(b);
        }
    }
    let mut split = Splits::default();
    let mut members = Vec::new();
    let mut hits = Vec::new();
    // A partition of singletons cannot split further: the queued splitters are skipped.
    while part.len() < class.len()
        && let Some(c) = work.pop()
    {
        // The splitter's states are copied: splitting may reorder its own block.
        members.clear();
        members.extend_from_slice(part.members(c));
        splitter.predecessors(&members, &mut hits);
        split.apply(&mut part, &mut work, &hits, &mut splitter);
    }
    part.into_classes()
}

/// The blocks waiting to be used as splitters (ids of the current partition), each at most once.
#[derive(Default)]
struct Worklist {
    stack: Vec<u32>,
    queued: Vec<bool>,
}

impl Worklist {
    fn push(&mut self, b: u32) {
        let i = b as usize;
        if i >= self.queued.len() {
            self.queued.resize(i + 1, false);
        }
        if !self.queued[i] {
            self.queued[i] = true;
            self.stack.push(b);
        }
    }

    fn pop(&mut self) -> Option<u32> {
        let b = self.stack.pop()?;
        self.queued[b as usize] = false;
        Some(b)
    }

    fn is_queued(&self, b: u32) -> bool {
        self.queued.get(b as usize).copied().unwrap_or(false)
    }
}

/// Buffers for splitting the blocks one splitter touches, reused from splitter to splitter. Every
/// per-block and per-key array is back to its empty value after each use.
#[derive(Default)]
struct Splits {
    /// Per block: hits of the current splitter in it (then: where its hits start in `by_block`).
    count: Vec<u32>,
    touched: Vec<u32>,
    by_block: Vec<(u32, Ref)>,
    /// Per key: the group of the current block with that ψ, or NONE.
    group: Vec<u32>,
    group_size: Vec<u32>,
    grouped: Vec<u32>,
    keys: Vec<u32>,
    /// The key of each hit of the current block.
    hit_keys: Vec<u32>,
    /// (block id, size) of the parts of the block being split.
    parts: Vec<(u32, usize)>,
}

impl Splits {
    /// Split every block that `hits` (state, root) touch into its states of equal ψ, and
    /// queue the new parts. Cost O(|hits|) plus the touched blocks, plus the projections of
    /// the hits that share their block with another hit (a lone hit is split off without one).
    fn apply(
        &mut self,
        part: &mut Partition,
        work: &mut Worklist,
        hits: &[(u32, Ref)],
        splitter: &mut Splitter,
    ) {
        if self.count.len() < part.len() {
            self.count.resize(part.len(), 0);
        }
        // Counting sort of the hits by block.
        self.touched.clear();
        for &(p, _) in hits {
            let b = part.block_of(p) as usize;
            if self.count[b] == 0 {
                self.touched.push(b as u32);
            }
            self.count[b] += 1;
        }
        let mut at = 0;
        for &b in &self.touched {
            let n = self.count[b as usize];
            self.count[b as usize] = at;
            at += n;
        }
        self.by_block.clear();
        self.by_block.resize(hits.len(), (0, Ref::leaf(0)));
        for &(p, k) in hits {
            let b = part.block_of(p) as usize;
            self.by_block[self.count[b] as usize] = (p, k);
            self.count[b] += 1;
        }
        let mut from = 0;
        for i in 0..self.touched.len() {
            let b = self.touched[i];
            let to = self.count[b as usize] as usize;
            self.count[b as usize] = 0;
            self.split_block(part, work, splitter, b, from, to);
            from = to;
        }
    }

    /// Split block `b` by the hits `by_block[from..to]`, all in `b`.
    fn split_block(
        &mut self,
        part: &mut Partition,
        work: &mut Worklist,
        splitter: &mut Splitter,
        b: u32,
        from: usize,
        to: usize,
    ) {
        // Group the hits by key: group ids in order of first appearance, then a counting sort.
        self.keys.clear();
        self.group_size.clear();
        self.hit_keys.clear();
        let hit = to - from;
        for &(_, root) in &self.by_block[from..to] {
            let k = if hit == 1 { 0 } else { splitter.key(root) };
            self.hit_keys.push(k);
            if k as usize >= self.group.len() {
                self.group.resize(k as usize + 1, NONE);
            }
            if self.group[k as usize] == NONE {
                self.group[k as usize] = self.group_size.len() as u32;
                self.group_size.push(0);
                self.keys.push(k);
            }
            self.group_size[self.group[k as usize] as usize] += 1;
        }
        let untouched = part.size(b) - hit;
        if untouched == 0 && self.group_size.len() == 1 {
            self.group[self.keys[0] as usize] = NONE;
            return;
        }
        let mut at = 0;
        for size in &mut self.group_size {
            let n = *size;
            *size = at;
            at += n;
        }
        self.grouped.clear();
        self.grouped.resize(hit, 0);
        for (&(p, _), &k) in self.by_block[from..to].iter().zip(&self.hit_keys) {
            let g = self.group[k as usize] as usize;
            self.grouped[self.group_size[g] as usize] = p;
            self.group_size[g] += 1;
        }
        for &k in &self.keys {
            self.group[k as usize] = NONE;
        }
        // Group g is grouped[end(g−1)..end(g)]. The untouched states stay in `b`; when there
        // are none, the largest group does (fewest moves).
        let end = |g: usize, sizes: &[u32]| sizes[g] as usize;
        let begin = |g: usize, sizes: &[u32]| if g == 0 { 0 } else { sizes[g - 1] as usize };
        let groups = self.group_size.len();
        let stay = if untouched > 0 {
            None
        } else {
            (0..groups).max_by_key(|&g| end(g, &self.group_size) - begin(g, &self.group_size))
        };
        self.parts.clear();
        for g in 0..groups {
            if Some(g) == stay {
                continue;
            }
            let states = &self.grouped[begin(g, &self.group_size)..end(g, &self.group_size)];
            let new = part.split_off(b, states);
            self.parts.push((new, states.len()));
        }
        self.parts.push((b, part.size(b)));
        if work.is_queued(b) {
            for &(p, _) in &self.parts {
                work.push(p);
            }
        } else if let Some(largest) = self.parts.iter().map(|p| p.1).max() {
            let skip = self.parts.iter().position(|p| p.1 == largest);
            for (i, &(p, _)) in self.parts.iter().enumerate() {
                if Some(i) != skip {
                    work.push(p);
                }
            }
        }
    }
}
