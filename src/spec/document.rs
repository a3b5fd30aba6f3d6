//! A parsed spec document, before expansion: its dialect, its statements, the parameters it
//! declares. One parse can be expanded many times with different overrides (a scaling study
//! expands one document per member).

use super::overrides::Overrides;
use super::{Spec, SpecError, expand};
use crate::syntax::ast::Stmt;
use crate::syntax::parse::parse_spec_tree;
use crate::syntax::{Dialect, Span};

/// A spec document's syntax tree.
///
/// ```
/// use bolt::spec::{Document, Overrides};
/// let doc = Document::parse("param n = 2;\nfluent p[1..n];\nformula f reward 1: F p[n];").unwrap();
/// assert_eq!(doc.params(), ["n"]);
/// let three = doc.expand(&Overrides::new(&[("n".to_owned(), 3)])).unwrap();
/// assert_eq!(three.fluents, ["p_1", "p_2", "p_3"]);
/// ```
pub struct Document {
    dialect: Dialect,
    stmts: Vec<Stmt>,
}

impl Document {
    /// Parse a spec document (syntax only: names are resolved by [`Document::expand`]).
    pub fn parse(text: &str) -> Result<Document, SpecError> {
        let (dialect, stmts) = parse_spec_tree(text)?;
        Ok(Document { dialect, stmts })
    }

    /// The dialect of the document's formulas (`dialect …;`, the default otherwise).
    pub fn dialect(&self) -> Dialect {
        self.dialect
    }

    /// The parameters the document declares, in document order.
    pub fn params(&self) -> Vec<&str> {
        self.declared().into_iter().map(|(n, _)| n).collect()
    }

    fn declared(&self) -> Vec<(&str, Span)> {
        self.stmts
            .iter()
            .filter_map(|s| match s {
                Stmt::Param { name, span, .. } => Some((name.as_str(), *span)),
                _ => None,
            })
            .collect()
    }

    /// Expand the document with `overrides` in place of parameter defaults; an override that
    /// names no parameter (and nothing another reader takes) is an error, see [`Overrides`].
    pub fn expand(&self, overrides: &Overrides) -> Result<Spec, SpecError> {
        let values = overrides.select(&self.declared())?;
        expand::expand(&self.stmts, self.dialect, values)
    }
}
