//! Shared transition diagrams: the working representation of the translator and the minimizer,
//! kept by the [`Dfa`]s they produce (see [`Backing`]).
//!
//! A [`SharedDfa`] keeps, for every state, its whole transition function as one multi-terminal
//! decision diagram over the fluents whose leaves are target states, and all states share one
//! hash-consed node table ([`Diagram`]), as MONA and Spot's MTDFAs do. Compared with a [`Dfa`]'s
//! one guard BDD per edge this matters when states have many edges: a state whose 2^k successors
//! are told apart by k fluents costs 2^k − 1 nodes here, built without a single BDD operation,
//! where separate guards cost k·2^k nodes and the Boolean operations that built them.
//!
//! Invariants: nodes are reduced (`lo != hi`) and unique (hash-consed), and every node's children
//! were created before it, so the node vector is in topological order (children first) and a
//! pass over it in index order meets children before parents. Variables increase downwards.
//! Leaves are state ids of the owning [`SharedDfa`].
//!
//! Conversions: [`SharedDfa::from_dfa`] folds a DFA's guards into the table (one if-then-else
//! per edge, memoized); [`SharedDfa::into_dfa`] extracts one guard per target — for each target,
//! only the nodes from which it is reachable are visited — and numbers states breadth-first.

use std::sync::{Arc, Mutex};

use biodivine_lib_bdd::{Bdd, BddNode, BddPointer, BddVariable};
use rustc_hash::FxHashMap;

use super::bdd_util::canonical_nodes;
use super::{Dfa, Edge, StateId};
use crate::alphabet::Alphabet;

const LEAF: u32 = 1 << 31;

/// A reference into a [`Diagram`]: an inner node, or a leaf naming a target state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Ref(u32);

impl Ref {
    /// The leaf of state `target`.
    pub(crate) fn leaf(target: u32) -> Ref {
        debug_assert!(target < LEAF);
        Ref(target | LEAF)
    }

    /// The target state of a leaf.
    pub(crate) fn target(self) -> Option<u32> {
        (self.0 & LEAF != 0).then_some(self.0 & !LEAF)
    }

    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }

    /// The reference as one word (below `u32::MAX`), for tables that store references.
    pub(crate) fn to_bits(self) -> u32 {
        self.0
    }

    /// The reference whose [`Ref::to_bits`] is `bits`.
    pub(crate) fn from_bits(bits: u32) -> Ref {
        Ref(bits)
    }
}

/// An inner node: `var` decides between `lo` (false) and `hi` (true).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Node {
    pub(crate) var: u16,
    pub(crate) lo: Ref,
    pub(crate) hi: Ref,
}

/// One well-mixed word per node: the unique tables hold millions of nodes whose fields differ
/// in few bits (leaves carry their flag in bit 31), which a field-by-field multiplicative hash
/// clusters.
impl Node {
    fn mixed_hash(&self) -> u64 {
        let mut x = (u64::from(self.lo.0) << 32 | u64::from(self.hi.0))
            ^ u64::from(self.var).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^ (x >> 31)
    }
}

/// A hash-consed table of reduced decision nodes with state leaves. The unique table holds
/// each node's id and 32 bits of its hash (8 bytes a slot; the nodes themselves are in
/// `nodes`): half the memory of a map keyed by nodes, which matters when it holds tens of
/// millions of them, and growing it never reads the nodes back.
#[derive(Clone, Debug, Default)]
pub(crate) struct Diagram {
    nodes: Vec<Node>,
    unique: hashbrown::HashTable<(u32, u32)>,
}

/// The table hash of a slot from its stored 32 bits: high bits pick the control tag, low bits
/// the bucket.
fn slot_hash(h: u32) -> u64 {
    u64::from(h) << 32 | u64::from(h)
}

