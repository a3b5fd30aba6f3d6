//! Printing then parsing gives back the same formula id, in every dialect, for random formulas
//! built directly with the arena constructors over every node kind (regular expressions too).

use bolt::syntax::{Arena, Dialect, Formula, Node, Regex, RegexNode, parse_formula, print};
use proptest::prelude::*;

/// A recipe for a formula, built into an arena afterwards.
#[derive(Clone, Debug)]
enum F {
    Leaf(u8),
    Atom(u8),
    Un(u8, Box<F>),
    Bin(u8, Box<F>, Box<F>),
    Nary(bool, Vec<F>),
    Modal(bool, Box<R>, Box<F>),
}

#[derive(Clone, Debug)]
enum R {
    Letter(P),
    Test(Box<F>),
    Seq(Box<R>, Box<R>),
    Choice(Box<R>, Box<R>),
    Star(Box<R>),
}

/// A propositional formula (the only kind allowed as a regex letter).
#[derive(Clone, Debug)]
enum P {
    Atom(u8),
    True,
    False,
    Not(Box<P>),
    And(Box<P>, Box<P>),
    Or(Box<P>, Box<P>),
    Imp(Box<P>, Box<P>),
    Xor(Box<P>, Box<P>),
}

const NAMES: [&str; 6] = ["a", "b", "Foo", "G", "x y", "q\"\\"];

fn prop() -> impl Strategy<Value = P> {
    let leaf = prop_oneof![(0u8..6).prop_map(P::Atom), Just(P::True), Just(P::False)];
    leaf.prop_recursive(3, 12, 2, |p| {
        prop_oneof![
            p.clone().prop_map(|x| P::Not(Box::new(x))),
            (p.clone(), p.clone()).prop_map(|(a, b)| P::And(Box::new(a), Box::new(b))),
            (p.clone(), p.clone()).prop_map(|(a, b)| P::Or(Box::new(a), Box::new(b))),
            (p.clone(), p.clone()).prop_map(|(a, b)| P::Imp(Box::new(a), Box::new(b))),
            (p.clone(), p).prop_map(|(a, b)| P::Xor(Box::new(a), Box::new(b))),
        ]
    })
}

fn formula() -> impl Strategy<Value = F> {
    let leaf = prop_oneof![(0u8..8).prop_map(F::Leaf), (0u8..6).prop_map(F::Atom)];
    leaf.prop_recursive(5, 40, 3, |f| {
        let regex = {
            let f = f.clone();
            let rleaf = prop_oneof![
                prop().prop_map(R::Letter),
                f.prop_map(|x| R::Test(Box::new(x))),
            ];
            rleaf.prop_recursive(3, 10, 2, |r| {
                prop_oneof![
                    (r.clone(), r.clone()).prop_map(|(a, b)| R::Seq(Box::new(a), Box::new(b))),
                    (r.clone(), r.clone()).prop_map(|(a, b)| R::Choice(Box::new(a), Box::new(b))),
                    r.prop_map(|x| R::Star(Box::new(x))),
                ]
            })
        };
        prop_oneof![
            (0u8..10, f.clone()).prop_map(|(k, x)| F::Un(k, Box::new(x))),
            (0u8..8, f.clone(), f.clone()).prop_map(|(k, a, b)| F::Bin(
                k,
                Box::new(a),
                Box::new(b)
            )),
            (any::<bool>(), proptest::collection::vec(f.clone(), 2..4))
                .prop_map(|(c, v)| F::Nary(c, v)),
            (any::<bool>(), regex, f).prop_map(|(d, r, x)| F::Modal(d, Box::new(r), Box::new(x))),
        ]
    })
}

fn build_p(ar: &mut Arena, p: &P) -> Formula {
    match p {
        P::Atom(i) => ar.atom_formula(NAMES[*i as usize]),
        P::True => ar.true_(),
        P::False => ar.false_(),
        P::Not(x) => {
            let x = build_p(ar, x);
            ar.not(x)
        }
        P::And(a, b) | P::Or(a, b) | P::Imp(a, b) | P::Xor(a, b) => {
            let (x, y) = (build_p(ar, a), build_p(ar, b));
            match p {
                P::And(..) => ar.and2(x, y),
                P::Or(..) => ar.or2(x, y),
                P::Imp(..) => ar.implies(x, y),
                _ => ar.xor(x, y),
            }
        }
    }
}

