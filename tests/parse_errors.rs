//! Parse errors: positions, messages and expected tokens for typical mistakes, and robustness on
//! hostile inputs (deep nesting, arbitrary strings and token sequences).

use bolt::syntax::{Arena, Dialect, MAX_DEPTH, ParseError, Span, parse_formula};
use proptest::prelude::*;

fn error(text: &str) -> ParseError {
    let mut ar = Arena::new();
    match parse_formula(&mut ar, text, Dialect::Default) {
        Ok(_) => panic!("{text:?} parsed"),
        Err(e) => e,
    }
}

#[test]
fn missing_operand() {
    let e = error("a &");
    assert_eq!(e.span, Span::new(3, 3));
    assert!(
        e.expected.contains(&"a formula".to_owned()),
        "{:?}",
        e.expected
    );
}

#[test]
fn glued_operators() {
    let e = error("G GFa");
    assert_eq!(e.span, Span::new(2, 5));
    assert!(e.message.contains("`G F a`"), "{}", e.message);
}

#[test]
fn uppercase_atom_must_be_quoted() {
    let e = error("a U Foo");
    assert_eq!(e.span, Span::new(4, 7));
    assert!(e.message.contains("\"Foo\""), "{}", e.message);
}

#[test]
fn unclosed_parenthesis() {
    let e = error("(a");
    assert_eq!(e.span, Span::new(2, 2));
    assert!(e.expected.contains(&"`)`".to_owned()), "{:?}", e.expected);
}

#[test]
fn unterminated_string() {
    let e = error("a & \"b");
    assert_eq!(e.span, Span::new(4, 5));
    assert!(e.message.contains("unterminated"));
}

#[test]
fn unexpected_token_names_it() {
    let e = error("a b");
    assert_eq!(e.span, Span::new(2, 3));
    assert!(e.message.contains("`b`"), "{}", e.message);
    assert!(e.expected.contains(&"`&`".to_owned()), "{:?}", e.expected);
}

#[test]
fn regex_letters_must_be_propositional() {
    let e = error("<a ; F b>c");
    assert_eq!(e.span, Span::new(5, 8));
    assert!(e.message.contains("test"), "{}", e.message);
    let e = error("<tt>a");
    assert_eq!(e.span, Span::new(1, 3));
    // A regular expression is not a formula.
    let e = error("a ; b");
    assert_eq!(e.span, Span::new(0, 5));
    let e = error("a & (b ; c)");
    assert_eq!(e.span, Span::new(5, 10));
}

#[test]
fn spec_constructs_are_rejected_in_plain_formulas() {
    let e = error("p[1]");
    assert!(e.message.contains("spec documents"), "{}", e.message);
    let e = error("f(2)");
    assert!(e.message.contains("spec documents"), "{}", e.message);
}

#[test]
fn strong_next_needs_its_four_characters_together() {
    // `X [!] a` is X applied to a box whose regex is `!` alone: a syntax error at `]`.
    let e = error("X [!] a");
    assert_eq!(e.span, Span::new(4, 5));
}

#[test]
fn hundred_thousand_parentheses() {
    let n = 100_000;
    let text = format!("{}a{}", "(".repeat(n), ")".repeat(n));
    let mut ar = Arena::new();
    let a = ar.atom_formula("a");
    assert_eq!(parse_formula(&mut ar, &text, Dialect::Default), Ok(a));
    let unbalanced = format!("{}a", "(".repeat(n));
    assert!(parse_formula(&mut ar, &unbalanced, Dialect::Default).is_err());
}

#[test]
fn operator_nesting_limit_is_an_error_not_a_crash() {
    // One level beyond the limit, in the four shapes of nesting: prefix, parenthesised, right
    // chain, postfix. Run with the default 2 MiB test stack: nothing may recurse.
    let n = MAX_DEPTH as usize + 1;
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let mut ar = Arena::new();
            for text in [
                format!("{}a", "!".repeat(n)),
                format!("{}a{}", "G (".repeat(n), ")".repeat(n)),
                format!("a{}", " -> a".repeat(n)),
                format!("<{}a{}>tt", "(".repeat(n), ")*".repeat(n)),
            ] {
                let e = parse_formula(&mut ar, &text, Dialect::Default).unwrap_err();
                assert!(e.message.contains("deeper"), "{}", e.message);
                assert!(e.span.end <= text.len());
            }
            // At the limit itself the formula is read.
            let text = format!("{}a", "!".repeat(n - 1));
            assert!(parse_formula(&mut ar, &text, Dialect::Default).is_ok());
        })
        .unwrap()
        .join()
        .unwrap();
}

