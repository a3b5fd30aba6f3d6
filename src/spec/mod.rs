//! Spec documents (`.bolt` files; full reference in `docs/spec-format.md`).
//!
//! A spec document declares integer parameters (overridable from the command line), fluents and
//! fluent families, `let` definitions and named formulas with rewards; its formulas are the
//! formula language plus indexed fluents `brick[r][c]`, big operators `&&[c in 1..cols] φ` /
//! `||[…] φ`, integer arithmetic on indices and `let` calls.
//!
//! The stages, one file each: [`Document::parse`] reads the text (the syntax's lexer and
//! grammar); [`Document::expand`] matches the command-line [`Overrides`] with the declared
//! parameters (`overrides.rs`: the one rule for `-D`) and expands every statement into plain
//! formulas of one [`Arena`] (`expand.rs`, with the names of `scope.rs`); the [`Spec`] it gives
//! has one alphabet for all its formulas (`alphabet.rs`: the one rule for a document's fluents
//! and their order). [`Spec::parse`] does the first two at once.

mod alphabet;
mod document;
mod expand;
mod overrides;
mod scope;

pub use alphabet::fluent_order;
pub use document::Document;
pub use overrides::{Overrides, parse_define};

use crate::syntax::lexer::UserError;
use crate::syntax::{Arena, Dialect, Formula, ParseError, Span};

/// The most fluents a document may declare (family members included).
pub const MAX_FLUENTS: usize = 1_000_000;

/// An error in a spec document, located in it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SpecError {
    /// Where (byte offsets into the document; for a command-line override, the document's first
    /// `param` statement, or `0..0` when it has none).
    pub span: Span,
    /// What.
    pub message: String,
    /// For syntax errors, what would have been accepted there (readable names).
    pub expected: Vec<String>,
}

impl From<UserError> for SpecError {
    fn from(e: UserError) -> Self {
        SpecError {
            span: e.span,
            message: e.message,
            expected: Vec::new(),
        }
    }
}

impl From<ParseError> for SpecError {
    fn from(e: ParseError) -> Self {
        SpecError {
            span: e.span,
            message: e.message,
            expected: e.expected,
        }
    }
}

/// A spec document, expanded.
#[derive(Clone)]
pub struct Spec {
    /// The arena of the formulas; the declared fluents are its first atoms, in order.
    pub arena: Arena,
    /// Every parameter with its value (the default or the override), in declaration order.
    pub params: Vec<(String, i64)>,
    /// Every declared fluent, family members included, in declaration order (a family's
    /// members with the last index varying fastest).
    pub fluents: Vec<String>,
    /// The named formulas, in document order.
    pub formulas: Vec<NamedFormula>,
    /// The dialect the document's formulas are written in (`dialect …;`, default otherwise).
    pub dialect: Dialect,
    /// The command-line definitions that replaced parameter defaults, in the order given.
    pub overrides: Vec<(String, i64)>,
}

/// One `formula name reward r: …;` statement.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedFormula {
    /// Its name.
    pub name: String,
    /// The expanded formula, in [`Spec::arena`].
    pub formula: Formula,
    /// The reward paid when it is satisfied.
    pub reward: f64,
    /// The statement's place in the document.
    pub span: Span,
}

pub(crate) fn fail<T>(span: Span, message: impl Into<String>) -> Result<T, SpecError> {
    Err(SpecError {
        span,
        message: message.into(),
        expected: Vec::new(),
    })
}

impl Spec {
    /// Parse and expand a spec document; `overrides` replace parameter defaults (each must name
    /// a declared parameter, once; see [`Overrides`]).
    ///
    /// ```
    /// use bolt::spec::Spec;
    /// let text = "param n = 2;\n\
    ///             fluent p[1..n];\n\
    ///             formula all reward 10: &&[i in 1..n] F p[i];";
    /// let spec = Spec::parse(text, &[("n".to_owned(), 3)]).unwrap();
    /// assert_eq!(spec.fluents, ["p_1", "p_2", "p_3"]);
    /// let f = &spec.formulas[0];
    /// assert_eq!(bolt::syntax::print::to_string(&spec.arena, f.formula, spec.dialect),
    ///            "F p_1 & F p_2 & F p_3");
    /// ```
    pub fn parse(text: &str, overrides: &[(String, i64)]) -> Result<Spec, SpecError> {
        Document::parse(text)?.expand(&Overrides::new(overrides))
    }
}
