//! Maps keyed by the node ids of one BDD manager, stored densely.
//!
//! Progression keeps several memos per node (compositions, acceptance, the cut of transitions,
//! the state of each function). A manager numbers its nodes by their slot in its node table, so
//! ids are small and dense, and a vector indexed by id answers without hashing and grows
//! without rehashing (a rehash of the hash maps it replaces measured about 14 % of nth_last
//! n = 12). Clearing touches only the entries set since the last clear, so a memo cleared for
//! every state (formulas with past) costs what it holds, not the table's size.
//!
//! Invariant: `touched` lists every id whose slot is `Some`, each once.

/// A map from node ids (`u32`) to `T`.
pub(super) struct NodeMap<T> {
    slots: Vec<Option<T>>,
    touched: Vec<u32>,
}

impl<T> Default for NodeMap<T> {
    fn default() -> Self {
        NodeMap {
            slots: Vec::new(),
            touched: Vec::new(),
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
        if i >= self.slots.len() {
            // Doubling keeps the amortized cost of growth constant per insert.
            let len = (i + 1).max(2 * self.slots.len()).max(64);
            self.slots.resize_with(len, || None);
        }
        if self.slots[i].replace(value).is_none() {
            self.touched.push(id);
        }
    }

    pub(super) fn clear(&mut self) {
        for &id in &self.touched {
            self.slots[id as usize] = None;
        }
        self.touched.clear();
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
    touched: Vec<u32>,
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
        if i >= self.slots.len() {
            let len = (i + 1).max(2 * self.slots.len()).max(64);
            self.slots.resize(len, END);
        }
        if std::mem::replace(&mut self.slots[i], value) == END {
            self.touched.push(id);
        }
    }

    pub(super) fn clear(&mut self) {
        for &id in &self.touched {
            self.slots[id as usize] = END;
        }
        self.touched.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::{NodeIndex, NodeMap};
    use proptest::prelude::*;
    use std::collections::HashMap;

    proptest! {
        /// Both maps behave as a hash map under any sequence of inserts and clears.
        #[test]
        fn behave_as_a_hash_map(ops in prop::collection::vec((0u32..300, 0u32..1000, 0u8..20), 0..400)) {
            let mut map = NodeMap::default();
            let mut index = NodeIndex::default();
            let mut reference = HashMap::new();
            for (id, value, op) in ops {
                if op == 0 {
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
    }
}
