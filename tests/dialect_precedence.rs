//! Every dialect reads binary operators as the tool it is named after: for each pair of binary
//! operators, `a OP1 b OP2 c` must parse as the grouping that the tool's grammar gives.
//!
//! The expected groupings come from the tables below, written from the grammar files (not from
//! bolt's output): for LTLf2DFA and flloat their `ltlf.lark`, `ppltl.lark` and `ldlf.lark` and
//! the transformers that give their n-ary nodes a meaning; for Lydia the precedence
//! declarations of its `ltlf/parser.yy` and `ldlf/parser.yy`; for the default dialect bolt's
//! own normative table (`docs/semantics.md`). Operators a tool does not have are placed next to
//! their relatives, as `docs/dialects.md` says.

use bolt::syntax::{Arena, Dialect, Formula, parse_formula};

/// How a chain of operators of one level groups.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Group {
    Left,
    Right,
    /// n-ary, read as "all operands equal".
    AllEqual,
}
use Group::{AllEqual, Left, Right};

/// `(operator, level, grouping)`: a higher level binds tighter. `&` and `|` are associative,
/// so their grouping is immaterial (written `Left`).
fn table(d: Dialect) -> Vec<(&'static str, u8, Group)> {
    match d {
        // Loosest first: `<-> ->` (right), `^`, `|`, `&`, `U R W M S` (right).
        Dialect::Default => vec![
            ("<->", 1, Right),
            ("->", 1, Right),
            ("^", 2, Left),
            ("|", 3, Left),
            ("&", 4, Left),
            ("U", 5, Right),
            ("R", 5, Right),
            ("W", 5, Right),
            ("M", 5, Right),
            ("S", 5, Right),
        ],
        // ltlf.lark: `?ltlf_equivalence: ltlf_implication (EQUIVALENCE ltlf_implication)*`,
        // then implication, or, and, until, release in that order, each `x (OP x)*`.
        // LTLfImplies.to_nnf folds `->` to the left; LTLfUntil/LTLfRelease.to_mona (and
        // flloat's truth) nest `U`/`R` to the right; LTLfEquivalence is `&fs | &!fs`: all
        // equal. ppltl.lark puts SINCE where ltlf.lark puts UNTIL. `^`, `W` and `M` are bolt's
        // additions: `^` below `|`, `W` with `U`, `M` with `R`.
        Dialect::Ltlf2dfa => vec![
            ("<->", 1, AllEqual),
            ("->", 2, Left),
            ("^", 3, Left),
            ("|", 4, Left),
            ("&", 5, Left),
            ("U", 6, Right),
            ("W", 6, Right),
            ("S", 6, Right),
            ("R", 7, Right),
            ("M", 7, Right),
        ],
        // parser.yy, loosest first: %left EQUIVALENCE, %right IMPLICATION, %left UNTIL,
        // %left RELEASE, %left OR, %left AND. Additions: `W S` with `U`, `M` with `R`, `^`
        // just below `|`.
        Dialect::Lydia => vec![
            ("<->", 1, Left),
            ("->", 2, Right),
            ("U", 3, Left),
            ("W", 3, Left),
            ("S", 3, Left),
            ("R", 4, Left),
            ("M", 4, Left),
            ("^", 5, Left),
            ("|", 6, Left),
            ("&", 7, Left),
        ],
    }
}

fn parse(ar: &mut Arena, text: &str, d: Dialect) -> Formula {
    parse_formula(ar, text, d).unwrap_or_else(|e| panic!("{d}: {text:?}: {e}"))
}

/// The grouping of `a o1 b o2 c` the table gives, as fully parenthesised text.
fn expected(d: Dialect, (o1, l1, g1): (&str, u8, Group), (o2, l2, _): (&str, u8, Group)) -> String {
    let left = format!("(a {o1} b) {o2} c");
    let right = format!("a {o1} (b {o2} c)");
    if l1 > l2 {
        left
    } else if l1 < l2 {
        right
    } else {
        match g1 {
            Left => left,
            Right => right,
            AllEqual => {
                assert_eq!((o1, o2), ("<->", "<->"), "{d}: a mixed all-equal level");
                "(a <-> b) & (b <-> c)".to_owned()
            }
        }
    }
}

