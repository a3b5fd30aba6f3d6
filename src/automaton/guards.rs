//! Per-edge guards read off the shared diagram: the on-demand view behind
//! [`Dfa::edges`](super::Dfa::edges).
//!
//! For each target of a state, its guard is the BDD of the letters whose path from the state's
//! root ends at that target's leaf. Only the nodes from which the leaf is reachable are visited
//! (found upwards through parent lists), and the guard's nodes are emitted directly in
//! biodivine's canonical layout, so no BDD operation runs. Cost per target: O(nodes that can
//! reach it), plus one biodivine `Bdd` allocation; for a DFA with millions of edges this is the
//! costly part of asking for guards, which is why nothing in the library asks for them.

use biodivine_lib_bdd::{Bdd, BddNode, BddPointer, BddVariable};
use rustc_hash::FxHashMap;

use super::bdd_util::canonical_nodes;
use super::diagram::{Diagram, Ref, Walk};
use crate::alphabet::Alphabet;

/// Guard extraction: for each target of a state, the BDD of the letters leading to it.
pub(crate) struct Extractor {
    walk: Walk,
    num_vars: u16,
    /// Per local node: parents (local indices), as a compressed adjacency list.
    parent_start: Vec<u32>,
    parents: Vec<u32>,
    /// Per leaf (index in `walk.leaves`): the local nodes with an edge to it, as a compressed
    /// adjacency list.
    leaf_start: Vec<u32>,
    leaf_parent: Vec<u32>,
    mark: Vec<u32>,
    mark_generation: u32,
    value: Vec<BddPointer>,
    done: Vec<u32>,
    stack: Vec<(u32, bool)>,
    ancestors: Vec<u32>,
    nodes: Vec<BddNode>,
    unique: FxHashMap<(u16, BddPointer, BddPointer), BddPointer>,
}

impl Extractor {
    pub(crate) fn new(diagram_nodes: usize, num_vars: u16) -> Extractor {
        Extractor {
            walk: Walk::new(diagram_nodes),
            num_vars,
            parent_start: Vec::new(),
            parents: Vec::new(),
            leaf_start: Vec::new(),
            leaf_parent: Vec::new(),
            mark: Vec::new(),
            mark_generation: 0,
            value: Vec::new(),
            done: Vec::new(),
            stack: Vec::new(),
            ancestors: Vec::new(),
            nodes: Vec::new(),
            unique: FxHashMap::default(),
        }
    }

