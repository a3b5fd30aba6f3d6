//! The transition function of a [`Dfa`](super::Dfa): one frozen shared [`Diagram`] and one
//! root per state, with the answers that need a pass over it.
//!
//! A `Backing` never changes once built, so it is shared between clones of a DFA (behind an
//! `Arc`) and caches what it computes: the edge count, and reusable buffers for walking one
//! state (behind locks, so a shared `Dfa` stays `Sync`).
//!
//! Costs: [`Backing::step`] walks one root-to-leaf path (at most one test per fluent);
//! [`Backing::targets`] walks one state's part of the diagram; [`Backing::num_edges`] is
//! O(min(Σ per-state diagram sizes, nodes × states / 64)) once, then cached; per-edge guards
//! ([`Backing::edges`]) are built only when asked for, and counted ([`Backing::guards_built`]).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use super::diagram::{Diagram, Ref, Walk};
use super::guards::Extractor;
use super::{Edge, StateId};
use crate::alphabet::Alphabet;

/// The transitions of a [`Dfa`](super::Dfa); see the module documentation.
pub(crate) struct Backing {
    pub(crate) diagram: Diagram,
    pub(crate) roots: Vec<Ref>,
    num_vars: u16,
    extractor: Mutex<Option<Extractor>>,
    walk: Mutex<Option<Walk>>,
    edges: OnceLock<usize>,
    guards_built: AtomicUsize,
}

impl std::fmt::Debug for Backing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Backing")
            .field("nodes", &self.diagram.len())
            .field("states", &self.roots.len())
            .finish()
    }
}

impl Backing {
    /// `num_vars`: the alphabet's size (the terminals' variable in extracted guards).
    pub(crate) fn new(diagram: Diagram, roots: Vec<Ref>, num_vars: u16) -> Backing {
        Backing {
            diagram,
            roots,
            num_vars,
            extractor: Mutex::new(None),
            walk: Mutex::new(None),
            edges: OnceLock::new(),
            guards_built: AtomicUsize::new(0),
        }
    }

    /// Number of inner nodes.
    pub(crate) fn nodes(&self) -> usize {
        self.diagram.len()
    }

    /// The edges of state `s`: one canonical guard per target, targets in the order of
    /// [`Backing::targets`].
    pub(crate) fn edges(&self, s: StateId, alphabet: &Alphabet) -> Vec<Edge> {
        let root = self.roots[s.index()];
        self.guards_built.fetch_add(1, Ordering::Relaxed);
        let mut lock = self.extractor.lock().unwrap_or_else(|e| e.into_inner());
        let ex = lock.get_or_insert_with(|| Extractor::new(self.diagram.len(), self.num_vars));
        ex.guards(&self.diagram, root, alphabet)
            .into_iter()
            .map(|(guard, t)| Edge {
                guard,
                target: StateId(t),
            })
            .collect()
    }

    /// How many states' guards have been built from this diagram.
    pub(crate) fn guards_built(&self) -> usize {
        self.guards_built.load(Ordering::Relaxed)
    }

    /// The distinct targets of `s`, in the order a low-first walk of its diagram meets them.
    pub(crate) fn targets(&self, s: StateId) -> Vec<StateId> {
        let root = self.roots[s.index()];
        if let Some(t) = root.target() {
            return vec![StateId(t)];
        }
        let mut lock = self.walk.lock().unwrap_or_else(|e| e.into_inner());
        let walk = lock.get_or_insert_with(|| Walk::new(self.diagram.len()));
        walk.walk(&self.diagram, root);
        walk.leaves.iter().map(|&t| StateId(t)).collect()
    }

    /// The successor of `s` on a letter: one root-to-leaf path. Fluents past the letter's end
    /// read as false.
    #[inline]
    pub(crate) fn step(&self, s: StateId, letter: &[bool]) -> StateId {
        let mut r = self.roots[s.index()];
        loop {
            if let Some(t) = r.target() {
                return StateId(t);
            }
            let n = self.diagram.node(r);
            r = if letter.get(n.var as usize).copied().unwrap_or(false) {
                n.hi
            } else {
                n.lo
            };
        }
    }

    /// Total number of edges (distinct targets summed over states), computed once.
    pub(crate) fn num_edges(&self) -> usize {
        match self.edges.get() {
            Some(&e) => e,
            None => {
                let e = count_edges(&self.diagram, &self.roots, usize::MAX)
                    .expect("an unlimited count finishes");
                *self.edges.get_or_init(|| e)
            }
        }
    }

    /// [`Backing::num_edges`] if counting costs at most `work` node visits (or is known).
    pub(crate) fn num_edges_within(&self, work: usize) -> Option<usize> {
        if let Some(&e) = self.edges.get() {
            return Some(e);
        }
        let e = count_edges(&self.diagram, &self.roots, work)?;
        Some(*self.edges.get_or_init(|| e))
    }
}

