//! Shared transition diagrams: the representation of every [`Dfa`]'s transition function, and
//! the working form of the translator and the minimizer ([`SharedDfa`]).
//!
//! Every state's whole transition function is one multi-terminal decision diagram over the
//! fluents whose leaves are target states, and all states share one hash-consed node table
//! ([`Diagram`]), as MONA and Spot's MTDFAs do. Compared with one guard BDD per edge this
//! matters when states have many edges: a state whose 2^k successors are told apart by k
//! fluents costs 2^k − 1 nodes here, built without a single BDD operation, where separate
//! guards cost k·2^k nodes and the Boolean operations that built them.
//!
//! Invariants: nodes are reduced (`lo != hi`) and unique (hash-consed), and every node's children
//! were created before it, so the node vector is in topological order (children first) and a
//! pass over it in index order meets children before parents. Variables increase downwards.
//! Leaves are state ids of the owning [`SharedDfa`] or [`Dfa`].
//!
//! Conversions: [`SharedDfa::from_dfa`] copies a DFA's diagram; [`SharedDfa::into_dfa`] keeps
//! the states the initial state reaches, numbered breadth-first, and the nodes they use.

use std::sync::Arc;

use biodivine_lib_bdd::{Bdd, BddPointer};
use rustc_hash::FxHashMap;

use super::unique::{Home, Probe, UniqueTable};
use super::{Dfa, StateId};
use crate::alphabet::Alphabet;

const LEAF: u32 = 1 << 31;

/// A reference into a [`Diagram`]: an inner node, or a leaf naming a target state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Ref(u32);

impl Ref {
    /// The leaf of state `target`.
    pub(crate) const fn leaf(target: u32) -> Ref {
        debug_assert!(target < LEAF);
        Ref(target | LEAF)
    }

