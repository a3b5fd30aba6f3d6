//! Printing formulas so that the text parses back to the same [`Formula`] id.
//!
//! The output is valid in every dialect at once: next is always written `X[!]` (strong) or `WX`
//! (weak), never plain `X`, and every binary or n-ary operand of another operator is put in
//! parentheses, so the dialects' different precedences never matter. Chains keep the grammar's
//! grouping: `a & b & c` is one n-ary node, `a ^ b ^ c` and `a ; b ; c` group to the left, and
//! a right-nested one is written with parentheses. Atoms that are keywords or not shaped like
//! `[a-z_][A-Za-z0-9_]*` are quoted, with `\"` and `\\` escaped.
//!
//! The printer works with an explicit stack, so it does not overflow on deep formulas; cost is
//! linear in the size of the formula as a tree.

use std::fmt;

use super::lexer::is_plain_atom;
use super::{Arena, Dialect, Formula, Node, Regex, RegexNode};

/// Print `f` as text that [`parse_formula`](super::parse_formula) reads back, in `dialect`,
/// as the same id.
///
/// ```
/// use bolt::syntax::{parse_formula, print, Arena, Dialect};
/// let mut arena = Arena::new();
/// let f = parse_formula(&mut arena, "G(a -> X b) & c U d", Dialect::Default).unwrap();
/// let text = print::to_string(&arena, f, Dialect::Default);
/// assert_eq!(text, "G (a -> WX b) & (c U d)");
/// assert_eq!(parse_formula(&mut arena, &text, Dialect::Lydia).unwrap(), f);
/// ```
pub fn to_string(arena: &Arena, f: Formula, dialect: Dialect) -> String {
    display(arena, f, dialect).to_string()
}

/// A [`Display`](fmt::Display) adaptor for a formula; see [`display`].
pub struct Printed<'a> {
    arena: &'a Arena,
    formula: Formula,
}

/// Display `f` without building a string first.
///
/// The text is the same in every dialect (it parses back in each of them), so `dialect` only
/// documents the intended reader.
///
/// ```
/// use bolt::syntax::{print, Arena, Dialect};
/// let mut arena = Arena::new();
/// let a = arena.atom_formula("Foo");
/// let f = arena.next(a);
/// assert_eq!(format!("{}", print::display(&arena, f, Dialect::Ltlf2dfa)), "X[!] \"Foo\"");
/// ```
pub fn display(arena: &Arena, f: Formula, _dialect: Dialect) -> Printed<'_> {
    Printed { arena, formula: f }
}

enum Item<'s> {
    Text(&'s str),
    /// A formula; `true` when it is an operand and needs parentheses if it is binary.
    F(Formula, bool),
    /// A regular expression; `true` when it is an operand of `;`, `+`, `*`.
    R(Regex, bool),
}

fn is_binary(node: &Node) -> bool {
    matches!(
        node,
        Node::And(_)
            | Node::Or(_)
            | Node::Implies(..)
            | Node::Equiv(..)
            | Node::Xor(..)
            | Node::Until(..)
            | Node::Release(..)
            | Node::WeakUntil(..)
            | Node::StrongRelease(..)
            | Node::Since(..)
    )
}

fn write_atom(out: &mut fmt::Formatter<'_>, name: &str) -> fmt::Result {
    if is_plain_atom(name) {
        return out.write_str(name);
    }
    out.write_str("\"")?;
    for c in name.chars() {
        if c == '"' || c == '\\' {
            out.write_str("\\")?;
        }
        write!(out, "{c}")?;
    }
    out.write_str("\"")
}