    /// The (guard, target) pairs of the state rooted at `root`: guards disjoint, complete,
    /// canonical; cost per target O(nodes that can reach it).
    pub(crate) fn guards(
        &mut self,
        diagram: &Diagram,
        root: Ref,
        alphabet: &Alphabet,
    ) -> Vec<(Bdd, u32)> {
        if let Some(t) = root.target() {
            return vec![(alphabet.tt(), t)];
        }
        self.walk.walk(diagram, root);
        let n = self.walk.order.len();
        let local = |w: &Walk, r: Ref| w.local[r.index()];
        // Parents of each local node, and of each leaf.
        let mut count = vec![0u32; n + 1];
        let leaves = self.walk.leaves.len();
        self.leaf_start.clear();
        self.leaf_start.resize(leaves + 1, 0);
        for &id in &self.walk.order {
            let node = diagram.node(Ref::node(id));
            for child in [node.lo, node.hi] {
                match child.target() {
                    Some(t) => self.leaf_start[self.walk.leaf_pos[t as usize] as usize + 1] += 1,
                    None => count[local(&self.walk, child) as usize + 1] += 1,
                }
            }
        }
        for l in 0..leaves {
            self.leaf_start[l + 1] += self.leaf_start[l];
        }
        self.leaf_parent.clear();
        self.leaf_parent.resize(self.leaf_start[leaves] as usize, 0);
        let mut leaf_fill = self.leaf_start.clone();
        for (i, &id) in self.walk.order.iter().enumerate() {
            let node = diagram.node(Ref::node(id));
            for child in [node.lo, node.hi] {
                if let Some(t) = child.target() {
                    let l = self.walk.leaf_pos[t as usize] as usize;
                    self.leaf_parent[leaf_fill[l] as usize] = i as u32;
                    leaf_fill[l] += 1;
                }
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        self.parent_start.clear();
        self.parent_start.extend_from_slice(&count);
        self.parents.clear();
        self.parents.resize(count[n] as usize, 0);
        let mut fill = count;
        for (i, &id) in self.walk.order.iter().enumerate() {
            let node = diagram.node(Ref::node(id));
            for child in [node.lo, node.hi] {
                if child.target().is_none() {
                    let c = local(&self.walk, child) as usize;
                    self.parents[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        self.mark.clear();
        self.mark.resize(n, 0);
        self.value.clear();
        self.value.resize(n, BddPointer::zero());
        self.done.clear();
        self.done.resize(n, 0);
        let mut out = Vec::with_capacity(self.walk.leaves.len());
        for leaf in 0..self.walk.leaves.len() {
            let target = self.walk.leaves[leaf];
            out.push((self.guard_of(diagram, leaf, target), target));
        }
        out
    }

    fn guard_of(&mut self, diagram: &Diagram, leaf: usize, target: u32) -> Bdd {
        self.mark_generation += 1;
        let g = self.mark_generation;
        self.ancestors.clear();
        // Breadth-first upwards from the leaf's parents, marking each ancestor once.
        let visit = |p: u32, this: &mut Extractor| {
            if this.mark[p as usize] != g {
                this.mark[p as usize] = g;
                this.ancestors.push(p);
            }
        };
        for k in self.leaf_start[leaf]..self.leaf_start[leaf + 1] {
            visit(self.leaf_parent[k as usize], self);
        }
        let mut head = 0;
        while head < self.ancestors.len() {
            let a = self.ancestors[head] as usize;
            head += 1;
            for k in self.parent_start[a]..self.parent_start[a + 1] {
                visit(self.parents[k as usize], self);
            }
        }
        // A low-first post-order walk from the root through the marked nodes emits each guard
        // node when it is first made, which is the canonical layout (`bdd_util`): reduced
        // ordered BDDs of equal functions are equal node for node, so nothing is emitted twice
        // and nothing emitted is left unused.
        self.nodes.clear();
        self.nodes.push(BddNode::mk_zero(self.num_vars));
        self.nodes.push(BddNode::mk_one(self.num_vars));
        self.unique.clear();
        self.stack.clear();
        let root = self.walk.order.len() - 1;
        self.stack.push((root as u32, false));
        let mut result = BddPointer::zero();
        while let Some((a, expanded)) = self.stack.pop() {
            let a = a as usize;
            if self.done[a] == g {
                continue;
            }
            let node = diagram.node(Ref::node(self.walk.order[a]));
            let child = |r: Ref, this: &Extractor| match r.target() {
                Some(t) if t == target => Err(BddPointer::one()),
                Some(_) => Err(BddPointer::zero()),
                None => {
                    let c = this.walk.local[r.index()] as usize;
                    if this.mark[c] == g {
                        Ok(c)
                    } else {
                        Err(BddPointer::zero())
                    }
                }
            };
            let (lo, hi) = (child(node.lo, self), child(node.hi, self));
            if !expanded {
                self.stack.push((a as u32, true));
                if let Ok(h) = hi {
                    self.stack.push((h as u32, false));
                }
                if let Ok(l) = lo {
                    self.stack.push((l as u32, false));
                }
                continue;
            }
            let value = |x: Result<usize, BddPointer>, this: &Extractor| match x {
                Ok(c) => this.value[c],
                Err(p) => p,
            };
            let (lo, hi) = (value(lo, self), value(hi, self));
            let v = if lo == hi {
                lo
            } else {
                let key = (node.var, lo, hi);
                match self.unique.get(&key) {
                    Some(&p) => p,
                    None => {
                        let p = BddPointer::from_index(self.nodes.len());
                        let var = BddVariable::from_index(node.var as usize);
                        self.nodes.push(BddNode::mk_node(var, lo, hi));
                        self.unique.insert(key, p);
                        p
                    }
                }
            };
            self.value[a] = v;
            self.done[a] = g;
            result = v;
        }
        let guard = Bdd::from_nodes(&self.nodes[..=result.to_index()])
            .expect("guard nodes are emitted children first over the alphabet's variables");
        debug_assert_eq!(guard, canonical_nodes(&self.nodes, result));
        guard
    }
}
