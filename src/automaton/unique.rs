//! The unique table of a [`super::diagram::Diagram`]: which node id holds a given node.
//!
//! Open addressing with linear probing in one array of 8-byte slots, each holding 32 bits of
//! the node's hash and its id plus one (0 marks an empty slot, so a new table is one zeroed
//! allocation, paged in as it fills). Lookups compare the stored hash before reading a node.
//!
//! *Homes near the children*: the tables hold millions of nodes, and a probe at a random slot
//! is a cache and TLB miss that costs more than the rest of making a node. Diagrams are built
//! children first (a walk makes a node right after its children, a relabelling pass goes
//! through the nodes in order), so a node's newest inner child is usually the node made just
//! before. A node with an inner child is therefore homed first at its *near* home, four slots
//! per three ids of that child plus a few bits of its hash: consecutive nodes land in neighbouring
//! slots, and most probes hit a cache line just used. A child with many parents would crowd its
//! neighbourhood, so the near home is only searched [`WINDOW`] slots far; a node that finds
//! neither itself nor an empty slot there goes to its *far* home, its hash's low bits, probed
//! without bound. A node without inner children has only the far home.
//!
//! Invariants: the number of slots is a power of two and at most three quarters of them are
//! full; a node is in the first empty-or-equal slot of its near window if that window had an
//! empty slot when it was added, and otherwise in the probe sequence of its far home before
//! any empty slot. Slots are never emptied one by one (only by rebuilding), so a window full
//! once stays full and a lookup follows the same path as the insertion did.

/// Slots of a table's first allocation.
const MIN_SLOTS: usize = 64;

/// How far a node's near home is searched: four cache lines.
pub(super) const WINDOW: usize = 32;

#[derive(Clone, Debug, Default)]
pub(super) struct UniqueTable {
    /// `hash << 32 | (id + 1)`, or 0 when empty.
    slots: Vec<u64>,
    len: usize,
}

/// Where a node is looked up: 32 bits of its hash and the id of its newest inner child, if any.
#[derive(Clone, Copy)]
pub(super) struct Home {
    pub(super) hash: u32,
    pub(super) near: Option<u32>,
}

/// The answer of [`UniqueTable::find`]: the id of the equal node, or the empty slot where it
/// goes.
pub(super) enum Probe {
    Found(u32),
    Vacant(usize),
}

impl UniqueTable {
    /// Number of nodes in the table.
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// The slot of the node at `home` for which `eq(id)` holds, or the empty slot where it
    /// goes. The table must have room for one more node ([`UniqueTable::has_room`]).
    #[inline]
    pub(super) fn find(&self, home: Home, eq: impl Fn(u32) -> bool) -> Probe {
        debug_assert!(self.len < self.slots.len());
        let mask = self.slots.len() - 1;
        let h = home.hash;
        let probe = |i: usize| {
            let s = self.slots[i];
            if s == 0 {
                Some(Probe::Vacant(i))
            } else if (s >> 32) as u32 == h && eq((s as u32) - 1) {
                Some(Probe::Found((s as u32) - 1))
            } else {
                None
            }
        };
        if let Some(near) = home.near {
            // Four slots per three ids: the ids of a table's nodes (below three quarters of
            // its slots) spread over all of them without wrapping around onto older ones.
            let near = near as usize;
            let start = near + near / 3 + (h as usize & 15);
            for k in 0..WINDOW {
                if let Some(p) = probe((start + k) & mask) {
                    return p;
                }
            }
        }
        let mut i = h as usize & mask;
        loop {
            if let Some(p) = probe(i) {
                return p;
            }
            i = (i + 1) & mask;
        }
    }

    /// Fill the empty slot `at` (from [`UniqueTable::find`], with no insert since) with `id`.
    #[inline]
    pub(super) fn fill(&mut self, at: usize, hash: u32, id: u32) {
        debug_assert_eq!(self.slots[at], 0);
        self.slots[at] = u64::from(hash) << 32 | u64::from(id + 1);
        self.len += 1;
    }

    /// Whether `additional` more nodes fit without growing.
    #[inline]
    pub(super) fn has_room(&self, additional: usize) -> bool {
        self.len.saturating_add(additional).saturating_mul(4) < self.slots.len() * 3
    }

    /// The ids in the table, in slot order.
    pub(super) fn ids(&self) -> Vec<u32> {
        let full = self.slots.iter().filter(|&&s| s != 0);
        full.map(|&s| (s as u32) - 1).collect()
    }

