//! Parsing formulas (owned by the grammar work; placeholder until it lands).

use super::{Arena, Dialect, Formula, Span};

/// A syntax error: where, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// Where the error is.
    pub span: Span,
    /// What is wrong.
    pub message: String,
    /// What would have been accepted there.
    pub expected: Vec<String>,
}

/// Parse one formula.
pub fn parse_formula(_arena: &mut Arena, _text: &str, _dialect: Dialect) -> Result<Formula, ParseError> {
    Err(ParseError { span: Span::default(), message: "parser not built yet".into(), expected: vec![] })
}
