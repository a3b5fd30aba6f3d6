//! The inverse of a shared transition diagram: for every reference (inner node or leaf), who
//! uses it — the inner nodes that have it as a child and the states that have it as their root.
//!
//! This is the inverse transition relation of Hopcroft's algorithm, lifted to diagrams: the
//! predecessors of a set of states `C` are the states whose root reaches a leaf of `C`, found by
//! walking upwards from those leaves. Only *live* nodes — those reachable from some state's root
//! — are indexed: a table may hold nodes that no state uses any more, and an upward walk through
//! them would be wasted.
//!
//! Layout: one compressed adjacency list over *coordinates* (inner node `i` is coordinate `i`,
//! the leaf of state `t` is coordinate `nodes + t`); an entry is a parent node's index, or a
//! rooted state's id with the top bit set. Memory: 4·(nodes + states + 1) bytes of offsets
//! and 4 bytes per entry (two per live node, one per state). Building it costs two passes over
//! the node table.

use crate::automaton::diagram::{Ref, SharedDfa};

/// Marks an entry that is a state (rooted at the coordinate) rather than a parent node.
const STATE: u32 = 1 << 31;

/// A user of a reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum User {
    /// An inner node with the reference as a child.
    Parent(u32),
    /// A state with the reference as its root.
    Root(u32),
}

/// For every reference of a [`SharedDfa`], its users (see the module doc).
pub(super) struct Inverse {
    nodes: usize,
    start: Vec<u32>,
    entries: Vec<u32>,
}

impl Inverse {
    pub(super) fn new(dfa: &SharedDfa) -> Inverse {
        let table = dfa.diagram.nodes();
        let nodes = table.len();
        let coordinate = |r: Ref| match r.target() {
            Some(t) => nodes + t as usize,
            None => r.index(),
        };
        // Children have smaller indices than their parents: one pass downwards from the top
        // marks everything below a root.
        let mut live = vec![false; nodes];
        for r in &dfa.roots {
            if r.target().is_none() {
                live[r.index()] = true;
            }
        }
        for i in (0..nodes).rev() {
            if live[i] {
                for c in [table[i].lo, table[i].hi] {
                    if c.target().is_none() {
                        live[c.index()] = true;
                    }
                }
            }
        }
        let mut start = vec![0u32; nodes + dfa.num_states() + 1];
        for (i, n) in table.iter().enumerate() {
            if live[i] {
                start[coordinate(n.lo) + 1] += 1;
                start[coordinate(n.hi) + 1] += 1;
            }
        }
        for &r in &dfa.roots {
            start[coordinate(r) + 1] += 1;
        }
        for k in 1..start.len() {
            start[k] += start[k - 1];
        }
        let mut fill = start.clone();
        let mut entries = vec![0u32; start[start.len() - 1] as usize];
        let mut put = |at: usize, entry: u32| {
            entries[fill[at] as usize] = entry;
            fill[at] += 1;
        };
        for (i, n) in table.iter().enumerate() {
            if live[i] {
                put(coordinate(n.lo), i as u32);
                put(coordinate(n.hi), i as u32);
            }
        }
        for (s, &r) in dfa.roots.iter().enumerate() {
            put(coordinate(r), s as u32 | STATE);
        }
        Inverse {
            nodes,
            start,
            entries,
        }
    }

    fn users_at(&self, coordinate: usize) -> impl Iterator<Item = User> + '_ {
        let range = self.start[coordinate] as usize..self.start[coordinate + 1] as usize;
        self.entries[range].iter().map(|&e| {
            if e & STATE != 0 {
                User::Root(e & !STATE)
            } else {
                User::Parent(e)
            }
        })
    }

    /// The users of inner node `i`.
    pub(super) fn users_of_node(&self, i: u32) -> impl Iterator<Item = User> + '_ {
        self.users_at(i as usize)
    }

    /// The users of the leaf of state `t`.
    pub(super) fn users_of_leaf(&self, t: u32) -> impl Iterator<Item = User> + '_ {
        self.users_at(self.nodes + t as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::automaton::diagram::Diagram;

    #[test]
    fn users_are_live_parents_and_rooted_states() {
        let mut diagram = Diagram::default();
        let (l0, l1, l2) = (Ref::leaf(0), Ref::leaf(1), Ref::leaf(2));
        let below = diagram.mk(1, l0, l1);
        let top = diagram.mk(0, below, l2);
        // A node no state uses: its edges to leaves 0 and 2 must not be listed.
        let dead = diagram.mk(1, l2, l0);
        let dfa = SharedDfa {
            diagram,
            roots: vec![top, below, l2],
            accepting: vec![false, true, false],
            initial: 0,
            names: None,
            numbered: false,
        };
        let inv = Inverse::new(&dfa);
        let users = |it: &mut dyn Iterator<Item = User>| {
            let mut v: Vec<User> = it.collect();
            v.sort_by_key(|u| format!("{u:?}"));
            v
        };
        let idx = |r: Ref| r.index() as u32;
        assert_eq!(
            users(&mut inv.users_of_node(idx(below))),
            vec![User::Parent(idx(top)), User::Root(1)]
        );
        assert_eq!(users(&mut inv.users_of_node(idx(top))), vec![User::Root(0)]);
        assert_eq!(users(&mut inv.users_of_node(idx(dead))), vec![]);
        assert_eq!(
            users(&mut inv.users_of_leaf(0)),
            vec![User::Parent(idx(below))]
        );
        assert_eq!(
            users(&mut inv.users_of_leaf(2)),
            vec![User::Parent(idx(top)), User::Root(2)]
        );
    }
}
