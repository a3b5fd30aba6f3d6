//! Maps keyed by pairs of small indices, the product's memos.
//!
//! A product memoizes its diagram walk by the pair of operand references and numbers its states
//! by the pair of operand states. Both coordinates are bounded by the operands' sizes, known
//! before the product starts, so the map can be the grid of all pairs: one `u32` per cell, no
//! hashing, no rehash as it fills. The grid is allocated zeroed and never written where no pair
//! lands, so the operating system provides its pages only as pairs reach them. A grid of at
//! most [`DENSE_CELLS`] cells is used from the start; a larger one (up to [`MAX_CELLS`]) only
//! once a hash map has filled a [`DENSITY`]-th of it, so that pairs scattered one to a page
//! cannot cost much more than a hash map would. On
//! conj_f n = 24 the last product's memo has 2·10^8 pairs on a grid of 7.5·10^8 cells, resident
//! 0.8 GB where a hash map takes about 4 GB and most of the time.
//!
//! Invariant: a dense cell holds 0 when empty and `value + 1` otherwise, so values must be
//! below `u32::MAX`.

use rustc_hash::FxHashMap;

/// Grids up to 2^16 cells (256 KiB, 64 pages) are dense from the start. Larger ones cost a page
/// fault for every page that a pair reaches first: with grids up to 2^26 cells dense from the
/// start, breakout_ev_r2 (many products of few, scattered pairs) is 2.4–3.3× slower at
/// n = 80–128 (0.019–0.034 s against 0.0065–0.0145 s).
pub(super) const DENSE_CELLS: usize = 1 << 16;

/// No grid is larger than 2^30 cells (4 GiB of address space).
pub(super) const MAX_CELLS: usize = 1 << 30;

/// A hash map moves to its grid when it holds one pair per `DENSITY` cells.
pub(super) const DENSITY: usize = 32;

/// A map from pairs `(x, y)` with `x < width_x` and `y < width_y` to `u32` values.
pub(super) enum PairMap {
    Dense {
        width_y: usize,
        cells: Vec<u32>,
    },
    Sparse {
        width_y: usize,
        /// The grid's size, or `None` when it would exceed [`MAX_CELLS`].
        cells: Option<usize>,
        map: FxHashMap<(u32, u32), u32>,
    },
}

impl PairMap {
    /// An empty map for pairs below `(width_x, width_y)`, whose grid (if it gets one) has at
    /// most `max_cells` cells as well as [`MAX_CELLS`].
    pub(super) fn new(width_x: usize, width_y: usize, max_cells: usize) -> PairMap {
        PairMap::with_dense_limit(width_x, width_y, DENSE_CELLS, max_cells)
    }

    /// [`PairMap::new`] with grids dense from the start up to `dense_cells` cells.
    fn with_dense_limit(
        width_x: usize,
        width_y: usize,
        dense_cells: usize,
        max_cells: usize,
    ) -> PairMap {
        let cells = width_x
            .checked_mul(width_y)
            .filter(|&c| c <= MAX_CELLS.min(max_cells));
        match cells {
            Some(cells) if cells <= dense_cells => PairMap::dense(width_y, cells),
            _ => PairMap::Sparse {
                width_y,
                cells,
                map: FxHashMap::default(),
            },
        }
    }

    fn dense(width_y: usize, cells: usize) -> PairMap {
        // `vec!` of zeros is one zeroed allocation, paged in lazily.
        PairMap::Dense {
            width_y,
            cells: vec![0; cells],
        }
    }

    /// The bytes the map holds: its grid, or its hash map's slots (a key, a value and a control
    /// byte, rounded up).
    pub(super) fn bytes(&self) -> u64 {
        match self {
            PairMap::Dense { cells, .. } => cells.capacity() as u64 * 4,
            PairMap::Sparse { map, .. } => map.capacity() as u64 * 16,
        }
    }

    pub(super) fn get(&self, x: u32, y: u32) -> Option<u32> {
        match self {
            PairMap::Dense { width_y, cells } => {
                cells[x as usize * width_y + y as usize].checked_sub(1)
            }
            PairMap::Sparse { map, .. } => map.get(&(x, y)).copied(),
        }
    }

    /// Set the value of `(x, y)`, replacing any earlier one. `value < u32::MAX`.
    pub(super) fn insert(&mut self, x: u32, y: u32, value: u32) {
        debug_assert!(value < u32::MAX);
        match self {
            PairMap::Dense { width_y, cells } => {
                cells[x as usize * *width_y + y as usize] = value + 1;
            }
            PairMap::Sparse {
                width_y,
                cells,
                map,
            } => {
                map.insert((x, y), value);
                if let Some(cells) = *cells
                    && map.len() * DENSITY >= cells
                {
                    let mut dense = PairMap::dense(*width_y, cells);
                    for (&(x, y), &v) in map.iter() {
                        dense.insert(x, y, v);
                    }
                    *self = dense;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Dense and sparse maps answer like a hash map on any sequence of inserts and reads.
        #[test]
        fn pair_maps_agree_with_a_hash_map(
            ops in proptest::collection::vec((0u32..40, 0u32..30, 0u32..1000, any::<bool>()), 0..300)
        ) {
            let mut dense = PairMap::new(40, 30, usize::MAX);
            prop_assert!(matches!(dense, PairMap::Dense { .. }), "dense");
            // Past the dense limit: a hash map that moves to the grid after 1200 / DENSITY pairs.
            let mut growing = PairMap::with_dense_limit(40, 30, 0, usize::MAX);
            prop_assert!(matches!(growing, PairMap::Sparse { cells: Some(_), .. }), "growing");
            // Past MAX_CELLS: a hash map throughout.
            let mut sparse = PairMap::new(MAX_CELLS, 2, usize::MAX);
            prop_assert!(matches!(sparse, PairMap::Sparse { cells: None, .. }), "sparse");
            let mut reference = std::collections::HashMap::new();
            for (x, y, v, write) in ops {
                if write {
                    dense.insert(x, y, v);
                    growing.insert(x, y, v);
                    sparse.insert(x, y, v);
                    reference.insert((x, y), v);
                }
                let expected = reference.get(&(x, y)).copied();
                prop_assert_eq!(dense.get(x, y), expected);
                prop_assert_eq!(growing.get(x, y), expected);
                prop_assert_eq!(sparse.get(x, y), expected);
            }
        }
    }

    #[test]
    fn a_hash_map_moves_to_its_grid_once_it_is_dense_enough() {
        let mut map = PairMap::with_dense_limit(40, 30, 0, usize::MAX);
        let pairs = 1200usize.div_ceil(DENSITY) as u32;
        for i in 0..pairs {
            assert!(
                matches!(map, PairMap::Sparse { .. }),
                "moved after {i} pairs"
            );
            map.insert(i, 29 - i % 30, 7 * i);
        }
        assert!(matches!(map, PairMap::Dense { .. }));
        for i in 0..pairs {
            assert_eq!(map.get(i, 29 - i % 30), Some(7 * i));
        }
        assert_eq!(map.get(0, 0), None);
    }
}
