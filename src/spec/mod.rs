//! Spec documents (`.bolt` files, `DESIGN.md` §4; full reference in `docs/spec-format.md`).
//!
//! A spec document declares integer parameters (overridable from the command line), fluents and
//! fluent families, `let` definitions and named formulas with rewards; its formulas are the
//! formula language plus indexed fluents `brick[r][c]`, big operators `&&[c in 1..cols] φ` /
//! `||[…] φ`, integer arithmetic on indices and `let` calls. [`Spec::parse`] expands everything
//! into plain formulas of one [`Arena`].
//!
//! Statements are processed in order, so a name must be declared above its first use (this also
//! rules out recursive `let`s). Family members are named by joining the family name and the
//! indices with `_`: `brick[2][3]` is the atom `brick_2_3`. Cost: linear in the expanded
//! formulas, capped at ten million nodes per formula.

use rustc_hash::FxHashSet;

use crate::syntax::ast::{FamilyDecl, Stmt};
use crate::syntax::expand::{Definitions, LetDef, SpecScope, member_name};
use crate::syntax::lexer::{UserError, is_keyword};
use crate::syntax::lower::lower_formula;
use crate::syntax::parse::parse_spec_tree;
use crate::syntax::{Arena, Dialect, Formula, ParseError, Span};

/// The most fluents a document may declare (family members included).
pub const MAX_FLUENTS: usize = 1_000_000;

/// An error in a spec document, located in it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SpecError {
    /// Where (byte offsets into the document; `0..0` for a command-line override).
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

fn fail<T>(span: Span, message: impl Into<String>) -> Result<T, SpecError> {
    Err(SpecError {
        span,
        message: message.into(),
        expected: Vec::new(),
    })
}

/// Read a `-D name=value` command-line definition.
///
/// ```
/// assert_eq!(bolt::spec::parse_define("rows=4"), Ok(("rows".to_owned(), 4)));
/// assert!(bolt::spec::parse_define("rows").is_err());
/// ```
pub fn parse_define(s: &str) -> Result<(String, i64), String> {
    let Some((name, value)) = s.split_once('=') else {
        return Err(format!("`{s}`: expected name=value, e.g. rows=4"));
    };
    let name = name.trim();
    if !crate::syntax::lexer::is_plain_atom(name) {
        return Err(format!("`{name}` is not a parameter name"));
    }
    let value = value.trim().parse::<i64>().map_err(|_| {
        format!(
            "`{}`: the value of `{name}` must be an integer",
            value.trim()
        )
    })?;
    Ok((name.to_owned(), value))
}

impl Spec {
    /// Parse and expand a spec document; `overrides` replace parameter defaults (each must name
    /// a declared parameter).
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
        let (dialect, stmts) = parse_spec_tree(text)?;
        Builder {
            spec: Spec {
                arena: Arena::new(),
                params: Vec::new(),
                fluents: Vec::new(),
                formulas: Vec::new(),
                dialect,
            },
            defs: Definitions::default(),
            overrides,
            used: FxHashSet::default(),
        }
        .run(stmts)
    }
}

struct Builder<'o> {
    spec: Spec,
    defs: Definitions,
    overrides: &'o [(String, i64)],
    used: FxHashSet<String>,
}

