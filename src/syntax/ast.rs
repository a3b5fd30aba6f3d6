//! The syntax tree the grammar builds before lowering into an [`Arena`](super::Arena).
//!
//! Formulas and regular expressions share one expression type, because a regular-expression
//! letter is a whole propositional formula (`<a & b*>c` stars the letter `a & b`) and the parser
//! cannot tell the two apart before it sees a `;`, `+`, `*` or `?`; lowering sorts them out.
//! Parentheses make no node. Left-associative chains (`& | ^ ; +`) are kept as lists, so long
//! flat formulas stay shallow.
//!
//! Every node records its `depth`, and the constructors refuse nodes deeper than [`MAX_DEPTH`],
//! a limit far above any formula written by hand or generated (it bounds memory, not the stack).
//! Nothing walks a tree by recursion: lowering uses an explicit stack, and dropping a tree takes
//! it apart with one ([`Drop`] is written out for [`Expr`] and [`IntExpr`]), so a formula nested
//! a hundred thousand deep is read with the default thread stack. For the same reason the trees
//! are neither `Clone` nor `Debug` (both would recurse).

use super::Span;
use super::lexer::{Const, TempOp, UnOp, UserError};

/// The deepest operator nesting accepted (parentheses do not count). Deeper text is refused with
/// a located error; nesting up to this depth costs memory linear in the text and no stack.
pub const MAX_DEPTH: u32 = 1_000_000;

/// One expression with its source span.
pub(crate) struct Expr {
    pub span: Span,
    /// Operators on the longest path down to a leaf, this node included (0 for a leaf).
    pub depth: u32,
    pub kind: Kind,
}

/// Big operators of spec documents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BigOp {
    And,
    Or,
}

/// `name in lo..hi`.
pub(crate) struct Binding {
    pub name: String,
    pub lo: IntExpr,
    pub hi: IntExpr,
    pub span: Span,
}

pub(crate) enum Kind {
    Const(Const),
    /// An unquoted lowercase name: an atom, or in a spec a `let` name or a fluent.
    Name(String),
    /// A quoted atom.
    Quoted(String),
    Unary(UnOp, Box<Expr>),
    And(Vec<Expr>),
    Or(Vec<Expr>),
    Xor(Vec<Expr>),
    Implies(Box<Expr>, Box<Expr>),
    Equiv(Box<Expr>, Box<Expr>),
    /// `a <-> b <-> …` read as "all equal" (the `ltlf2dfa` dialect).
    AllEqual(Vec<Expr>),
    Temporal(TempOp, Box<Expr>, Box<Expr>),
    Diamond(Box<Expr>, Box<Expr>),
    BoxModal(Box<Expr>, Box<Expr>),
    Seq(Vec<Expr>),
    Choice(Vec<Expr>),
    Star(Box<Expr>),
    Test(Box<Expr>),
    /// `family[i][j]` (spec documents).
    Index(String, Vec<IntExpr>),
    /// `name(args)` (spec documents).
    Call(String, Vec<IntExpr>),
    /// `&&[bindings] body` / `||[bindings] body` (spec documents).
    Big(BigOp, Vec<Binding>, Box<Expr>),
}

/// Integer expressions of spec documents (indices, ranges, parameter defaults).
pub(crate) struct IntExpr {
    pub span: Span,
    /// Operators on the longest path down to a leaf (0 for a literal or a name).
    pub depth: u32,
    pub kind: IntKind,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum IntOp {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
}

pub(crate) enum IntKind {
    Lit(i64),
    Var(String),
    Neg(Box<IntExpr>),
    Bin(IntOp, Box<IntExpr>, Box<IntExpr>),
}

fn too_deep(span: Span) -> UserError {
    UserError::new(
        span,
        format!(
            "formula nested deeper than {MAX_DEPTH} operators; split it with `let` or simplify it"
        ),
    )
}

impl Expr {
    /// A node over `children`, refused when it would nest more than [`MAX_DEPTH`] operators.
    pub fn new(l: usize, r: usize, kind: Kind) -> Result<Expr, UserError> {
        let span = Span::new(l, r);
        let depth = match kind {
            Kind::Const(_) | Kind::Name(_) | Kind::Quoted(_) => 0,
            _ => kind.max_child_depth() + 1,
        };
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        Ok(Expr { span, depth, kind })
    }

    /// Append `e` to this list node (`&`, `|`, …), which then ends at `end`.
    pub fn extend(&mut self, end: usize, e: Expr) -> Result<(), UserError> {
        let depth = self.depth.max(e.depth + 1);
        if depth > MAX_DEPTH {
            return Err(too_deep(Span::new(self.span.start, end)));
        }
        if let Kind::And(xs)
        | Kind::Or(xs)
        | Kind::Xor(xs)
        | Kind::AllEqual(xs)
        | Kind::Seq(xs)
        | Kind::Choice(xs) = &mut self.kind
        {
            xs.push(e);
        }
        self.depth = depth;
        self.span.end = end;
        Ok(())
    }

