//! Formula parsing: every operator and alias in each dialect lowers to the expected node, the
//! precedence table of docs/semantics.md, and examples in the styles of Spot, Lydia and the
//! finite-synthesis datasets. Expected formulas are built by hand with the arena constructors.

use bolt::syntax::{Arena, Dialect, Formula, Node, RegexNode, parse_formula};

fn parse(ar: &mut Arena, text: &str, d: Dialect) -> Formula {
    match parse_formula(ar, text, d) {
        Ok(f) => f,
        Err(e) => panic!("{text:?} in {d}: {e:?}"),
    }
}

fn atoms(ar: &mut Arena) -> (Formula, Formula, Formula) {
    (
        ar.atom_formula("a"),
        ar.atom_formula("b"),
        ar.atom_formula("c"),
    )
}

#[test]
fn boolean_operators_and_aliases() {
    for d in Dialect::ALL {
        let mut ar = Arena::new();
        let (a, b, _) = atoms(&mut ar);
        let not_a = ar.not(a);
        let and = ar.and2(a, b);
        let or = ar.or2(a, b);
        let imp = ar.implies(a, b);
        let eqv = ar.equiv(a, b);
        let xor = ar.xor(a, b);
        for (texts, want) in [
            (&["!a", "~a"][..], not_a),
            (&["a & b", "a && b"][..], and),
            (&["a | b", "a || b"][..], or),
            (&["a -> b", "a => b"][..], imp),
            (&["a <-> b", "a <=> b"][..], eqv),
            (&["a ^ b", "a xor b"][..], xor),
        ] {
            for t in texts {
                assert_eq!(parse(&mut ar, t, d), want, "{t} in {d}");
            }
        }
    }
}

#[test]
fn constants() {
    let mut ar = Arena::new();
    for (t, n) in [
        ("true", Node::True),
        ("false", Node::False),
        ("tt", Node::Tt),
        ("ff", Node::Ff),
        ("last", Node::Last),
        ("end", Node::End),
        ("start", Node::Start),
        ("first", Node::Start),
    ] {
        let f = parse(&mut ar, t, Dialect::Default);
        assert_eq!(ar.node(f), &n, "{t}");
    }
}

#[test]
fn temporal_operators_in_every_dialect() {
    for d in Dialect::ALL {
        let mut ar = Arena::new();
        let (a, b, _) = atoms(&mut ar);
        let cases: Vec<(&str, Node)> = vec![
            ("X[!] a", Node::Next(a)),
            ("WX a", Node::WeakNext(a)),
            ("N a", Node::WeakNext(a)),
            ("F a", Node::Eventually(a)),
            ("G a", Node::Always(a)),
            ("Y a", Node::Yesterday(a)),
            ("WY a", Node::WeakYesterday(a)),
            ("O a", Node::Once(a)),
            ("H a", Node::Historically(a)),
            ("a U b", Node::Until(a, b)),
            ("a R b", Node::Release(a, b)),
            ("a V b", Node::Release(a, b)),
            ("a W b", Node::WeakUntil(a, b)),
            ("a M b", Node::StrongRelease(a, b)),
            ("a S b", Node::Since(a, b)),
        ];
        for (t, n) in cases {
            let f = parse(&mut ar, t, d);
            assert_eq!(ar.node(f), &n, "{t} in {d}");
        }
    }
}

#[test]
fn plain_x_is_weak_except_in_ltlf2dfa() {
    let mut ar = Arena::new();
    let a = ar.atom_formula("a");
    let weak = ar.weak_next(a);
    let strong = ar.next(a);
    assert_eq!(parse(&mut ar, "X a", Dialect::Default), weak);
    assert_eq!(parse(&mut ar, "X a", Dialect::Lydia), weak);
    assert_eq!(parse(&mut ar, "X a", Dialect::Ltlf2dfa), strong);
    assert_eq!(parse(&mut ar, "X[!] a", Dialect::Ltlf2dfa), strong);
    assert_eq!(parse(&mut ar, "WX a", Dialect::Ltlf2dfa), weak);
}

