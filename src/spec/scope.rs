//! The scope of a spec document's formulas: parameters, fluent families, `let` definitions and
//! big operators, expanded on the lowering [`Machine`].
//!
//! A `let` call replaces the local names by the call's arguments, schedules the body and, below
//! it, a job that restores the caller's names; a big operator binds its indices, schedules the
//! body once per combination (an odometer job advances them) and joins the values. The machine
//! runs jobs last-in first-out, so each expansion is complete before the caller's names come
//! back: nothing recurses, however deep the `let`s nest. Integer expressions are evaluated with
//! an explicit stack too.
//!
//! Costs: one machine visit per expanded node, within
//! [`EXPANSION_LIMIT`](crate::syntax::lower::EXPANSION_LIMIT).

use rustc_hash::{FxHashMap, FxHashSet};

use crate::syntax::Span;
use crate::syntax::ast::{BigOp, Binding, Expr, IntExpr, IntKind, IntOp, Kind};
use crate::syntax::lexer::{UserError, excerpt};
use crate::syntax::lower::{Lowered, Machine, Scope};
use crate::syntax::{Formula, Regex, RegexNode};

/// A value bound to a name inside an expansion: an integer, or a fluent family passed to a `let`.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    Int(i64),
    Family(String),
}

/// A `let` definition of a spec document (its body borrowed from the document's tree).
pub(crate) struct LetDef<'d> {
    pub params: Vec<String>,
    pub body: &'d Expr,
}

/// What a spec document has declared so far.
#[derive(Default)]
pub(crate) struct Definitions<'d> {
    pub params: FxHashMap<String, i64>,
    /// Family name → inclusive index ranges (empty for a plain fluent).
    pub families: FxHashMap<String, Vec<(i64, i64)>>,
    /// Every declared fluent name (family members included).
    pub fluents: FxHashSet<String>,
    pub lets: Vec<LetDef<'d>>,
    pub let_index: FxHashMap<String, usize>,
}

/// The atom name of a family member: the family name and the indices joined by `_`.
pub(crate) fn member_name(family: &str, indices: &[i64]) -> String {
    let mut name = family.to_owned();
    for i in indices {
        name.push('_');
        name.push_str(&i.to_string());
    }
    name
}

fn err<T>(span: Span, message: impl Into<String>) -> Result<T, UserError> {
    Err(UserError::new(span, message))
}

/// The names visible at one point of a spec document.
pub(crate) struct SpecScope<'e> {
    defs: &'e Definitions<'e>,
    locals: Vec<(String, Value)>,
    visible_lets: usize,
}

/// Work a [`SpecScope`] schedules on the machine.
pub(crate) enum SpecJob<'e> {
    /// After a `let` body: give the caller its names back.
    Restore {
        locals: Vec<(String, Value)>,
        visible_lets: usize,
    },
    /// After one body of a big operator: the next combination, or the join.
    Big(Box<BigLoop<'e>>),
}

/// A big operator being expanded.
pub(crate) struct BigLoop<'e> {
    op: BigOp,
    bindings: &'e [Binding],
    body: &'e Expr,
    span: Span,
    /// The upper bound of each bound index (their current values are the last locals).
    highs: Vec<i64>,
    /// The number of locals before the first binding.
    base_locals: usize,
    /// The number of machine values before the first body.
    base_values: usize,
}

impl<'e> SpecScope<'e> {
    /// The scope of a `formula` statement: every definition of `defs` is visible.
    pub fn new(defs: &'e Definitions<'e>) -> Self {
        SpecScope {
            defs,
            locals: Vec::new(),
            visible_lets: defs.lets.len(),
        }
    }