    /// A list node (`&`, `|`, …) from its first element and the rest.
    pub fn list(
        l: usize,
        r: usize,
        first: Expr,
        mut rest: Vec<Expr>,
        make: fn(Vec<Expr>) -> Kind,
    ) -> Result<Expr, UserError> {
        rest.insert(0, first);
        Expr::new(l, r, make(rest))
    }
}

impl Kind {
    fn max_child_depth(&self) -> u32 {
        let max = |es: &[Expr]| es.iter().map(|e| e.depth).max().unwrap_or(0);
        let ints = |is: &[IntExpr]| is.iter().map(|e| e.depth).max().unwrap_or(0);
        match self {
            Kind::Const(_) | Kind::Name(_) | Kind::Quoted(_) => 0,
            Kind::Unary(_, e) | Kind::Star(e) | Kind::Test(e) => e.depth,
            Kind::And(es)
            | Kind::Or(es)
            | Kind::Xor(es)
            | Kind::AllEqual(es)
            | Kind::Seq(es)
            | Kind::Choice(es) => max(es),
            Kind::Implies(a, b)
            | Kind::Equiv(a, b)
            | Kind::Temporal(_, a, b)
            | Kind::Diamond(a, b)
            | Kind::BoxModal(a, b) => a.depth.max(b.depth),
            Kind::Index(_, is) | Kind::Call(_, is) => ints(is),
            Kind::Big(_, bs, e) => bs
                .iter()
                .map(|b| b.lo.depth.max(b.hi.depth))
                .max()
                .unwrap_or(0)
                .max(e.depth),
        }
    }
}

impl IntExpr {
    /// An integer node, refused when it would nest more than [`MAX_DEPTH`] operators.
    pub fn new(l: usize, r: usize, kind: IntKind) -> Result<IntExpr, UserError> {
        let span = Span::new(l, r);
        let depth = match &kind {
            IntKind::Lit(_) | IntKind::Var(_) => 0,
            IntKind::Neg(e) => e.depth + 1,
            IntKind::Bin(_, a, b) => a.depth.max(b.depth) + 1,
        };
        if depth > MAX_DEPTH {
            return Err(too_deep(span));
        }
        Ok(IntExpr { span, depth, kind })
    }
}

impl Drop for Expr {
    /// Takes the tree apart with an explicit stack: the derived drop would recurse once per
    /// level of nesting.
    fn drop(&mut self) {
        let mut stack = Vec::new();
        self.kind.take_children(&mut stack);
        while let Some(mut e) = stack.pop() {
            e.kind.take_children(&mut stack);
        }
    }
}

impl Kind {
    /// Move the sub-expressions out (into `out`), leaving a leaf behind.
    fn take_children(&mut self, out: &mut Vec<Expr>) {
        if matches!(self, Kind::Const(_) | Kind::Name(_) | Kind::Quoted(_)) {
            return;
        }
        match std::mem::replace(self, Kind::Const(Const::True)) {
            Kind::Unary(_, x) | Kind::Star(x) | Kind::Test(x) => out.push(*x),
            Kind::And(xs)
            | Kind::Or(xs)
            | Kind::Xor(xs)
            | Kind::AllEqual(xs)
            | Kind::Seq(xs)
            | Kind::Choice(xs) => out.extend(xs),
            Kind::Implies(a, b)
            | Kind::Equiv(a, b)
            | Kind::Temporal(_, a, b)
            | Kind::Diamond(a, b)
            | Kind::BoxModal(a, b) => {
                out.push(*a);
                out.push(*b);
            }
            Kind::Big(_, _, body) => out.push(*body),
            // Integer expressions drop themselves without recursion.
            Kind::Index(..) | Kind::Call(..) | Kind::Const(_) | Kind::Name(_) | Kind::Quoted(_) => {
            }
        }
    }
}

impl Drop for IntExpr {
    fn drop(&mut self) {
        let mut stack = Vec::new();
        self.kind.take_children(&mut stack);
        while let Some(mut e) = stack.pop() {
            e.kind.take_children(&mut stack);
        }
    }
}

impl IntKind {
    fn take_children(&mut self, out: &mut Vec<IntExpr>) {
        if matches!(self, IntKind::Lit(_) | IntKind::Var(_)) {
            return;
        }
        match std::mem::replace(self, IntKind::Lit(0)) {
            IntKind::Neg(x) => out.push(*x),
            IntKind::Bin(_, a, b) => {
                out.push(*a);
                out.push(*b);
            }
            IntKind::Lit(_) | IntKind::Var(_) => {}
        }
    }
}

/// A statement of a spec document.
pub(crate) enum Stmt {
    Dialect {
        span: Span,
    },
    Param {
        name: String,
        value: IntExpr,
        span: Span,
    },
    Fluent(Vec<FamilyDecl>),
    Let {
        name: String,
        params: Vec<(String, Span)>,
        body: Expr,
        span: Span,
    },
    Formula {
        name: String,
        reward: f64,
        body: Expr,
        span: Span,
    },
}

/// `name[lo..hi]…` in a `fluent` statement.
pub(crate) struct FamilyDecl {
    pub name: String,
    pub quoted: bool,
    pub dims: Vec<(IntExpr, IntExpr)>,
    pub span: Span,
}

/// The error type of the grammar's fallible actions.
pub(crate) type GrammarError = lalrpop_util::ParseError<usize, super::lexer::Tok, UserError>;

/// Wrap a constructor's error for the grammar.
pub(crate) fn user(error: UserError) -> GrammarError {
    lalrpop_util::ParseError::User { error }
}

/// flloat's prefix test `?φ`, read in the `ltlf2dfa` dialect only.
pub(crate) fn prefix_test(
    dialect: super::Dialect,
    l: usize,
    r: usize,
    e: Expr,
) -> Result<Expr, GrammarError> {
    if dialect != super::Dialect::Ltlf2dfa {
        return Err(user(UserError::new(
            Span::new(l, l + 1),
            "a test is written after its formula, `φ?` (the prefix test `?φ` is flloat's: \
             read it with the ltlf2dfa dialect)",
        )));
    }
    Expr::new(l, r, Kind::Test(Box::new(e))).map_err(user)
}

/// A binary integer node for the grammar.
pub(crate) fn int_bin(
    l: usize,
    r: usize,
    op: IntOp,
    a: IntExpr,
    b: IntExpr,
) -> Result<IntExpr, GrammarError> {
    IntExpr::new(l, r, IntKind::Bin(op, Box::new(a), Box::new(b))).map_err(user)
}
