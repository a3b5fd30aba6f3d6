//! Spec documents (placeholder until the spec work lands).

/// An error in a spec document.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SpecError {
    /// Where.
    pub span: crate::syntax::Span,
    /// What.
    pub message: String,
}
