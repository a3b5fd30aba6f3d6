//! Products, equivalence and conjunctions, checked against running the operands directly.
//!
//! Random complete DFAs are built by splitting `true` with random literals (so guards are
//! disjoint and complete by construction); every product must give on random words, and on
//! every short word of a two-fluent alphabet, the operator applied to both operands' verdicts.

use std::sync::Arc;

use bolt::alphabet::{Alphabet, FluentId};
use bolt::automaton::{Dfa, StateId};
use bolt::product::{BoolOp, ProductConfig, ProductError, equivalent, product};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn random_dfa(ab: &Arc<Alphabet>, rng: &mut Pcg64, max_states: usize) -> Dfa {
    let n = rng.random_range(1..=max_states);
    let mut d = Dfa::builder(ab.clone(), n, StateId(rng.random_range(0..n) as u32));
    for s in 0..n {
        let mut parts = vec![ab.tt()];
        for _ in 0..rng.random_range(0..5) {
            let i = rng.random_range(0..parts.len());
            let mut cube = ab.literal(
                FluentId(rng.random_range(0..ab.len()) as u16),
                rng.random_bool(0.5),
            );
            if rng.random_bool(0.3) {
                cube = cube.and(&ab.literal(
                    FluentId(rng.random_range(0..ab.len()) as u16),
                    rng.random_bool(0.5),
                ));
            }
            let (inside, outside) = (parts[i].and(&cube), parts[i].and_not(&cube));
            if !inside.is_false() && !outside.is_false() {
                parts[i] = inside;
                parts.push(outside);
            }
        }
        for p in parts {
            d.add_edge(StateId(s as u32), p, StateId(rng.random_range(0..n) as u32));
        }
        d.set_accepting(StateId(s as u32), rng.random_bool(0.4));
    }
    d.build()
        .expect("the generator builds complete deterministic DFAs")
}

fn random_word(ab: &Alphabet, rng: &mut Pcg64, max_len: usize) -> Vec<Vec<bool>> {
    let len = rng.random_range(0..=max_len);
    (0..len)
        .map(|_| (0..ab.len()).map(|_| rng.random_bool(0.5)).collect())
        .collect()
}

/// Every word of length at most `max_len` over an alphabet of `fluents` fluents.
fn all_words(fluents: usize, max_len: usize) -> Vec<Vec<Vec<bool>>> {
    let letters: Vec<Vec<bool>> = (0..1u32 << fluents)
        .map(|bits| (0..fluents).map(|i| bits >> i & 1 == 1).collect())
        .collect();
    let mut words = vec![Vec::new()];
    let mut frontier: Vec<Vec<Vec<bool>>> = vec![Vec::new()];
    for _ in 0..max_len {
        let mut next = Vec::new();
        for w in &frontier {
            for l in &letters {
                let mut v = w.clone();
                v.push(l.clone());
                next.push(v);
            }
        }
        words.extend(next.iter().cloned());
        frontier = next;
    }
    words
}

/// "An odd number of letters so far had fluent `f`"-style counter: `k` states counting letters
/// with `f` modulo `k`, accepting at 0. Over independent fluents all pairs are reachable.
fn counter(ab: &Arc<Alphabet>, f: &str, k: u32) -> Dfa {
    let g = ab.literal(ab.fluent(f).unwrap(), true);
    let mut d = Dfa::builder(ab.clone(), k as usize, StateId(0));
    for s in 0..k {
        d.add_edge(StateId(s), g.clone(), StateId((s + 1) % k));
        d.add_edge(StateId(s), g.not(), StateId(s));
    }
    d.set_accepting(StateId(0), true);
    d.build().unwrap()
}

