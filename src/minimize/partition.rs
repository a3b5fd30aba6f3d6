//! A refinable partition of the states `0..n`, the data structure of the splitter worklist.
//!
//! The states are kept in one array, each block a contiguous range of it, with every state's
//! position and block recorded (Valmari and Lehtinen's layout). Splitting a set of states off
//! their block moves each of them to the end of the block's range and shrinks the range: the
//! cost is the number of states moved, never the size of the block they leave, which is what
//! lets the worklist pay only for the states a splitter reaches.
//!
//! Invariants: `elems` is a permutation of the states; `pos[elems[i]] == i`; block `b` is the
//! range `start[b]..end[b]` of `elems`, never empty, and the ranges of all blocks tile `elems`;
//! `block[s]` is the block whose range holds `pos[s]`. Block ids are dense, `0..len()`.

/// A partition of `0..n` into non-empty blocks, with splitting in time proportional to what
/// moves.
pub(super) struct Partition {
    elems: Vec<u32>,
    pos: Vec<u32>,
    block: Vec<u32>,
    start: Vec<u32>,
    end: Vec<u32>,
}

impl Partition {
    /// The partition whose blocks are the classes of `class`, which must number the states
    /// densely (every id below `count` used). Cost O(n + count).
    pub(super) fn from_classes(class: &[u32], count: usize) -> Partition {
        let n = class.len();
        let mut start = vec![0u32; count + 1];
        for &c in class {
            start[c as usize + 1] += 1;
        }
        for b in 0..count {
            start[b + 1] += start[b];
        }
        let mut fill = start.clone();
        let mut elems = vec![0u32; n];
        let mut pos = vec![0u32; n];
        for (s, &c) in class.iter().enumerate() {
            let p = fill[c as usize];
            elems[p as usize] = s as u32;
            pos[s] = p;
            fill[c as usize] += 1;
        }
        let end = start[1..].to_vec();
        start.truncate(count);
        debug_assert!(start.iter().zip(&end).all(|(s, e)| s < e), "empty class");
        Partition {
            elems,
            pos,
            block: class.to_vec(),
            start,
            end,
        }
    }

    /// Number of blocks.
    pub(super) fn len(&self) -> usize {
        self.start.len()
    }

    /// The block of state `s`.
    pub(super) fn block_of(&self, s: u32) -> u32 {
        self.block[s as usize]
    }

    /// Number of states in block `b`.
    pub(super) fn size(&self, b: u32) -> usize {
        (self.end[b as usize] - self.start[b as usize]) as usize
    }

    /// The states of block `b`, in no particular order.
    pub(super) fn members(&self, b: u32) -> &[u32] {
        &self.elems[self.start[b as usize] as usize..self.end[b as usize] as usize]
    }

    /// Move `states` — distinct members of block `b`, fewer than all of them — into a new
    /// block, and return its id. Cost O(|states|).
    pub(super) fn split_off(&mut self, b: u32, states: &[u32]) -> u32 {
        let bi = b as usize;
        debug_assert!(!states.is_empty() && states.len() < self.size(b));
        let new = self.start.len() as u32;
        for &s in states {
            debug_assert_eq!(self.block[s as usize], b);
            // Swap `s` with the last state of `b`'s range, then shrink the range past it.
            let last = self.end[bi] - 1;
            let here = self.pos[s as usize];
            let other = self.elems[last as usize];
            self.elems.swap(here as usize, last as usize);
            self.pos[other as usize] = here;
            self.pos[s as usize] = last;
            self.end[bi] = last;
            self.block[s as usize] = new;
        }
        self.start.push(self.end[bi]);
        self.end.push(self.end[bi] + states.len() as u32);
        new
    }

    /// The block of every state: dense class ids.
    pub(super) fn into_classes(self) -> Vec<u32> {
        self.block
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Check every invariant of the module doc.
    fn check(p: &Partition) {
        let n = p.elems.len();
        let mut seen = vec![false; n];
        for (i, &s) in p.elems.iter().enumerate() {
            assert!(!seen[s as usize]);
            seen[s as usize] = true;
            assert_eq!(p.pos[s as usize] as usize, i);
        }
        let mut covered = 0;
        for b in 0..p.len() as u32 {
            assert!(p.size(b) > 0);
            covered += p.size(b);
            for &s in p.members(b) {
                assert_eq!(p.block_of(s), b);
            }
        }
        assert_eq!(covered, n);
    }

    #[test]
    fn splitting_keeps_blocks_contiguous_and_moves_only_what_it_must() {
        let mut p = Partition::from_classes(&[1, 0, 1, 1, 0, 1, 1], 2);
        check(&p);
        assert_eq!(p.size(1), 5);
        let new = p.split_off(1, &[3, 0]);
        check(&p);
        assert_eq!(new, 2);
        let mut moved = p.members(2).to_vec();
        moved.sort_unstable();
        assert_eq!(moved, vec![0, 3]);
        assert_eq!(p.size(1), 3);
        let again = p.split_off(1, &[6]);
        check(&p);
        assert_eq!(p.members(again), &[6]);
        let classes = p.into_classes();
        assert_eq!(classes, vec![2, 0, 1, 2, 0, 1, 3]);
    }
}