#[test]
fn ldlf_modalities_and_regexes() {
    let mut ar = Arena::new();
    let (a, b, c) = atoms(&mut ar);
    let tt = ar.tt();
    let la = ar.intern_regex(RegexNode::Letter(a));
    let lb = ar.intern_regex(RegexNode::Letter(b));
    // `<a;b*>tt`: the star binds to `b` only.
    let sb = ar.intern_regex(RegexNode::Star(lb));
    let seq = ar.intern_regex(RegexNode::Seq(la, sb));
    let want = ar.diamond(seq, tt);
    assert_eq!(parse(&mut ar, "<a;b*>tt", Dialect::Default), want);
    // `<a & b*>c` stars the whole letter `a & b`.
    let ab = ar.and2(a, b);
    let lab = ar.intern_regex(RegexNode::Letter(ab));
    let sab = ar.intern_regex(RegexNode::Star(lab));
    let want = ar.diamond(sab, c);
    assert_eq!(parse(&mut ar, "<a & b*>c", Dialect::Default), want);
    // `[true*](a -> <b>tt)`.
    let t = ar.true_();
    let lt = ar.intern_regex(RegexNode::Letter(t));
    let st = ar.intern_regex(RegexNode::Star(lt));
    let db = ar.diamond(lb, tt);
    let imp = ar.implies(a, db);
    let want = ar.box_(st, imp);
    assert_eq!(
        parse(&mut ar, "[true*](a -> <b>tt)", Dialect::Default),
        want
    );
    // `+` is looser than `;`, and both group to the left.
    let lc = ar.intern_regex(RegexNode::Letter(c));
    let ab_seq = ar.intern_regex(RegexNode::Seq(la, lb));
    let choice = ar.intern_regex(RegexNode::Choice(ab_seq, lc));
    let want = ar.diamond(choice, tt);
    assert_eq!(parse(&mut ar, "<a ; b + c>tt", Dialect::Default), want);
    let abc = ar.intern_regex(RegexNode::Seq(ab_seq, lc));
    let want = ar.diamond(abc, tt);
    assert_eq!(parse(&mut ar, "<a ; b ; c>tt", Dialect::Default), want);
    // A test takes a whole formula, temporal ones included.
    let fa = ar.eventually(a);
    let test = ar.intern_regex(RegexNode::Test(fa));
    let want = ar.diamond(test, b);
    assert_eq!(parse(&mut ar, "<F a?>b", Dialect::Default), want);
}

#[test]
fn precedence_table() {
    let mut ar = Arena::new();
    let (a, b, c) = atoms(&mut ar);
    let buc = ar.until(b, c);
    let want = ar.and2(a, buc);
    assert_eq!(parse(&mut ar, "a & b U c", Dialect::Default), want);
    let na = ar.not(a);
    let want = ar.until(na, b);
    assert_eq!(parse(&mut ar, "!a U b", Dialect::Default), want);
    let bc = ar.implies(b, c);
    let want = ar.implies(a, bc);
    assert_eq!(parse(&mut ar, "a -> b -> c", Dialect::Default), want);
    let ga = ar.always(a);
    let want = ar.eventually(ga);
    assert_eq!(parse(&mut ar, "F G a", Dialect::Default), want);
    // `U` is right-associative.
    let want = ar.until(a, buc);
    assert_eq!(parse(&mut ar, "a U b U c", Dialect::Default), want);
    // `^` is below `|`, which is below `&`.
    let bc_and = ar.and2(b, c);
    let or = ar.or2(a, bc_and);
    let x = ar.xor(or, c);
    assert_eq!(parse(&mut ar, "a | b & c ^ c", Dialect::Default), x);
    // `^` groups to the left.
    let ab = ar.xor(a, b);
    let want = ar.xor(ab, c);
    assert_eq!(parse(&mut ar, "a ^ b ^ c", Dialect::Default), want);
    // Binary temporal operators bind tighter than `->`.
    let aub = ar.until(a, b);
    let want = ar.implies(aub, c);
    assert_eq!(parse(&mut ar, "a U b -> c", Dialect::Default), want);
    // Parentheses override.
    let ab_and = ar.and2(a, b);
    let want = ar.until(ab_and, c);
    assert_eq!(parse(&mut ar, "(a & b) U c", Dialect::Default), want);
}

#[test]
fn lydia_until_is_looser_and_left_associative() {
    let mut ar = Arena::new();
    let (a, b, c) = atoms(&mut ar);
    let ab = ar.and2(a, b);
    let want = ar.until(ab, c);
    assert_eq!(parse(&mut ar, "a & b U c", Dialect::Lydia), want);
    let bc = ar.or2(b, c);
    let want = ar.release(a, bc);
    assert_eq!(parse(&mut ar, "a R b | c", Dialect::Lydia), want);
    let aub = ar.until(a, b);
    let want = ar.until(aub, c);
    assert_eq!(parse(&mut ar, "a U b U c", Dialect::Lydia), want);
    // Still tighter than `->`.
    let want = ar.implies(aub, c);
    assert_eq!(parse(&mut ar, "a U b -> c", Dialect::Lydia), want);
    // And ltlf2dfa keeps the default precedence.
    let buc = ar.until(b, c);
    let want = ar.and2(a, buc);
    assert_eq!(parse(&mut ar, "a & b U c", Dialect::Ltlf2dfa), want);
}