#[test]
fn products_agree_with_both_operands_on_random_words() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..40 {
        let (x, y) = (random_dfa(&ab, &mut rng, 6), random_dfa(&ab, &mut rng, 6));
        for op in BoolOp::ALL {
            for collapse in [true, false] {
                let config = ProductConfig::new().op(op).collapse_sinks(collapse);
                let p = product([&x, &y], &config).unwrap();
                p.validate().unwrap();
                assert!(p.num_states() <= x.num_states() * y.num_states() + 2);
                for _ in 0..60 {
                    let w = random_word(&ab, &mut rng, 8);
                    assert_eq!(
                        p.accepts(&w),
                        op.apply(x.accepts(&w), y.accepts(&w)),
                        "{op:?} on {w:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn products_agree_with_both_operands_on_every_short_word() {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let words = all_words(2, 4);
    let mut rng = Pcg64::seed_from_u64(11);
    for _ in 0..15 {
        let (x, y) = (random_dfa(&ab, &mut rng, 5), random_dfa(&ab, &mut rng, 5));
        for op in BoolOp::ALL {
            let p = product([&x, &y], &ProductConfig::new().op(op)).unwrap();
            p.validate().unwrap();
            for w in &words {
                assert_eq!(
                    p.accepts(w),
                    op.apply(x.accepts(w), y.accepts(w)),
                    "{op:?} on {w:?}"
                );
            }
        }
    }
}

#[test]
fn product_numbering_is_breadth_first_from_the_initial_pair() {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..20 {
        let (x, y) = (random_dfa(&ab, &mut rng, 5), random_dfa(&ab, &mut rng, 5));
        let p = product([&x, &y], &ProductConfig::new().op(BoolOp::Xor)).unwrap();
        // Breadth-first numbering is a fixed point of renumbering breadth-first.
        let order: Vec<u32> = p.bfs_order().iter().map(|s| s.0).collect();
        assert_eq!(order, (0..p.num_states() as u32).collect::<Vec<_>>());
        assert_eq!(p.initial(), StateId(0));
    }
}

#[test]
fn collapsing_sinks_merges_decided_pairs() {
    // x = "G !a": 0 accepting, a leads to the rejecting sink 1.
    // y = "F b": b leads from 0 to the accepting sink 1.
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let a = ab.literal(ab.fluent("a").unwrap(), true);
    let b = ab.literal(ab.fluent("b").unwrap(), true);
    let mut x = Dfa::builder(ab.clone(), 2, StateId(0));
    x.add_edge(StateId(0), a.not(), StateId(0));
    x.add_edge(StateId(0), a.clone(), StateId(1));
    x.add_edge(StateId(1), ab.tt(), StateId(1));
    x.set_accepting(StateId(0), true);
    let x = x.build().unwrap();
    let mut y = Dfa::builder(ab.clone(), 2, StateId(0));
    y.add_edge(StateId(0), b.not(), StateId(0));
    y.add_edge(StateId(0), b.clone(), StateId(1));
    y.add_edge(StateId(1), ab.tt(), StateId(1));
    y.set_accepting(StateId(1), true);
    let y = y.build().unwrap();
    // Without collapsing, all four pairs are reachable from (0, 0) by one letter each.
    let plain = product([&x, &y], &ProductConfig::new().collapse_sinks(false)).unwrap();
    assert_eq!(plain.num_states(), 4);
    // (1, 0) and (1, 1) are both decided false for And: one sink remains, with (0, 0), (0, 1).
    let collapsed = product([&x, &y], &ProductConfig::new()).unwrap();
    collapsed.validate().unwrap();
    assert_eq!(collapsed.num_states(), 3);
    assert_eq!(collapsed.rejecting_sinks().len(), 1);
    assert_eq!(equivalent(&plain, &collapsed).unwrap(), None);
    // For Or, (0, 1) and (1, 1) are decided true (y accepts forever) and merge instead.
    let or = product([&x, &y], &ProductConfig::new().op(BoolOp::Or)).unwrap();
    assert_eq!(or.num_states(), 3);
    assert_eq!(or.accepting_sinks().len(), 1);
}

#[test]
fn a_dfa_is_equivalent_to_itself_and_to_renumbered_copies() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..30 {
        let x = random_dfa(&ab, &mut rng, 7);
        assert_eq!(equivalent(&x, &x).unwrap(), None);
        assert_eq!(equivalent(&x, &x.reachable_part()).unwrap(), None);
        assert_eq!(
            equivalent(&x, &product([&x, &x], &ProductConfig::new()).unwrap()).unwrap(),
            None
        );
        // x ↔ x accepts everything, so it is the complement of x xor x.
        let all = product([&x, &x], &ProductConfig::new().op(BoolOp::Equiv)).unwrap();
        let none = product([&x, &x], &ProductConfig::new().op(BoolOp::Xor)).unwrap();
        assert!(none.is_empty());
        assert_eq!(equivalent(&all, &none.complement()).unwrap(), None);
    }
}

#[test]
fn de_morgan_holds_for_products() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(13);
    for _ in 0..30 {
        let (x, y) = (random_dfa(&ab, &mut rng, 6), random_dfa(&ab, &mut rng, 6));
        let or = product([&x, &y], &ProductConfig::new().op(BoolOp::Or)).unwrap();
        let not_and_not = product([&x.complement(), &y.complement()], &ProductConfig::new())
            .unwrap()
            .complement();
        assert_eq!(equivalent(&or, &not_and_not).unwrap(), None);
        let implies = product([&x, &y], &ProductConfig::new().op(BoolOp::Implies)).unwrap();
        let not_x_or_y =
            product([&x.complement(), &y], &ProductConfig::new().op(BoolOp::Or)).unwrap();
        assert_eq!(equivalent(&implies, &not_x_or_y).unwrap(), None);
    }
}

#[test]
fn counterexamples_distinguish_and_are_shortest() {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let words = all_words(2, 3);
    let mut rng = Pcg64::seed_from_u64(17);
    let mut found = 0;
    for _ in 0..60 {
        let (x, y) = (random_dfa(&ab, &mut rng, 4), random_dfa(&ab, &mut rng, 4));
        match equivalent(&x, &y).unwrap() {
            Some(w) => {
                found += 1;
                assert_ne!(x.accepts(&w), y.accepts(&w), "{w:?} does not distinguish");
                // No shorter word (among those enumerated) distinguishes them.
                for v in words.iter().filter(|v| v.len() < w.len()) {
                    assert_eq!(
                        x.accepts(v),
                        y.accepts(v),
                        "{v:?} is shorter than {w:?} and distinguishes"
                    );
                }
            }
            None => {
                for v in &words {
                    assert_eq!(
                        x.accepts(v),
                        y.accepts(v),
                        "called equivalent but {v:?} distinguishes"
                    );
                }
            }
        }
    }
    assert!(
        found > 10,
        "the random pairs should mostly differ, got {found}"
    );
}

#[test]
fn equivalence_finds_a_long_difference() {
    // counter(a, 5) and counter(a, 6) first differ after five letters with a: "aaaaa" is
    // accepted by the first only.
    let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    let w = equivalent(&counter(&ab, "a", 5), &counter(&ab, "a", 6))
        .unwrap()
        .unwrap();
    assert_eq!(w, vec![vec![true]; 5]);
}

#[test]
fn alphabets_must_match() {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let ba = Arc::new(Alphabet::new(["b", "a"]).unwrap());
    let x = counter(&ab, "a", 2);
    let y = counter(&ba, "a", 2);
    let err = product([&x, &y], &ProductConfig::new()).unwrap_err();
    assert_eq!(
        err,
        ProductError::AlphabetMismatch {
            left: vec!["a".into(), "b".into()],
            right: vec!["b".into(), "a".into()]
        }
    );
    assert!(matches!(
        equivalent(&x, &y),
        Err(ProductError::AlphabetMismatch { .. })
    ));
    assert!(matches!(
        product([&x, &y], &ProductConfig::new()),
        Err(ProductError::AlphabetMismatch { .. })
    ));
}

#[test]
fn equal_alphabets_in_other_arcs_combine_with_the_left_arc() {
    let ab1 = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let ab2 = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let p = product(
        [&counter(&ab1, "a", 2), &counter(&ab2, "b", 3)],
        &ProductConfig::new(),
    )
    .unwrap();
    assert!(Arc::ptr_eq(p.alphabet(), &ab1));
    assert_eq!(p.num_states(), 6);
}

#[test]
fn the_state_limit_is_enforced() {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let (x, y) = (counter(&ab, "a", 3), counter(&ab, "b", 4));
    assert_eq!(
        product([&x, &y], &ProductConfig::new().max_states(11)).unwrap_err(),
        ProductError::TooManyStates { limit: 11 }
    );
    assert_eq!(
        product([&x, &y], &ProductConfig::new().max_states(12))
            .unwrap()
            .num_states(),
        12
    );
}

#[test]
fn a_product_of_many_is_the_fold_of_its_operator() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(19);
    for op in [BoolOp::And, BoolOp::Or, BoolOp::Xor, BoolOp::Equiv] {
        for _ in 0..20 {
            let k = rng.random_range(1..=4);
            let dfas: Vec<Dfa> = (0..k).map(|_| random_dfa(&ab, &mut rng, 4)).collect();
            let all = product(&dfas, &ProductConfig::new().op(op)).unwrap();
            all.validate().unwrap();
            for _ in 0..100 {
                let w = random_word(&ab, &mut rng, 8);
                let fold = dfas
                    .iter()
                    .map(|d| d.accepts(&w))
                    .reduce(|x, y| op.apply(x, y));
                assert_eq!(Some(all.accepts(&w)), fold, "{op:?} on {w:?}");
            }
        }
    }
    assert_eq!(
        product([], &ProductConfig::new()).unwrap_err(),
        ProductError::NoOperands
    );
    let x = random_dfa(&ab, &mut rng, 4);
    let implies = ProductConfig::new().op(BoolOp::Implies);
    assert_eq!(
        product([&x, &x, &x], &implies).unwrap_err(),
        ProductError::NotBinary(3)
    );
}

#[test]
fn a_product_of_many_multiplies_the_smallest_first() {
    // Without sink collapsing, a left-to-right fold of these would build 4 * 2 = 8 states at
    // its first product, past the limit of 5; smallest first multiplies the two 2-state DFAs
    // (2 states, empty) and stops there.
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let x = counter(&ab, "a", 2);
    let (c4, xc, c3) = (counter(&ab, "b", 4), x.complement(), counter(&ab, "c", 3));
    let config = ProductConfig::new().collapse_sinks(false).max_states(5);
    let all = product([&c4, &x, &c3, &xc], &config).unwrap();
    assert!(all.is_empty());
    assert_eq!(
        product([&c4, &x], &config).unwrap_err(),
        ProductError::TooManyStates { limit: 5 }
    );
}

#[test]
fn a_conjunction_stops_at_an_empty_product() {
    // Without sink collapsing, the empty product of the two 2-state DFAs has 2 states and its
    // product with the 3-state counter 6, past the limit of 5: the conjunction succeeds only
    // because it stops at the empty product.
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let x = counter(&ab, "a", 2);
    let (xc, c3, c4) = (x.complement(), counter(&ab, "b", 3), counter(&ab, "a", 4));
    let config = ProductConfig::new().collapse_sinks(false).max_states(5);
    let all = product([&x, &xc, &c3, &c4], &config).unwrap();
    assert!(all.is_empty());
    assert_eq!(
        product([&x, &x, &c3, &c4], &config).unwrap_err(),
        ProductError::TooManyStates { limit: 5 }
    );
}

#[test]
fn operators_have_their_truth_tables() {
    // Rows (a, b) = (F, F), (F, T), (T, F), (T, T), written out by hand: the product tests use
    // `apply` as their oracle, so it must be right on its own.
    let table = [
        (BoolOp::And, [false, false, false, true]),
        (BoolOp::Or, [false, true, true, true]),
        (BoolOp::Xor, [false, true, true, false]),
        (BoolOp::Implies, [true, true, false, true]),
        (BoolOp::Equiv, [true, false, false, true]),
    ];
    for (op, expected) in table {
        let got = [(false, false), (false, true), (true, false), (true, true)]
            .map(|(a, b)| op.apply(a, b));
        assert_eq!(got, expected, "{op:?}");
    }
}
