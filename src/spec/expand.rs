//! Expansion of a spec document's statements into a [`Spec`]: parameters (with their
//! overrides), fluents and fluent families, `let` definitions and named formulas.
//!
//! Statements are processed in order, so a name must be declared above its first use (this also
//! rules out recursive `let`s). Family members are named by joining the family name and the
//! indices with `_`: `brick[2][3]` is the atom `brick_2_3`; they are declared in row-major order
//! (the last index varies fastest), and every declared fluent is interned in the arena at its
//! declaration, so the arena's first atoms are the declared fluents, in order. Formulas are
//! lowered on the syntax's machine with a [`SpecScope`]. Cost: linear in the expanded formulas,
//! capped at ten million nodes per formula and [`MAX_FLUENTS`] fluents.

use rustc_hash::{FxHashMap, FxHashSet};

use super::scope::{Definitions, LetDef, SpecScope, member_name};
use super::{MAX_FLUENTS, NamedFormula, Spec, SpecError, fail};
use crate::syntax::ast::{FamilyDecl, Stmt};
use crate::syntax::lexer::is_keyword;
use crate::syntax::lower::lower_formula;
use crate::syntax::{Arena, Dialect, Span};

/// Expand `stmts`, written in `dialect`, with the parameter values `overrides` (already checked
/// to name declared parameters) in place of the defaults.
pub(crate) fn expand(
    stmts: &[Stmt],
    dialect: Dialect,
    overrides: Vec<(String, i64)>,
) -> Result<Spec, SpecError> {
    let values: FxHashMap<&str, i64> = overrides.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let mut b = Builder {
        spec: Spec {
            arena: Arena::new(),
            params: Vec::new(),
            fluents: Vec::new(),
            formulas: Vec::new(),
            dialect,
            overrides: Vec::new(),
        },
        defs: Definitions::default(),
    };
    let mut formula_names = FxHashSet::default();
    for (i, stmt) in stmts.iter().enumerate() {
        match stmt {
            Stmt::Dialect { span } => {
                if i > 0 {
                    return fail(
                        *span,
                        "`dialect` must be the first statement of the document",
                    );
                }
            }
            Stmt::Param { name, value, span } => {
                b.fresh(name, *span)?;
                let v = match values.get(name.as_str()) {
                    Some(&v) => v,
                    None => SpecScope::new(&b.defs).int(value)?,
                };
                b.defs.params.insert(name.clone(), v);
                b.spec.params.push((name.clone(), v));
            }
            Stmt::Fluent(decls) => {
                for d in decls {
                    b.family(d)?;
                }
            }
            Stmt::Let {
                name,
                params,
                body,
                span,
            } => {
                b.fresh(name, *span)?;
                let mut seen = FxHashSet::default();
                for (p, pspan) in params {
                    if !seen.insert(p.as_str()) {
                        return fail(*pspan, format!("parameter `{p}` appears twice"));
                    }
                }
                b.defs.let_index.insert(name.clone(), b.defs.lets.len());
                b.defs.lets.push(LetDef {
                    params: params.iter().map(|(p, _)| p.clone()).collect(),
                    body,
                });
            }
            Stmt::Formula {
                name,
                reward,
                body,
                span,
            } => {
                if !formula_names.insert(name.as_str()) {
                    return fail(
                        *span,
                        format!("a formula named `{name}` is already defined"),
                    );
                }
                let formula = lower_formula(
                    &mut b.spec.arena,
                    dialect,
                    &mut SpecScope::new(&b.defs),
                    body,
                )?;
                b.spec.formulas.push(NamedFormula {
                    name: name.clone(),
                    formula,
                    reward: *reward,
                    span: *span,
                });
            }
        }
    }
    b.spec.overrides = overrides;
    Ok(b.spec)
}

struct Builder<'d> {
    spec: Spec,
    defs: Definitions<'d>,
}

impl Builder<'_> {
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

    fn family(&mut self, d: &FamilyDecl) -> Result<(), SpecError> {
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
                    self.defs.families.insert(d.name.clone(), dims);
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
