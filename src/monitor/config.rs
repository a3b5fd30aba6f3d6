//! The monitor's options ([`MonitorConfig`]: compilation limits, grouping budget,
//! explanations) and why building a monitor fails ([`MonitorError`]). Plain data; the costs
//! each option trades are stated on it.

use super::CompileConfig;
use super::compiled::CompileError;

/// Why a monitor could not be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MonitorError {
    /// A monitor needs at least one DFA (it takes its alphabet from the first).
    #[error("a monitor needs at least one formula")]
    NoFormulas,
    /// DFA `index` is over another alphabet than DFA 0.
    #[error("formula {index} is over another alphabet than formula 0")]
    AlphabetMismatch {
        /// Position of the offending DFA.
        index: usize,
    },
    /// DFA `index` could not be compiled.
    #[error("formula {index}: {source}")]
    Compile {
        /// Position of the DFA.
        index: usize,
        /// Why.
        source: CompileError,
    },
}

/// Configuration of a [`Monitor`].
///
/// ```
/// use bolt::monitor::MonitorConfig;
/// let config = MonitorConfig::default().explain(true).path_limit(16);
/// assert!(config.explains());
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MonitorConfig {
    pub(super) compile: CompileConfig,
    pub(super) explain: bool,
    pub(super) path_limit: usize,
    pub(super) group_max_entries: usize,
}

/// The default product-table budget of a group: 2^14 two-byte entries (32 KiB), small enough
/// that the tables of a few dozen groups stay in the L2 cache under random letters.
const DEFAULT_GROUP_MAX_ENTRIES: usize = 1 << 14;

impl Default for MonitorConfig {
    /// No explanations (when turned on, the last 64 path segments are kept); groups of small
    /// formulas with product tables of at most 2^14 entries.
    fn default() -> Self {
        MonitorConfig {
            compile: CompileConfig::default(),
            explain: false,
            path_limit: 64,
            group_max_entries: DEFAULT_GROUP_MAX_ENTRIES,
        }
    }
}

impl MonitorConfig {
    /// How each DFA is compiled.
    pub fn compile(mut self, compile: CompileConfig) -> Self {
        self.compile = compile;
        self
    }

    /// Record what [`Monitor::explain`] needs (state paths, the deciding letter).
    pub fn explain(mut self, on: bool) -> Self {
        self.explain = on;
        self
    }

    /// Keep at most this many segments (runs of one state) of each state path, the latest ones;
    /// at least 1.
    pub fn path_limit(mut self, segments: usize) -> Self {
        self.path_limit = segments.max(1);
        self
    }

    /// Step consecutive small formulas together through one product table of at most `n`
    /// entries (2 bytes each); 0 steps every formula on its own. See [`Monitor::num_groups`].
    pub fn group_max_entries(mut self, n: usize) -> Self {
        self.group_max_entries = n;
        self
    }

    /// True when explanations are recorded.
    pub fn explains(&self) -> bool {
        self.explain
    }
}
