//! Syntax of LTLf, LDLf and PLTLf: formulas, parsing, printing, normal forms.
//!
//! [`Arena`] owns hash-consed [`Formula`]s; [`parse`] reads text in any [`Dialect`] into an
//! arena, with errors that carry byte [`Span`]s; [`print`] writes a formula back so that it parses
//! to the same id; [`nnf`] and [`simplify`] rewrite formulas without changing their meaning.

mod arena;
pub(crate) mod ast;
mod dialect;
pub(crate) mod lexer;
pub(crate) mod lower;
pub mod nnf;
pub mod parse;
pub(crate) mod precedence;
pub mod print;
pub mod random;
pub mod simplify;
mod walk;

pub use arena::{Arena, Atom, Formula, Node, Regex, RegexNode};
pub use ast::MAX_DEPTH;
pub use dialect::Dialect;
pub use parse::{ParseError, parse_formula};

/// A byte range `start..end` in some source text.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }
}