impl Builder<'_> {
    fn run(mut self, stmts: Vec<Stmt>) -> Result<Spec, SpecError> {
        let mut formula_names = FxHashSet::default();
        for (i, stmt) in stmts.into_iter().enumerate() {
            match stmt {
                Stmt::Dialect { span, .. } => {
                    if i > 0 {
                        return fail(
                            span,
                            "`dialect` must be the first statement of the document",
                        );
                    }
                }
                Stmt::Param { name, value, span } => {
                    self.fresh(&name, span)?;
                    let v = match self.overrides.iter().rev().find(|(n, _)| *n == name) {
                        Some(&(_, v)) => v,
                        None => SpecScope::new(&self.defs).int(&value)?,
                    };
                    self.used.insert(name.clone());
                    self.defs.params.insert(name.clone(), v);
                    self.spec.params.push((name, v));
                }
                Stmt::Fluent(decls) => {
                    for d in decls {
                        self.family(d)?;
                    }
                }
                Stmt::Let {
                    name,
                    params,
                    body,
                    span,
                } => {
                    self.fresh(&name, span)?;
                    let mut seen = FxHashSet::default();
                    for (p, pspan) in &params {
                        if !seen.insert(p.as_str()) {
                            return fail(*pspan, format!("parameter `{p}` appears twice"));
                        }
                    }
                    self.defs.let_index.insert(name, self.defs.lets.len());
                    self.defs.lets.push(LetDef {
                        params: params.into_iter().map(|(p, _)| p).collect(),
                        body,
                    });
                }
                Stmt::Formula {
                    name,
                    reward,
                    body,
                    span,
                } => {
                    if !formula_names.insert(name.clone()) {
                        return fail(span, format!("a formula named `{name}` is already defined"));
                    }
                    let formula = lower_formula(
                        &mut self.spec.arena,
                        self.spec.dialect,
                        &mut SpecScope::new(&self.defs),
                        &body,
                    )?;
                    self.spec.formulas.push(NamedFormula {
                        name,
                        formula,
                        reward,
                        span,
                    });
                }
            }
        }
        if let Some((name, _)) = self.overrides.iter().find(|(n, _)| !self.used.contains(n)) {
            let declared: Vec<&str> = self.spec.params.iter().map(|(n, _)| n.as_str()).collect();
            let list = if declared.is_empty() {
                "it declares none".to_owned()
            } else {
                format!("it declares {}", declared.join(", "))
            };
            return fail(
                Span::default(),
                format!("-D {name}: the document has no parameter `{name}` ({list})"),
            );
        }
        Ok(self.spec)
    }

    /// A new parameter, family or `let` name must not be taken already.
    fn fresh(&self, name: &str, span: Span) -> Result<(), SpecError> {
        let taken = if self.defs.params.contains_key(name) {
            Some("a parameter")
        } else if self.defs.families.contains_key(name) || self.defs.fluents.contains(name) {
            Some("a fluent")
        } else if self.defs.let_index.contains_key(name) {
            Some("a `let` definition")
        } else {
            None
        };
        match taken {
            Some(what) => fail(span, format!("`{name}` is already declared as {what}")),
            None => Ok(()),
        }
    }

    fn family(&mut self, d: FamilyDecl) -> Result<(), SpecError> {
        if is_keyword(&d.name) {
            return fail(
                d.span,
                format!(
                    "the fluent `{}` collides with the keyword `{}`; rename it",
                    d.name, d.name
                ),
            );
        }
        if d.quoted && !d.dims.is_empty() {
            return fail(d.span, "a fluent family needs a plain (unquoted) name");
        }
        self.fresh(&d.name, d.span)?;
        let mut dims = Vec::with_capacity(d.dims.len());
        let mut count: usize = 1;
        for (lo, hi) in &d.dims {
            let span = Span::new(lo.span.start, hi.span.end);
            let (l, h) = SpecScope::new(&self.defs).range(lo, hi, span)?;
            if l < 0 {
                return fail(span, "the indices of a fluent family must not be negative");
            }
            let size = usize::try_from(h - l + 1).unwrap_or(usize::MAX);
            count = count.saturating_mul(size);
            dims.push((l, h));
        }
        if self.spec.fluents.len().saturating_add(count) > MAX_FLUENTS {
            return fail(d.span, format!("more than {MAX_FLUENTS} fluents declared"));
        }
        // Members in row-major order: the last index varies fastest.
        let mut index: Vec<i64> = dims.iter().map(|&(l, _)| l).collect();
        loop {
            let name = member_name(&d.name, &index);
            if !self.defs.fluents.insert(name.clone()) {
                return fail(d.span, format!("the fluent `{name}` is declared twice"));
            }
            self.spec.arena.atom(&name);
            self.spec.fluents.push(name);
            let mut k = dims.len();
            loop {
                if k == 0 {
                    self.defs.families.insert(d.name, dims);
                    return Ok(());
                }
                k -= 1;
                if index[k] < dims[k].1 {
                    index[k] += 1;
                    break;
                }
                index[k] = dims[k].0;
            }
        }
    }
}
