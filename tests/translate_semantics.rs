//! The DFA of a formula against the reference evaluator, on thousands of random formulas and
//! random traces, in both empty-trace modes; and the minimization laws.
//!
//! Two independent computations: the translator (symbolic progression + minimization) and the
//! direct recursive evaluator of `docs/semantics.md`.

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::automaton::Dfa;
use bolt::minimize::{Algorithm, MinimizeConfig, minimize};
use bolt::monitor::{Monitor, MonitorConfig, Verdict};
use bolt::semantics::{EmptyTrace, holds};
use bolt::syntax::random::{RandomConfig, atom_pool, random_formula, random_trace};
use bolt::syntax::{Arena, Atom, Formula};
use bolt::translate::{TranslateConfig, TranslateError, Translator};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn letters(trace: &[Vec<Atom>], pool: &[Atom]) -> Vec<Vec<bool>> {
    trace
        .iter()
        .map(|l| pool.iter().map(|a| l.contains(a)).collect())
        .collect()
}

struct Case {
    arena: Arena,
    f: Formula,
    pool: Vec<Atom>,
    alphabet: Arc<Alphabet>,
}

fn case(rng: &mut Pcg64, config: &RandomConfig) -> Case {
    let mut arena = Arena::new();
    let f = random_formula(&mut arena, rng, config);
    let pool = atom_pool(&mut arena, config.atoms);
    let names: Vec<&str> = pool.iter().map(|&a| arena.atom_name(a)).collect();
    let alphabet = Arc::new(Alphabet::new(names).unwrap());
    Case {
        arena,
        f,
        pool,
        alphabet,
    }
}

/// The translation of a case, or `None` when the formula has a past operator over a future one
/// (which the translator rejects by design); any other error fails the test.
fn translated(c: &Case, config: &TranslateConfig, minimize: bool) -> Option<Dfa> {
    let translator = Translator::new(config.clone())
        .alphabet(c.alphabet.clone())
        .minimize(minimize);
    match translator.translate(&c.arena, c.f) {
        Ok(t) => Some(t.dfa),
        Err(TranslateError::FutureUnderPast) => None,
        Err(e) => panic!("translation of formula #{} failed: {e}", c.f.index()),
    }
}

fn check_against_evaluator(seed: u64, formulas: usize, config: &RandomConfig) -> usize {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut checked = 0;
    for _ in 0..formulas {
        let c = case(&mut rng, config);
        for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
            let tc = TranslateConfig {
                empty_trace: mode,
                ..TranslateConfig::default()
            };
            let Some(dfa) = translated(&c, &tc, true) else {
                continue;
            };
            // A DFA steps on its shared diagram; its on-demand per-edge guards must give the
            // same runs.
            dfa.validate().unwrap();
            let by_guards = |word: &[Vec<bool>]| {
                let mut s = dfa.initial();
                for l in word {
                    s = dfa
                        .edges(s)
                        .iter()
                        .find(|e| c.alphabet.eval(&e.guard, l))
                        .expect("guards cover every letter")
                        .target;
                }
                dfa.is_accepting(s)
            };
            for _ in 0..40 {
                let len = rng.random_range(0..=12);
                let trace = random_trace(&mut rng, &c.pool, len);
                let expected = holds(&c.arena, c.f, &trace, mode);
                let word = letters(&trace, &c.pool);
                assert_eq!(
                    by_guards(&word),
                    expected,
                    "guard steps, formula #{}",
                    c.f.index()
                );
                let got = dfa.accepts(&word);
                assert_eq!(
                    got,
                    expected,
                    "formula #{} ({mode:?}) on trace {trace:?}: dfa {got}, evaluator {expected}",
                    c.f.index()
                );
            }
            checked += 1;
        }
    }
    checked
}

#[test]
fn ltlf_formulas_agree_with_the_evaluator() {
    let config = RandomConfig {
        atoms: 3,
        max_depth: 5,
        future: true,
        past: false,
        ldlf: false,
    };
    assert!(check_against_evaluator(1, 600, &config) >= 1000);
}

#[test]
fn ldlf_formulas_agree_with_the_evaluator() {
    let config = RandomConfig {
        atoms: 3,
        max_depth: 4,
        future: false,
        past: false,
        ldlf: true,
    };
    assert!(check_against_evaluator(2, 500, &config) >= 800);
}

#[test]
fn pure_past_formulas_agree_with_the_evaluator() {
    let config = RandomConfig {
        atoms: 3,
        max_depth: 5,
        future: false,
        past: true,
        ldlf: false,
    };
    assert!(check_against_evaluator(3, 500, &config) >= 800);
}

#[test]
fn mixed_formulas_agree_with_the_evaluator() {
    let config = RandomConfig {
        atoms: 4,
        max_depth: 6,
        future: true,
        past: true,
        ldlf: true,
    };
    // Past operators over future ones are rejected; enough of the rest must remain.
    assert!(check_against_evaluator(4, 700, &config) >= 300);
}

#[test]
fn wide_alphabets_agree_with_the_evaluator() {
    let config = RandomConfig {
        atoms: 6,
        max_depth: 6,
        future: true,
        past: false,
        ldlf: true,
    };
    assert!(check_against_evaluator(5, 300, &config) >= 500);
}

