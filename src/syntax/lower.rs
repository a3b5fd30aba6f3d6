//! Lowering of syntax trees into an [`Arena`]: formulas, regular expressions and, for spec
//! documents, the expansion of parameters, fluent families, `let` definitions and big operators.
//!
//! Lowering decides what the grammar could not: whether an expression is a formula or a regular
//! expression (a formula in a regular expression is a letter and must be propositional), what a
//! name denotes in a spec document, and which node plain `X` becomes in the dialect.
//!
//! Costs and limits: one visit per expanded node. Recursion follows the tree, which the grammar
//! keeps within [`MAX_DEPTH`]; `let` expansion nests inside that same budget, so the stack stays
//! bounded on any input. The total number of expanded nodes is capped at [`EXPANSION_LIMIT`], so
//! a big operator over a huge range returns an error instead of running out of memory.

use rustc_hash::{FxHashMap, FxHashSet};

use super::ast::{BigOp, Binding, Expr, IntExpr, IntKind, IntOp, Kind, MAX_DEPTH};
use super::lexer::{Const, TempOp, UnOp, UserError};
use super::{Arena, Dialect, Formula, Node, Regex, RegexNode, Span};

/// The most nodes one formula may expand to in a spec document.
pub const EXPANSION_LIMIT: u64 = 10_000_000;

/// A value bound to a name inside an expansion: an integer, or a fluent family passed to a `let`.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    Int(i64),
    Family(String),
}

/// A `let` definition of a spec document.
#[derive(Clone, Debug)]
pub(crate) struct LetDef {
    pub params: Vec<String>,
    pub body: Expr,
}

/// What a spec document has declared so far.
#[derive(Clone, Debug, Default)]
pub(crate) struct Definitions {
    pub params: FxHashMap<String, i64>,
    /// Family name → inclusive index ranges (empty for a plain fluent).
    pub families: FxHashMap<String, Vec<(i64, i64)>>,
    /// Every declared fluent name (family members included).
    pub fluents: FxHashSet<String>,
    pub lets: Vec<LetDef>,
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

enum Lowered {
    F(Formula),
    R(Regex),
}

/// One lowering run: formulas of one text into one arena.
pub(crate) struct Lowerer<'a> {
    arena: &'a mut Arena,
    dialect: Dialect,
    defs: Option<&'a Definitions>,
    locals: Vec<(String, Value)>,
    visible_lets: usize,
    depth: u32,
    expanded: u64,
}

fn err<T>(span: Span, message: impl Into<String>) -> Result<T, UserError> {
    Err(UserError::new(span, message))
}

impl<'a> Lowerer<'a> {
    /// A lowerer for plain formulas (no spec constructs).
    pub fn new(arena: &'a mut Arena, dialect: Dialect) -> Self {
        Lowerer {
            arena,
            dialect,
            defs: None,
            locals: Vec::new(),
            visible_lets: 0,
            depth: 0,
            expanded: 0,
        }
    }

    /// A lowerer for a spec document's formulas, seeing `defs` (all its `let`s included).
    pub fn with_definitions(arena: &'a mut Arena, dialect: Dialect, defs: &'a Definitions) -> Self {
        let mut lowerer = Lowerer::new(arena, dialect);
        lowerer.visible_lets = defs.lets.len();
        lowerer.defs = Some(defs);
        lowerer
    }

    /// Lower `e`, which must be a formula.
    pub fn formula(&mut self, e: &Expr) -> Result<Formula, UserError> {
        match self.lower(e)? {
            Lowered::F(f) => Ok(f),
            Lowered::R(_) => err(
                e.span,
                "a regular expression stands where a formula is expected; \
                 use it inside `<…>φ` or `[…]φ`",
            ),
        }
    }

    fn regex(&mut self, e: &Expr) -> Result<Regex, UserError> {
        match self.lower(e)? {
            Lowered::R(r) => Ok(r),
            Lowered::F(f) => self.letter(f, e.span),
        }
    }

    fn letter(&mut self, f: Formula, span: Span) -> Result<Regex, UserError> {
        if !self.arena.is_propositional(f) {
            return err(
                span,
                "a letter of a regular expression must be propositional (atoms, true, false and \
                 Boolean connectives; not tt, ff, last, end or temporal operators); \
                 write a test `φ?` to check another formula",
            );
        }
        Ok(self.arena.intern_regex(RegexNode::Letter(f)))
    }