#[test]
fn words_quotes_and_comments() {
    let mut ar = Arena::new();
    let foo = ar.atom_formula("Foo");
    assert_eq!(parse(&mut ar, "\"Foo\"", Dialect::Default), foo);
    let g = ar.atom_formula("G");
    let fg = ar.eventually(g);
    assert_eq!(parse(&mut ar, "F \"G\"", Dialect::Default), fg);
    let odd = ar.atom_formula("say \"hi\" \\ bye");
    assert_eq!(
        parse(&mut ar, r#""say \"hi\" \\ bye""#, Dialect::Default),
        odd
    );
    let a = ar.atom_formula("a");
    assert_eq!(parse(&mut ar, "\"a\"", Dialect::Default), a);
    let b = ar.atom_formula("_b2");
    let both = ar.and2(a, b);
    assert_eq!(
        parse(&mut ar, "a # first\n & // second\n _b2", Dialect::Default),
        both
    );
    // Maximal munch: `Fa` is not `F a`, but `xor`, `tt` inside longer words are atoms.
    let xora = ar.atom_formula("xora");
    assert_eq!(parse(&mut ar, "xora", Dialect::Default), xora);
}

#[test]
fn examples_of_the_fields_tools() {
    let mut ar = Arena::new();
    let (a, b, c) = atoms(&mut ar);
    // Spot's LTLf style.
    let xb = ar.next(b);
    let imp = ar.implies(a, xb);
    let want = ar.always(imp);
    assert_eq!(parse(&mut ar, "G(a -> X[!] b)", Dialect::Default), want);
    let buc = ar.until(b, c);
    let xbuc = ar.next(buc);
    let conj = ar.and2(a, xbuc);
    let want = ar.eventually(conj);
    assert_eq!(
        parse(&mut ar, "F(a & X[!] (b U c))", Dialect::Default),
        want
    );
    // Lydia's `.ldlf` style.
    let tt = ar.tt();
    let la = ar.intern_regex(RegexNode::Letter(a));
    let lb = ar.intern_regex(RegexNode::Letter(b));
    let ab = ar.intern_regex(RegexNode::Seq(la, lb));
    let star = ar.intern_regex(RegexNode::Star(ab));
    let want = ar.diamond(star, tt);
    assert_eq!(parse(&mut ar, "<(a; b)*>tt", Dialect::Lydia), want);
    let t = ar.true_();
    let lt = ar.intern_regex(RegexNode::Letter(t));
    let st = ar.intern_regex(RegexNode::Star(lt));
    let db = ar.diamond(lb, tt);
    let want = ar.box_(st, db);
    assert_eq!(parse(&mut ar, "[true*]<b>tt", Dialect::Lydia), want);
    let sa = ar.intern_regex(RegexNode::Star(la));
    let tb = ar.intern_regex(RegexNode::Test(b));
    let seq = ar.intern_regex(RegexNode::Seq(sa, tb));
    let want = ar.diamond(seq, tt);
    assert_eq!(parse(&mut ar, "<a*; b?>tt", Dialect::Lydia), want);
    // finite-synthesis-datasets style.
    let p12 = ar.atom_formula("p12");
    let q3 = ar.atom_formula("q3");
    let xq = ar.next(q3);
    let imp = ar.implies(p12, xq);
    let g = ar.always(imp);
    let eq = ar.equiv(a, b);
    let want = ar.and2(g, eq);
    assert_eq!(
        parse(&mut ar, "G(p12 -> X[!] q3) && (a <-> b)", Dialect::Default),
        want
    );
}

#[test]
fn deep_but_allowed_nesting_and_long_chains() {
    let mut ar = Arena::new();
    let text = format!("{}a", "!".repeat(900));
    let f = parse(&mut ar, &text, Dialect::Default);
    assert_eq!(ar.size(f), 901);
    let long = vec!["a"; 50_000].join(" & ");
    let a = ar.atom_formula("a");
    assert_eq!(parse(&mut ar, &long, Dialect::Default), a);
    let distinct: Vec<String> = (0..20_000).map(|i| format!("p{i}")).collect();
    let f = parse(&mut ar, &distinct.join(" | "), Dialect::Default);
    assert!(matches!(ar.node(f), Node::Or(cs) if cs.len() == 20_000));
}