impl Diagram {
    /// The node `var ? hi : lo`, reduced and shared.
    pub(crate) fn mk(&mut self, var: u16, lo: Ref, hi: Ref) -> Ref {
        if lo == hi {
            return lo;
        }
        let node = Node { var, lo, hi };
        let h = (node.mixed_hash() >> 32) as u32;
        let nodes = &self.nodes;
        let entry = self.unique.entry(
            slot_hash(h),
            |&(id, hh)| hh == h && nodes[id as usize] == node,
            |&(_, hh)| slot_hash(hh),
        );
        match entry {
            hashbrown::hash_table::Entry::Occupied(e) => Ref(e.get().0),
            hashbrown::hash_table::Entry::Vacant(e) => {
                let id = self.nodes.len() as u32;
                debug_assert!(id < LEAF, "more than 2^31 diagram nodes");
                e.insert((id, h));
                self.nodes.push(node);
                Ref(id)
            }
        }
    }

    /// Append the node `var ? hi : lo` without looking for an equal one: the caller knows it is
    /// reduced (`lo != hi`) and distinct from every node of the table. A table built this way
    /// is read-only, like [`Diagram::frozen`] (`mk` would not find its nodes).
    pub(crate) fn push_distinct(&mut self, var: u16, lo: Ref, hi: Ref) -> Ref {
        debug_assert_ne!(lo, hi);
        let id = self.nodes.len() as u32;
        debug_assert!(id < LEAF, "more than 2^31 diagram nodes");
        self.nodes.push(Node { var, lo, hi });
        Ref(id)
    }

    /// A table to read only: `nodes` must already be reduced and distinct, children first
    /// (`mk` on it would not find the existing nodes).
    fn frozen(nodes: Vec<Node>) -> Diagram {
        Diagram {
            nodes,
            unique: hashbrown::HashTable::new(),
        }
    }

    /// The table with every leaf `t` renamed to `rename(t)`, in place and without hashing:
    /// when the renaming is injective on the leaves, nodes stay distinct and reduced. The
    /// result is read-only, like [`Diagram::frozen`].
    pub(crate) fn with_leaves_renamed(mut self, rename: impl Fn(u32) -> u32) -> Diagram {
        let leaf = |r: Ref| r.target().map_or(r, |t| Ref::leaf(rename(t)));
        for n in &mut self.nodes {
            n.lo = leaf(n.lo);
            n.hi = leaf(n.hi);
        }
        Diagram::frozen(self.nodes)
    }

    /// Remove the nodes made after the first `len` (nothing made before refers to them).
    pub(crate) fn truncate(&mut self, len: usize) {
        if len < self.nodes.len() {
            self.nodes.truncate(len);
            self.unique.retain(|&mut (id, _)| (id as usize) < len);
        }
    }

    /// Remove every node, keeping the allocations.
    pub(crate) fn clear(&mut self) {
        self.nodes.clear();
        self.unique.clear();
    }

    /// Number of inner nodes.
    pub(crate) fn len(&self) -> usize {
        self.nodes.len()
    }

    /// The inner node behind `r` (which must not be a leaf).
    pub(crate) fn node(&self, r: Ref) -> Node {
        self.nodes[r.index()]
    }

    /// All inner nodes, children before parents.
    pub(crate) fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    fn var(&self, r: Ref) -> u16 {
        match r.target() {
            Some(_) => u16::MAX,
            None => self.nodes[r.index()].var,
        }
    }

    /// `guard ? then : rest`, where `guard` is a BDD over the fluents.
    fn ite(
        &mut self,
        guard: &Bdd,
        p: BddPointer,
        then: Ref,
        rest: Ref,
        memo: &mut FxHashMap<(BddPointer, Ref), Ref>,
    ) -> Ref {
        if p.is_zero() {
            return rest;
        }
        if p.is_one() {
            return then;
        }
        if let Some(&r) = memo.get(&(p, rest)) {
            return r;
        }
        let gv = guard.var_of(p).to_index() as u16;
        let rv = self.var(rest);
        let v = gv.min(rv);
        let (g0, g1) = if gv == v {
            (guard.low_link_of(p), guard.high_link_of(p))
        } else {
            (p, p)
        };
        let (r0, r1) = if rv == v {
            let n = self.node(rest);
            (n.lo, n.hi)
        } else {
            (rest, rest)
        };
        let lo = self.ite(guard, g0, then, r0, memo);
        let hi = self.ite(guard, g1, then, r1, memo);
        let r = self.mk(v, lo, hi);
        memo.insert((p, rest), r);
        r
    }
}

