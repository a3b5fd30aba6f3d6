//! Formulas nested a hundred thousand deep: parsed, printed, evaluated, put in negation normal
//! form, simplified, expanded from spec documents and generated at random, each in a thread with
//! the default 2 MiB test stack (nothing may recurse over the depth of the input).
//!
//! Where a deep formula has a shallow equivalent (`a U (a U … (a U b))` and `a U b`, an even
//! number of negations and none), the reference evaluator's truth tables of the two are compared
//! on random traces; where the expected formula is known, it is built through the arena directly
//! and compared by id.

use bolt::semantics::Evaluator;
use bolt::spec::Spec;
use bolt::syntax::nnf::{is_nnf, nnf};
use bolt::syntax::random::{RandomConfig, atom_pool, random_nested, random_trace};
use bolt::syntax::simplify::simplify;
use bolt::syntax::{Arena, Dialect, Formula, Node, RegexNode, parse_formula, print};
use rand::SeedableRng;
use rand_pcg::Pcg64;

const DEEP: usize = 100_000;

/// Run `f` in a thread with a 2 MiB stack (the default of test threads, stated explicitly).
fn on_small_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap();
}

fn parse(ar: &mut Arena, text: &str, d: Dialect) -> Formula {
    parse_formula(ar, text, d).unwrap_or_else(|e| panic!("{e} at {:?}", e.span))
}

/// `f` prints to text that parses back to `f` (in the default dialect; that the text reads the
/// same in every dialect is tested on shallow formulas in `parse_roundtrip.rs`).
fn round_trips(ar: &mut Arena, f: Formula) {
    let text = print::to_string(ar, f, Dialect::Default);
    assert_eq!(parse(ar, &text, Dialect::Default), f);
}

/// The truth tables of `f` and `g` agree on `count` random traces over `p0`, `p1` (lengths 0,
/// 7, 5, 3, …: short traces, but long enough for every operator to matter).
fn same_tables(ar: &mut Arena, f: Formula, g: Formula, count: usize) {
    let atoms = atom_pool(ar, 2);
    let mut rng = Pcg64::seed_from_u64(7);
    for len in 0..count {
        let trace = random_trace(&mut rng, &atoms, len * 7 % 9);
        let mut ev = Evaluator::new(ar, &trace);
        let tf = ev.table(f).to_vec();
        assert_eq!(tf, ev.table(g), "trace {len}");
    }
}

#[test]
fn strong_next_chain() {
    on_small_stack(|| {
        let mut ar = Arena::new();
        let text = format!("{}p0", "X[!] ".repeat(DEEP));
        let f = parse(&mut ar, &text, Dialect::Default);
        let mut want = ar.atom_formula("p0");
        for _ in 0..DEEP {
            want = ar.next(want);
        }
        assert_eq!(f, want);
        // The printer's documented form is the input's: `X[!] ` before each level.
        assert_eq!(print::to_string(&ar, f, Dialect::Default), text);
        round_trips(&mut ar, f);
        // Plain `X` is strong next in ltlf2dfa.
        let plain = format!("{}p0", "X ".repeat(DEEP));
        assert_eq!(parse(&mut ar, &plain, Dialect::Ltlf2dfa), f);
        // On traces shorter than the chain it holds nowhere; its weak twin everywhere.
        let ff = ar.ff();
        same_tables(&mut ar, f, ff, 4);
        let weak = parse(&mut ar, &plain, Dialect::Default);
        assert!(matches!(ar.node(weak), Node::WeakNext(_)));
        let tt = ar.tt();
        same_tables(&mut ar, weak, tt, 4);
        // Nothing to simplify, whatever the depth.
        assert_eq!(simplify(&mut ar, f), f);
        assert_eq!(ar.size(f), DEEP as u64 + 1);
    });
}

#[test]
fn until_chains_right_nested_and_parenthesised() {
    on_small_stack(|| {
        let mut ar = Arena::new();
        // `U` is right-associative in the default dialect: both texts are one formula.
        let bare = format!("{}p1", "p0 U ".repeat(DEEP));
        let parens = format!("{}p1{}", "p0 U (".repeat(DEEP), ")".repeat(DEEP));
        let f = parse(&mut ar, &bare, Dialect::Default);
        assert_eq!(parse(&mut ar, &parens, Dialect::Default), f);
        let (a, b) = (ar.atom_formula("p0"), ar.atom_formula("p1"));
        let mut want = b;
        for _ in 0..DEEP {
            want = ar.until(a, want);
        }
        assert_eq!(f, want);
        round_trips(&mut ar, f);
        // a U (a U b) = a U b.
        let shallow = ar.until(a, b);
        same_tables(&mut ar, f, shallow, 4);
        // Lydia's U is left-associative: the bare chain is the left-nested one there.
        let left = parse(&mut ar, &bare, Dialect::Lydia);
        let mut want = a;
        for i in 0..DEEP {
            want = ar.until(want, if i + 1 == DEEP { b } else { a });
        }
        assert_eq!(left, want);
        round_trips(&mut ar, left);
        let text = print::to_string(&ar, left, Dialect::Default);
        assert_eq!(parse(&mut ar, &text, Dialect::Lydia), left);
        let g = nnf(&mut ar, f);
        assert!(is_nnf(&ar, g));
        same_tables(&mut ar, f, g, 4);
    });
}

