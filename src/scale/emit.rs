//! Formulas as text for other tools (`bolt scale --emit`).
//!
//! The printer's text already parses back in every dialect (it writes next as `X[!]` / `WX`
//! and parenthesises every binary operand). For the LTLf2DFA dialect, where plain `X` is strong
//! next, `X[!]` is written `X`, which LTLf2DFA and flloat read natively; quoted atoms are left
//! alone. Cost: linear in the text.

use crate::syntax::{Arena, Dialect, Formula, print};

/// `f` as one line of text in `dialect`.
///
/// ```
/// use bolt::scale::{emit, Family};
/// use bolt::syntax::{Arena, Dialect};
/// let mut arena = Arena::new();
/// let f = Family::Xn.build(&mut arena, 2, 0);
/// assert_eq!(emit(&arena, f, Dialect::Default), "X[!] X[!] p");
/// assert_eq!(emit(&arena, f, Dialect::Ltlf2dfa), "X X p");
/// ```
pub fn emit(arena: &Arena, f: Formula, dialect: Dialect) -> String {
    let text = print::to_string(arena, f, dialect);
    if dialect.x_is_strong() {
        plain_strong_next(&text)
    } else {
        text
    }
}

/// Replace the token `X[!]` by `X` outside quoted atoms.
fn plain_strong_next(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut quoted = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if !quoted && rest.starts_with("X[!]") {
            out.push('X');
            rest = &rest[4..];
            continue;
        }
        if quoted {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                quoted = false;
            }
        } else if c == '"' {
            quoted = true;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_atoms_are_kept() {
        // A quoted atom may contain the characters X[!]; only the operator changes.
        let text = r#"X[!] "a X[!] \" X[!]" & X[!] b"#;
        assert_eq!(plain_strong_next(text), r#"X "a X[!] \" X[!]" & X b"#);
    }
}
