//! Implication between formulas at every position that has a letter, proved syntactically: the
//! rules that decide which obligations imply which (see [`implications`](super::implications)),
//! and the reach that bounds which pairs a proof can connect.
//!
//! The rules are monotonicity of the operators and the unfolding laws (`a U b` holds where `b`
//! does, `F y` wherever `F y` holds later), each proved at positions `i < n` only; the kinds of
//! two obligations decide whether that is enough for them (the end of the trace, see
//! `Progress::obligation_implies`).
//!
//! Invariants: [`implies_at_letters`] is sound (the tests compare it with the reference
//! evaluator on random traces); every rule follows one premise in which the implying formula
//! moves only by [`Side::Down`] steps and the implied one only by [`Side::Up`] steps, at most
//! [`IMPLICATION_DEPTH`] in all, so that [`reach`] finds every pair a proof can connect.
//!
//! Costs: a proof tries each rule's premises to depth [`IMPLICATION_DEPTH`], a few dozen steps on
//! the formulas met; [`reach`] is one pass over the nodes within that depth.

use crate::syntax::{Arena, Formula, Node};

/// How many steps down the two formulas [`implies_at_letters`] takes before it gives up.
pub(super) const IMPLICATION_DEPTH: u32 = 8;

/// The two directions of the reach of [`Implications`](super::implications::Implications).
#[derive(Clone, Copy)]
pub(super) enum Side {
    /// From the implying formula: into a conjunct, under `G`, `F`, `X[!]` and `WX`, to the
    /// second operand of `U`, `R` and `M`.
    Down,
    /// From the implied formula: into a disjunct, under `F`, `G`, `X[!]` and `WX`, to the
    /// second operand of `U` and `W`.
    Up,
}

/// The nodes `f` reaches on `side` within [`IMPLICATION_DEPTH`] steps, and whether one of them
/// is the constant a proof can end on there (false down, true up).
pub(super) fn reach(arena: &Arena, f: Formula, side: Side) -> (Vec<Formula>, bool) {
    let mut seen = rustc_hash::FxHashSet::default();
    seen.insert(f);
    let mut all = vec![f];
    let mut layer = 0..1;
    for _ in 0..IMPLICATION_DEPTH {
        for i in layer.clone() {
            let g = all[i];
            let mut step = |h: Formula| {
                if seen.insert(h) {
                    all.push(h);
                }
            };
            match (side, arena.node(g)) {
                (Side::Down, Node::And(cs)) | (Side::Up, Node::Or(cs)) => {
                    cs.iter().for_each(|&c| step(c))
                }
                (_, Node::Always(x) | Node::Eventually(x) | Node::Next(x) | Node::WeakNext(x))
                | (_, Node::Until(_, x))
                | (Side::Down, Node::Release(_, x) | Node::StrongRelease(_, x))
                | (Side::Up, Node::WeakUntil(_, x)) => step(*x),
                _ => {}
            }
        }
        layer = layer.end..all.len();
    }
    let constant = all.iter().any(|&g| match side {
        Side::Down => matches!(arena.node(g), Node::Ff | Node::False),
        Side::Up => matches!(arena.node(g), Node::Tt | Node::True),
    });
    (all, constant)
}

