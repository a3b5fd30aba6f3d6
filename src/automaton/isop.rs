//! Irredundant sums of products (Minato–Morreale ISOP) of Boolean functions held in a scratch
//! [`Diagram`] whose two leaves are `false` and `true`: the labels of targets that a state
//! reaches by many paths.
//!
//! `isop(L, U)` returns a cover `C` with `L ≤ C ≤ U` in which no cube can be dropped and every
//! cube is a prime implicant of `U`: on the top variable `x`, the cubes that need `¬x` cover what
//! of `L₀` lies outside `U₁`, those that need `x` what of `L₁` lies outside `U₀`, and the rest —
//! the part of `L` those two left uncovered, within `U₀ ∧ U₁` — is covered without `x`. The
//! exports call it with `L = U = f`, the letters that lead to one target.
//!
//! Invariants: the scratch diagram is reduced and hash-consed, so equal functions are equal
//! references and the memos key on references; cubes are chains of literals (shared tails,
//! variables increasing from the head), so putting a literal in front of every cube of a cover
//! costs one cell per cube.
//!
//! Costs: the Boolean operations are memoized per pair of nodes, `isop` per pair of functions;
//! each cube of a result is copied once per level it is pulled up through. Recursion follows the
//! variables (at most one frame per fluent on any path), with the stack grown on demand for
//! alphabets of tens of thousands of fluents.

use rustc_hash::FxHashMap;

use super::diagram::{Diagram, Ref};

/// The constant `false` of the scratch diagram.
pub(crate) const FALSE: Ref = Ref::leaf(0);
/// The constant `true` of the scratch diagram.
pub(crate) const TRUE: Ref = Ref::leaf(1);

/// The cube `true` (the end of every chain).
const EMPTY: u32 = 0;

/// Stack kept free before each recursive call, and the size of a segment added when less is
/// left: every frame is far smaller.
const RED_ZONE: usize = 64 * 1024;
const SEGMENT: usize = 4 * 1024 * 1024;

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Op {
    And,
    Or,
    AndNot,
}

/// Buffers and memos for the covers of one diagram's labels; [`Isop::clear`] between functions.
#[derive(Default)]
pub(crate) struct Isop {
    /// The functions (leaves [`FALSE`] and [`TRUE`]).
    pub(crate) bdd: Diagram,
    apply_memo: FxHashMap<(Op, Ref, Ref), Ref>,
    memo: FxHashMap<(Ref, Ref), (u32, u32, Ref)>,
    /// Covers: `ids[start..end]` are the cubes of one cover, each the head of a chain.
    ids: Vec<u32>,
    /// Chains: cell `i` is `(literal, tail)`; cell 0 is the empty cube.
    cells: Vec<(u32, u32)>,
}

impl Isop {
    /// Forget every function and cover.
    pub(crate) fn clear(&mut self) {
        self.bdd.clear();
        self.apply_memo.clear();
        self.memo.clear();
        self.ids.clear();
        self.cells.clear();
    }

    /// An irredundant cover of `f`: its cubes' literals (`var << 1 | value`, variables
    /// increasing) appended to `lits`, each cube's end appended to `ends`.
    pub(crate) fn cover(&mut self, f: Ref, lits: &mut Vec<u32>, ends: &mut Vec<u32>) {
        if self.cells.is_empty() {
            self.cells.push((u32::MAX, EMPTY));
        }
        let (start, end, _) = self.isop(f, f);
        for k in start..end {
            let mut c = self.ids[k as usize];
            while c != EMPTY {
                let (lit, tail) = self.cells[c as usize];
                lits.push(lit);
                c = tail;
            }
            ends.push(lits.len() as u32);
        }
    }

    fn var(&self, r: Ref) -> u16 {
        match r.target() {
            Some(_) => u16::MAX,
            None => self.bdd.node(r).var,
        }
    }

    /// The cofactors of `r` on `var` (false side, true side).
    fn cofactors(&self, r: Ref, var: u16) -> (Ref, Ref) {
        if self.var(r) == var {
            let n = self.bdd.node(r);
            (n.lo, n.hi)
        } else {
            (r, r)
        }
    }

    fn apply(&mut self, op: Op, a: Ref, b: Ref) -> Ref {
        match op {
            Op::And if a == FALSE || b == FALSE => return FALSE,
            Op::And if a == TRUE || a == b => return b,
            Op::And if b == TRUE => return a,
            Op::Or if a == TRUE || b == TRUE => return TRUE,
            Op::Or if a == FALSE || a == b => return b,
            Op::Or if b == FALSE => return a,
            Op::AndNot if a == FALSE || b == TRUE || a == b => return FALSE,
            Op::AndNot if b == FALSE => return a,
            _ => {}
        }
        if let Some(&r) = self.apply_memo.get(&(op, a, b)) {
            return r;
        }
        let v = self.var(a).min(self.var(b));
        let (a0, a1) = self.cofactors(a, v);
        let (b0, b1) = self.cofactors(b, v);
        let (lo, hi) = stacker::maybe_grow(RED_ZONE, SEGMENT, || {
            (self.apply(op, a0, b0), self.apply(op, a1, b1))
        });
        let r = self.bdd.mk(v, lo, hi);
        self.apply_memo.insert((op, a, b), r);
        r
    }

