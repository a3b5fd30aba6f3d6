//! Maps keyed by the node ids of one BDD manager, stored densely.
//!
//! Progression keeps several memos per node (compositions, acceptance, the cut of transitions,
//! the state of each function). A manager numbers its nodes by their slot in its node table, so
//! ids are small and dense, and a vector indexed by id answers without hashing and grows
//! without rehashing (rehashing a hash map of the same memos costs about 14 % of nth_last
//! n = 12). Clearing touches only the entries set since the last clear, so a memo cleared for
//! every state (formulas with past) costs what it holds, not the table's size.
//!
//! Memory is what large translations pay for most (its first touch, see
//! `platform`), so the vectors grow by a quarter, not double (at nth_last n = 24 the
//! ids end just past 2^26 and doubling gave the state index 2^27 slots, half of them never
//! used), and the list of entries set stops being kept once it would be longer than an eighth
//! of the slots: the next clear resets every slot, at most eight times the cost of the entries
//! it clears (the lists were 0.6 GB of nth_last n = 24).
//!
//! Invariant: unless `Touched::all`, `touched` lists every id whose slot is set, each once.

use rustc_hash::FxHashMap;

/// The ids set since the last clear, or `all` once that list grew past an eighth of the slots.
#[derive(Default)]
struct Touched {
    ids: Vec<u32>,
    all: bool,
}

impl Touched {
    /// Note that `id` was set (it was empty), in a map of `slots` slots.
    fn note(&mut self, id: u32, slots: usize) {
        if self.all {
            return;
        }
        if self.ids.len() >= 64 && self.ids.len() * 8 >= slots {
            self.all = true;
            self.ids = Vec::new();
        } else {
            self.ids.push(id);
        }
    }

    /// Empty `slots` (those listed, or all of them) and start listing again.
    fn clear<S>(&mut self, slots: &mut [S], empty: impl Fn() -> S) {
        if self.all {
            slots.iter_mut().for_each(|s| *s = empty());
            self.all = false;
        } else {
            for &id in &self.ids {
                slots[id as usize] = empty();
            }
        }
        self.ids.clear();
    }
}

/// Make `slots` long enough for index `i`, growing by at least a quarter (amortized constant
/// per insert; large vectors are moved by the allocator without copying).
fn grow<S>(slots: &mut Vec<S>, i: usize, empty: impl FnMut() -> S) {
    if i >= slots.len() {
        let len = (i + 1).max(slots.len() + slots.len() / 4).max(64);
        slots.resize_with(len, empty);
    }
}

/// A map from node ids (`u32`) to `T`.
pub(super) struct NodeMap<T> {
    slots: Vec<Option<T>>,
    touched: Touched,
}

impl<T> Default for NodeMap<T> {
    fn default() -> Self {
        NodeMap {
            slots: Vec::new(),
            touched: Touched::default(),
        }
    }
}

impl<T> NodeMap<T> {
    pub(super) fn get(&self, id: u32) -> Option<&T> {
        self.slots.get(id as usize).and_then(Option::as_ref)
    }

    pub(super) fn contains(&self, id: u32) -> bool {
        self.get(id).is_some()
    }

    /// Set the value of `id`, replacing any earlier one.
    pub(super) fn insert(&mut self, id: u32, value: T) {
        let i = id as usize;
        grow(&mut self.slots, i, || None);
        if self.slots[i].replace(value).is_none() {
            self.touched.note(id, self.slots.len());
        }
    }

    pub(super) fn clear(&mut self) {
        self.touched.clear(&mut self.slots, || None);
    }
}

impl<T> std::ops::Index<u32> for NodeMap<T> {
    type Output = T;

    fn index(&self, id: u32) -> &T {
        self.get(id)
            .unwrap_or_else(|| panic!("node {id} is not in the map"))
    }
}

/// A map from node ids to `u32` values other than `u32::MAX` (which marks an empty slot): the
/// same as a [`NodeMap<u32>`] in half the memory, for the state of each function (67 M slots at
/// nth_last n = 24).
#[derive(Default)]
pub(super) struct NodeIndex {
    slots: Vec<u32>,
    touched: Touched,
}

/// The empty slot of a [`NodeIndex`].
const END: u32 = u32::MAX;

impl NodeIndex {
    pub(super) fn get(&self, id: u32) -> Option<u32> {
        self.slots.get(id as usize).copied().filter(|&v| v != END)
    }

    /// Set the value of `id` (not `u32::MAX`), replacing any earlier one.
    pub(super) fn insert(&mut self, id: u32, value: u32) {
        debug_assert_ne!(value, END);
        let i = id as usize;
        grow(&mut self.slots, i, || END);
        if std::mem::replace(&mut self.slots[i], value) == END {
            self.touched.note(id, self.slots.len());
        }
    }

    pub(super) fn clear(&mut self) {
        self.touched.clear(&mut self.slots, || END);
    }
}

/// A map from triples of node ids `(f, g, h)` to `T`, dense on `h`: the first [`CHAIN`]
/// triples with a given `h` form a chain from `h`'s slot, found without hashing, and further
/// triples with that `h` go to a hash map. nth_last's triples have distinct else-branches `h`
/// (its states' own), and the dense chains measured 15–20 % faster there than a hash map of all
/// triples (locality: recent states have nearby node ids); conjunctions translated directly
/// share a few `h` among most of their triples, and unbounded chains would make them 200×
/// slower.
///
/// Invariant: a triple is in the overflow map only if its `h` has a chain of `CHAIN` entries.
pub(super) struct TripleMap<T> {
    head: NodeIndex,
    /// `(f, g, value, next entry of the same h)`.
    entries: Vec<(u32, u32, T, u32)>,
    overflow: FxHashMap<(u32, u32, u32), T>,
}