    fn lower(&mut self, e: &Expr) -> Result<Lowered, UserError> {
        if self.depth >= MAX_DEPTH {
            return err(
                e.span,
                format!("expansion nested deeper than {MAX_DEPTH} operators"),
            );
        }
        self.expanded += 1;
        if self.expanded > EXPANSION_LIMIT {
            return err(
                e.span,
                format!("the formula expands to more than {EXPANSION_LIMIT} nodes"),
            );
        }
        self.depth += 1;
        let out = self.lower_node(e);
        self.depth -= 1;
        out
    }

    fn lower_node(&mut self, e: &Expr) -> Result<Lowered, UserError> {
        use Lowered::F;
        let span = e.span;
        Ok(match &e.kind {
            Kind::Const(c) => F(self.arena.intern(match c {
                Const::True => Node::True,
                Const::False => Node::False,
                Const::Tt => Node::Tt,
                Const::Ff => Node::Ff,
                Const::Last => Node::Last,
                Const::End => Node::End,
                Const::Start => Node::Start,
            })),
            Kind::Name(n) => return self.name(n, span),
            Kind::Quoted(n) => F(self.quoted(n, span)?),
            Kind::Unary(op, x) => {
                let f = self.formula(x)?;
                F(self.arena.intern(match op {
                    UnOp::Not => Node::Not(f),
                    UnOp::X if self.dialect.x_is_strong() => Node::Next(f),
                    UnOp::X | UnOp::WeakX => Node::WeakNext(f),
                    UnOp::StrongX => Node::Next(f),
                    UnOp::F => Node::Eventually(f),
                    UnOp::G => Node::Always(f),
                    UnOp::Y => Node::Yesterday(f),
                    UnOp::WeakY => Node::WeakYesterday(f),
                    UnOp::O => Node::Once(f),
                    UnOp::H => Node::Historically(f),
                }))
            }
            Kind::And(xs) => {
                let fs = self.formulas(xs)?;
                F(self.arena.and(fs))
            }
            Kind::Or(xs) => {
                let fs = self.formulas(xs)?;
                F(self.arena.or(fs))
            }
            Kind::Xor(xs) => {
                let fs = self.formulas(xs)?;
                let mut acc = fs[0];
                for &f in &fs[1..] {
                    acc = self.arena.xor(acc, f);
                }
                F(acc)
            }
            Kind::Implies(a, b) => {
                let (a, b) = (self.formula(a)?, self.formula(b)?);
                F(self.arena.implies(a, b))
            }
            Kind::Equiv(a, b) => {
                let (a, b) = (self.formula(a)?, self.formula(b)?);
                F(self.arena.equiv(a, b))
            }
            Kind::Temporal(op, a, b) => {
                let (a, b) = (self.formula(a)?, self.formula(b)?);
                F(self.arena.intern(match op {
                    TempOp::Until => Node::Until(a, b),
                    TempOp::Release => Node::Release(a, b),
                    TempOp::WeakUntil => Node::WeakUntil(a, b),
                    TempOp::StrongRelease => Node::StrongRelease(a, b),
                    TempOp::Since => Node::Since(a, b),
                }))
            }
            Kind::Diamond(r, f) => {
                let (r, f) = (self.regex(r)?, self.formula(f)?);
                F(self.arena.diamond(r, f))
            }
            Kind::BoxModal(r, f) => {
                let (r, f) = (self.regex(r)?, self.formula(f)?);
                F(self.arena.box_(r, f))
            }
            Kind::Seq(xs) => Lowered::R(self.regex_fold(xs, RegexNode::Seq)?),
            Kind::Choice(xs) => Lowered::R(self.regex_fold(xs, RegexNode::Choice)?),
            Kind::Star(x) => {
                let r = self.regex(x)?;
                Lowered::R(self.arena.intern_regex(RegexNode::Star(r)))
            }
            Kind::Test(x) => {
                let f = self.formula(x)?;
                Lowered::R(self.arena.intern_regex(RegexNode::Test(f)))
            }
            Kind::Index(n, ix) => F(self.member(n, ix, span)?),
            Kind::Call(n, args) => return self.call(n, args, span),
            Kind::Big(op, bs, body) => return self.big(*op, bs, body, span),
        })
    }

    fn formulas(&mut self, xs: &[Expr]) -> Result<Vec<Formula>, UserError> {
        xs.iter().map(|x| self.formula(x)).collect()
    }

