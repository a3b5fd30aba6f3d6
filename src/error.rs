//! The crate-wide error type: one variant family per layer.
//!
//! Each layer defines its own error (with spans where the input has positions) and the crate
//! error wraps them, so a library user can match on the layer or just print.

/// Any error bolt can return.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A formula did not parse.
    #[error(transparent)]
    Parse(#[from] crate::syntax::ParseError),
    /// A spec document is malformed or does not expand.
    #[error(transparent)]
    Spec(#[from] crate::spec::SpecError),
    /// A trace file is malformed.
    #[error(transparent)]
    Trace(#[from] crate::trace::TraceError),
    /// A product of DFAs failed (alphabet mismatch, state limit).
    #[error(transparent)]
    Product(#[from] crate::product::ProductError),
    /// A DFA could not be exported or read back.
    #[error(transparent)]
    Export(#[from] crate::export::ExportError),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
}

/// Result with the crate-wide error.
pub type Result<T, E = Error> = std::result::Result<T, E>;
