//! Symbolic splitters: which states a set of states `C` tells apart, letter by letter.
//!
//! For a splitter `C` and a state `p`, let ψ_p be the Boolean function over letters
//! ψ_p(ℓ) = [δ(p, ℓ) ∈ C]: `p`'s diagram with every leaf projected to *in C* / *not in C*,
//! rebuilt reduced in a hash-consed table so that two states have the same ψ iff their
//! projections are the same reference — an integer comparison. States of one block with
//! different ψ cannot be equivalent; Hopcroft's algorithm splits blocks by ψ.
//!
//! Only predecessors of `C` (states with some leaf in `C`) have ψ ≠ false: they are found by
//! walking the [`Inverse`] upwards from `C`'s leaves. The walk marks the *ancestors of C*, the
//! nodes from which a leaf of `C` can be reached; the projection of a node outside them is
//! `false` without looking at it, and the projection of an ancestor is computed once per
//! splitter (memoized across the states that share it), children first.
//!
//! Cost of one splitter: O(|anc(C)| + |pred(C)|) steps and one hash-consed node per ancestor,
//! where anc(C) is the set of ancestors above; not O(states) nor O(table). The per-node stamps
//! make starting a splitter free. The projection table is kept across splitters (equal
//! references keep meaning equal functions, which is all a splitter compares) and cleared once it
//! outgrows the diagram, so its memory stays proportional to the diagram.

use super::inverse::{Inverse, User};
use crate::automaton::diagram::{Diagram, Ref, SharedDfa};

/// The projection of a leaf in the splitter.
fn yes() -> Ref {
    Ref::leaf(1)
}

/// The projection of a leaf outside the splitter, and of a node that reaches none.
fn no() -> Ref {
    Ref::leaf(0)
}

/// The state that computes ψ for one splitter after another over one [`SharedDfa`].
pub(super) struct Splitter<'a> {
    dfa: &'a SharedDfa,
    inverse: Inverse,
    /// Per state: the generation of the splitter it belongs to.
    in_c: Vec<u32>,
    /// Per node: the generation of the splitter it is an ancestor of.
    reach: Vec<u32>,
    /// Per node: the generation of the splitter its projection was computed for, and the value.
    done: Vec<u32>,
    proj: Vec<Ref>,
    generation: u32,
    /// The ancestors found, in upward walk order.
    ancestors: Vec<u32>,
    stack: Vec<(u32, bool)>,
    table: Diagram,
    /// Size past which the projection table is cleared between splitters.
    limit: usize,
}