const TOKENS: &[&str] = &[
    "a", "b", "\"Q\"", "true", "tt", "last", "end", "start", "!", "X", "X[!]", "WX", "F", "G", "Y",
    "O", "H", "U", "R", "W", "M", "S", "&", "|", "^", "->", "<->", "(", ")", "<", ">", "[", "]",
    ";", "+", "*", "?", "1", "..", ",", "-", "p[1]", "f(2)", "#c\n",
];

proptest! {
    #[test]
    fn arbitrary_strings_never_panic(s in "\\PC{0,60}") {
        let mut ar = Arena::new();
        for d in Dialect::ALL {
            let _ = parse_formula(&mut ar, &s, d);
        }
    }

    #[test]
    fn arbitrary_token_sequences_never_panic(
        idx in proptest::collection::vec(0..TOKENS.len(), 0..40)
    ) {
        let text: Vec<&str> = idx.into_iter().map(|i| TOKENS[i]).collect();
        let text = text.join(" ");
        let mut ar = Arena::new();
        for d in Dialect::ALL {
            if let Err(e) = parse_formula(&mut ar, &text, d) {
                prop_assert!(e.span.start <= e.span.end && e.span.end <= text.len());
            }
        }
    }
}

#[test]
fn an_empty_quoted_atom_is_a_located_error() {
    let e = error("a & \"\" | b");
    assert_eq!(e.span, Span::new(4, 6));
    assert!(e.message.contains("empty"), "{}", e.message);
    let Err(e) = bolt::spec::Spec::parse("fluent a, \"\";\nformula f reward 1: F a;", &[]) else {
        panic!("an empty fluent name was accepted");
    };
    assert_eq!(e.span, Span::new(10, 12));
    // A quoted atom with a name is fine, even one that needs the quotes.
    let mut ar = Arena::new();
    let f = parse_formula(&mut ar, "\" \"", Dialect::Default).unwrap();
    assert_eq!(f, ar.atom_formula(" "));
}

#[test]
fn a_leading_byte_order_mark_is_skipped_in_formulas_and_spec_documents() {
    let mut ar = Arena::new();
    let plain = parse_formula(&mut ar, "G (a -> F b)", Dialect::Default).unwrap();
    let bom = parse_formula(&mut ar, "\u{feff}G (a -> F b)", Dialect::Default).unwrap();
    assert_eq!(bom, plain);
    // Spans stay byte offsets into the text as given.
    let e = parse_formula(&mut ar, "\u{feff}a &", Dialect::Default).unwrap_err();
    assert_eq!(e.span, Span::new(6, 6));
    let spec = bolt::spec::Spec::parse("\u{feff}fluent a;\nformula f reward 1: F a;", &[]).unwrap();
    assert_eq!(spec.fluents, ["a"]);
    // Anywhere else it is a character like any other: an error.
    let e = parse_formula(&mut ar, "a & \u{feff}b", Dialect::Default).unwrap_err();
    assert_eq!(e.span, Span::new(4, 7));
}

#[test]
fn messages_quote_at_most_a_short_excerpt_of_a_huge_token() {
    let huge = "x".repeat(1_000_000);
    for text in [
        format!("a \"{huge}\""),
        format!("a & {}", huge.to_uppercase()),
        format!("a & 9{}", "9".repeat(100_000)),
    ] {
        let e = error(&text);
        assert!(e.message.len() < 300, "{} bytes", e.message.len());
        assert!(e.message.contains('…'), "{}", e.message);
    }
}

/// The CLI's rendering of an error on a 1 MB line is a short window around it, at the right
/// line and column.
#[test]
fn the_cli_shows_a_bounded_window_of_a_long_line() {
    let dir = std::env::temp_dir().join(format!("bolt-longline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("long.ltlf");
    let n = 250_000;
    std::fs::write(
        &file,
        format!("\u{feff}{}) {}c", "a & ".repeat(n), "b & ".repeat(n)),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_bolt"))
        .arg("parse")
        .arg(&file)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.len() < 2000, "{} bytes of stderr", stderr.len());
    // The byte-order mark is one character of line 1: the `)` is at column 4n + 2.
    assert!(
        stderr.contains(&format!("long.ltlf:1:{}", 4 * n + 2)),
        "{stderr}"
    );
    assert!(stderr.contains("unexpected `)`"), "{stderr}");
}