fn build_r(ar: &mut Arena, r: &R) -> Regex {
    let node = match r {
        R::Letter(p) => RegexNode::Letter(build_p(ar, p)),
        R::Test(f) => RegexNode::Test(build(ar, f)),
        R::Seq(a, b) => RegexNode::Seq(build_r(ar, a), build_r(ar, b)),
        R::Choice(a, b) => RegexNode::Choice(build_r(ar, a), build_r(ar, b)),
        R::Star(a) => RegexNode::Star(build_r(ar, a)),
    };
    ar.intern_regex(node)
}

fn build(ar: &mut Arena, f: &F) -> Formula {
    match f {
        F::Leaf(k) => ar.intern(match k {
            0 => Node::True,
            1 => Node::False,
            2 => Node::Tt,
            3 => Node::Ff,
            4 => Node::Last,
            5 => Node::End,
            _ => Node::Start,
        }),
        F::Atom(i) => ar.atom_formula(NAMES[*i as usize]),
        F::Un(k, x) => {
            let x = build(ar, x);
            ar.intern(match k {
                0 => Node::Not(x),
                1 => Node::Next(x),
                2 => Node::WeakNext(x),
                3 => Node::Eventually(x),
                4 => Node::Always(x),
                5 => Node::Yesterday(x),
                6 => Node::WeakYesterday(x),
                7 => Node::Once(x),
                8 => Node::Historically(x),
                _ => Node::Not(x),
            })
        }
        F::Bin(k, a, b) => {
            let (x, y) = (build(ar, a), build(ar, b));
            ar.intern(match k {
                0 => Node::Implies(x, y),
                1 => Node::Equiv(x, y),
                2 => Node::Xor(x, y),
                3 => Node::Until(x, y),
                4 => Node::Release(x, y),
                5 => Node::WeakUntil(x, y),
                6 => Node::StrongRelease(x, y),
                _ => Node::Since(x, y),
            })
        }
        F::Nary(conj, v) => {
            let xs: Vec<Formula> = v.iter().map(|x| build(ar, x)).collect();
            if *conj { ar.and(xs) } else { ar.or(xs) }
        }
        F::Modal(diamond, r, x) => {
            let (r, x) = (build_r(ar, r), build(ar, x));
            if *diamond {
                ar.diamond(r, x)
            } else {
                ar.box_(r, x)
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn print_then_parse_is_identity(recipe in formula()) {
        let mut ar = Arena::new();
        let f = build(&mut ar, &recipe);
        for d in Dialect::ALL {
            let text = print::to_string(&ar, f, d);
            let back = parse_formula(&mut ar, &text, d);
            prop_assert_eq!(back, Ok(f), "dialect {} text {}", d, text);
        }
    }
}

#[test]
fn printing_is_explicit_about_next() {
    let mut ar = Arena::new();
    let a = ar.atom_formula("a");
    let x = ar.next(a);
    let wx = ar.weak_next(a);
    let both = ar.and2(x, wx);
    assert_eq!(
        print::to_string(&ar, both, Dialect::Default),
        "X[!] a & WX a"
    );
    // Keywords and non-identifier names are quoted.
    let g = ar.atom_formula("G");
    let in_ = ar.atom_formula("in");
    let f = ar.or2(g, in_);
    assert_eq!(print::to_string(&ar, f, Dialect::Default), "\"G\" | \"in\"");
}

#[test]
fn deep_formulas_print_without_overflow() {
    let mut ar = Arena::new();
    let mut f = ar.atom_formula("a");
    for _ in 0..200_000 {
        f = ar.always(f);
    }
    let text = print::to_string(&ar, f, Dialect::Default);
    assert_eq!(text.len(), 200_000 * 2 + 1);
    // Within the depth limit the text parses back.
    let mut g = ar.atom_formula("a");
    for i in 0..900 {
        let b = ar.atom_formula("b");
        g = if i % 2 == 0 {
            ar.until(g, b)
        } else {
            ar.not(g)
        };
    }
    let text = print::to_string(&ar, g, Dialect::Default);
    assert_eq!(parse_formula(&mut ar, &text, Dialect::Lydia), Ok(g));
}