    /// Inner node number `index`.
    pub(crate) fn node(index: u32) -> Ref {
        debug_assert!(index < LEAF);
        Ref(index)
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

/// A hash-consed table of reduced decision nodes with state leaves. The unique table
/// ([`UniqueTable`]) holds each node's id and 32 bits of its hash (8 bytes a slot; the nodes
/// themselves are in `nodes`), homed near the node's newest inner child so that nodes made one
/// after the other are looked up in neighbouring slots.
#[derive(Clone, Debug, Default)]
pub(crate) struct Diagram {
    nodes: Vec<Node>,
    unique: UniqueTable,
}

impl Node {
    /// Where the unique table looks for the node.
    fn home(&self) -> Home {
        let inner = |r: Ref| r.target().is_none().then_some(r.0);
        Home {
            hash: (self.mixed_hash() >> 32) as u32,
            near: inner(self.lo).max(inner(self.hi)),
        }
    }
}

impl Diagram {
    /// The node `var ? hi : lo`, reduced and shared.
    pub(crate) fn mk(&mut self, var: u16, lo: Ref, hi: Ref) -> Ref {
        if lo == hi {
            return lo;
        }
        let node = Node { var, lo, hi };
        let home = node.home();
        if !self.unique.has_room(1) {
            self.grow(1);
        }
        let nodes = &self.nodes;
        match self.unique.find(home, |id| nodes[id as usize] == node) {
            Probe::Found(id) => Ref(id),
            Probe::Vacant(at) => {
                let id = self.nodes.len() as u32;
                debug_assert!(id < LEAF, "more than 2^31 diagram nodes");
                self.unique.fill(at, home.hash, id);
                self.nodes.push(node);
                Ref(id)
            }
        }
    }

    /// Room for `additional` more nodes made by [`Diagram::mk`] without growing the unique
    /// table (each growth moves every slot), for a caller that can estimate how many it will
    /// make. The slots are zeroed memory, paged in as nodes reach them.
    pub(crate) fn reserve(&mut self, additional: usize) {
        if !self.unique.has_room(additional) {
            self.rehash(self.unique.len() + additional);
        }
    }

    /// A unique table with room for at least `additional` more nodes, twice its size at least.
    fn grow(&mut self, additional: usize) {
        let capacity = (self.unique.len() + additional).max(self.unique.len() * 2);
        self.rehash(capacity);
    }

    /// The unique table rebuilt with room for `capacity` nodes, keeping its nodes. When it
    /// holds every node (a table only `mk` has filled), they are added in the order they were
    /// made, reading the nodes in order.
    fn rehash(&mut self, capacity: usize) {
        let nodes = &self.nodes;
        let home = |id: u32| nodes[id as usize].home();
        if self.unique.len() == nodes.len() {
            self.unique.rebuild(capacity, 0..nodes.len() as u32, home);
        } else {
            let ids = self.unique.ids();
            self.unique.rebuild(capacity, ids, home);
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
    pub(crate) fn frozen(nodes: Vec<Node>) -> Diagram {
        Diagram {
            nodes,
            unique: UniqueTable::default(),
        }
    }

    /// The nodes some root reaches, renumbered in their order (children still first), and the
    /// roots renumbered to match; the result is read-only, like [`Diagram::frozen`]. O(nodes).
    pub(crate) fn reachable_from(&self, roots: &mut [Ref]) -> Diagram {
        let mut used = vec![false; self.nodes.len()];
        for r in roots.iter().filter(|r| r.target().is_none()) {
            used[r.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if used[i] {
                let n = self.nodes[i];
                for c in [n.lo, n.hi] {
                    if c.target().is_none() {
                        used[c.index()] = true;
                    }
                }
            }
        }
        let mut id = vec![u32::MAX; self.nodes.len()];
        let mut nodes = Vec::with_capacity(used.iter().filter(|&&u| u).count());
        let map = |r: Ref, id: &[u32]| match r.target() {
            Some(_) => r,
            None => Ref(id[r.index()]),
        };
        for (i, n) in self.nodes.iter().enumerate() {
            if used[i] {
                id[i] = nodes.len() as u32;
                nodes.push(Node {
                    var: n.var,
                    lo: map(n.lo, &id),
                    hi: map(n.hi, &id),
                });
            }
        }
        for r in roots.iter_mut() {
            *r = map(*r, &id);
        }
        Diagram::frozen(nodes)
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
            let all = self.unique.len() == self.nodes.len();
            self.nodes.truncate(len);
            let nodes = &self.nodes;
            let home = |id: u32| nodes[id as usize].home();
            if all {
                self.unique.rebuild(len, 0..len as u32, home);
            } else {
                let ids = self
                    .unique
                    .ids()
                    .into_iter()
                    .filter(|&id| (id as usize) < len);
                let ids: Vec<u32> = ids.collect();
                self.unique.rebuild(len, ids, home);
            }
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

    /// `guard ? then : rest`, where `guard` is a BDD over the fluents, starting at its node `p`
    /// (memoized per guard in `memo`, which the caller clears between guards).
    pub(crate) fn ite(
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
    /// The states are numbered as [`SharedDfa::into_dfa`] numbers them (breadth-first from
    /// the initial state 0, each state's targets in low-first order) and every node is used
    /// by some state, so that `into_dfa` has nothing to renumber. Set by whoever builds the
    /// DFA in that order (the products); any change of states, initial state or leaves must
    /// clear it. False is always safe.
    pub(crate) numbered: bool,
}

impl SharedDfa {
    /// Number of states.
    pub(crate) fn num_states(&self) -> usize {
        self.roots.len()
    }

    /// The DFA's diagram as it is (unreachable states included: minimization and
    /// [`SharedDfa::into_dfa`] only ever keep what the initial state reaches). The copy is
    /// read-only, like [`Diagram::frozen`]. Cost: one copy of the node table.
    pub(crate) fn from_dfa(dfa: &Dfa) -> SharedDfa {
        let b = dfa.backing();
        SharedDfa {
            diagram: Diagram::frozen(b.diagram.nodes().to_vec()),
            roots: b.roots.clone(),
            accepting: dfa.states().map(|s| dfa.is_accepting(s)).collect(),
            initial: dfa.initial().0,
            names: (0..dfa.num_states())
                .map(|i| dfa.state_name(StateId(i as u32)).map(str::to_owned))
                .collect(),
            numbered: false,
        }
    }

    /// The reachable part as a [`Dfa`] over `alphabet`, states numbered breadth-first from the
    /// initial state (targets of a state in the order a low-first walk of its diagram meets
    /// them), keeping only the nodes those states use. Cost: O(nodes + states), nothing when
    /// the DFA is [`SharedDfa::numbered`] already.
    pub(crate) fn into_dfa(self, alphabet: &Arc<Alphabet>) -> Dfa {
        if self.numbered {
            debug_assert!({
                let (order, _, used) = bfs_numbering(&self.diagram, &self.roots, self.initial);
                self.initial == 0
                    && order.iter().enumerate().all(|(i, &s)| s as usize == i)
                    && order.len() == self.num_states()
                    && used.iter().all(|&u| u)
            });
            return Dfa::from_parts(
                alphabet.clone(),
                self.diagram,
                self.roots,
                self.accepting,
                StateId(0),
                self.names,
            );
        }
        // Breadth-first over states, each state's targets in low-first order. A node already
        // visited (from any state) is skipped: every leaf below it is numbered already, so the
        // numbering is the one of walking each state's diagram on its own, at the cost of the
        // shared table once instead of every state's diagram unshared.
        let (order, new_id, visited) = bfs_numbering(&self.diagram, &self.roots, self.initial);
        let rename = |t: u32| new_id[t as usize];
        let all_used = visited.iter().all(|&v| v);
        let (diagram, node_id) = if all_used {
            // Renaming leaves injectively keeps every node distinct and reduced, so the table
            // keeps its nodes with their leaves renamed in place, without hashing.
            (self.diagram.with_leaves_renamed(rename), None)
        } else {
            // Keep the visited nodes, in their order (children still first), renumbered.
            let mut node_id = vec![u32::MAX; self.diagram.len()];
            let mut nodes = Vec::with_capacity(visited.iter().filter(|&&v| v).count());
            let map = |r: Ref, node_id: &[u32]| match r.target() {
                Some(t) => Ref::leaf(rename(t)),
                None => Ref(node_id[r.index()]),
            };
            for (i, n) in self.diagram.nodes().iter().enumerate() {
                if visited[i] {
                    node_id[i] = nodes.len() as u32;
                    nodes.push(Node {
                        var: n.var,
                        lo: map(n.lo, &node_id),
                        hi: map(n.hi, &node_id),
                    });
                }
            }
            (Diagram::frozen(nodes), Some(node_id))
        };
        let roots = order
            .iter()
            .map(|&s| {
                let r = self.roots[s as usize];
                match (r.target(), &node_id) {
                    (Some(t), _) => Ref::leaf(rename(t)),
                    (None, Some(ids)) => Ref(ids[r.index()]),
                    (None, None) => r,
                }
            })
            .collect();
        let accepting = order.iter().map(|&s| self.accepting[s as usize]).collect();
        let names = self
            .names
            .as_ref()
            .map(|names| order.iter().map(|&s| names[s as usize].clone()).collect());
        Dfa::from_parts(
            alphabet.clone(),
            diagram,
            roots,
            accepting,
            StateId(0),
            names,
        )
    }
}

/// Breadth-first numbering of the states `initial` reaches: the states in order, each state's
/// new number (`u32::MAX` when unreachable), and which nodes the reachable states use.
/// Each state's targets are numbered in the order a low-first walk of its diagram meets them;
/// a node met before is not walked again, since every leaf below it is numbered already.
/// Cost: O(nodes + states).
pub(crate) fn bfs_numbering(
    diagram: &Diagram,
    roots: &[Ref],
    initial: u32,
) -> (Vec<u32>, Vec<u32>, Vec<bool>) {
    let mut visited = vec![false; diagram.len()];
    let mut new_id = vec![u32::MAX; roots.len()];
    let mut order = vec![initial];
    new_id[initial as usize] = 0;
    let mut stack = Vec::new();
    let mut head = 0;
    while head < order.len() {
        stack.push(roots[order[head] as usize]);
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
                    let n = diagram.node(r);
                    stack.push(n.hi);
                    stack.push(n.lo);
                }
            }
        }
    }
    (order, new_id, visited)
}

/// Reusable buffers for walking one state's part of a diagram.
pub(crate) struct Walk {
    stamp: Vec<u32>,
    generation: u32,
    /// Per node: its position in `order` (valid for the nodes of the last walk).
    pub(crate) local: Vec<u32>,
    /// Inner nodes of the last walk, children before parents (the root last).
    pub(crate) order: Vec<u32>,
    /// Distinct leaf targets of the last walk, in first-met order.
    pub(crate) leaves: Vec<u32>,
    /// Per target state: the walk that last met it, and its index in `leaves` then.
    leaf_stamp: Vec<u32>,
    pub(crate) leaf_pos: Vec<u32>,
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

    /// Start a walk: a new generation of stamps.
    fn next_generation(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.leaf_stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
    }

    /// Stamp leaf `t` for this generation; false if it was stamped already.
    fn stamp_leaf(&mut self, t: u32) -> bool {
        let t = t as usize;
        if t >= self.leaf_stamp.len() {
            self.leaf_stamp.resize(t + 1, 0);
            self.leaf_pos.resize(t + 1, 0);
        }
        let fresh = self.leaf_stamp[t] != self.generation;
        self.leaf_stamp[t] = self.generation;
        fresh
    }

    /// The numbers of distinct leaves and of nodes below `root`, by a plain depth-first search
    /// (cheaper than [`Walk::walk`], which also records the nodes in post-order); `None` as
    /// soon as more than `limit` nodes have been met.
    pub(crate) fn count_leaves(
        &mut self,
        diagram: &Diagram,
        root: Ref,
        limit: usize,
    ) -> Option<(usize, usize)> {
        self.next_generation();
        let (mut count, mut nodes) = (0, 0);
        self.stack.clear();
        self.stack.push((root, false));
        while let Some((r, _)) = self.stack.pop() {
            match r.target() {
                Some(t) => count += usize::from(self.stamp_leaf(t)),
                None if self.seen(r) => {}
                None => {
                    nodes += 1;
                    if nodes > limit {
                        return None;
                    }
                    self.stamp[r.index()] = self.generation;
                    let n = diagram.node(r);
                    self.stack.push((n.hi, false));
                    self.stack.push((n.lo, false));
                }
            }
        }
        Some((count, nodes))
    }

    /// True when every node and leaf below `root` is reached by exactly one path (the state's
    /// diagram is a tree with distinct leaves); stops at the first one reached twice.
    pub(crate) fn is_tree(&mut self, diagram: &Diagram, root: Ref) -> bool {
        self.next_generation();
        self.stack.clear();
        self.stack.push((root, false));
        while let Some((r, _)) = self.stack.pop() {
            match r.target() {
                Some(t) if !self.stamp_leaf(t) => return false,
                Some(_) => {}
                None if self.seen(r) => return false,
                None => {
                    self.stamp[r.index()] = self.generation;
                    let n = diagram.node(r);
                    self.stack.push((n.hi, false));
                    self.stack.push((n.lo, false));
                }
            }
        }
        true
    }

    /// Visit the nodes below `root`: post-order (low before high) into `order`, leaves into
    /// `leaves`; `local[node]` is the node's position in `order`.
    pub(crate) fn walk(&mut self, diagram: &Diagram, root: Ref) {
        self.next_generation();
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
