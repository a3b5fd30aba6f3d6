//! Lowering of syntax trees into an [`Arena`]: formulas and regular expressions.
//!
//! Lowering decides what the grammar could not: whether an expression is a formula or a regular
//! expression (a formula in a regular expression is a letter and must be propositional), and
//! which node plain `X` becomes in the dialect. What a *name* denotes is the business of a
//! [`Scope`]: for a plain formula ([`Plain`]) every name is an atom; a spec document's scope
//! resolves parameters, fluent families, `let` definitions and big operators, which it expands by
//! scheduling more work on the same machine.
//!
//! The [`Machine`] runs on two explicit stacks — jobs to do and values made — so lowering never
//! recurses, whatever the depth of the tree or of the `let` expansions: a formula nested a
//! hundred thousand deep is lowered with the default thread stack. Jobs run in last-in first-out
//! order, so the work a job schedules is finished before any job scheduled earlier runs; a scope
//! relies on this to restore its state after an expansion.
//!
//! Costs and limits: one visit per expanded node. The number of visits is capped at
//! [`EXPANSION_LIMIT`], so a big operator over a huge range, or `let`s that double at each level,
//! return an error instead of running out of memory; the stacks never hold more entries than
//! visits.

use super::ast::{Expr, Kind};
use super::lexer::{Const, TempOp, UnOp, UserError};
use super::{Arena, Dialect, Formula, Node, Regex, RegexNode, Span};

/// The most nodes one formula may expand to (a spec document's `let`s and big operators
/// multiply the nodes written).
pub const EXPANSION_LIMIT: u64 = 10_000_000;

/// A lowered expression: a formula or a regular expression.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Lowered {
    F(Formula),
    R(Regex),
}

/// What names denote, and how the constructs of spec documents expand.
pub(crate) trait Scope<'e> {
    /// The scope's own jobs (state to restore after an expansion, loops to continue).
    type Job;

    /// Lower one of the constructs the machine leaves to the scope (`Name`, `Quoted`, `Index`,
    /// `Call`, `Big`): push its value, or schedule the work that will push it.
    fn visit(&mut self, m: &mut Machine<'_, 'e, Self::Job>, e: &'e Expr) -> Result<(), UserError>;

    /// Run a job the scope scheduled.
    fn resume(
        &mut self,
        m: &mut Machine<'_, 'e, Self::Job>,
        job: Self::Job,
    ) -> Result<(), UserError>;
}

