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

#[test]
fn overrides_follow_one_rule() {
    use bolt::spec::{Document, Overrides};
    let Ok(doc) = Document::parse(
        "# board\nparam rows = 4;\nparam cols = 6;\nfluent a;\nformula f reward 1: F a;",
    ) else {
        panic!("the document does not parse")
    };
    assert_eq!(doc.params(), ["rows", "cols"]);
    let defs = |d: &[(&str, i64)]| {
        d.iter()
            .map(|(n, v)| ((*n).to_owned(), *v))
            .collect::<Vec<_>>()
    };
    let expand_err = |o: Overrides| match doc.expand(&o) {
        Ok(_) => panic!("{:?} accepted", o.defines()),
        Err(e) => e,
    };
    // A typo: located at the first `param` statement, naming the declared parameters, with
    // the closest one suggested.
    let e = expand_err(Overrides::new(&defs(&[("row", 2)])));
    assert_eq!(e.span.start, 8);
    assert!(
        e.message.contains("it declares rows, cols"),
        "{}",
        e.message
    );
    assert!(e.message.contains("did you mean `rows`?"), "{}", e.message);
    // No suggestion when nothing is close.
    let e = expand_err(Overrides::new(&defs(&[("speed", 2)])));
    assert!(!e.message.contains("did you mean"), "{}", e.message);
    // A name given twice is an error, even with the same value.
    for twice in [[("rows", 2), ("rows", 3)], [("cols", 5), ("cols", 5)]] {
        let e = expand_err(Overrides::new(&defs(&twice)));
        assert!(e.message.contains("given twice"), "{}", e.message);
    }
    // Names another reader takes pass through; the document applies its own, in order.
    let shared = Overrides::new(&defs(&[("fire", 1), ("cols", 8), ("rows", 2)]))
        .shared_with("environment `breakout`", ["rows", "cols", "fire"]);
    let Ok(spec) = doc.expand(&shared) else {
        panic!("shared names refused")
    };
    assert_eq!(
        spec.params,
        [("rows".to_owned(), 2), ("cols".to_owned(), 8)]
    );
    assert_eq!(spec.overrides, defs(&[("cols", 8), ("rows", 2)]));
    // Names nobody takes are still errors, naming both readers' names.
    let e = expand_err(
        Overrides::new(&defs(&[("firee", 1)])).shared_with("environment `breakout`", ["fire"]),
    );
    assert!(
        e.message.contains("environment `breakout` takes fire"),
        "{}",
        e.message
    );
    assert!(e.message.contains("did you mean `fire`?"), "{}", e.message);
    // One parse, many expansions.
    for rows in 1..4 {
        let Ok(spec) = doc.expand(&Overrides::new(&defs(&[("rows", rows)]))) else {
            panic!("rows = {rows} refused")
        };
        assert_eq!(spec.params[0], ("rows".to_owned(), rows));
    }
}

#[test]
fn a_spec_has_one_alphabet_for_every_command() {
    use bolt::spec::fluent_order;
    use bolt::translate::VariableOrder;
    let spec = parsed(
        "fluent z, a, m[1..2];\nformula f reward 1: F (m[2] & a);\nformula g reward 1: G (a -> F z);",
        &[],
    );
    // Declaration order by default, every declared fluent included.
    assert_eq!(
        spec.fluent_order(&VariableOrder::FirstAppearance).unwrap(),
        ["z", "a", "m_1", "m_2"]
    );
    // A given list first, then the other declared fluents.
    let given = VariableOrder::Given(vec!["a".into(), "m_2".into(), "z".into()]);
    assert_eq!(spec.fluent_order(&given).unwrap(), ["a", "m_2", "z", "m_1"]);
    // The list must name every fluent the formulas use.
    assert!(
        spec.fluent_order(&VariableOrder::Given(vec!["a".into()]))
            .is_err()
    );
    // Clusters of the formulas in document order, then the unused fluents.
    assert_eq!(
        spec.fluent_order(&VariableOrder::Clustered).unwrap(),
        ["m_2", "a", "z", "m_1"]
    );
    assert_eq!(spec.alphabet(&VariableOrder::Clustered).unwrap().len(), 4);
    // A lone formula is the document that declares its atoms: the rule gives `arrange`.
    let mut ar = bolt::syntax::Arena::new();
    let f = bolt::syntax::parse_formula(&mut ar, "G (b -> F (c U a))", Default::default()).unwrap();
    let atoms: Vec<String> = ar
        .atoms(f)
        .into_iter()
        .map(|a| ar.atom_name(a).to_owned())
        .collect();
    for order in [
        VariableOrder::FirstAppearance,
        VariableOrder::Clustered,
        VariableOrder::Given(vec!["c".into(), "a".into(), "b".into(), "x".into()]),
    ] {
        assert_eq!(
            fluent_order(&ar, &[f], &atoms, &order).unwrap(),
            order.arrange(&ar, f).unwrap(),
            "{order:?}"
        );
    }
}

/// `bolt train` matches `-D` with the spec and the environment through that one rule: a typo
/// is a located error (exit 2, nothing written), the environment's own options pass.
#[test]
fn train_rejects_a_define_that_neither_the_spec_nor_the_environment_takes() {
    let dir = std::env::temp_dir().join(format!("bolt-train-defines-{}", std::process::id()));
    let train = |defines: &[&str]| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_bolt"));
        cmd.args([
            "train",
            "breakout",
            "--episodes",
            "1",
            "--eval-every",
            "0",
            "--out",
        ]);
        cmd.arg(&dir);
        for d in defines {
            cmd.args(["-D", d]);
        }
        cmd.output().unwrap()
    };
    let out = train(&["row=2"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("did you mean `rows`?"), "{stderr}");
    assert!(
        stderr.contains("param rows"),
        "the error points at the parameters: {stderr}"
    );
    assert!(!dir.exists(), "nothing is written");
    let out = train(&["rows=2", "fire=1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