/// A DFA whose transitions live in one shared [`Diagram`]: state `s` goes, on a letter, to the
/// leaf reached from `roots[s]`.
#[derive(Clone, Debug, Default)]
pub(crate) struct SharedDfa {
    pub(crate) diagram: Diagram,
    pub(crate) roots: Vec<Ref>,
    pub(crate) accepting: Vec<bool>,
    pub(crate) initial: u32,
    pub(crate) names: Option<Vec<String>>,
}

impl SharedDfa {
    /// Number of states.
    pub(crate) fn num_states(&self) -> usize {
        self.roots.len()
    }

    /// The reachable part of a valid `dfa`, states in breadth-first order (or, for a DFA that
    /// still has its diagram, that diagram as it is).
    pub(crate) fn from_dfa(dfa: &Dfa) -> SharedDfa {
        if let Some(b) = dfa.backing() {
            // A DFA built from a diagram still has it: reuse it, unreachable states included
            // (minimization and `into_dfa` only ever keep what the initial state reaches).
            return SharedDfa {
                diagram: Diagram::frozen(b.diagram.nodes().to_vec()),
                roots: b.roots.clone(),
                accepting: dfa.states().map(|s| dfa.is_accepting(s)).collect(),
                initial: dfa.initial().0,
                names: (0..dfa.num_states())
                    .map(|i| dfa.state_name(StateId(i as u32)).map(str::to_owned))
                    .collect(),
            };
        }
        let order = dfa.bfs_order();
        let mut new_id = vec![u32::MAX; dfa.num_states()];
        for (i, s) in order.iter().enumerate() {
            new_id[s.index()] = i as u32;
        }
        let mut out = SharedDfa {
            initial: 0,
            ..SharedDfa::default()
        };
        let mut memo = FxHashMap::default();
        for &s in &order {
            let edges = dfa.edges(s);
            // Guards are disjoint and complete: start from the last target and overwrite the
            // letters of each other edge.
            let mut root = match edges.last() {
                Some(e) => Ref::leaf(new_id[e.target.index()]),
                None => Ref::leaf(new_id[s.index()]),
            };
            for e in edges.iter().rev().skip(1) {
                memo.clear();
                let leaf = Ref::leaf(new_id[e.target.index()]);
                root = out
                    .diagram
                    .ite(&e.guard, e.guard.root_pointer(), leaf, root, &mut memo);
            }
            out.roots.push(root);
            out.accepting.push(dfa.is_accepting(s));
        }
        out.names = (0..dfa.num_states())
            .all(|i| dfa.state_name(StateId(i as u32)).is_some())
            .then(|| {
                order
                    .iter()
                    .filter_map(|&s| dfa.state_name(s).map(str::to_owned))
                    .collect()
            });
        out
    }

    /// The reachable part as a [`Dfa`] over `alphabet`, states numbered breadth-first from the
    /// initial state (targets of a state in the order a low-first walk of its diagram meets
    /// them). The DFA keeps the diagram and builds each state's guards when first asked for.
    pub(crate) fn into_dfa(self, alphabet: &Arc<Alphabet>) -> Dfa {
        // Breadth-first over states, each state's targets in low-first order. A node already
        // visited (from any state) is skipped: every leaf below it is numbered already, so the
        // numbering is the one of walking each state's diagram on its own, at the cost of the
        // shared table once instead of every state's diagram unshared (3^n nodes against
        // n·2^n for a conjunction of n eventualities).
        let mut visited = vec![false; self.diagram.len()];
        let mut new_id = vec![u32::MAX; self.num_states()];
        let mut order = vec![self.initial];
        new_id[self.initial as usize] = 0;
        let mut stack = Vec::new();
        let mut head = 0;
        while head < order.len() {
            stack.push(self.roots[order[head] as usize]);
            head += 1;
            while let Some(r) = stack.pop() {
                match r.target() {
                    Some(t) if new_id[t as usize] == u32::MAX => {
                        new_id[t as usize] = order.len() as u32;
                        order.push(t);
                    }
                    Some(_) => {}
                    None if visited[r.index()] => {}
                    None => {
                        visited[r.index()] = true;
                        let n = self.diagram.node(r);
                        stack.push(n.hi);
                        stack.push(n.lo);
                    }
                }
            }
        }
        // Renaming leaves injectively keeps every node distinct and reduced, so the node table
        // keeps its nodes with their leaves renamed in place, without hashing; nodes of
        // unreachable states keep their old leaves and are never visited.
        let rename = |t: u32| match new_id[t as usize] {
            u32::MAX => t,
            new => new,
        };
        let roots = order
            .iter()
            .map(|&s| {
                let r = self.roots[s as usize];
                r.target().map_or(r, |t| Ref::leaf(rename(t)))
            })
            .collect();
        let accepting = order.iter().map(|&s| self.accepting[s as usize]).collect();
        let diagram = self.diagram.with_leaves_renamed(rename);
        let backing = Backing::new(diagram, roots, alphabet.len() as u16);
        let mut dfa = Dfa::from_backing(alphabet.clone(), backing, accepting, StateId(0));
        if let Some(names) = &self.names {
            dfa.set_state_names(order.iter().map(|&s| names[s as usize].clone()).collect());
        }
        dfa
    }