#[test]
fn every_pair_of_binary_operators_groups_as_the_tools_grammar_says() {
    let mut checked = 0;
    for d in Dialect::ALL {
        let t = table(d);
        for &op1 in &t {
            for &op2 in &t {
                let mut ar = Arena::new();
                let text = format!("a {} b {} c", op1.0, op2.0);
                let want_text = expected(d, op1, op2);
                let got = parse(&mut ar, &text, d);
                let want = parse(&mut ar, &want_text, d);
                assert_eq!(got, want, "{d}: `{text}` should read `{want_text}`");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 3 * 10 * 10);
}

#[test]
fn the_reported_misreadings_are_gone() {
    let cases = [
        (Dialect::Ltlf2dfa, "a -> b <-> c", "(a -> b) <-> c"),
        (Dialect::Ltlf2dfa, "a R b U c", "(a R b) U c"),
        (Dialect::Lydia, "a U b R c", "a U (b R c)"),
        (Dialect::Lydia, "a -> b <-> c", "(a -> b) <-> c"),
    ];
    for (d, text, want) in cases {
        let mut ar = Arena::new();
        assert_eq!(
            parse(&mut ar, text, d),
            parse(&mut ar, want, d),
            "{d}: {text}"
        );
    }
}

#[test]
fn unary_operators_bind_tighter_than_every_binary_one() {
    for d in Dialect::ALL {
        for (op, _, _) in table(d) {
            for un in [
                "!", "X", "X[!]", "WX", "N", "F", "G", "Y", "WY", "O", "H", "<p>", "[p]",
            ] {
                let mut ar = Arena::new();
                let text = format!("{un} a {op} b");
                let want = format!("({un} a) {op} b");
                assert_eq!(
                    parse(&mut ar, &text, d),
                    parse(&mut ar, &want, d),
                    "{d}: {text}"
                );
            }
        }
    }
}

#[test]
fn longer_chains_group_by_level_then_direction() {
    // Four operands, two levels: the tighter pair first, then the looser chain's direction.
    let cases = [
        (Dialect::Default, "a U b & c U d", "(a U b) & (c U d)"),
        (Dialect::Lydia, "a U b & c U d", "(a U (b & c)) U d"),
        (Dialect::Ltlf2dfa, "a U b R c U d", "a U ((b R c) U d)"),
        (Dialect::Lydia, "a U b R c U d", "(a U (b R c)) U d"),
        (
            Dialect::Ltlf2dfa,
            "a -> b -> c <-> d",
            "((a -> b) -> c) <-> d",
        ),
        (Dialect::Lydia, "a <-> b -> c -> d", "a <-> (b -> (c -> d))"),
        (
            Dialect::Ltlf2dfa,
            "a <-> b <-> c <-> d",
            "(a <-> b) & (b <-> c) & (c <-> d)",
        ),
        (Dialect::Default, "a ^ b ^ c | d", "(a ^ b) ^ (c | d)"),
    ];
    for (d, text, want) in cases {
        let mut ar = Arena::new();
        assert_eq!(
            parse(&mut ar, text, d),
            parse(&mut ar, want, d),
            "{d}: {text}"
        );
    }
}

#[test]
fn regular_expressions_group_alike_in_every_dialect() {
    // `+` loosest, then `;`, then the postfix `*` and `?`, then the formula operators of a
    // letter (flloat's ldlf.lark: re_union, re_sequence, re_star; Lydia's ldlf/parser.yy:
    // %left UNION, %left SEQUENCE, %left STAR, %left TEST below the formula operators).
    let cases = [
        ("<a ; b + c>d", "<(a ; b) + c>d"),
        ("<a + b ; c>d", "<a + (b ; c)>d"),
        ("<a ; b*>c", "<a ; (b*)>c"),
        ("<a & b*>c", "<(a & b)*>c"),
        ("<a | b ; c>d", "<(a | b) ; c>d"),
        ("<a -> b ; c>d", "<(a -> b) ; c>d"),
        ("<<a>tt & b? ; c>d", "<((<a>tt & b)?) ; c>d"),
        ("<a ; b ; c>d", "<(a ; b) ; c>d"),
    ];
    for d in Dialect::ALL {
        for (text, want) in cases {
            let mut ar = Arena::new();
            assert_eq!(
                parse(&mut ar, text, d),
                parse(&mut ar, want, d),
                "{d}: {text}"
            );
        }
    }
}

#[test]
fn flloat_prefix_tests_are_read_in_the_ltlf2dfa_dialect_only() {
    // ldlf.lark: `?re_test: TEST ldlf_formula`, `?re_star: re_test STAR?`.
    let mut ar = Arena::new();
    let d = Dialect::Ltlf2dfa;
    for (text, want) in [
        ("<?a ; b>c", "<a? ; b>c"),
        ("<?a -> b ; c>d", "<(a -> b)? ; c>d"),
        ("<?a*>b", "<(a?)*>b"),
    ] {
        assert_eq!(parse(&mut ar, text, d), parse(&mut ar, want, d), "{text}");
    }
    for d in [Dialect::Default, Dialect::Lydia] {
        let e = parse_formula(&mut ar, "<?a ; b>c", d).unwrap_err();
        assert_eq!(e.span.start, 1);
        assert!(e.message.contains("ltlf2dfa"), "{}", e.message);
    }
}

#[test]
fn long_flat_chains_stay_one_node() {
    for d in Dialect::ALL {
        let mut ar = Arena::new();
        let names: Vec<String> = (0..20_000).map(|i| format!("p{i}")).collect();
        let f = parse(&mut ar, &names.join(" & "), d);
        assert!(matches!(ar.node(f), bolt::syntax::Node::And(cs) if cs.len() == 20_000));
    }
}
