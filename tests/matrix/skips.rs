//! The matrix's skip list: every (row, configuration) cell that is not run, with its reason.
//!
//! An entry names configurations by prefixes (`translate/direct/` is the three direct cells) and
//! rows by a [`Rows`] selector. Two kinds of entry:
//! - *cost*: a row too large for an engine within the matrix's time budget; the cell is not run;
//! - *form*: a stepping form the monitor does not build for this DFA (a dense table needs a
//!   small support and table). The runner checks such an entry both ways: the form is indeed
//!   not built (else the entry is too broad, a failure), and a form that is not built without
//!   an entry is a failure too.
//!
//! Every entry must skip at least one cell, so that the list cannot outlive its reasons.

/// Which rows an entry covers.
pub enum Rows {
    /// Known-size rows of this family from member `from_n` on.
    Family { name: &'static str, from_n: u32 },
    /// Known-size rows whose minimal DFA has more states than this.
    StatesOver(usize),
    /// Rows whose DFA has more edges (distinct targets summed over states) than this.
    EdgesOver(usize),
    /// Rows whose DFA tests more than 12 fluents, has more than `states` states, or whose
    /// table (states × 2^support) has more than `entries` entries.
    TableOver { entries: usize, states: usize },
}

/// One entry of the skip list.
pub struct Skip {
    /// Prefixes of the configuration names it covers.
    pub configs: &'static [&'static str],
    /// The rows it covers.
    pub rows: Rows,
    /// Why those cells are not run.
    pub reason: &'static str,
}

/// The table budget the matrix gives the grouped monitor (and the compile config's default
/// for a single DFA's table).
pub const TABLE_ENTRIES: usize = 1 << 18;

/// The skip list.
pub const SKIPS: &[Skip] = &[
    Skip {
        configs: &[""],
        rows: Rows::StatesOver(40_000),
        reason: "cost: nth_last 16 (131,072 states) took about 5 s of cells on a loaded 2-core \
                 machine (each translation 0.6-1.1 s, bolt check 0.9 s), 18 and 20 have 4 and 16 \
                 times the states",
    },
    Skip {
        configs: &["translate/direct/", "unminimized/direct"],
        rows: Rows::Family {
            name: "breakout_ev_r2",
            from_n: 18,
        },
        reason: "cost: direct progression grows steeply on this family: 0.7 s per translation \
                 at n = 18, 3.6 s at 32, 10-13 s at 48; the compositional cells cover them",
    },
    Skip {
        configs: &["translate/direct/", "unminimized/direct"],
        rows: Rows::Family {
            name: "conj_f",
            from_n: 11,
        },
        reason: "cost: direct progression builds the 2^n subsets one by one: 0.8-1.3 s per \
                 translation at n = 11, 1.8 s at 12; the compositional cells cover them",
    },
    Skip {
        configs: &["export/hoa", "export/mona", "export/dot"],
        rows: Rows::EdgesOver(4000),
        reason: "cost: the test readers turn every edge label into a BDD and check each \
                 state's labels for overlaps, about 4,000 edges/s: conj_f 10 (59,049 edges) took \
                 5-6 s per format, conj_f 12 over 70 s",
    },
    Skip {
        configs: &["export/hoa", "export/dot"],
        rows: Rows::Family {
            name: "breakout_r2",
            from_n: 40,
        },
        reason: "cost: the edge labels are sums of cubes growing with the square of the \
                 columns; from here on each format took over 0.35 s (breakout_r2 128: 11-13 s)",
    },
    Skip {
        configs: &["export/hoa", "export/dot"],
        rows: Rows::Family {
            name: "breakout_r3",
            from_n: 24,
        },
        reason: "cost: as for breakout_r2; breakout_r3 128 writes 2.7 MB of HOA in 2.8 s and \
                 the reader takes 18 s on it",
    },
    Skip {
        configs: &["export/hoa", "export/dot"],
        rows: Rows::Family {
            name: "breakout_ev_r2",
            from_n: 16,
        },
        reason: "cost: as for breakout_r2; breakout_ev_r2 64 writes 11 MB of HOA",
    },
    Skip {
        configs: &["monitor/dense"],
        rows: Rows::TableOver {
            entries: TABLE_ENTRIES,
            states: usize::MAX,
        },
        reason: "form: the monitor builds a dense table only for a support of at most 12 \
                 fluents and at most 2^18 entries; these DFAs step by their diagram",
    },
    Skip {
        configs: &["monitor/grouped"],
        rows: Rows::TableOver {
            entries: TABLE_ENTRIES,
            states: 4096,
        },
        reason: "form: a group's product table needs a support of at most 12 fluents, at \
                 most 4096 product states and at most 2^18 entries (the matrix's budget); \
                 these DFAs are stepped alone",
    },
];

impl Skip {
    /// True when the entry is about a form the monitor may not build (checked both ways).
    pub fn is_form(&self) -> bool {
        matches!(self.rows, Rows::TableOver { .. })
    }
}

/// What the selectors look at: the row's family and known size, and the DFA's shape (once
/// translated).
pub struct Facts<'a> {
    pub family: Option<(&'a str, u32)>,
    pub known_states: Option<usize>,
    /// (states, support size, edges) of the row's DFA.
    pub shape: Option<(usize, usize, usize)>,
}

/// The index of the first entry that skips `config` on a row with these facts.
pub fn find(config: &str, facts: &Facts<'_>) -> Option<usize> {
    SKIPS.iter().position(|s| {
        s.configs.iter().any(|c| config.starts_with(c))
            && match s.rows {
                Rows::Family { name, from_n } => {
                    facts.family.is_some_and(|(f, n)| f == name && n >= from_n)
                }
                Rows::StatesOver(limit) => facts.known_states.is_some_and(|n| n > limit),
                Rows::EdgesOver(limit) => facts.shape.is_some_and(|(_, _, e)| e > limit),
                Rows::TableOver { entries, states } => {
                    facts.shape.is_some_and(|(n, support, _)| {
                        support > 12 || n > states || n << support > entries
                    })
                }
            }
    })
}