    fn local(&self, name: &str) -> Option<&Value> {
        self.locals
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v)
    }

    fn visible_let(&self, name: &str) -> Option<(usize, &'e LetDef<'e>)> {
        let defs = self.defs;
        defs.let_index
            .get(name)
            .filter(|&&i| i < self.visible_lets)
            .map(|&i| (i, &defs.lets[i]))
    }

    fn atom<J>(m: &mut Machine<'_, 'e, J>, name: &str) {
        let f = m.arena.atom_formula(name);
        m.push(Lowered::F(f));
    }

    fn name(
        &mut self,
        m: &mut Machine<'_, 'e, SpecJob<'e>>,
        n: &str,
        span: Span,
    ) -> Result<(), UserError> {
        let defs = self.defs;
        match self.local(n) {
            Some(Value::Int(_)) => {
                return err(
                    span,
                    format!("`{n}` is an integer (an index or a `let` parameter), not a formula"),
                );
            }
            Some(Value::Family(fam)) => {
                let name = self.member_of(&fam.clone(), &[], span)?;
                Self::atom(m, &name);
                return Ok(());
            }
            None => {}
        }
        if let Some((index, def)) = self.visible_let(n) {
            return self.expand(m, n, index, def, Vec::new(), span);
        }
        if let Some(dims) = defs.families.get(n)
            && !dims.is_empty()
        {
            let brackets = "[…]".repeat(dims.len());
            return err(
                span,
                format!(
                    "`{n}` is a fluent family with {} indices: write `{n}{brackets}`",
                    dims.len()
                ),
            );
        }
        if defs.fluents.contains(n) {
            Self::atom(m, n);
            return Ok(());
        }
        if defs.params.contains_key(n) {
            return err(
                span,
                format!("`{n}` is a parameter (an integer), not a formula"),
            );
        }
        if defs.let_index.contains_key(n) {
            return err(
                span,
                format!(
                    "`{n}` is defined further down; a `let` may only use the definitions above it"
                ),
            );
        }
        let n = excerpt(n);
        err(
            span,
            format!(
                "undeclared fluent `{n}`: declare it with `fluent {n};` or define it with `let`"
            ),
        )
    }

    /// The atom name of `fam[values]`, checked against the family's declaration.
    fn member_of(&self, fam: &str, values: &[i64], span: Span) -> Result<String, UserError> {
        let Some(dims) = self.defs.families.get(fam) else {
            return err(span, format!("unknown fluent family `{fam}`"));
        };
        if dims.len() != values.len() {
            return err(
                span,
                format!(
                    "fluent family `{fam}` has {} indices, {} given",
                    dims.len(),
                    values.len()
                ),
            );
        }
        for (k, (&v, &(lo, hi))) in values.iter().zip(dims).enumerate() {
            if v < lo || v > hi {
                return err(
                    span,
                    format!(
                        "index {} of `{fam}` is {v}, outside its declared range {lo}..{hi}",
                        k + 1
                    ),
                );
            }
        }
        Ok(member_name(fam, values))
    }

    fn member(&self, n: &str, ix: &[IntExpr], span: Span) -> Result<String, UserError> {
        let fam = match self.local(n) {
            Some(Value::Family(f)) => f.clone(),
            Some(Value::Int(_)) => {
                return err(span, format!("`{n}` is an integer, not a fluent family"));
            }
            None => n.to_owned(),
        };
        let values = ix
            .iter()
            .map(|i| self.int(i))
            .collect::<Result<Vec<_>, _>>()?;
        self.member_of(&fam, &values, span)
    }

    fn call(
        &mut self,
        m: &mut Machine<'_, 'e, SpecJob<'e>>,
        n: &str,
        args: &[IntExpr],
        span: Span,
    ) -> Result<(), UserError> {
        let defs = self.defs;
        let Some((index, def)) = self.visible_let(n) else {
            let message = if defs.families.contains_key(n) {
                format!("`{n}` is a fluent family: index it with brackets, `{n}[…]`")
            } else if defs.let_index.contains_key(n) {
                format!(
                    "`{n}` is defined further down; a `let` may only use the definitions above it"
                )
            } else {
                format!("undefined `let` name `{n}`")
            };
            return err(span, message);
        };
        let mut values = Vec::with_capacity(args.len());
        for a in args {
            values.push(self.argument(a)?);
        }
        self.expand(m, n, index, def, values, span)
    }

    /// A bare name that denotes a fluent family is passed as the family; anything else is an
    /// integer expression.
    fn argument(&self, a: &IntExpr) -> Result<Value, UserError> {
        if let IntKind::Var(v) = &a.kind {
            match self.local(v) {
                Some(value) => return Ok(value.clone()),
                None if self.defs.families.contains_key(v) && !self.defs.params.contains_key(v) => {
                    return Ok(Value::Family(v.clone()));
                }
                None => {}
            }
        }
        self.int(a).map(Value::Int)
    }

    /// Schedule the body of `def` with its parameters bound to `values`, and the restoration of
    /// the caller's names after it.
    fn expand(
        &mut self,
        m: &mut Machine<'_, 'e, SpecJob<'e>>,
        n: &str,
        index: usize,
        def: &'e LetDef<'e>,
        values: Vec<Value>,
        span: Span,
    ) -> Result<(), UserError> {
        if def.params.len() != values.len() {
            return err(
                span,
                format!(
                    "`{n}` takes {} argument{}, {} given",
                    def.params.len(),
                    if def.params.len() == 1 { "" } else { "s" },
                    values.len()
                ),
            );
        }
        let locals = std::mem::replace(
            &mut self.locals,
            def.params.iter().cloned().zip(values).collect(),
        );
        let visible_lets = std::mem::replace(&mut self.visible_lets, index);
        m.schedule(SpecJob::Restore {
            locals,
            visible_lets,
        });
        m.schedule_visit(def.body);
        Ok(())
    }

    /// Bind the bindings from `big.highs.len()` on to their lower bounds (the later ones may use
    /// the earlier ones in their bounds).
    fn fill(&mut self, big: &mut BigLoop<'e>) -> Result<(), UserError> {
        while big.highs.len() < big.bindings.len() {
            let b = &big.bindings[big.highs.len()];
            let (lo, hi) = self.range(&b.lo, &b.hi, b.span)?;
            self.locals.push((b.name.clone(), Value::Int(lo)));
            big.highs.push(hi);
        }
        Ok(())
    }

    /// The next combination of the bindings (the last one varies fastest); false when done.
    fn advance(&mut self, big: &mut BigLoop<'e>) -> bool {
        loop {
            let Some(&hi) = big.highs.last() else {
                return false;
            };
            match self.locals.last_mut() {
                Some((_, Value::Int(v))) if *v < hi => {
                    *v += 1;
                    return true;
                }
                _ => {
                    self.locals.pop();
                    big.highs.pop();
                }
            }
        }
    }

    fn big_step(
        &mut self,
        m: &mut Machine<'_, 'e, SpecJob<'e>>,
        mut big: Box<BigLoop<'e>>,
    ) -> Result<(), UserError> {
        if self.advance(&mut big) {
            self.fill(&mut big)?;
            let body = big.body;
            m.schedule(SpecJob::Big(big));
            m.schedule_visit(body);
            return Ok(());
        }
        self.locals.truncate(big.base_locals);
        let parts = m.take_from(big.base_values);
        let value = join(m, big.op, parts, big.body.span, big.span)?;
        m.push(value);
        Ok(())
    }

    /// The inclusive range `lo..hi`, which must not be empty.
    pub fn range(&self, lo: &IntExpr, hi: &IntExpr, span: Span) -> Result<(i64, i64), UserError> {
        let (l, h) = (self.int(lo)?, self.int(hi)?);
        if l > h {
            return err(
                span,
                format!(
                    "empty range {l}..{h}: a range `lo..hi` includes both ends and needs lo ≤ hi"
                ),
            );
        }
        Ok((l, h))
    }

    /// The value of an integer expression.
    pub fn int(&self, e: &IntExpr) -> Result<i64, UserError> {
        eval_int(e, |n, span| match self.local(n) {
            Some(Value::Int(v)) => Ok(*v),
            Some(Value::Family(_)) => {
                err(span, format!("`{n}` is a fluent family, not an integer"))
            }
            None => match self.defs.params.get(n) {
                Some(v) => Ok(*v),
                None => err(
                    span,
                    format!(
                        "unknown parameter `{n}` (not a declared parameter, index or `let` parameter)"
                    ),
                ),
            },
        })
    }
}