/// What one node visit of a walk costs, in words of [`count_edges_by_bits`] (measured on conj_f
/// and gf_resp: a visit is a stack push and pop, a stamp test and scattered loads; a word of
/// the bits is two loads, an or and a store, in passes over a table larger than the caches).
const VISIT: usize = 2;

/// Sampled states after which their mean cost is projected onto all the states.
const PROJECT_AFTER: usize = 4;

/// How far past the budget a projection from [`PROJECT_AFTER`] sampled states must reach before
/// counting is given up on it alone (a margin for samples that happen to be costlier than most).
const PROJECT_MARGIN: usize = 8;

/// Σ over states of their distinct targets, or `None` if that costs more than `work` visits
/// (or a sample of the states says it would cost more than twice as many).
/// Walking each state's diagram costs the sum of the states' diagram sizes, which sharing
/// across states can make far larger than the table (G(p_i → F q_i): 10^5 nodes, 3·10^7
/// per-state visits); counting with one bit per state per node costs nodes × states / 64
/// words, which many states make larger (conj_f). The walks' cost is estimated on a sample of
/// the states; the bits are used when cheaper, and the walks give way to them once they have
/// cost as much as the bits would.
///
/// The sample is walked in an order spread over the whole range of states, so that its first
/// few states already stand for all of them: once [`PROJECT_AFTER`] have been walked, their
/// mean cost times the number of states is a projection of the walks' total, and a projection
/// [`PROJECT_MARGIN`] times past the budget gives up at once. Where states have diagrams of
/// 10^5–10^6 nodes each (gf_resp n = 18: 2^18 targets per state), that answers after a few
/// walks instead of after an eighth of the budget.
fn count_edges(diagram: &Diagram, roots: &[Ref], work: usize) -> Option<usize> {
    let bits_cost = diagram
        .len()
        .saturating_mul(roots.len().div_ceil(64))
        .max(64);
    let bits_fit = bits_cost / VISIT <= work;
    let mut walk = Walk::new(diagram.len());
    // Each node is entered once and pushes its two children.
    let cost = |r: Ref, walk: &mut Walk, limit: usize| {
        let (leaves, nodes) = walk.count_leaves(diagram, r, limit)?;
        Some((leaves, 2 * nodes + 1))
    };
    // The walks' cost estimated on every `step`-th state (a sixteenth, or all of few states),
    // stopping as soon as the estimate passes the bits' cost.
    let step = (roots.len() / 64).clamp(1, 16);
    let sample = roots.len().div_ceil(step);
    // Visits of the first sampled states past which the projection from the first
    // `PROJECT_AFTER` of them is sure to give up, whatever the others cost: a walk stops there.
    let hopeless = work
        .saturating_mul(PROJECT_MARGIN)
        .saturating_mul(PROJECT_AFTER)
        / roots.len().max(1);
    // The sample is bounded by `work` as well: the visits it made are a lower bound of the
    // walks' total, and an estimate over twice the budget is not worth confirming.
    let mut sampled = 0usize;
    for (k, i) in sample_order(sample).enumerate() {
        let limit = if bits_fit || k >= PROJECT_AFTER || sample < PROJECT_AFTER {
            usize::MAX
        } else {
            hopeless.saturating_sub(sampled) / 2
        };
        let (_, visits) = cost(roots[i * step], &mut walk, limit)?;
        sampled += visits;
        let mut estimate = sampled.saturating_mul(step);
        let mut too_many = sampled > work || estimate > work.saturating_mul(2);
        if k + 1 >= PROJECT_AFTER {
            let projected = (sampled / (k + 1)).saturating_mul(roots.len());
            estimate = estimate.max(projected);
            too_many |= projected / PROJECT_MARGIN > work;
        }
        if bits_fit && estimate.saturating_mul(VISIT) > bits_cost {
            return Some(count_edges_by_bits(diagram, roots));
        }
        if !bits_fit && too_many {
            return None;
        }
    }
    let (mut visits, mut total) = (0usize, 0usize);
    for &r in roots {
        let (leaves, v) = cost(r, &mut walk, usize::MAX).expect("an unlimited walk finishes");
        visits += v;
        total += leaves;
        if visits.saturating_mul(VISIT) > bits_cost && bits_fit {
            return Some(count_edges_by_bits(diagram, roots));
        }
        if visits > work {
            return None;
        }
    }
    Some(total)
}

/// The numbers `0..n`, each once, in an order that spreads every prefix over the whole range: a
/// stride of about n / φ, coprime with `n`.
fn spread(n: usize) -> impl Iterator<Item = usize> {
    let mut stride = ((n as f64 * 0.618_034) as usize).max(1);
    while gcd(stride, n) > 1 {
        stride += 1;
    }
    (0..n).map(move |k| k * stride % n)
}