/// Does `a` imply `b` at every position that has a letter (i < n)? A sound, incomplete
/// syntactic check (monotonicity of the temporal operators and the unfolding laws), bounded in
/// depth so that it stays cheap.
pub(super) fn implies_at_letters(arena: &Arena, a: Formula, b: Formula, depth: u32) -> bool {
    if a == b {
        return true;
    }
    if depth == 0 {
        return false;
    }
    let d = depth - 1;
    let rec = |x: Formula, y: Formula| implies_at_letters(arena, x, y, d);
    match arena.node(b) {
        Node::Tt | Node::True => return true,
        Node::Or(cs) if cs.iter().any(|&c| rec(a, c)) => return true,
        Node::Until(_, y) | Node::WeakUntil(_, y) | Node::Eventually(y) if rec(a, *y) => {
            return true;
        }
        _ => {}
    }
    match (arena.node(a), arena.node(b)) {
        (Node::Ff | Node::False, _) => true,
        (Node::And(cs), _) if cs.iter().any(|&c| rec(c, b)) => true,
        (Node::Always(x), _) if rec(*x, b) => true,
        (Node::Release(_, y) | Node::StrongRelease(_, y), _) if rec(*y, b) => true,
        (Node::Until(x1, y1), Node::Until(x2, y2) | Node::WeakUntil(x2, y2)) => {
            rec(*x1, *x2) && rec(*y1, *y2)
        }
        // `F y` holds wherever it holds later: `x U y'`, `F x` and `X[!] x` imply it when `y'`
        // or `x` does (the eventuality of `F(p1 ∧ X[!] F(p2 ∧ …))` implies the next one).
        (Node::Until(_, y1), Node::Eventually(y2)) => rec(*y1, *y2) || rec(*y1, b),
        (Node::Eventually(x), Node::Eventually(y)) => rec(*x, *y) || rec(*x, b),
        (Node::Next(x), Node::Eventually(_)) => rec(*x, b),
        (Node::Always(x), Node::Always(y)) => rec(*x, *y),
        (Node::Next(x), Node::Next(y) | Node::WeakNext(y))
        | (Node::WeakNext(x), Node::WeakNext(y)) => rec(*x, *y),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::semantics::Evaluator;
    use crate::syntax::random::{RandomConfig, atom_pool, random_formula, random_trace};
    use rand::SeedableRng;

    /// Every implication proved between subformulas of random formulas holds at every position
    /// with a letter of random traces, by the reference evaluator.
    #[test]
    fn every_implication_proved_holds_on_random_traces() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(23);
        let config = RandomConfig {
            atoms: 2,
            max_depth: 6,
            past: false,
            ..RandomConfig::default()
        };
        let mut proved = 0;
        for _ in 0..300 {
            let mut arena = Arena::new();
            let f = random_formula(&mut arena, &mut rng, &config);
            let atoms = atom_pool(&mut arena, config.atoms);
            let subs = arena.subformulas(f);
            let pairs: Vec<(Formula, Formula)> = subs
                .iter()
                .flat_map(|&a| subs.iter().map(move |&b| (a, b)))
                .filter(|&(a, b)| a != b && implies_at_letters(&arena, a, b, IMPLICATION_DEPTH))
                .collect();
            proved += pairs.len();
            for len in 1..=6 {
                let trace = random_trace(&mut rng, &atoms, len);
                let mut eval = Evaluator::new(&arena, &trace);
                for &(a, b) in &pairs {
                    for i in 0..len {
                        assert!(
                            !eval.holds_at(a, i) || eval.holds_at(b, i),
                            "{} does not imply {} at {i} of {trace:?}",
                            crate::syntax::print::to_string(
                                &arena,
                                a,
                                crate::syntax::Dialect::Default
                            ),
                            crate::syntax::print::to_string(
                                &arena,
                                b,
                                crate::syntax::Dialect::Default
                            ),
                        );
                    }
                }
            }
        }
        assert!(proved > 500, "{proved} implications proved");
    }

    /// `F y` holds wherever it holds later: in `F(p1 ∧ X[!] F(p2 ∧ X[!] F p3))` each eventuality
    /// implies the next one (and so its states are closed literals of one chain), not the
    /// previous one.
    #[test]
    fn an_eventuality_implies_the_eventualities_it_waits_for() {
        let mut arena = Arena::new();
        let text = "F(p1 & X[!] F(p2 & X[!] F p3))";
        let f = crate::syntax::parse_formula(&mut arena, text, crate::syntax::Dialect::Default)
            .unwrap();
        let eventualities: Vec<Formula> = arena
            .subformulas(f)
            .into_iter()
            .filter(|&g| matches!(arena.node(g), Node::Eventually(_)))
            .collect();
        // Subformulas come children first: F p3, then the middle one, then f.
        let [third, second, first] = eventualities[..] else {
            panic!("three eventualities in {text}");
        };
        assert_eq!(first, f);
        for (a, b) in [(first, second), (second, third), (first, third)] {
            assert!(implies_at_letters(&arena, a, b, IMPLICATION_DEPTH));
            assert!(!implies_at_letters(&arena, b, a, IMPLICATION_DEPTH));
        }
        let x = arena.node(second).clone();
        let Node::Eventually(body) = x else {
            unreachable!()
        };
        let strong_next = arena.next(third);
        assert!(implies_at_letters(
            &arena,
            strong_next,
            third,
            IMPLICATION_DEPTH
        ));
        let p1 = arena.atom_formula("p1");
        let until = arena.until(p1, body);
        assert!(implies_at_letters(&arena, until, third, IMPLICATION_DEPTH));
    }
}