    /// `; +` group to the left: `a ; b ; c` is `(a ; b) ; c`.
    fn regex_fold(
        &mut self,
        xs: &[Expr],
        make: fn(Regex, Regex) -> RegexNode,
    ) -> Result<Regex, UserError> {
        let mut acc = self.regex(&xs[0])?;
        for x in &xs[1..] {
            let r = self.regex(x)?;
            acc = self.arena.intern_regex(make(acc, r));
        }
        Ok(acc)
    }

    fn spec_only(&self, span: Span, what: &str) -> Result<&'a Definitions, UserError> {
        self.defs.ok_or_else(|| {
            UserError::new(span, format!("{what} are only allowed in spec documents"))
        })
    }

    fn local(&self, name: &str) -> Option<&Value> {
        self.locals
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v)
    }

    fn visible_let(&self, defs: &'a Definitions, name: &str) -> Option<&'a LetDef> {
        defs.let_index
            .get(name)
            .filter(|&&i| i < self.visible_lets)
            .map(|&i| &defs.lets[i])
    }

    fn name(&mut self, n: &str, span: Span) -> Result<Lowered, UserError> {
        let Some(defs) = self.defs else {
            return Ok(Lowered::F(self.arena.atom_formula(n)));
        };
        match self.local(n) {
            Some(Value::Int(_)) => {
                return err(
                    span,
                    format!("`{n}` is an integer (an index or a `let` parameter), not a formula"),
                );
            }
            Some(Value::Family(fam)) => {
                let fam = fam.clone();
                return Ok(Lowered::F(self.member_of(&fam, &[], span)?));
            }
            None => {}
        }
        if let Some(def) = self.visible_let(defs, n) {
            return self.expand(n, def, Vec::new(), span);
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
            return Ok(Lowered::F(self.arena.atom_formula(n)));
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
        err(
            span,
            format!(
                "undeclared fluent `{n}`: declare it with `fluent {n};` or define it with `let`"
            ),
        )
    }

    fn quoted(&mut self, n: &str, span: Span) -> Result<Formula, UserError> {
        match self.defs {
            Some(defs) if !defs.fluents.contains(n) => err(
                span,
                format!("undeclared fluent \"{n}\": declare it with `fluent \"{n}\";`"),
            ),
            _ => Ok(self.arena.atom_formula(n)),
        }
    }

    fn member(&mut self, n: &str, ix: &[IntExpr], span: Span) -> Result<Formula, UserError> {
        self.spec_only(span, "indexed fluents")?;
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

    fn member_of(&mut self, fam: &str, values: &[i64], span: Span) -> Result<Formula, UserError> {
        let defs = self.spec_only(span, "fluent families")?;
        let Some(dims) = defs.families.get(fam) else {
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
        Ok(self.arena.atom_formula(&member_name(fam, values)))
    }

    fn call(&mut self, n: &str, args: &[IntExpr], span: Span) -> Result<Lowered, UserError> {
        let defs = self.spec_only(span, "`let` calls")?;
        let Some(def) = self.visible_let(defs, n) else {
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
            values.push(self.argument(defs, a)?);
        }
        self.expand(n, def, values, span)
    }

    /// A bare name that denotes a fluent family is passed as the family; anything else is an
    /// integer expression.
    fn argument(&mut self, defs: &Definitions, a: &IntExpr) -> Result<Value, UserError> {
        if let IntKind::Var(v) = &a.kind {
            match self.local(v) {
                Some(Value::Family(f)) => return Ok(Value::Family(f.clone())),
                Some(Value::Int(i)) => return Ok(Value::Int(*i)),
                None if defs.families.contains_key(v) && !defs.params.contains_key(v) => {
                    return Ok(Value::Family(v.clone()));
                }
                None => {}
            }
        }
        self.int(a).map(Value::Int)
    }

    fn expand(
        &mut self,
        n: &str,
        def: &'a LetDef,
        values: Vec<Value>,
        span: Span,
    ) -> Result<Lowered, UserError> {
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
        let defs = self.spec_only(span, "`let` definitions")?;
        let index = defs.let_index.get(n).copied().unwrap_or(0);
        let saved_locals = std::mem::replace(
            &mut self.locals,
            def.params.iter().cloned().zip(values).collect(),
        );
        let saved_visible = std::mem::replace(&mut self.visible_lets, index);
        let out = self.lower(&def.body);
        self.locals = saved_locals;
        self.visible_lets = saved_visible;
        out
    }

    fn big(
        &mut self,
        op: BigOp,
        bs: &[Binding],
        body: &Expr,
        span: Span,
    ) -> Result<Lowered, UserError> {
        self.spec_only(span, "big operators")?;
        let base = self.locals.len();
        let mut parts = Vec::new();
        let out = self.big_loop(bs, body, &mut parts);
        self.locals.truncate(base);
        out?;
        let any_regex = parts.iter().any(|p| matches!(p, Lowered::R(_)));
        match op {
            BigOp::Or if any_regex => {
                let mut acc: Option<Regex> = None;
                for p in parts {
                    let r = match p {
                        Lowered::R(r) => r,
                        Lowered::F(f) => self.letter(f, body.span)?,
                    };
                    acc = Some(match acc {
                        None => r,
                        Some(a) => self.arena.intern_regex(RegexNode::Choice(a, r)),
                    });
                }
                match acc {
                    Some(r) => Ok(Lowered::R(r)),
                    None => err(span, "empty big operator"),
                }
            }
            _ if any_regex => err(
                body.span,
                "`&&[…]` joins formulas, not regular expressions (`||[…]` over regular \
                 expressions is their choice `+`)",
            ),
            BigOp::Or => {
                let fs = parts.into_iter().filter_map(as_formula);
                Ok(Lowered::F(self.arena.or(fs.collect::<Vec<_>>())))
            }
            BigOp::And => {
                let fs = parts.into_iter().filter_map(as_formula);
                Ok(Lowered::F(self.arena.and(fs.collect::<Vec<_>>())))
            }
        }
    }

    /// Every combination of the bindings, the later ones inside the earlier ones (which they
    /// may use in their bounds), as an odometer so that many bindings cannot deepen the stack.
    fn big_loop(
        &mut self,
        bs: &[Binding],
        body: &Expr,
        parts: &mut Vec<Lowered>,
    ) -> Result<(), UserError> {
        let mut highs: Vec<i64> = Vec::with_capacity(bs.len());
        loop {
            while highs.len() < bs.len() {
                let b = &bs[highs.len()];
                let (lo, hi) = self.range(&b.lo, &b.hi, b.span)?;
                self.locals.push((b.name.clone(), Value::Int(lo)));
                highs.push(hi);
            }
            parts.push(self.lower(body)?);
            loop {
                let Some(&hi) = highs.last() else {
                    return Ok(());
                };
                match self.locals.last_mut() {
                    Some((_, Value::Int(v))) if *v < hi => {
                        *v += 1;
                        break;
                    }
                    _ => {
                        self.locals.pop();
                        highs.pop();
                    }
                }
            }
        }
    }

    /// The inclusive range `lo..hi`, which must not be empty.
    pub fn range(
        &mut self,
        lo: &IntExpr,
        hi: &IntExpr,
        span: Span,
    ) -> Result<(i64, i64), UserError> {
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
    pub fn int(&mut self, e: &IntExpr) -> Result<i64, UserError> {
        let overflow = || UserError::new(e.span, "integer overflow");
        match &e.kind {
            IntKind::Lit(v) => Ok(*v),
            IntKind::Var(n) => match self.local(n) {
                Some(Value::Int(v)) => Ok(*v),
                Some(Value::Family(_)) => {
                    err(e.span, format!("`{n}` is a fluent family, not an integer"))
                }
                None => match self.defs.and_then(|d| d.params.get(n)) {
                    Some(v) => Ok(*v),
                    None => err(
                        e.span,
                        format!(
                            "unknown parameter `{n}` (not a declared parameter, index or `let` parameter)"
                        ),
                    ),
                },
            },
            IntKind::Neg(x) => self.int(x)?.checked_neg().ok_or_else(overflow),
            IntKind::Bin(op, a, b) => {
                let (a, b) = (self.int(a)?, self.int(b)?);
                if matches!(op, IntOp::Div | IntOp::Rem) && b == 0 {
                    return err(e.span, "division by zero");
                }
                match op {
                    IntOp::Add => a.checked_add(b),
                    IntOp::Sub => a.checked_sub(b),
                    IntOp::Mul => a.checked_mul(b),
                    IntOp::Div => a.checked_div_euclid(b),
                    IntOp::Rem => a.checked_rem_euclid(b),
                }
                .ok_or_else(overflow)
            }
        }
    }
}

fn as_formula(l: Lowered) -> Option<Formula> {
    match l {
        Lowered::F(f) => Some(f),
        Lowered::R(_) => None,
    }
}