/// The sampled states' order: the first few spread over the whole range (for the projection),
/// then the others in order (walks in order reuse the caches: a spread order throughout cost
/// nth_last n = 20 a few percent).
fn sample_order(n: usize) -> impl Iterator<Item = usize> {
    let head: Vec<usize> = spread(n).take(4 * PROJECT_AFTER).collect();
    let rest = (0..n).filter({
        let head = head.clone();
        move |i| !head.contains(i)
    });
    head.into_iter().chain(rest)
}

fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Words of state bits per node in one pass of [`count_edges_by_bits`].
const WORDS: usize = 8;

/// [`count_edges`] by sets of reachable leaves as bits, `64 · WORDS` states per pass over the
/// table (children first), so the memory is `WORDS` words per node whatever the state count.
fn count_edges_by_bits(diagram: &Diagram, roots: &[Ref]) -> usize {
    let nodes = diagram.nodes();
    let mut bits = vec![0u64; nodes.len() * WORDS];
    let mut total = 0usize;
    let span = 64 * WORDS;
    let add = |acc: &mut [u64; WORDS], r: Ref, bits: &[u64], base: usize| match r.target() {
        Some(t) => {
            let d = (t as usize).wrapping_sub(base);
            if d < span {
                acc[d / 64] |= 1 << (d % 64);
            }
        }
        None => {
            let from: &[u64; WORDS] = bits[r.index() * WORDS..][..WORDS]
                .try_into()
                .expect("a node's bits are WORDS words");
            for (a, b) in acc.iter_mut().zip(from) {
                *a |= b;
            }
        }
    };
    for base in (0..roots.len()).step_by(span) {
        for (i, n) in nodes.iter().enumerate() {
            let mut acc = [0u64; WORDS];
            add(&mut acc, n.lo, &bits, base);
            add(&mut acc, n.hi, &bits, base);
            bits[i * WORDS..][..WORDS].copy_from_slice(&acc);
        }
        for &r in roots {
            let mut acc = [0u64; WORDS];
            add(&mut acc, r, &bits, base);
            total += acc.iter().map(|w| w.count_ones() as usize).sum::<usize>();
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sample order visits every state once.
    #[test]
    fn spread_is_a_permutation() {
        for n in 0..300 {
            let mut seen: Vec<usize> = spread(n).collect();
            seen.sort_unstable();
            assert_eq!(seen, (0..n).collect::<Vec<_>>(), "n = {n}");
            let mut seen: Vec<usize> = sample_order(n).collect();
            seen.sort_unstable();
            assert_eq!(seen, (0..n).collect::<Vec<_>>(), "n = {n}");
        }
    }

    /// Both ways of counting edges agree on random shared diagrams (many leaves, so that the
    /// bit sets span several words and passes).
    #[test]
    fn edge_counts_by_walks_and_by_bits_agree() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
        for round in 0..30 {
            let states = rng.random_range(1..700u32);
            let vars = rng.random_range(1..8u16);
            let mut d = Diagram::default();
            let mut refs: Vec<Ref> = Vec::new();
            let pick = |rng: &mut rand_pcg::Pcg64, refs: &[Ref], var: u16, d: &Diagram| loop {
                if refs.is_empty() || rng.random_bool(0.3) {
                    return Ref::leaf(rng.random_range(0..states));
                }
                let r = refs[rng.random_range(0..refs.len())];
                if d.node(r).var > var {
                    return r;
                }
                if rng.random_bool(0.2) {
                    return Ref::leaf(rng.random_range(0..states));
                }
            };
            for var in (0..vars).rev() {
                for _ in 0..rng.random_range(1..40) {
                    let lo = pick(&mut rng, &refs, var, &d);
                    let hi = pick(&mut rng, &refs, var, &d);
                    let r = d.mk(var, lo, hi);
                    if r.target().is_none() {
                        refs.push(r);
                    }
                }
            }
            let roots: Vec<Ref> = (0..states)
                .map(|_| {
                    if refs.is_empty() || rng.random_bool(0.1) {
                        Ref::leaf(rng.random_range(0..states))
                    } else {
                        refs[rng.random_range(0..refs.len())]
                    }
                })
                .collect();
            let mut walk = Walk::new(d.len());
            let by_walks: usize = roots
                .iter()
                .map(|&r| {
                    walk.walk(&d, r);
                    walk.leaves.len()
                })
                .sum();
            assert_eq!(count_edges_by_bits(&d, &roots), by_walks, "round {round}");
            assert_eq!(
                count_edges(&d, &roots, usize::MAX),
                Some(by_walks),
                "round {round}"
            );
            assert_eq!(count_edges(&d, &roots, 0), None, "round {round}");
        }
    }
}
