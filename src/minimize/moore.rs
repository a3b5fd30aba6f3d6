//! Moore's algorithm on shared diagrams: rounds that re-sign every state at once.
//!
//! The signature of a state under a partition is its diagram under the partition
//! ([`super::quotient::relabel_all`]); a round gives each state the class of its pair (old
//! class, signature), and the rounds stop when no class splits. Letters are never enumerated
//! and no guard BDD is built.
//!
//! Cost: one round is one pass over the shared table, children first — O(nodes) hash-consing
//! steps, whatever the number of states or targets — plus O(states) to number the pairs. The
//! number of rounds is the distinguishing depth plus one: 1–3 on most translations, but as many
//! as there are states on a chain or cycle whose states are told apart only by how far they are
//! from an accepting one (O(states · nodes) in all), which is where Hopcroft's worklist
//! ([`super::hopcroft`]) is faster.

use super::quotient::{relabel, relabel_all};
use crate::automaton::diagram::{Diagram, Ref, SharedDfa};

/// Refine `class` (dense ids below `*count`) by rounds until it is stable, or until
/// `go_on(classes before, classes after)` returns false after a round that split some class.
/// `class` and `count` hold the last round's partition, dense again. Returns `None` when it is
/// stable, and otherwise the partition before the last round: the last one is stable under
/// each of its classes (states in one class have equal signatures under it).
pub(super) fn refine(
    dfa: &SharedDfa,
    class: &mut Vec<u32>,
    count: &mut usize,
    mut go_on: impl FnMut(usize, usize) -> bool,
) -> Option<Vec<u32>> {
    let nodes = dfa.diagram.nodes();
    let mut mapped: Vec<Ref> = vec![Ref::leaf(0); nodes.len()];
    // Reused by every round: memory allocated afresh is page-faulted in again (see
    // `translate::pages`); a class vector allocated per round would cost a fifth of the page
    // faults of nth_last n = 22 (25 rounds). The table is not reserved at the shared table's
    // size, which a round can reach: on conj_f n = 22 that costs 0.5 GB more (a round's table there ends at
    // one node per state, a twelfth of the shared table).
    let mut table = Diagram::default();
    let mut ids = Signatures::with_capacity(nodes.len() + class.len(), class.len());
    let mut next = Vec::with_capacity(class.len());
    loop {
        // Equal relabelled roots mean equal transitions up to the current classes. Only
        // equality of the relabelled roots matters, so the table itself is not kept.
        relabel_all(dfa, class, &mut mapped, &mut table);
        ids.reset(table.len() + *count);
        next.clear();
        for (s, &root) in dfa.roots.iter().enumerate() {
            // A relabelled root is a node of `table` or a leaf naming a class (< count).
            let r = relabel(&mapped, class, root);
            let slot = r.target().map_or(r.index(), |c| table.len() + c as usize);
            next.push(ids.id(slot, class[s]));
        }
        let new_count = ids.len();
        std::mem::swap(class, &mut next);
        let old_count = std::mem::replace(count, new_count);
        // Stable when no class split, or when every state is alone in its class (nothing is
        // left to split: this saves the confirming round on DFAs that were minimal already).
        if new_count == old_count || new_count == class.len() {
            return None;
        }
        if !go_on(old_count, new_count) {
            return Some(next);
        }
    }
}

/// The numbering of one Moore round: (class, relabelled root) pairs get ids in order of first
/// appearance. Roots index a dense head array (they are nodes of the round's table or class
/// leaves), each the start of a chain of the classes seen with that root. A chain holds at most
/// two classes: states split by an earlier round's signatures have different signatures under
/// every finer partition, so states with one relabelled root were only ever told apart by the
/// initial partition, acceptance. No hashing: on the 8·10^6 states of nth_last n = 22 the hash
/// map it replaces was most of minimization.
struct Signatures {
    head: Vec<u32>,
    /// Entry `i` is the pair with id `i`: its class and the next entry of its root's chain.
    entries: Vec<(u32, u32)>,
}

const NONE: u32 = u32::MAX;

impl Signatures {
    /// Signatures for rounds of at most `slots` roots and `states` states, without growing.
    fn with_capacity(slots: usize, states: usize) -> Signatures {
        Signatures {
            head: Vec::with_capacity(slots),
            entries: Vec::with_capacity(states),
        }
    }

    fn reset(&mut self, slots: usize) {
        self.head.clear();
        self.head.resize(slots, NONE);
        self.entries.clear();
    }

    fn id(&mut self, slot: usize, class: u32) -> u32 {
        let mut e = self.head[slot];
        while e != NONE {
            let (c, next) = self.entries[e as usize];
            if c == class {
                return e;
            }
            e = next;
        }
        let id = self.entries.len() as u32;
        self.entries.push((class, self.head[slot]));
        self.head[slot] = id;
        id
    }

    fn len(&self) -> usize {
        self.entries.len()
    }
}