    /// A cover `C` of the interval `[l, u]` as a span of `ids`, and `C` as a function.
    fn isop(&mut self, l: Ref, u: Ref) -> (u32, u32, Ref) {
        if l == FALSE {
            let at = self.ids.len() as u32;
            return (at, at, FALSE);
        }
        if u == TRUE {
            let at = self.ids.len() as u32;
            self.ids.push(EMPTY);
            return (at, at + 1, TRUE);
        }
        if let Some(&hit) = self.memo.get(&(l, u)) {
            return hit;
        }
        let v = self.var(l).min(self.var(u));
        let (l0, l1) = self.cofactors(l, v);
        let (u0, u1) = self.cofactors(u, v);
        let ((s0, e0, r0), (s1, e1, r1), (sd, ed, rd)) =
            stacker::maybe_grow(RED_ZONE, SEGMENT, || {
                let only0 = self.apply(Op::AndNot, l0, u1);
                let c0 = self.isop(only0, u0);
                let only1 = self.apply(Op::AndNot, l1, u0);
                let c1 = self.isop(only1, u1);
                let left0 = self.apply(Op::AndNot, l0, c0.2);
                let left1 = self.apply(Op::AndNot, l1, c1.2);
                let left = self.apply(Op::Or, left0, left1);
                let both = self.apply(Op::And, u0, u1);
                let cd = self.isop(left, both);
                (c0, c1, cd)
            });
        let start = self.ids.len() as u32;
        let neg = u32::from(v) << 1;
        for (s, e, lit) in [(s0, e0, neg), (s1, e1, neg | 1)] {
            for k in s..e {
                let tail = self.ids[k as usize];
                self.cells.push((lit, tail));
                self.ids.push(self.cells.len() as u32 - 1);
            }
        }
        for k in sd..ed {
            let id = self.ids[k as usize];
            self.ids.push(id);
        }
        let split = self.bdd.mk(v, r0, r1);
        let r = self.apply(Op::Or, split, rd);
        let hit = (start, self.ids.len() as u32, r);
        self.memo.insert((l, u), hit);
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A random function of `n` variables as a truth table (entry `bits` gives variable `i`
    /// the value of bit `i`) and its diagram, by Shannon expansion.
    fn random_function(isop: &mut Isop, n: u16, rng: &mut rand_pcg::Pcg64) -> (Vec<bool>, Ref) {
        fn build(isop: &mut Isop, table: &[bool], n: u16, var: u16, bits: usize) -> Ref {
            if var == n {
                return if table[bits] { TRUE } else { FALSE };
            }
            let lo = build(isop, table, n, var + 1, bits);
            let hi = build(isop, table, n, var + 1, bits | 1 << var);
            isop.bdd.mk(var, lo, hi)
        }
        let table: Vec<bool> = (0..1u32 << n).map(|_| rng.random_bool(0.4)).collect();
        let f = build(isop, &table, n, 0, 0);
        (table, f)
    }

    fn holds(cube: &[u32], bits: u32) -> bool {
        cube.iter()
            .all(|&l| (bits >> (l >> 1) & 1 == 1) == (l & 1 == 1))
    }

    /// Every cover equals its function, no cube can be dropped, every cube is prime (no literal
    /// can be dropped), and variables increase within a cube: checked on every letter of random
    /// functions of up to 7 variables.
    #[test]
    fn covers_are_exact_irredundant_and_prime() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for round in 0..300 {
            let n = 1 + (round % 7) as u16;
            let mut isop = Isop::default();
            let (table, f) = random_function(&mut isop, n, &mut rng);
            let (mut lits, mut ends) = (Vec::new(), Vec::new());
            isop.cover(f, &mut lits, &mut ends);
            let cubes: Vec<&[u32]> = ends
                .iter()
                .scan(0usize, |s, &e| {
                    let c = &lits[*s..e as usize];
                    *s = e as usize;
                    Some(c)
                })
                .collect();
            for c in &cubes {
                assert!(c.windows(2).all(|w| w[0] >> 1 < w[1] >> 1));
            }
            let letters = 0..1u32 << n;
            for bits in letters.clone() {
                let covered = cubes.iter().any(|c| holds(c, bits));
                assert_eq!(covered, table[bits as usize], "round {round}");
            }
            for (i, c) in cubes.iter().enumerate() {
                let needed = letters.clone().any(|bits| {
                    holds(c, bits)
                        && !cubes
                            .iter()
                            .enumerate()
                            .any(|(j, d)| j != i && holds(d, bits))
                });
                assert!(needed, "round {round}: cube {i} is redundant");
                for drop in 0..c.len() {
                    let wider: Vec<u32> = c
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| k != drop)
                        .map(|(_, &l)| l)
                        .collect();
                    let implicant = letters
                        .clone()
                        .all(|bits| !holds(&wider, bits) || table[bits as usize]);
                    assert!(!implicant, "round {round}: cube {i} is not prime");
                }
            }
        }
    }
}
