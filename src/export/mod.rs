//! Writing DFAs out: Graphviz DOT, bolt's JSON (which also reads back), HOA, MONA's `.dfa`
//! text format, and one-line statistics.
//!
//! Every writer is deterministic: states are printed with their stored numbers and edges in
//! their stored order, so callers that want stable artefacts pass a breadth-first numbered DFA
//! (for example [`Dfa::reachable_part`](crate::automaton::Dfa::reachable_part)). Guards are
//! printed as disjunctions of cubes computed from the BDD (`to_optimized_dnf`), never by
//! enumerating letters; the cost of a writer is the size of the DFA plus the size of those
//! disjunctions.

mod dot;
mod hoa;
mod json;
mod mona;
mod stats;

pub use dot::to_dot;
pub use hoa::to_hoa;
pub use json::{from_json, to_json};
pub use mona::to_mona;
pub use stats::{Stats, stats};

use biodivine_lib_bdd::Bdd;

use crate::alphabet::{AlphabetError, FluentId};
use crate::automaton::InvalidDfa;

/// Why a DFA could not be read or written.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The text is not JSON of the expected shape (the message has line and column).
    #[error("malformed bolt DFA JSON: {0}")]
    Json(String),
    /// The `format` field is not `bolt-dfa`.
    #[error("not a bolt DFA: format is `{0}`, expected `bolt-dfa`")]
    Format(String),
    /// The `version` field is not one this build reads.
    #[error("bolt DFA format version {0} is not supported (this build reads version 1)")]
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
    /// The automaton read is not a complete deterministic DFA.
    #[error("not a valid DFA: {0}")]
    Invalid(#[from] InvalidDfa),
    /// A fluent name cannot be written in MONA's format, which separates names by white space.
    #[error(
        "fluent `{0}` cannot be written in MONA format (names must be non-empty, without white space)"
    )]
    MonaName(String),
}

/// The cubes of a guard, each as (fluent, value) literals in fluent order; `true` is one empty
/// cube and `false` no cube.
pub(crate) fn cubes(guard: &Bdd) -> Vec<Vec<(FluentId, bool)>> {
    if guard.is_false() {
        return Vec::new();
    }
    if guard.is_true() {
        return vec![Vec::new()];
    }
    guard
        .to_optimized_dnf()
        .iter()
        .map(|c| {
            c.to_values()
                .into_iter()
                .map(|(v, b)| (FluentId(v.to_index() as u16), b))
                .collect()
        })
        .collect()
}