enum Job<'e, J> {
    /// Lower this expression: push one value.
    Visit(&'e Expr),
    /// The children of this expression are lowered (their values on top, in order): combine.
    Build(&'e Expr),
    /// A job of the scope.
    Scope(J),
}

/// The lowering machine: an arena, the dialect, and the two stacks.
pub(crate) struct Machine<'a, 'e, J> {
    /// The arena being built.
    pub arena: &'a mut Arena,
    /// How plain `X` is read.
    pub dialect: Dialect,
    jobs: Vec<Job<'e, J>>,
    values: Vec<Lowered>,
    expanded: u64,
}

fn err<T>(span: Span, message: impl Into<String>) -> Result<T, UserError> {
    Err(UserError::new(span, message))
}

/// Lower `e`, which must be a formula, with names resolved by `scope`.
pub(crate) fn lower_formula<'e, S: Scope<'e>>(
    arena: &mut Arena,
    dialect: Dialect,
    scope: &mut S,
    e: &'e Expr,
) -> Result<Formula, UserError> {
    let mut m = Machine {
        arena,
        dialect,
        jobs: vec![Job::Visit(e)],
        values: Vec::new(),
        expanded: 0,
    };
    while let Some(job) = m.jobs.pop() {
        match job {
            Job::Visit(e) => m.visit(scope, e)?,
            Job::Build(e) => m.build(e)?,
            Job::Scope(j) => scope.resume(&mut m, j)?,
        }
    }
    let value = m.values.pop();
    debug_assert!(m.values.is_empty());
    match value {
        Some(v) => m.formula(v, e.span),
        None => err(e.span, "nothing to lower"),
    }
}

impl<'e, J> Machine<'_, 'e, J> {
    /// Schedule `e` to be lowered (its value is pushed when the job runs).
    pub fn schedule_visit(&mut self, e: &'e Expr) {
        self.jobs.push(Job::Visit(e));
    }

    /// Schedule a job of the scope.
    pub fn schedule(&mut self, job: J) {
        self.jobs.push(Job::Scope(job));
    }

    /// Push a finished value.
    pub fn push(&mut self, v: Lowered) {
        self.values.push(v);
    }

    /// How many values are on the stack (to take the ones pushed since, with [`Self::take_from`]).
    pub fn value_count(&self) -> usize {
        self.values.len()
    }

    /// The values pushed since the stack held `base` of them, in order.
    pub fn take_from(&mut self, base: usize) -> Vec<Lowered> {
        self.values.split_off(base.min(self.values.len()))
    }

    /// The top value. Every Build job runs after the visits of its children, each of which
    /// pushed one value, so the stack is never short; if it were, that is an error, not a panic.
    fn pop(&mut self, span: Span) -> Result<Lowered, UserError> {
        match self.values.pop() {
            Some(v) => Ok(v),
            None => err(span, "internal error: an operand is missing"),
        }
    }

    /// `v` as a formula; a regular expression standing at `span` is an error.
    pub fn formula(&mut self, v: Lowered, span: Span) -> Result<Formula, UserError> {
        match v {
            Lowered::F(f) => Ok(f),
            Lowered::R(_) => err(
                span,
                "a regular expression stands where a formula is expected; \
                 use it inside `<…>φ` or `[…]φ`",
            ),
        }
    }

    /// `v` as a regular expression; a formula standing at `span` becomes a letter.
    pub fn regex(&mut self, v: Lowered, span: Span) -> Result<Regex, UserError> {
        match v {
            Lowered::R(r) => Ok(r),
            Lowered::F(f) => self.letter(f, span),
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

    fn visit<S: Scope<'e, Job = J>>(
        &mut self,
        scope: &mut S,
        e: &'e Expr,
    ) -> Result<(), UserError> {
        self.expanded += 1;
        if self.expanded > EXPANSION_LIMIT {
            return err(
                e.span,
                format!("the formula expands to more than {EXPANSION_LIMIT} nodes"),
            );
        }
        match &e.kind {
            Kind::Const(c) => {
                let f = self.arena.intern(match c {
                    Const::True => Node::True,
                    Const::False => Node::False,
                    Const::Tt => Node::Tt,
                    Const::Ff => Node::Ff,
                    Const::Last => Node::Last,
                    Const::End => Node::End,
                    Const::Start => Node::Start,
                });
                self.values.push(Lowered::F(f));
            }
            Kind::Name(_) | Kind::Quoted(_) | Kind::Index(..) | Kind::Call(..) | Kind::Big(..) => {
                scope.visit(self, e)?
            }
            Kind::Unary(_, x) | Kind::Star(x) | Kind::Test(x) => {
                self.jobs.push(Job::Build(e));
                self.jobs.push(Job::Visit(x));
            }
            Kind::And(xs)
            | Kind::Or(xs)
            | Kind::Xor(xs)
            | Kind::AllEqual(xs)
            | Kind::Seq(xs)
            | Kind::Choice(xs) => {
                self.jobs.push(Job::Build(e));
                self.jobs.extend(xs.iter().rev().map(Job::Visit));
            }
            Kind::Implies(a, b)
            | Kind::Equiv(a, b)
            | Kind::Temporal(_, a, b)
            | Kind::Diamond(a, b)
            | Kind::BoxModal(a, b) => {
                self.jobs.push(Job::Build(e));
                self.jobs.push(Job::Visit(b));
                self.jobs.push(Job::Visit(a));
            }
        }
        Ok(())
    }

    /// The formulas of the last `xs.len()` values, in order.
    fn formulas(&mut self, xs: &[Expr]) -> Result<Vec<Formula>, UserError> {
        let base = self.values.len().saturating_sub(xs.len());
        let values = self.values.split_off(base);
        values
            .into_iter()
            .zip(xs)
            .map(|(v, x)| self.formula(v, x.span))
            .collect()
    }

    fn build(&mut self, e: &'e Expr) -> Result<(), UserError> {
        let value = match &e.kind {
            Kind::Unary(op, x) => {
                let v = self.pop(e.span)?;
                let f = self.formula(v, x.span)?;
                Lowered::F(self.arena.intern(match op {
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
                Lowered::F(self.arena.and(fs))
            }
            Kind::Or(xs) => {
                let fs = self.formulas(xs)?;
                Lowered::F(self.arena.or(fs))
            }
            Kind::Xor(xs) => {
                let fs = self.formulas(xs)?;
                let mut acc = fs[0];
                for &f in &fs[1..] {
                    acc = self.arena.xor(acc, f);
                }
                Lowered::F(acc)
            }
            // All equal: each operand equivalent to the next.
            Kind::AllEqual(xs) => {
                let fs = self.formulas(xs)?;
                let pairs: Vec<Formula> = fs
                    .windows(2)
                    .map(|w| self.arena.equiv(w[0], w[1]))
                    .collect();
                Lowered::F(self.arena.and(pairs))
            }
            Kind::Implies(a, b)
            | Kind::Equiv(a, b)
            | Kind::Temporal(_, a, b)
            | Kind::Diamond(a, b)
            | Kind::BoxModal(a, b) => {
                let vb = self.pop(e.span)?;
                let va = self.pop(e.span)?;
                Lowered::F(match &e.kind {
                    Kind::Diamond(..) => {
                        let r = self.regex(va, a.span)?;
                        let fb = self.formula(vb, b.span)?;
                        self.arena.diamond(r, fb)
                    }
                    Kind::BoxModal(..) => {
                        let r = self.regex(va, a.span)?;
                        let fb = self.formula(vb, b.span)?;
                        self.arena.box_(r, fb)
                    }
                    kind => {
                        let fa = self.formula(va, a.span)?;
                        let fb = self.formula(vb, b.span)?;
                        self.arena.intern(match kind {
                            Kind::Implies(..) => Node::Implies(fa, fb),
                            Kind::Equiv(..) => Node::Equiv(fa, fb),
                            Kind::Temporal(TempOp::Until, ..) => Node::Until(fa, fb),
                            Kind::Temporal(TempOp::Release, ..) => Node::Release(fa, fb),
                            Kind::Temporal(TempOp::WeakUntil, ..) => Node::WeakUntil(fa, fb),
                            Kind::Temporal(TempOp::StrongRelease, ..) => {
                                Node::StrongRelease(fa, fb)
                            }
                            _ => Node::Since(fa, fb),
                        })
                    }
                })
            }
            // `; +` group to the left: `a ; b ; c` is `(a ; b) ; c`.
            Kind::Seq(xs) | Kind::Choice(xs) => {
                let base = self.values.len().saturating_sub(xs.len());
                let values = self.values.split_off(base);
                let mut acc: Option<Regex> = None;
                for (v, x) in values.into_iter().zip(xs) {
                    let r = self.regex(v, x.span)?;
                    acc = Some(match acc {
                        None => r,
                        Some(l) if matches!(e.kind, Kind::Seq(_)) => {
                            self.arena.intern_regex(RegexNode::Seq(l, r))
                        }
                        Some(l) => self.arena.intern_regex(RegexNode::Choice(l, r)),
                    });
                }
                match acc {
                    Some(r) => Lowered::R(r),
                    None => return err(e.span, "empty regular expression"),
                }
            }
            Kind::Star(x) => {
                let v = self.pop(e.span)?;
                let r = self.regex(v, x.span)?;
                Lowered::R(self.arena.intern_regex(RegexNode::Star(r)))
            }
            Kind::Test(x) => {
                let v = self.pop(e.span)?;
                let f = self.formula(v, x.span)?;
                Lowered::R(self.arena.intern_regex(RegexNode::Test(f)))
            }
            // Leaves and the scope's constructs push their value when visited.
            Kind::Const(_)
            | Kind::Name(_)
            | Kind::Quoted(_)
            | Kind::Index(..)
            | Kind::Call(..)
            | Kind::Big(..) => return Ok(()),
        };
        self.values.push(value);
        Ok(())
    }
}

/// The scope of a plain formula: every name is an atom; spec constructs are errors.
pub(crate) struct Plain;

impl<'e> Scope<'e> for Plain {
    type Job = std::convert::Infallible;

    fn visit(&mut self, m: &mut Machine<'_, 'e, Self::Job>, e: &'e Expr) -> Result<(), UserError> {
        let what = match &e.kind {
            Kind::Name(n) | Kind::Quoted(n) => {
                let f = m.arena.atom_formula(n);
                m.push(Lowered::F(f));
                return Ok(());
            }
            Kind::Index(..) => "indexed fluents",
            Kind::Call(..) => "`let` calls",
            _ => "big operators",
        };
        err(e.span, format!("{what} are only allowed in spec documents"))
    }

    fn resume(
        &mut self,
        _m: &mut Machine<'_, 'e, Self::Job>,
        job: Self::Job,
    ) -> Result<(), UserError> {
        match job {}
    }
}