/// The parts of a big operator joined: `&&` conjoins formulas, `||` disjoins formulas or, when a
/// part is a regular expression, chooses between regular expressions.
fn join<J>(
    m: &mut Machine<'_, '_, J>,
    op: BigOp,
    parts: Vec<Lowered>,
    body: Span,
    span: Span,
) -> Result<Lowered, UserError> {
    let any_regex = parts.iter().any(|p| matches!(p, Lowered::R(_)));
    match op {
        BigOp::Or if any_regex => {
            let mut acc: Option<Regex> = None;
            for p in parts {
                let r = m.regex(p, body)?;
                acc = Some(match acc {
                    None => r,
                    Some(a) => m.arena.intern_regex(RegexNode::Choice(a, r)),
                });
            }
            match acc {
                Some(r) => Ok(Lowered::R(r)),
                None => err(span, "empty big operator"),
            }
        }
        _ if any_regex => err(
            body,
            "`&&[…]` joins formulas, not regular expressions (`||[…]` over regular \
             expressions is their choice `+`)",
        ),
        BigOp::Or => {
            let fs: Vec<Formula> = parts.into_iter().filter_map(as_formula).collect();
            Ok(Lowered::F(m.arena.or(fs)))
        }
        BigOp::And => {
            let fs: Vec<Formula> = parts.into_iter().filter_map(as_formula).collect();
            Ok(Lowered::F(m.arena.and(fs)))
        }
    }
}

