//! The syntax tree the grammar builds before lowering into an [`Arena`](super::Arena).
//!
//! Formulas and regular expressions share one expression type, because a regular-expression
//! letter is a whole propositional formula (`<a & b*>c` stars the letter `a & b`) and the parser
//! cannot tell the two apart before it sees a `;`, `+`, `*` or `?`; lowering sorts them out.
//! Parentheses make no node. Left-associative chains (`& | ^ ; +`) are kept as lists, so long
//! flat formulas stay shallow.
//!
//! Invariant: every node's `depth` is at most [`MAX_DEPTH`]; the constructors refuse deeper
//! nodes, so later passes may recurse over the tree without exhausting the stack, and dropping
//! a tree never recurses deeper than that either.

use super::Span;
use super::lexer::{Const, TempOp, UnOp, UserError};

/// The deepest operator nesting accepted (parentheses do not count).
pub const MAX_DEPTH: u32 = 1000;

/// One expression with its source span.
#[derive(Clone, Debug)]
pub(crate) struct Expr {
    pub span: Span,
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
#[derive(Clone, Debug)]
pub(crate) struct Binding {
    pub name: String,
    pub lo: IntExpr,
    pub hi: IntExpr,
    pub span: Span,
}

#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
pub(crate) struct IntExpr {
    pub span: Span,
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

#[derive(Clone, Debug)]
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
    /// A node over `children`, refused when it would be deeper than [`MAX_DEPTH`].
    pub fn new(l: usize, r: usize, kind: Kind) -> Result<Expr, UserError> {
        let span = Span::new(l, r);
        let child_depth = kind.max_child_depth();
        if child_depth >= MAX_DEPTH {
            return Err(too_deep(span));
        }
        Ok(Expr {
            span,
            depth: child_depth + 1,
            kind,
        })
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
            Kind::And(es) | Kind::Or(es) | Kind::Xor(es) | Kind::Seq(es) | Kind::Choice(es) => {
                max(es)
            }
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
    /// An integer node, refused when deeper than [`MAX_DEPTH`].
    pub fn new(l: usize, r: usize, kind: IntKind) -> Result<IntExpr, UserError> {
        let span = Span::new(l, r);
        let child_depth = match &kind {
            IntKind::Lit(_) | IntKind::Var(_) => 0,
            IntKind::Neg(e) => e.depth,
            IntKind::Bin(_, a, b) => a.depth.max(b.depth),
        };
        if child_depth >= MAX_DEPTH {
            return Err(too_deep(span));
        }
        Ok(IntExpr {
            span,
            depth: child_depth + 1,
            kind,
        })
    }
}

/// A statement of a spec document.
#[derive(Clone, Debug)]
pub(crate) enum Stmt {
    Dialect {
        name: String,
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
#[derive(Clone, Debug)]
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