impl fmt::Display for Printed<'_> {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let arena = self.arena;
        let mut stack = vec![Item::F(self.formula, false)];
        while let Some(item) = stack.pop() {
            match item {
                Item::Text(s) => out.write_str(s)?,
                Item::F(f, operand) => {
                    let node = arena.node(f);
                    if operand && is_binary(node) {
                        out.write_str("(")?;
                        stack.push(Item::Text(")"));
                    }
                    push_formula(arena, node, &mut stack, out)?;
                }
                Item::R(r, operand) => {
                    let node = arena.regex_node(r);
                    let compound = matches!(node, RegexNode::Seq(..) | RegexNode::Choice(..));
                    if operand && compound {
                        out.write_str("(")?;
                        stack.push(Item::Text(")"));
                    }
                    match node {
                        RegexNode::Letter(f) => stack.push(Item::F(*f, true)),
                        RegexNode::Test(f) => {
                            stack.push(Item::Text("?"));
                            stack.push(Item::F(*f, true));
                        }
                        // `; +` group to the left: only a right operand of the same kind
                        // needs parentheses, but parenthesising every compound one is simpler
                        // and as exact.
                        RegexNode::Seq(a, b) | RegexNode::Choice(a, b) => {
                            let op = if matches!(node, RegexNode::Seq(..)) {
                                " ; "
                            } else {
                                " + "
                            };
                            stack.push(Item::R(*b, true));
                            stack.push(Item::Text(op));
                            let left_chain = std::mem::discriminant(arena.regex_node(*a))
                                == std::mem::discriminant(node);
                            stack.push(Item::R(*a, !left_chain));
                        }
                        RegexNode::Star(a) => {
                            stack.push(Item::Text("*"));
                            let inner = arena.regex_node(*a);
                            if matches!(inner, RegexNode::Test(_)) {
                                stack.push(Item::Text(")"));
                                stack.push(Item::R(*a, true));
                                stack.push(Item::Text("("));
                            } else {
                                stack.push(Item::R(*a, true));
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// Push the parts of `node` (whose parentheses, if any, are already written).
fn push_formula<'s>(
    arena: &Arena,
    node: &Node,
    stack: &mut Vec<Item<'s>>,
    out: &mut fmt::Formatter<'_>,
) -> fmt::Result {
    let unary = |stack: &mut Vec<Item<'s>>, op: &'s str, a: Formula| {
        stack.push(Item::F(a, true));
        stack.push(Item::Text(op));
    };
    let binary = |stack: &mut Vec<Item<'s>>, op: &'s str, a: Formula, b: Formula| {
        stack.push(Item::F(b, true));
        stack.push(Item::Text(op));
        stack.push(Item::F(a, true));
    };
    match node {
        Node::Atom(a) => write_atom(out, arena.atom_name(*a))?,
        Node::True => out.write_str("true")?,
        Node::False => out.write_str("false")?,
        Node::Tt => out.write_str("tt")?,
        Node::Ff => out.write_str("ff")?,
        Node::Last => out.write_str("last")?,
        Node::End => out.write_str("end")?,
        Node::Start => out.write_str("start")?,
        Node::Not(a) => unary(stack, "!", *a),
        Node::Next(a) => unary(stack, "X[!] ", *a),
        Node::WeakNext(a) => unary(stack, "WX ", *a),
        Node::Eventually(a) => unary(stack, "F ", *a),
        Node::Always(a) => unary(stack, "G ", *a),
        Node::Yesterday(a) => unary(stack, "Y ", *a),
        Node::WeakYesterday(a) => unary(stack, "WY ", *a),
        Node::Once(a) => unary(stack, "O ", *a),
        Node::Historically(a) => unary(stack, "H ", *a),
        Node::And(cs) | Node::Or(cs) => {
            let op = if matches!(node, Node::And(_)) {
                " & "
            } else {
                " | "
            };
            for (i, &c) in cs.iter().enumerate().rev() {
                stack.push(Item::F(c, true));
                if i > 0 {
                    stack.push(Item::Text(op));
                }
            }
        }
        Node::Xor(a, b) => {
            stack.push(Item::F(*b, true));
            stack.push(Item::Text(" ^ "));
            // `^` groups to the left, so a left chain needs no parentheses.
            let left_chain = matches!(arena.node(*a), Node::Xor(..));
            stack.push(Item::F(*a, !left_chain));
        }
        Node::Implies(a, b) => binary(stack, " -> ", *a, *b),
        Node::Equiv(a, b) => binary(stack, " <-> ", *a, *b),
        Node::Until(a, b) => binary(stack, " U ", *a, *b),
        Node::Release(a, b) => binary(stack, " R ", *a, *b),
        Node::WeakUntil(a, b) => binary(stack, " W ", *a, *b),
        Node::StrongRelease(a, b) => binary(stack, " M ", *a, *b),
        Node::Since(a, b) => binary(stack, " S ", *a, *b),
        Node::Diamond(r, a) | Node::Box(r, a) => {
            let (open, close) = if matches!(node, Node::Diamond(..)) {
                ("<", ">")
            } else {
                ("[", "]")
            };
            stack.push(Item::F(*a, true));
            stack.push(Item::Text(close));
            stack.push(Item::R(*r, false));
            stack.push(Item::Text(open));
        }
    }
    Ok(())
}