/// The longest chain walked.
const CHAIN: usize = 4;

impl<T> Default for TripleMap<T> {
    fn default() -> Self {
        TripleMap {
            head: NodeIndex::default(),
            entries: Vec::new(),
            overflow: FxHashMap::default(),
        }
    }
}

impl<T> TripleMap<T> {
    /// The value of a triple, and the length of its `h`'s chain.
    fn find(&self, (f, g, h): (u32, u32, u32)) -> (Option<&T>, usize) {
        let mut e = self.head.get(h).unwrap_or(END);
        let mut len = 0;
        while e != END {
            let (ef, eg, ref value, next) = self.entries[e as usize];
            if (ef, eg) == (f, g) {
                return (Some(value), len);
            }
            len += 1;
            e = next;
        }
        (None, len)
    }

    pub(super) fn get(&self, key: (u32, u32, u32)) -> Option<&T> {
        match self.find(key) {
            (Some(v), _) => Some(v),
            (None, CHAIN) => self.overflow.get(&key),
            (None, _) => None,
        }
    }

    /// Add the value of a triple that is not in the map.
    pub(super) fn insert_new(&mut self, key: (u32, u32, u32), value: T) {
        let (found, len) = self.find(key);
        debug_assert!(found.is_none());
        if len == CHAIN {
            self.overflow.insert(key, value);
            return;
        }
        let h = key.2;
        let next = self.head.get(h).unwrap_or(END);
        self.head.insert(h, self.entries.len() as u32);
        self.entries.push((key.0, key.1, value, next));
    }

    pub(super) fn clear(&mut self) {
        self.head.clear();
        self.entries.clear();
        self.overflow.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::{CHAIN, NodeIndex, NodeMap, TripleMap};
    use proptest::prelude::*;
    use std::collections::HashMap;

    /// Triples sharing one else-branch never make a lookup walk more than a few entries (an
    /// unbounded chain would walk one entry per triple).
    #[test]
    fn chains_stay_bounded_when_triples_share_an_else_branch() {
        let mut map = TripleMap::default();
        for f in 0..1000 {
            map.insert_new((f, f % 7, 3), f);
        }
        for f in 0..1000 {
            let (found, walked) = map.find((f, f % 7, 3));
            assert!(walked <= 8, "walked {walked} entries for triple {f}");
            assert_eq!(found.or_else(|| map.get((f, f % 7, 3))), Some(&f));
        }
        assert_eq!(map.get((5, 0, 3)), None);
        assert_eq!(map.overflow.len(), 1000 - CHAIN);
    }

    /// Past the listing bound, a clear still empties every slot, and listing starts again.
    #[test]
    fn clears_empty_every_slot_once_the_list_stopped() {
        let mut map = NodeMap::default();
        let mut index = NodeIndex::default();
        for round in 0..3u32 {
            for id in (0..2000).step_by(3) {
                map.insert(id, id + round);
                index.insert(id, id + round);
            }
            assert!(map.touched.all && index.touched.all);
            map.clear();
            index.clear();
            assert!(!map.touched.all && !index.touched.all);
            assert!((0..2000).all(|id| map.get(id).is_none() && index.get(id).is_none()));
            // A few entries are listed again, and only they are cleared.
            map.insert(7, 1);
            index.insert(7, 1);
            assert_eq!(map.touched.ids, [7]);
            map.clear();
            index.clear();
            assert_eq!((map.get(7), index.get(7)), (None, None));
        }
    }

    proptest! {
        /// Both maps behave as a hash map under any sequence of inserts and clears. Clears come
        /// once in 10 to 200 operations, so that some runs between clears set enough ids to stop
        /// the list and others do not.
        #[test]
        fn behave_as_a_hash_map(ops in prop::collection::vec((0u32..300, 0u32..1000, 0u8..200), 0..400), clears in 1u8..20) {
            let mut map = NodeMap::default();
            let mut index = NodeIndex::default();
            let mut reference = HashMap::new();
            for (id, value, op) in ops {
                if op < clears {
                    map.clear();
                    index.clear();
                    reference.clear();
                } else {
                    map.insert(id, value);
                    index.insert(id, value);
                    reference.insert(id, value);
                }
                for probe in 0..300 {
                    prop_assert_eq!(map.get(probe), reference.get(&probe));
                    prop_assert_eq!(map.contains(probe), reference.contains_key(&probe));
                    prop_assert_eq!(index.get(probe), reference.get(&probe).copied());
                }
            }
        }

        /// The triple map behaves as a hash map of triples under inserts of new triples and
        /// clears, with chains past their bound (few `h` values, many `(f, g)` on each).
        #[test]
        fn triples_behave_as_a_hash_map(ops in prop::collection::vec((0u32..6, 0u32..6, 0u32..40, any::<u8>(), 0u8..30), 0..300)) {
            let mut dense = TripleMap::default();
            let mut reference = HashMap::new();
            for (f, g, h, value, op) in ops {
                if op == 0 {
                    dense.clear();
                    reference.clear();
                } else if let std::collections::hash_map::Entry::Vacant(e) = reference.entry((f, g, h)) {
                    e.insert(value);
                    dense.insert_new((f, g, h), value);
                }
                for (f, g, h) in (0..6).flat_map(|f| (0..6).flat_map(move |g| (0..40).map(move |h| (f, g, h)))) {
                    prop_assert_eq!(dense.get((f, g, h)), reference.get(&(f, g, h)));
                }
            }
        }
    }
}
