//! Trace files (placeholder until the trace readers land).

/// An error in a trace file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct TraceError {
    /// What.
    pub message: String,
}
