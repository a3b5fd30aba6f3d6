//! Writing DFAs out: Graphviz DOT, bolt's JSON (which also reads back), HOA, MONA's `.dfa`
//! text format, and one-line statistics; and documents of several named automata.
//!
//! Every writer streams into an [`std::io::Write`] in one pass over the DFA's shared transition
//! diagram (wrap files and standard output in a `BufWriter`); the `to_*` functions are thin
//! wrappers that collect the same bytes into a `String`. Nothing builds a per-edge BDD guard:
//! MONA and JSON write the diagram itself, and HOA and DOT label each (state, target) edge with
//! cubes read off the diagram's paths (the crate-internal `labels` module), so the cost of a
//! writer is the size of the diagram plus the size of what it writes.
//!
//! Every writer is deterministic: states are printed with their stored numbers and edges in
//! [`Dfa::successors`](crate::automaton::Dfa::successors) order, so callers that want stable
//! artefacts pass a breadth-first numbered DFA (for example
//! [`Dfa::reachable_part`](crate::automaton::Dfa::reachable_part)).
//!
//! Documents with several automata (a spec document's formulas): JSON writes one document
//! keyed by name ([`JsonSet`]), HOA a stream of automata ([`write_hoa_named`]), DOT one graph
//! with a cluster per automaton ([`DotSet`]); MONA's format holds one automaton per file.

mod dot;
mod hoa;
mod json;
mod json_v1;
mod mona;
mod stats;
mod text;

pub use dot::{DotSet, to_dot, write_dot};
pub use hoa::{to_hoa, write_hoa, write_hoa_named};
pub use json::{JsonSet, NamedDfa, from_json, read_automata, to_json, write_json};
pub use mona::{to_mona, write_mona};
pub use stats::{Stats, stats};

use crate::alphabet::AlphabetError;
use crate::automaton::InvalidDfa;

/// Why a DFA could not be read or written.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The text is not JSON of the expected shape (the message has line and column).
    #[error("malformed bolt DFA JSON: {0}")]
    Json(String),
    /// The `format` field is not `bolt-dfa` (or `bolt-dfa-set` where a set is read).
    #[error("not a bolt DFA: format is `{0}`, expected `bolt-dfa` or `bolt-dfa-set`")]
    Format(String),
    /// The `version` field is not one this build reads.
    #[error(
        "bolt DFA format version {0} is not supported (this build reads versions 1 and 2 of `bolt-dfa`, version 2 of `bolt-dfa-set`)"
    )]
    Version(u64),
    /// The fluent list is not a valid alphabet.
    #[error(transparent)]
    Alphabet(#[from] AlphabetError),
    /// A guard mentions a fluent the alphabet does not list.
    #[error("state {state}: a guard mentions the unknown fluent `{fluent}`")]
    UnknownFluent {
        /// The state whose edge has the guard.
        state: u64,
        /// The unknown name.
        fluent: String,
    },
    /// A state id is out of range, or the state list is not numbered 0, 1, 2, ….
    #[error("state {0} does not exist or is out of order")]
    BadState(u64),
    /// An edge has an empty list of cubes (the guard `false`).
    #[error("state {0}: an edge has no cube (guard false)")]
    EmptyGuard(u64),
    /// Some states have names and others do not.
    #[error("either every state has a name or none has")]
    PartialNames,
    /// A per-state list does not have one entry per state.
    #[error("`{field}` has {found} entries, but the automaton has {states} states")]
    Length {
        /// The list.
        field: &'static str,
        /// Its entries.
        found: usize,
        /// The states (entries of `accepting`).
        states: usize,
    },
    /// A node of a stored diagram is not valid.
    #[error("node {node}: {problem}")]
    BadNode {
        /// The node's index in `nodes`.
        node: u64,
        /// What is wrong.
        problem: &'static str,
    },
    /// A root names neither an earlier node nor a state.
    #[error("state {state}: root {root} names neither a node nor a state")]
    BadRoot {
        /// The state.
        state: u64,
        /// The reference.
        root: i64,
    },
    /// Two automata of a set document have the same name.
    #[error("two automata are named `{0}`")]
    DuplicateName(String),
    /// The automaton read is not a complete deterministic DFA.
    #[error("not a valid DFA: {0}")]
    Invalid(#[from] InvalidDfa),
    /// A fluent name cannot be written in MONA format, which separates names by white space.
    #[error(
        "fluent `{0}` cannot be written in MONA format (names must be non-empty, without white space)"
    )]
    MonaName(String),
    /// Writing failed (the message of the I/O error).
    #[error("writing failed: {0}")]
    Io(String),
}

impl From<std::io::Error> for ExportError {
    fn from(e: std::io::Error) -> ExportError {
        ExportError::Io(e.to_string())
    }
}

/// The text a writer produced into a byte buffer (writers only write UTF-8).
fn into_string(bytes: Vec<u8>) -> String {
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}