    /// The distinct targets of state `s`, in the order a low-first walk meets them.
    #[cfg(test)]
    pub(crate) fn targets(&self, s: usize, scratch: &mut Walk) -> Vec<u32> {
        scratch.walk(&self.diagram, self.roots[s]);
        scratch.leaves.clone()
    }
}

/// The transitions of a [`Dfa`] built from a diagram: the diagram, one root per state, and
/// reusable buffers for extracting guards (behind a lock, so a shared `Dfa` stays `Sync`).
pub(crate) struct Backing {
    diagram: Diagram,
    roots: Vec<Ref>,
    num_vars: u16,
    scratch: Mutex<Option<Extractor>>,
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
            scratch: Mutex::new(None),
        }
    }

    pub(crate) fn nodes(&self) -> usize {
        self.diagram.len()
    }

    fn with_scratch<R>(&self, f: impl FnOnce(&mut Extractor) -> R) -> R {
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let ex = guard.get_or_insert_with(|| Extractor::new(self.diagram.len(), self.num_vars));
        f(ex)
    }

    /// The edges of state `s`: one canonical guard per target.
    pub(crate) fn edges(&self, s: StateId, alphabet: &Alphabet) -> Vec<Edge> {
        let root = self.roots[s.index()];
        self.with_scratch(|ex| {
            ex.guards(&self.diagram, root, alphabet)
                .into_iter()
                .map(|(guard, t)| Edge {
                    guard,
                    target: StateId(t),
                })
                .collect()
        })
    }

    /// The distinct targets of `s`, in edge order.
    pub(crate) fn targets(&self, s: StateId) -> Vec<StateId> {
        let root = self.roots[s.index()];
        if let Some(t) = root.target() {
            return vec![StateId(t)];
        }
        self.with_scratch(|ex| {
            ex.walk.walk(&self.diagram, root);
            ex.walk.leaves.iter().map(|&t| StateId(t)).collect()
        })
    }

    /// The successor of `s` on a letter: one root-to-leaf path.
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
}

/// Reusable buffers for walking one state's part of a diagram.
pub(crate) struct Walk {
    stamp: Vec<u32>,
    generation: u32,
    local: Vec<u32>,
    /// Inner nodes of the last walk, children before parents.
    order: Vec<u32>,
    /// Distinct leaf targets of the last walk, in first-met order.
    leaves: Vec<u32>,
    /// Per target state: the walk that last met it, and its index in `leaves` then.
    leaf_stamp: Vec<u32>,
    leaf_pos: Vec<u32>,
    stack: Vec<(Ref, bool)>,
}

impl Walk {
    pub(crate) fn new(nodes: usize) -> Walk {
        Walk {
            stamp: vec![0; nodes],
            generation: 0,
            local: vec![0; nodes],
            order: Vec::new(),
            leaves: Vec::new(),
            leaf_stamp: Vec::new(),
            leaf_pos: Vec::new(),
            stack: Vec::new(),
        }
    }

    fn seen(&self, r: Ref) -> bool {
        self.stamp[r.index()] == self.generation
    }

