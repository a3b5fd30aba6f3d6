//! Spec documents: expansion compared with formulas parsed from hand-written text, every file
//! of `specs/` with defaults and overrides, and each kind of spec error at its line and column.

use bolt::spec::{Spec, SpecError, parse_define};
use bolt::syntax::{Dialect, parse_formula};
use proptest::prelude::*;

fn spec_file(name: &str) -> String {
    let path = format!("{}/specs/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn parsed(text: &str, defs: &[(&str, i64)]) -> Spec {
    let defs: Vec<(String, i64)> = defs.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    Spec::parse(text, &defs).unwrap_or_else(|e| panic!("{e:?}"))
}

/// The formula `text` parsed into the spec's own arena: equal ids mean equal formulas.
fn same(spec: &mut Spec, index: usize, text: &str) {
    let want = parse_formula(&mut spec.arena, text, Dialect::Default).expect("reference parses");
    assert_eq!(
        spec.formulas[index].formula, want,
        "{}",
        spec.formulas[index].name
    );
}

#[test]
fn breakout_two_by_three_expands_as_written_by_hand() {
    let mut spec = parsed(&spec_file("breakout.bolt"), &[("rows", 2), ("cols", 3)]);
    assert_eq!(
        spec.params,
        [("rows".to_owned(), 2), ("cols".to_owned(), 3)]
    );
    assert_eq!(
        spec.fluents,
        [
            "brick_1_1",
            "brick_1_2",
            "brick_1_3",
            "brick_2_1",
            "brick_2_2",
            "brick_2_3"
        ]
    );
    assert_eq!(spec.formulas[0].reward, 1000.0);
    same(
        &mut spec,
        0,
        // The order rule is the original automaton's: a column is not emptied before the
        // columns left of it (it was "no brick of column c+1 touched", which ended almost every
        // Breakout episode at the first brick hit; see docs/environments.md).
        "(!(brick_1_2 & brick_2_2) U (brick_1_1 & brick_2_1))
         & (!(brick_1_3 & brick_2_3) U (brick_1_2 & brick_2_2))
         & F (brick_1_1 & brick_2_1 & brick_1_2 & brick_2_2 & brick_1_3 & brick_2_3)",
    );
}

#[test]
fn sapientino_s2_pairs_cells_of_one_colour() {
    let spec = parsed(&spec_file("sapientino_s2.bolt"), &[]);
    assert_eq!(spec.fluents.len(), 22);
    assert_eq!(spec.fluents[0], "bip");
    assert_eq!(&spec.fluents[19..], ["purple_1", "purple_2", "purple_3"]);
    // The red part, written out by hand, must occur as a subformula of the expansion.
    let mut spec = spec;
    // The first bip of a pair names its cell exclusively (`only(f, k)`, added so that letters
    // with two cells of one colour at once, which the sensor never produces, do not add states
    // to the minimal DFA: 30 states instead of 58).
    let red = "<(((bip & (red_1 & !red_2 & !red_3)) ; (!bip)* ; (bip & (red_1 | red_2 | red_3) & !red_1) ; (!bip)*)
               + ((bip & (red_2 & !red_3 & !red_1)) ; (!bip)* ; (bip & (red_1 | red_2 | red_3) & !red_2) ; (!bip)*))
               + ((bip & (red_3 & !red_1 & !red_2)) ; (!bip)* ; (bip & (red_1 | red_2 | red_3) & !red_3) ; (!bip)*)>tt";
    let red = parse_formula(&mut spec.arena, red, Dialect::Default).expect("parses");
    let bolt::syntax::Node::Diamond(want, _) = *spec.arena.node(red) else {
        panic!("not a diamond")
    };
    let f = spec.formulas[0].formula;
    let bolt::syntax::Node::Diamond(all, _) = *spec.arena.node(f) else {
        panic!("not a diamond")
    };
    let mut found = false;
    let mut stack = vec![all];
    while let Some(r) = stack.pop() {
        found |= r == want;
        if let bolt::syntax::RegexNode::Seq(a, b) = *spec.arena.regex_node(r) {
            stack.extend([a, b]);
        }
    }
    assert!(found, "the red pair is not a part of the sequence");
}

#[test]
fn every_spec_parses_with_defaults_and_overrides() {
    for (file, defs, formulas) in [
        ("breakout.bolt", &[("rows", 3), ("cols", 2)][..], 1),
        ("sapientino_s2.bolt", &[][..], 1),
        ("sapientino_s3.bolt", &[][..], 1),
        ("cocktail.bolt", &[][..], 1),
        ("minecraft.bolt", &[][..], 10),
    ] {
        let text = spec_file(file);
        assert_eq!(parsed(&text, &[]).formulas.len(), formulas, "{file}");
        assert_eq!(parsed(&text, defs).formulas.len(), formulas, "{file}");
    }
    let mut mc = parsed(&spec_file("minecraft.bolt"), &[]);
    same(
        &mut mc,
        9,
        "<true*; get_wood; true*; use_workbench; true*; get_iron; true*; use_toolshed; true*; use_axe> tt",
    );
}

fn error(text: &str, defs: &[(&str, i64)]) -> SpecError {
    let defs: Vec<(String, i64)> = defs.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    match Spec::parse(text, &defs) {
        Ok(_) => panic!("{text:?} parsed"),
        Err(e) => e,
    }
}