#[test]
fn deep_boolean_nests() {
    on_small_stack(|| {
        let mut ar = Arena::new();
        let (a, b) = (ar.atom_formula("p0"), ar.atom_formula("p1"));
        // An even number of negations is the atom itself.
        let nots = format!("{}p0", "!".repeat(DEEP));
        let f = parse(&mut ar, &nots, Dialect::Default);
        assert_eq!(simplify(&mut ar, f), a);
        assert_eq!(nnf(&mut ar, f), a);
        same_tables(&mut ar, f, a, 4);
        round_trips(&mut ar, f);
        // Nested conjunctions flatten: `p0 & (p1 & (p0 & …))` is `p0 & p1`.
        let ands = format!(
            "{}p1{}",
            "p0 & (p1 & (".repeat(DEEP / 2),
            "))".repeat(DEEP / 2)
        );
        let want = ar.and2(a, b);
        assert_eq!(parse(&mut ar, &ands, Dialect::Default), want);
        // Implications to the right: `a -> (a -> … b)` is `a -> b`.
        let imps = format!("{}p1", "p0 -> ".repeat(DEEP));
        let f = parse(&mut ar, &imps, Dialect::Default);
        let shallow = ar.implies(a, b);
        same_tables(&mut ar, f, shallow, 4);
        round_trips(&mut ar, f);
        // `a <-> (a <-> x)` is `x`: an even chain of equivalences is its last operand.
        let eqs = format!("{}p1{}", "p0 <-> (".repeat(DEEP), ")".repeat(DEEP));
        let f = parse(&mut ar, &eqs, Dialect::Default);
        same_tables(&mut ar, f, b, 4);
        let g = nnf(&mut ar, f);
        assert!(is_nnf(&ar, g));
        same_tables(&mut ar, f, g, 3);
        // Alternating negations and disjunctions, through NNF and simplification.
        let mixed = format!("{}p1{}", "!(p0 | ".repeat(DEEP), ")".repeat(DEEP));
        let f = parse(&mut ar, &mixed, Dialect::Default);
        let (g, h) = (nnf(&mut ar, f), simplify(&mut ar, f));
        assert!(is_nnf(&ar, g));
        same_tables(&mut ar, f, g, 4);
        same_tables(&mut ar, f, h, 4);
        round_trips(&mut ar, f);
    });
}

#[test]
fn deep_temporal_unaries_simplify_to_shallow_ones() {
    on_small_stack(|| {
        let mut ar = Arena::new();
        let a = ar.atom_formula("p0");
        let fa = ar.eventually(a);
        let f = parse(
            &mut ar,
            &format!("{}p0", "F ".repeat(DEEP)),
            Dialect::Default,
        );
        assert_eq!(simplify(&mut ar, f), fa);
        same_tables(&mut ar, f, fa, 4);
        let past = parse(
            &mut ar,
            &format!("{}p0", "O H ".repeat(DEEP / 2)),
            Dialect::Default,
        );
        assert!(ar.is_pure_past(past));
        let g = nnf(&mut ar, past);
        assert!(ar.is_pure_past(g));
        same_tables(&mut ar, past, g, 4);
        round_trips(&mut ar, past);
    });
}