fn as_formula(l: Lowered) -> Option<Formula> {
    match l {
        Lowered::F(f) => Some(f),
        Lowered::R(_) => None,
    }
}

impl<'e> Scope<'e> for SpecScope<'e> {
    type Job = SpecJob<'e>;

    fn visit(&mut self, m: &mut Machine<'_, 'e, Self::Job>, e: &'e Expr) -> Result<(), UserError> {
        let span = e.span;
        match &e.kind {
            Kind::Name(n) => self.name(m, n, span),
            Kind::Quoted(n) => {
                if !self.defs.fluents.contains(n) {
                    let n = excerpt(n);
                    return err(
                        span,
                        format!("undeclared fluent \"{n}\": declare it with `fluent \"{n}\";`"),
                    );
                }
                Self::atom(m, n);
                Ok(())
            }
            Kind::Index(n, ix) => {
                let name = self.member(n, ix, span)?;
                Self::atom(m, &name);
                Ok(())
            }
            Kind::Call(n, args) => self.call(m, n, args, span),
            Kind::Big(op, bindings, body) => {
                let mut big = Box::new(BigLoop {
                    op: *op,
                    bindings,
                    body,
                    span,
                    highs: Vec::with_capacity(bindings.len()),
                    base_locals: self.locals.len(),
                    base_values: m.value_count(),
                });
                if let Err(e) = self.fill(&mut big) {
                    self.locals.truncate(big.base_locals);
                    return Err(e);
                }
                m.schedule(SpecJob::Big(big));
                m.schedule_visit(body);
                Ok(())
            }
            // The machine lowers every other kind itself.
            _ => err(span, "internal error: not a spec construct"),
        }
    }

    fn resume(
        &mut self,
        m: &mut Machine<'_, 'e, Self::Job>,
        job: Self::Job,
    ) -> Result<(), UserError> {
        match job {
            SpecJob::Restore {
                locals,
                visible_lets,
            } => {
                self.locals = locals;
                self.visible_lets = visible_lets;
                Ok(())
            }
            SpecJob::Big(big) => self.big_step(m, big),
        }
    }
}

/// Evaluate an integer expression with an explicit stack; `var` gives the value of a name.
/// Operands are evaluated left to right, so the first error met is the leftmost one.
pub(crate) fn eval_int(
    e: &IntExpr,
    var: impl Fn(&str, Span) -> Result<i64, UserError>,
) -> Result<i64, UserError> {
    let mut jobs: Vec<(&IntExpr, bool)> = vec![(e, false)];
    let mut values: Vec<i64> = Vec::new();
    while let Some((x, operands_done)) = jobs.pop() {
        let overflow = || UserError::new(x.span, "integer overflow");
        match (&x.kind, operands_done) {
            (IntKind::Lit(v), _) => values.push(*v),
            (IntKind::Var(n), _) => values.push(var(n, x.span)?),
            (IntKind::Neg(a), false) => {
                jobs.push((x, true));
                jobs.push((a, false));
            }
            (IntKind::Bin(_, a, b), false) => {
                jobs.push((x, true));
                jobs.push((b, false));
                jobs.push((a, false));
            }
            (IntKind::Neg(_), true) => {
                let v = values.pop().ok_or_else(overflow)?;
                values.push(v.checked_neg().ok_or_else(overflow)?);
            }
            (IntKind::Bin(op, ..), true) => {
                let (Some(b), Some(a)) = (values.pop(), values.pop()) else {
                    return Err(overflow());
                };
                if matches!(op, IntOp::Div | IntOp::Rem) && b == 0 {
                    return err(x.span, "division by zero");
                }
                let v = match op {
                    IntOp::Add => a.checked_add(b),
                    IntOp::Sub => a.checked_sub(b),
                    IntOp::Mul => a.checked_mul(b),
                    IntOp::Div => a.checked_div_euclid(b),
                    IntOp::Rem => a.checked_rem_euclid(b),
                };
                values.push(v.ok_or_else(overflow)?);
            }
        }
    }
    values
        .pop()
        .ok_or_else(|| UserError::new(e.span, "empty integer expression"))
}
