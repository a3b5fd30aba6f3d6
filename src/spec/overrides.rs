//! Command-line definitions `-D name=value` and the one rule that matches them with a spec
//! document's parameters.
//!
//! The rule, for every command and for the bolt: each definition must name a parameter the
//! document declares, or a name that another reader of the same definitions takes (the
//! environment of `bolt train`, whose options share `-D`); a name may be defined once. Anything
//! else is an error that names the declared parameters (and the other reader's names), suggests
//! the closest one, and points at the document's first `param` statement. Definitions that
//! name parameters replace their defaults; the others are left to the other reader.

use super::{SpecError, fail};
use crate::syntax::Span;
use crate::syntax::lexer::{excerpt, is_plain_atom};

/// Read a `-D name=value` command-line definition.
///
/// ```
/// assert_eq!(bolt::spec::parse_define("rows=4"), Ok(("rows".to_owned(), 4)));
/// assert!(bolt::spec::parse_define("rows").is_err());
/// ```
pub fn parse_define(s: &str) -> Result<(String, i64), String> {
    let Some((name, value)) = s.split_once('=') else {
        return Err(format!(
            "`{}`: expected name=value, e.g. rows=4",
            excerpt(s)
        ));
    };
    let name = name.trim();
    if !is_plain_atom(name) {
        return Err(format!("`{}` is not a parameter name", excerpt(name)));
    }
    let value = value.trim().parse::<i64>().map_err(|_| {
        format!(
            "`{}`: the value of `{name}` must be an integer",
            excerpt(value.trim())
        )
    })?;
    Ok((name.to_owned(), value))
}

/// Definitions for a spec document's parameters, and the names another reader takes.
///
/// ```
/// use bolt::spec::{Document, Overrides};
/// let doc = Document::parse("param rows = 4;\nfluent a;\nformula f reward 1: F a;").unwrap();
/// let defines = [("rows".to_owned(), 2), ("fire".to_owned(), 1)];
/// // `fire` is the environment's: accepted when the environment is named as a reader.
/// let shared = Overrides::new(&defines).shared_with("environment `breakout`", ["fire"]);
/// assert_eq!(doc.expand(&shared).unwrap().params, [("rows".to_owned(), 2)]);
/// // A typo is an error that names what is declared.
/// let typo = [("row".to_owned(), 2)];
/// let Err(e) = doc.expand(&Overrides::new(&typo)) else { panic!("a typo was accepted") };
/// assert!(e.message.contains("did you mean `rows`"), "{}", e.message);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Overrides {
    defines: Vec<(String, i64)>,
    /// Who else reads the definitions, and the names it takes.
    other: Option<(String, Vec<String>)>,
}

impl Overrides {
    /// `defines`, each of which must name a parameter of the document.
    pub fn new(defines: &[(String, i64)]) -> Self {
        Overrides {
            defines: defines.to_vec(),
            other: None,
        }
    }

    /// Also accept the `names` that `reader` takes (for messages, e.g. "environment
    /// `breakout`"); the document ignores those it does not declare.
    pub fn shared_with(
        mut self,
        reader: impl Into<String>,
        names: impl IntoIterator<Item = impl Into<String>>,
    ) -> Self {
        self.other = Some((reader.into(), names.into_iter().map(Into::into).collect()));
        self
    }

    /// The definitions as given.
    pub fn defines(&self) -> &[(String, i64)] {
        &self.defines
    }

    /// The definitions of the document's parameters `declared` (names and statement spans, in
    /// document order), in the order given; an error for a name defined twice or taken by
    /// nobody.
    pub(crate) fn select(
        &self,
        declared: &[(&str, Span)],
    ) -> Result<Vec<(String, i64)>, SpecError> {
        let at = declared.first().map_or(Span::default(), |(_, s)| *s);
        let mut out = Vec::new();
        for (i, (name, value)) in self.defines.iter().enumerate() {
            if let Some((_, first)) = self.defines[..i].iter().find(|(n, _)| n == name) {
                return fail(
                    at,
                    format!("-D {name} is given twice ({first}, then {value}): give it once"),
                );
            }
            let ours = declared.iter().any(|(n, _)| n == name);
            let theirs = self
                .other
                .as_ref()
                .is_some_and(|(_, names)| names.contains(name));
            if ours {
                out.push((name.clone(), *value));
            } else if !theirs {
                return fail(at, self.unknown(name, declared));
            }
        }
        Ok(out)
    }

    fn unknown(&self, name: &str, declared: &[(&str, Span)]) -> String {
        let ours: Vec<&str> = declared.iter().map(|(n, _)| *n).collect();
        let name = excerpt(name);
        let mut message = format!("-D {name}: the document has no parameter `{name}` (");
        if ours.is_empty() {
            message.push_str("it declares none");
        } else {
            message.push_str(&format!("it declares {}", ours.join(", ")));
        }
        let mut candidates = ours.clone();
        if let Some((reader, names)) = &self.other {
            if names.is_empty() {
                message.push_str(&format!("; {reader} takes none"));
            } else {
                message.push_str(&format!("; {reader} takes {}", names.join(", ")));
            }
            candidates.extend(names.iter().map(String::as_str));
        }
        message.push(')');
        let closest = candidates
            .into_iter()
            .map(|c| (strsim::levenshtein(&name, c), c))
            .filter(|&(d, c)| d <= 2 && d < c.chars().count())
            .min();
        if let Some((_, c)) = closest {
            message.push_str(&format!("; did you mean `{c}`?"));
        }
        message
    }
}