fn same_language_on_random_words(a: &Dfa, b: &Dfa, rng: &mut Pcg64) {
    let k = a.alphabet().len();
    for _ in 0..200 {
        let len = rng.random_range(0..=10);
        let w: Vec<Vec<bool>> = (0..len)
            .map(|_| (0..k).map(|_| rng.random_bool(0.5)).collect())
            .collect();
        assert_eq!(a.accepts(&w), b.accepts(&w));
    }
}

#[test]
fn minimization_laws() {
    let config = RandomConfig {
        atoms: 3,
        max_depth: 5,
        future: true,
        past: true,
        ldlf: true,
    };
    let mut rng = Pcg64::seed_from_u64(6);
    let mut checked = 0;
    for _ in 0..400 {
        let c = case(&mut rng, &config);
        let tc = TranslateConfig::default();
        let Some(raw) = translated(&c, &tc, false) else {
            continue;
        };
        raw.validate().unwrap();
        let moore = minimize(&raw, &MinimizeConfig::new().algorithm(Algorithm::Moore));
        let hop = minimize(&raw, &MinimizeConfig::new().algorithm(Algorithm::Hopcroft));
        moore.validate().unwrap();
        hop.validate().unwrap();
        // The minimal DFA is unique: both algorithms find the same size, never more than the input.
        assert_eq!(moore.num_states(), hop.num_states());
        assert!(moore.num_states() <= raw.num_states());
        // Minimizing a minimal DFA changes nothing (the path that renames leaves in place).
        let again = minimize(&moore, &MinimizeConfig::new().algorithm(Algorithm::Moore));
        again.validate().unwrap();
        assert_eq!(again.num_states(), moore.num_states());
        assert_eq!(bolt::product::equivalent(&again, &moore).unwrap(), None);
        assert_eq!(
            minimize(&hop, &MinimizeConfig::new().algorithm(Algorithm::Hopcroft)).num_states(),
            hop.num_states()
        );
        same_language_on_random_words(&raw, &moore, &mut rng);
        same_language_on_random_words(&raw, &hop, &mut rng);
        checked += 1;
    }
    assert!(checked > 200);
}

#[test]
fn direct_and_compositional_strategies_agree() {
    use bolt::product::equivalent;
    use bolt::translate::Strategy;
    let config = RandomConfig {
        atoms: 3,
        max_depth: 5,
        future: true,
        past: true,
        ldlf: true,
    };
    let mut rng = Pcg64::seed_from_u64(7);
    let mut checked = 0;
    for _ in 0..400 {
        let c = case(&mut rng, &config);
        for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
            let direct = TranslateConfig {
                empty_trace: mode,
                strategy: Strategy::Direct,
                ..TranslateConfig::default()
            };
            let comp = TranslateConfig {
                strategy: Strategy::Compositional,
                ..direct.clone()
            };
            let Some(a) = translated(&c, &direct, true) else {
                continue;
            };
            let b = Translator::new(comp.clone())
                .alphabet(c.alphabet.clone())
                .translate(&c.arena, c.f)
                .map(|t| t.dfa)
                .unwrap();
            b.validate().unwrap();
            assert_eq!(
                equivalent(&a, &b).unwrap(),
                None,
                "formula #{} ({mode:?})",
                c.f.index()
            );
            // Both are minimal, and the minimal DFA is unique.
            assert_eq!(a.num_states(), b.num_states());
            for _ in 0..20 {
                let len = rng.random_range(0..=10);
                let trace = random_trace(&mut rng, &c.pool, len);
                assert_eq!(
                    b.accepts(&letters(&trace, &c.pool)),
                    holds(&c.arena, c.f, &trace, mode)
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 400);
}

/// The monitor's verdict after every prefix agrees with evaluating the formula on that prefix,
/// and a permanent verdict is never contradicted later in the trace.
#[test]
fn monitor_agrees_with_the_evaluator_on_every_prefix() {
    let config = RandomConfig {
        atoms: 3,
        max_depth: 5,
        future: true,
        past: true,
        ldlf: true,
    };
    let mut rng = Pcg64::seed_from_u64(8);
    let mut checked = 0;
    for _ in 0..300 {
        let c = case(&mut rng, &config);
        for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
            let tc = TranslateConfig {
                empty_trace: mode,
                ..TranslateConfig::default()
            };
            let Some(dfa) = translated(&c, &tc, true) else {
                continue;
            };
            let mut monitor = Monitor::new([&dfa], &MonitorConfig::default()).unwrap();
            for _ in 0..5 {
                monitor.reset();
                let trace = random_trace(&mut rng, &c.pool, 12);
                let word = letters(&trace, &c.pool);
                let mut permanent: Option<Verdict> = None;
                for k in 0..=trace.len() {
                    if k > 0 {
                        monitor.step(&word[k - 1]);
                    }
                    let v = monitor.verdicts()[0];
                    let expected = holds(&c.arena, c.f, &trace[..k], mode);
                    assert_eq!(
                        v.is_satisfied(),
                        expected,
                        "formula #{} prefix {k}",
                        c.f.index()
                    );
                    if let Some(p) = permanent {
                        assert_eq!(v, p, "a permanent verdict changed");
                    } else if v.is_permanent() {
                        permanent = Some(v);
                    }
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 300);
}