#[test]
fn deep_ldlf_regular_expressions() {
    on_small_stack(|| {
        let mut ar = Arena::new();
        let a = ar.atom_formula("p0");
        // A sequence of letters, flat (grouped to the left) and nested to the right: the same
        // language, different trees.
        let flat = format!("<{}p0>tt", "p0 ; ".repeat(DEEP));
        let nested = format!("<{}p0{}>tt", "p0 ; (".repeat(DEEP), ")".repeat(DEEP));
        let (f, g) = (
            parse(&mut ar, &flat, Dialect::Default),
            parse(&mut ar, &nested, Dialect::Default),
        );
        assert_ne!(f, g);
        same_tables(&mut ar, f, g, 4);
        round_trips(&mut ar, f);
        round_trips(&mut ar, g);
        // Choices nested to the right: `<p0 + (p1 + (p0 + …))>tt` is `<p0 + p1>tt`.
        let choices = format!(
            "<{}p1{}>tt",
            "p0 + (p1 + (".repeat(DEEP / 2),
            "))".repeat(DEEP / 2)
        );
        let f = parse(&mut ar, &choices, Dialect::Default);
        let shallow = parse(&mut ar, "<p0 + p1>tt", Dialect::Default);
        same_tables(&mut ar, f, shallow, 4);
        round_trips(&mut ar, f);
        let n = nnf(&mut ar, f);
        same_tables(&mut ar, f, n, 4);
        // Stars of stars collapse; `[ρ]φ` through NNF.
        let stars = format!("[{}p0{}]p1", "(".repeat(DEEP), ")*".repeat(DEEP));
        let f = parse(&mut ar, &stars, Dialect::Default);
        round_trips(&mut ar, f);
        let once = parse(&mut ar, "[p0*]p1", Dialect::Default);
        assert_eq!(simplify(&mut ar, f), once);
        let negated = ar.not(f);
        let n = nnf(&mut ar, negated);
        assert!(is_nnf(&ar, n));
        assert!(matches!(ar.node(n), Node::Diamond(..)));
        // Modalities nested through tests: `<(<(… <p0>tt …)?>tt)?>tt` is `p0`.
        let tests = format!("{}<p0>tt{}", "<(".repeat(DEEP), ")?>tt".repeat(DEEP));
        let f = parse(&mut ar, &tests, Dialect::Default);
        same_tables(&mut ar, f, a, 4);
        round_trips(&mut ar, f);
        let letter = ar.intern_regex(RegexNode::Letter(a));
        assert_eq!(ar.subregexes(letter), [letter]);
    });
}

#[test]
fn random_nested_formulas_agree_through_every_pass() {
    on_small_stack(|| {
        for seed in 0..2 {
            let mut ar = Arena::new();
            let mut rng = Pcg64::seed_from_u64(seed);
            let config = RandomConfig {
                atoms: 2,
                max_depth: 1,
                ..RandomConfig::default()
            };
            let f = random_nested(&mut ar, &mut rng, &config, DEEP);
            round_trips(&mut ar, f);
            let (g, h) = (nnf(&mut ar, f), simplify(&mut ar, f));
            assert!(is_nnf(&ar, g));
            same_tables(&mut ar, f, g, 3);
            same_tables(&mut ar, f, h, 3);
            assert_eq!(ar.is_pure_past(f), ar.is_pure_past(g));
        }
    });
}

#[test]
fn spec_documents_with_deep_formulas_lets_and_integers() {
    on_small_stack(|| {
        // A `let` chain: each definition one `X[!]` above the previous one.
        let mut text = String::from("fluent p;\nlet f0 = p;\n");
        for i in 1..=DEEP {
            text.push_str(&format!("let f{i} = X[!] f{};\n", i - 1));
        }
        // A parameter whose value is a long sum and a deep negation.
        text.push_str(&format!("param n = {}1;\n", "1 + ".repeat(DEEP - 1)));
        text.push_str(&format!(
            "param m = {}3{};\n",
            "-(".repeat(DEEP),
            ")".repeat(DEEP)
        ));
        text.push_str(&format!("formula top reward 1: f{DEEP};\n"));
        text.push_str(&format!(
            "formula direct reward 2: {}p{};\n",
            "WX (".repeat(DEEP),
            ")".repeat(DEEP)
        ));
        let spec = Spec::parse(&text, &[]).unwrap();
        assert_eq!(
            spec.params,
            [("n".to_owned(), DEEP as i64), ("m".to_owned(), 3)]
        );
        let mut ar = spec.arena.clone();
        let p = ar.atom_formula("p");
        let (mut strong, mut weak) = (p, p);
        for _ in 0..DEEP {
            strong = ar.next(strong);
            weak = ar.weak_next(weak);
        }
        assert_eq!(spec.formulas[0].formula, strong);
        assert_eq!(spec.formulas[1].formula, weak);
        // A big operator whose body is deep.
        let big = format!(
            "fluent q[1..3];\nformula all reward 1: &&[i in 1..3] {}q[i]{};\n",
            "F (".repeat(DEEP),
            ")".repeat(DEEP)
        );
        let spec = Spec::parse(&big, &[]).unwrap();
        assert_eq!(
            spec.arena.size(spec.formulas[0].formula),
            3 * (DEEP as u64 + 1) + 1
        );
    });
}

#[test]
fn the_cli_reads_a_deep_formula_file() {
    let dir = std::env::temp_dir().join(format!("bolt-deep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("deep.ltlf");
    let text = format!("{}p", "X[!] ".repeat(DEEP));
    std::fs::write(&file, &text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_bolt"))
        .arg("parse")
        .arg(&file)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut lines = stdout.lines();
    assert_eq!(lines.next(), Some(text.as_str()));
    assert_eq!(lines.next(), Some("atoms: p"));
    assert_eq!(lines.next(), Some(format!("size: {}", DEEP + 1).as_str()));
}