    /// Empty the table into one with room for `capacity` nodes (at least its slots now), then
    /// add `ids`, distinct nodes, each at its `home(id)`. Adding ids in the order their nodes
    /// were made keeps the additions near each other, as they were first made.
    pub(super) fn rebuild(
        &mut self,
        capacity: usize,
        ids: impl IntoIterator<Item = u32>,
        home: impl Fn(u32) -> Home,
    ) {
        let slots = (capacity.saturating_mul(4) / 3 + 1)
            .next_power_of_two()
            .max(MIN_SLOTS)
            .max(self.slots.len());
        if slots == self.slots.len() {
            self.clear();
        } else {
            // Zeroed by writing, not allocated zeroed: the table is dense, and the `bolt`
            // command's allocator puts written blocks, not zeroed ones, on huge pages.
            #[expect(
                clippy::slow_vector_initialization,
                reason = "`vec![0; n]` is a zeroed allocation, which stays on small pages"
            )]
            let fresh = {
                let mut fresh = Vec::with_capacity(slots);
                fresh.resize(slots, 0);
                fresh
            };
            self.slots = fresh;
            self.len = 0;
        }
        for id in ids {
            let h = home(id);
            match self.find(h, |_| false) {
                Probe::Vacant(at) => self.fill(at, h.hash, id),
                Probe::Found(_) => unreachable!("a lookup that compares nothing finds nothing"),
            }
        }
    }

    /// Remove every node, keeping the allocation.
    pub(super) fn clear(&mut self) {
        self.slots.iter_mut().for_each(|s| *s = 0);
        self.len = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A table of keys `keys[id]`, homed near `near(key)` when it has one, the way a diagram
    /// homes its nodes.
    struct Keys {
        table: UniqueTable,
        keys: Vec<u32>,
    }

    /// 32 hashes only, homed in the last slots (probes run long and wrap around); keys below
    /// 100 have no near home, and the others crowd near a few ids (so that near windows fill).
    fn home(key: u32) -> Home {
        Home {
            hash: key.wrapping_mul(0x9e37_79b9) >> 27 | 0xffff_ffe0,
            near: (key >= 100).then_some(key % 7),
        }
    }

    impl Keys {
        fn insert(&mut self, key: u32) -> u32 {
            if !self.table.has_room(1) {
                let ids = 0..self.keys.len() as u32;
                let keys = &self.keys;
                self.table
                    .rebuild(self.keys.len() * 2, ids, |id| home(keys[id as usize]));
            }
            let keys = &self.keys;
            match self.table.find(home(key), |id| keys[id as usize] == key) {
                Probe::Found(id) => id,
                Probe::Vacant(at) => {
                    let id = self.keys.len() as u32;
                    self.keys.push(key);
                    self.table.fill(at, home(key).hash, id);
                    id
                }
            }
        }
    }

    proptest! {
        /// Through growth and truncation, the table finds exactly the keys inserted, like a
        /// hash map, with near windows that fill up and far probes that wrap around.
        #[test]
        fn the_table_agrees_with_a_hash_map(
            ops in proptest::collection::vec((0u32..1000, 0usize..60), 1..800)
        ) {
            let mut t = Keys { table: UniqueTable::default(), keys: Vec::new() };
            let mut reference = std::collections::HashMap::new();
            for (key, cut) in ops {
                if cut == 0 {
                    let len = t.keys.len() / 2;
                    t.keys.truncate(len);
                    let keys = &t.keys;
                    let kept: Vec<u32> = t.table.ids().into_iter().filter(|&id| (id as usize) < len).collect();
                    t.table.rebuild(len, kept, |id| home(keys[id as usize]));
                    reference.retain(|_, id: &mut u32| (*id as usize) < len);
                }
                let id = t.insert(key);
                let expected = *reference.entry(key).or_insert(id);
                prop_assert_eq!(id, expected);
                prop_assert_eq!(t.table.len(), reference.len());
            }
        }
    }

    proptest! {
        /// Through a diagram: `mk` on random nodes (children among the nodes made so far and a
        /// few leaves, so that some children have many parents and crowd their near windows),
        /// with truncations, gives the ids of a map keyed by the reduced node.
        #[test]
        fn mk_agrees_with_a_map_of_nodes(
            ops in proptest::collection::vec((0u16..4, 0u32..1000, 0u32..1000, 0u8..50), 1..1500)
        ) {
            use crate::automaton::diagram::{Diagram, Ref};
            let mut d = Diagram::default();
            let mut reference: std::collections::HashMap<(u16, Ref, Ref), Ref> =
                std::collections::HashMap::new();
            let child = |d: &Diagram, x: u32| {
                let len = d.len() as u32;
                if x.is_multiple_of(3) || len == 0 {
                    Ref::leaf(x % 5)
                } else if x % 3 == 1 {
                    Ref::node(len - 1 - (x / 3) % len.min(4))
                } else {
                    Ref::node((x / 3) % len.min(8))
                }
            };
            for (var, x, y, cut) in ops {
                if cut == 0 {
                    let len = d.len() / 2;
                    d.truncate(len);
                    reference.retain(|_, r| r.index() < len);
                }
                let (lo, hi) = (child(&d, x), child(&d, y));
                let r = d.mk(var, lo, hi);
                if lo == hi {
                    prop_assert_eq!(r, lo);
                } else {
                    let expected = *reference.entry((var, lo, hi)).or_insert(r);
                    prop_assert_eq!(r, expected);
                    prop_assert_eq!(d.node(r).lo, lo);
                }
                prop_assert_eq!(d.len(), reference.len());
            }
        }
    }
}
