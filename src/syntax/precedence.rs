//! How chains of binary operators group, dialect by dialect.
//!
//! The grammar reads `a OP b OP c …` as a flat chain of operands and operators, the same in every
//! dialect; [`resolve`] then groups the chain by the dialect's table
//! ([`Dialect::binding`]): each operator has a level (a higher level binds tighter) and each
//! level a grouping — to the left, to the right, or (LTLf2DFA's and flloat's `<->`) one n-ary
//! "all equal" node. `&`, `|` and `^` chains become one n-ary node each, so a long flat
//! conjunction stays one level deep.
//!
//! The resolution is operator-precedence parsing with two explicit stacks (operands and pending
//! operators): linear in the chain, no recursion, so a chain of a million operators is as cheap
//! as a short one.

use super::Dialect;
use super::Span;
use super::ast::{Expr, GrammarError, Kind, user};
use super::lexer::{TempOp, UserError};

/// A binary operator of formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BinOp {
    Equiv,
    Implies,
    Xor,
    Or,
    And,
    Temporal(TempOp),
}

/// How a chain of operators of one level groups.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Assoc {
    /// `a op b op c` is `(a op b) op c` (n-ary for `&`, `|`, `^`, which are associative or,
    /// for `^`, folded to the left).
    Left,
    /// `a op b op c` is `a op (b op c)`.
    Right,
    /// `a <-> b <-> c` holds when all operands are equal (LTLf2DFA and flloat).
    AllEqual,
}

impl BinOp {
    /// Does a chain of this operator at one level make one n-ary node?
    fn is_list(self, assoc: Assoc) -> bool {
        matches!(self, BinOp::And | BinOp::Or | BinOp::Xor) || assoc == Assoc::AllEqual
    }
}

/// An operand on the stack: the expression, and the operator of the n-ary node it is, when it
/// was built by this chain (so that the next operator of the same kind extends it).
struct Operand {
    expr: Expr,
    list: Option<BinOp>,
}

/// Group `first (op operand)*` as `dialect` does.
pub(crate) fn resolve(
    dialect: Dialect,
    first: Expr,
    rest: Vec<(BinOp, Expr)>,
) -> Result<Expr, GrammarError> {
    if rest.is_empty() {
        return Ok(first);
    }
    let mut operands = vec![Operand {
        expr: first,
        list: None,
    }];
    let mut pending: Vec<BinOp> = Vec::new();
    for (op, operand) in rest {
        let (level, assoc) = dialect.binding(op);
        while let Some(&top) = pending.last() {
            let (top_level, _) = dialect.binding(top);
            let reduce = top_level > level || (top_level == level && assoc != Assoc::Right);
            if !reduce {
                break;
            }
            pending.pop();
            reduce_top(dialect, top, &mut operands).map_err(user)?;
        }
        pending.push(op);
        operands.push(Operand {
            expr: operand,
            list: None,
        });
    }
    while let Some(op) = pending.pop() {
        reduce_top(dialect, op, &mut operands).map_err(user)?;
    }
    match operands.pop() {
        Some(o) if operands.is_empty() => Ok(o.expr),
        _ => Err(user(UserError::new(
            Span::default(),
            "internal error: unbalanced operator chain",
        ))),
    }
}

/// Replace the two operands on top by `left op right`.
fn reduce_top(dialect: Dialect, op: BinOp, operands: &mut Vec<Operand>) -> Result<(), UserError> {
    let (Some(right), Some(mut left)) = (operands.pop(), operands.pop()) else {
        return Err(UserError::new(
            Span::default(),
            "internal error: an operand is missing",
        ));
    };
    let (_, assoc) = dialect.binding(op);
    let (l, r) = (left.expr.span.start, right.expr.span.end);
    if left.list == Some(op) {
        left.expr.extend(r, right.expr)?;
        operands.push(left);
        return Ok(());
    }
    let (a, b) = (left.expr, right.expr);
    let kind = match op {
        BinOp::And => Kind::And(vec![a, b]),
        BinOp::Or => Kind::Or(vec![a, b]),
        BinOp::Xor => Kind::Xor(vec![a, b]),
        BinOp::Equiv if assoc == Assoc::AllEqual => Kind::AllEqual(vec![a, b]),
        BinOp::Equiv => Kind::Equiv(Box::new(a), Box::new(b)),
        BinOp::Implies => Kind::Implies(Box::new(a), Box::new(b)),
        BinOp::Temporal(t) => Kind::Temporal(t, Box::new(a), Box::new(b)),
    };
    operands.push(Operand {
        expr: Expr::new(l, r, kind)?,
        list: op.is_list(assoc).then_some(op),
    });
    Ok(())
}