/// 1-based line and column of a byte offset (computed here, independently of the CLI).
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |p| p + 1) + 1;
    (line, col)
}

/// A spec text, its overrides, the expected (line, column) and a fragment of the message.
type ErrorCase<'a> = (&'a str, &'a [(&'a str, i64)], (usize, usize), &'a str);

#[test]
fn errors_point_at_their_place() {
    let cases: &[ErrorCase] = &[
        (
            "param n = 2;\nfluent p[1..m];",
            &[],
            (2, 13),
            "unknown parameter `m`",
        ),
        (
            "param n = 2;\nfluent p[3..n];",
            &[],
            (2, 10),
            "empty range 3..2",
        ),
        (
            "fluent p[1..2];\nformula f reward 1: &&[i in 2..1] p[i];",
            &[],
            (2, 24),
            "empty range",
        ),
        (
            "fluent p;\nformula f reward 1:\n  q;",
            &[],
            (3, 3),
            "undeclared fluent `q`",
        ),
        (
            "fluent p;\nformula f reward 1: g(1);",
            &[],
            (2, 21),
            "undefined `let` name `g`",
        ),
        (
            "fluent p[1..2];\nlet g(i) = p[i];\nformula f reward 1: g(1, 2);",
            &[],
            (3, 21),
            "takes 1 argument, 2 given",
        ),
        (
            "fluent p;\nformula f reward 1: p;\nformula f reward 2: p;",
            &[],
            (3, 1),
            "already defined",
        ),
        (
            "fluent p[1..2];\nformula f reward 1: p[3];",
            &[],
            (2, 21),
            "outside its declared range 1..2",
        ),
        ("fluent \"G\";", &[], (1, 8), "collides with the keyword"),
        (
            "fluent p[1..2];\nformula f reward 1: p[1] &;",
            &[],
            (2, 27),
            "unexpected",
        ),
        (
            "param n = 1;\nfluent p;",
            &[("m", 3)],
            (1, 1),
            "no parameter `m`",
        ),
        (
            "fluent p;\nlet a = b;\nlet b = p;\nformula f reward 1: a;",
            &[],
            (2, 9),
            "defined further down",
        ),
        ("fluent p, p;", &[], (1, 11), "already declared"),
    ];
    for (text, defs, (line, col), needle) in cases {
        let e = error(text, defs);
        assert_eq!(
            line_col(text, e.span.start),
            (*line, *col),
            "{text:?}: {e:?}"
        );
        assert!(e.message.contains(needle), "{text:?}: {}", e.message);
    }
}

#[test]
fn overrides_and_defaults() {
    let text = "param n = 2;\nparam m = n * 2 + 1;\nfluent p[0..m];\nformula f reward -1.5: p[m];";
    let s = parsed(text, &[]);
    assert_eq!(s.params, [("n".to_owned(), 2), ("m".to_owned(), 5)]);
    assert_eq!(s.fluents.len(), 6);
    assert_eq!(s.formulas[0].reward, -1.5);
    let s = parsed(text, &[("n", 4)]);
    assert_eq!(s.params[1], ("m".to_owned(), 9));
    assert_eq!(parse_define("rows = 7"), Ok(("rows".to_owned(), 7)));
    assert!(parse_define("rows=x").is_err());
    assert!(parse_define("=3").is_err());
}

#[test]
fn lydia_dialect_declaration_changes_precedence_and_regex_choice() {
    let mut s = parsed(
        "dialect lydia;\nfluent a, b, c;\nformula f reward 1: a & b U c;",
        &[],
    );
    same(&mut s, 0, "(a & b) U c");
    let mut s = parsed(
        "dialect ltlf2dfa;\nfluent a;\nformula f reward 1: X a;",
        &[],
    );
    same(&mut s, 0, "X[!] a");
    let e = error("fluent a;\ndialect lydia;", &[]);
    assert!(e.message.contains("first"));
    let mut s = parsed(
        "fluent p[1..2];\nformula f reward 1: <||[i in 1..2] (p[i] ; p[i])>tt;",
        &[],
    );
    same(&mut s, 0, "<(p_1 ; p_1) + (p_2 ; p_2)>tt");
}

proptest! {
    #[test]
    fn arbitrary_documents_never_panic(s in "\\PC{0,80}") {
        let _ = Spec::parse(&s, &[]);
    }

    #[test]
    fn arbitrary_statement_soup_never_panics(
        idx in proptest::collection::vec(0..SOUP.len(), 0..30)
    ) {
        let text: Vec<&str> = idx.into_iter().map(|i| SOUP[i]).collect();
        let _ = Spec::parse(&text.join(" "), &[("n".to_owned(), 2)]);
    }
}

const SOUP: &[&str] = &[
    "param",
    "n",
    "=",
    "2",
    ";",
    "fluent",
    "p[1..n]",
    "q",
    "let",
    "g(i)",
    "formula",
    "f",
    "reward",
    "1",
    ":",
    "&&[i in 1..n]",
    "||[j in 0..i]",
    "p[i]",
    "p[i+1]",
    "g(j)",
    "&",
    "U",
    "<",
    ">",
    "*",
    "tt",
    "(",
    ")",
    "dialect",
    "lydia",
    "-",
    "..",
    ",",
];