impl<'a> Splitter<'a> {
    pub(super) fn new(dfa: &'a SharedDfa) -> Splitter<'a> {
        let nodes = dfa.diagram.len();
        Splitter {
            dfa,
            inverse: Inverse::new(dfa),
            in_c: vec![0; dfa.num_states()],
            reach: vec![0; nodes],
            done: vec![0; nodes],
            proj: vec![no(); nodes],
            generation: 0,
            ancestors: Vec::new(),
            stack: Vec::new(),
            table: Diagram::default(),
            limit: nodes.max(1 << 12),
        }
    }

    /// Into `hits` (emptied first), every predecessor `p` of the states `c`, with the root
    /// of its diagram (a node above `c`, or a leaf in `c`). States absent from `hits` have
    /// ψ = false, and states in `hits` have ψ ≠ false: a reduced ordered diagram reaches a leaf
    /// only along paths some letter takes. [`Splitter::key`] gives a hit's ψ, until the next
    /// call.
    pub(super) fn predecessors(&mut self, c: &[u32], hits: &mut Vec<(u32, Ref)>) {
        self.begin();
        let g = self.generation;
        hits.clear();
        self.ancestors.clear();
        for &t in c {
            self.in_c[t as usize] = g;
        }
        for &t in c {
            for user in self.inverse.users_of_leaf(t) {
                match user {
                    User::Parent(v) => {
                        if self.reach[v as usize] != g {
                            self.reach[v as usize] = g;
                            self.ancestors.push(v);
                        }
                    }
                    User::Root(p) => hits.push((p, Ref::leaf(t))),
                }
            }
        }
        let mut head = 0;
        while head < self.ancestors.len() {
            let v = self.ancestors[head];
            head += 1;
            for user in self.inverse.users_of_node(v) {
                match user {
                    User::Parent(u) => {
                        if self.reach[u as usize] != g {
                            self.reach[u as usize] = g;
                            self.ancestors.push(u);
                        }
                    }
                    User::Root(p) => hits.push((p, Ref::from_bits(v))),
                }
            }
        }
    }

    /// A dense key of ψ for a hit's root: two roots of the current splitter's hits have equal
    /// keys iff their ψ are equal. Keys are below the number of nodes made so far plus one.
    /// Each call projects only the ancestors below `root` not projected yet for this splitter.
    pub(super) fn key(&mut self, root: Ref) -> u32 {
        if root.target().is_some() {
            return 0;
        }
        let psi = self.project(root.index() as u32);
        debug_assert_ne!(psi, no(), "a hit reaches the splitter");
        match psi.target() {
            Some(_) => 0,
            None => psi.index() as u32 + 1,
        }
    }

    /// Start a splitter: a new generation, and an empty projection table when it has grown
    /// past its limit.
    fn begin(&mut self) {
        if self.table.len() > self.limit {
            self.table.clear();
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.in_c.iter_mut().for_each(|x| *x = 0);
            self.reach.iter_mut().for_each(|x| *x = 0);
            self.done.iter_mut().for_each(|x| *x = 0);
            self.generation = 1;
        }
    }

    /// The projection of a child reference whose own children, if any, are projected already.
    fn child(&self, r: Ref) -> Ref {
        let g = self.generation;
        match r.target() {
            Some(t) if self.in_c[t as usize] == g => yes(),
            Some(_) => no(),
            None if self.reach[r.index()] == g => self.proj[r.index()],
            None => no(),
        }
    }

    /// The projection of ancestor `v`: a post-order walk through the ancestors below it that
    /// are not projected yet.
    fn project(&mut self, v: u32) -> Ref {
        let g = self.generation;
        let diagram = &self.dfa.diagram;
        self.stack.clear();
        self.stack.push((v, false));
        while let Some((i, expanded)) = self.stack.pop() {
            if self.done[i as usize] == g {
                continue;
            }
            let n = diagram.nodes()[i as usize];
            if !expanded {
                self.stack.push((i, true));
                for c in [n.hi, n.lo] {
                    if c.target().is_none()
                        && self.reach[c.index()] == g
                        && self.done[c.index()] != g
                    {
                        self.stack.push((c.index() as u32, false));
                    }
                }
                continue;
            }
            let (lo, hi) = (self.child(n.lo), self.child(n.hi));
            self.proj[i as usize] = self.table.mk(n.var, lo, hi);
            self.done[i as usize] = g;
        }
        self.proj[v as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three states over one fluent `a` (variable 0): 0 goes to 1 on `a` and to 2 otherwise,
    /// 1 to 2 on `a` and to 1 otherwise, 2 always to 1. Splitting by {1}: ψ_0 = a, ψ_1 = ¬a,
    /// ψ_2 = true; by {2}: ψ_0 = ¬a, ψ_1 = a, and 2 is no predecessor.
    #[test]
    fn projections_tell_states_apart_by_the_letters_that_enter_the_splitter() {
        let mut diagram = Diagram::default();
        let r0 = diagram.mk(0, Ref::leaf(2), Ref::leaf(1));
        let r1 = diagram.mk(0, Ref::leaf(1), Ref::leaf(2));
        let dfa = SharedDfa {
            diagram,
            roots: vec![r0, r1, Ref::leaf(1)],
            accepting: vec![false; 3],
            initial: 0,
            names: None,
            numbered: false,
        };
        let mut splitter = Splitter::new(&dfa);
        let mut hits = Vec::new();
        let keys = |splitter: &mut Splitter, hits: &mut Vec<(u32, Ref)>| {
            hits.sort_unstable_by_key(|h| h.0);
            let roots: Vec<Ref> = hits.iter().map(|h| h.1).collect();
            let states: Vec<u32> = hits.iter().map(|h| h.0).collect();
            let keys: Vec<u32> = roots.into_iter().map(|r| splitter.key(r)).collect();
            (states, keys)
        };
        splitter.predecessors(&[1], &mut hits);
        let (states, k) = keys(&mut splitter, &mut hits);
        assert_eq!(states, vec![0, 1, 2]);
        assert!(k[0] != k[1] && k[1] != k[2] && k[0] != k[2]);
        assert_eq!(k[2], 0, "true");
        // The projections are the functions a and ¬a over variable 0.
        let node = |s: &Splitter, k: u32| {
            let n = s.table.node(Ref::from_bits(k - 1));
            (n.var, n.lo, n.hi)
        };
        assert_eq!(node(&splitter, k[0]), (0, no(), yes()));
        assert_eq!(node(&splitter, k[1]), (0, yes(), no()));
        // By {0}: nobody enters 0.
        splitter.predecessors(&[0], &mut hits);
        assert!(hits.is_empty());
        // By {1, 2}: every letter enters it, from every state, so ψ = true for all.
        splitter.predecessors(&[1, 2], &mut hits);
        let (states, k) = keys(&mut splitter, &mut hits);
        assert_eq!(states, vec![0, 1, 2]);
        assert_eq!(k, vec![0, 0, 0]);
        // By {2} after the others: the memo of earlier splitters is not reused.
        splitter.predecessors(&[2], &mut hits);
        let (states, k) = keys(&mut splitter, &mut hits);
        assert_eq!(states, vec![0, 1]);
        assert_eq!(node(&splitter, k[0]), (0, yes(), no()));
        assert_eq!(node(&splitter, k[1]), (0, no(), yes()));
    }
}