    /// Visit the nodes below `root`: post-order (low before high) into `order`, leaves into
    /// `leaves`; `local[node]` is the node's position in `order`.
    fn walk(&mut self, diagram: &Diagram, root: Ref) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.leaf_stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        self.order.clear();
        self.leaves.clear();
        self.stack.clear();
        self.stack.push((root, false));
        while let Some((r, expanded)) = self.stack.pop() {
            if let Some(t) = r.target() {
                let t = t as usize;
                if t >= self.leaf_stamp.len() {
                    self.leaf_stamp.resize(t + 1, 0);
                    self.leaf_pos.resize(t + 1, 0);
                }
                if self.leaf_stamp[t] != self.generation {
                    self.leaf_stamp[t] = self.generation;
                    self.leaf_pos[t] = self.leaves.len() as u32;
                    self.leaves.push(t as u32);
                }
                continue;
            }
            if expanded {
                self.local[r.index()] = self.order.len() as u32;
                self.order.push(r.0);
                continue;
            }
            if self.seen(r) {
                continue;
            }
            self.stamp[r.index()] = self.generation;
            let n = diagram.node(r);
            self.stack.push((r, true));
            self.stack.push((n.hi, false));
            self.stack.push((n.lo, false));
        }
    }
}

/// Guard extraction: for each target of a state, the BDD of the letters leading to it.
struct Extractor {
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
    fn new(diagram_nodes: usize, num_vars: u16) -> Extractor {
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
    fn guards(&mut self, diagram: &Diagram, root: Ref, alphabet: &Alphabet) -> Vec<(Bdd, u32)> {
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
            let node = diagram.node(Ref(id));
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
            let node = diagram.node(Ref(id));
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
            let node = diagram.node(Ref(id));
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
            let node = diagram.node(Ref(self.walk.order[a]));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn ab() -> Arc<Alphabet> {
        Arc::new(Alphabet::new(["a", "b", "c"]).unwrap())
    }

    /// A DFA over three fluents whose state 0 has four targets picked by a and b.
    fn sample() -> Dfa {
        let ab = ab();
        let lit = |i: u16, v: bool| ab.literal(crate::alphabet::FluentId(i), v);
        let mut d = Dfa::new(ab.clone(), 4, StateId(0));
        d.add_edge(StateId(0), lit(0, true).and(&lit(1, true)), StateId(1));
        d.add_edge(StateId(0), lit(0, true).and(&lit(1, false)), StateId(2));
        d.add_edge(StateId(0), lit(0, false).and(&lit(2, true)), StateId(3));
        d.add_edge(StateId(0), lit(0, false).and(&lit(2, false)), StateId(0));
        for s in 1..4 {
            d.add_edge(StateId(s), ab.tt(), StateId(s));
        }
        d.set_accepting(StateId(2), true);
        d
    }

    #[test]
    fn round_trip_keeps_every_transition() {
        let d = sample();
        d.validate().unwrap();
        let shared = SharedDfa::from_dfa(&d);
        // 0's diagram: a, then b on one side and c on the other: three nodes, four targets.
        let mut walk = Walk::new(shared.diagram.len());
        walk.walk(&shared.diagram, shared.roots[0]);
        assert_eq!(walk.order.len(), 3);
        assert_eq!(shared.targets(0, &mut walk).len(), 4);
        let back = shared.into_dfa(d.alphabet());
        back.validate().unwrap();
        assert_eq!(back.num_states(), 4);
        assert_eq!(back.num_edges(), d.num_edges());
        for bits in 0..8u32 {
            let letter: Vec<bool> = (0..3).map(|i| bits >> i & 1 == 1).collect();
            // Both numbered breadth-first from 0 in this sample's edge order? Compare by
            // language instead: the accepting verdict after each one- and two-letter word.
            for bits2 in 0..8u32 {
                let l2: Vec<bool> = (0..3).map(|i| bits2 >> i & 1 == 1).collect();
                let w = [letter.clone(), l2];
                assert_eq!(d.accepts(&w), back.accepts(&w));
            }
        }
    }

    #[test]
    fn extracted_guards_are_canonical_cubes() {
        let d = sample();
        let back = SharedDfa::from_dfa(&d).into_dfa(d.alphabet());
        let sizes: Vec<usize> = back
            .edges(StateId(0))
            .iter()
            .map(|e| e.guard.size())
            .collect();
        // Two-literal cubes: two decision nodes and two terminals each.
        assert_eq!(sizes, vec![4, 4, 4, 4]);
        for e in back.edges(StateId(0)) {
            assert_eq!(e.guard, crate::automaton::bdd_util::canonical(&e.guard));
        }
    }

    /// A translated DFA answers `step`, `successors` and `num_edges` from its diagram before any
    /// guard exists; the guards built later must agree with those answers on every letter.
    #[test]
    fn lazy_guards_agree_with_the_diagram() {
        use crate::syntax::{Dialect, parse_formula};
        use crate::translate::{TranslateConfig, translate};
        let mut arena = crate::syntax::Arena::new();
        let f = parse_formula(
            &mut arena,
            "G(a -> F b) & (c U (a & X[!] b)) & F(c & !a)",
            Dialect::Default,
        )
        .unwrap();
        let lazy = translate(&arena, f, &TranslateConfig::default()).unwrap();
        let n = lazy.alphabet().len();
        let letters: Vec<Vec<bool>> = (0..1u32 << n)
            .map(|bits| (0..n).map(|i| bits >> i & 1 == 1).collect())
            .collect();
        let before_steps: Vec<Vec<StateId>> = lazy
            .states()
            .map(|s| letters.iter().map(|l| lazy.step(s, l)).collect())
            .collect();
        let before_succ: Vec<Vec<StateId>> = lazy.states().map(|s| lazy.successors(s)).collect();
        let before_edges = lazy.num_edges();
        let eager = lazy.clone();
        eager.validate().unwrap();
        assert_eq!(eager.num_edges(), before_edges);
        for s in eager.states() {
            let targets: Vec<StateId> = eager.edges(s).iter().map(|e| e.target).collect();
            assert_eq!(targets, before_succ[s.index()]);
            for (l, &t) in letters.iter().zip(&before_steps[s.index()]) {
                let by_guard = eager
                    .edges(s)
                    .iter()
                    .find(|e| crate::alphabet::eval_bdd(&e.guard, l))
                    .map(|e| e.target);
                assert_eq!(by_guard, Some(t));
            }
        }
        // Editing detaches the diagram: the edit is seen by every query.
        let mut edited = lazy.clone();
        let s0 = edited.initial();
        edited.set_edges(
            s0,
            vec![Edge {
                guard: edited.alphabet().tt(),
                target: s0,
            }],
        );
        assert_eq!(edited.successors(s0), vec![s0]);
        assert_eq!(edited.step(s0, &letters[0]), s0);
        assert_eq!(edited.diagram_nodes(), None);
        assert!(lazy.diagram_nodes().is_some());
    }

    /// Minimizing a translated DFA reuses its diagram, unreachable states included: moving the
    /// initial state must give the same minimal DFA as minimizing the guard-built copy.
    #[test]
    fn minimizing_a_diagram_dfa_with_unreachable_states() {
        use crate::minimize::{Algorithm, minimize};
        use crate::syntax::{Dialect, parse_formula};
        use crate::translate::{TranslateConfig, translate};
        let mut arena = crate::syntax::Arena::new();
        let f = parse_formula(&mut arena, "(a U b) & F(c & X[!] a)", Dialect::Default).unwrap();
        let translated = translate(&arena, f, &TranslateConfig::default()).unwrap();
        for s in translated.states() {
            let mut moved = translated.clone();
            moved.set_initial(s);
            assert!(moved.backing().is_some());
            let mut rebuilt = moved.clone();
            rebuilt.set_edges(s, moved.edges(s).to_vec()); // drops the diagram
            assert!(rebuilt.backing().is_none());
            for algorithm in [Algorithm::Moore, Algorithm::Hopcroft] {
                let (x, y) = (minimize(&moved, algorithm), minimize(&rebuilt, algorithm));
                x.validate().unwrap();
                assert_eq!(x.num_states(), y.num_states(), "initial {s:?}");
                assert!(crate::product::equivalent(&x, &y).unwrap().is_none());
            }
        }
    }
}
