//! One `Translator` used for many translations against a new translator for each: the kept BDD
//! workspace must not change any result. Random formulas of every logic over alphabets of
//! different sizes (the workspace's variables change roles between translations), minimized
//! and not (the construction's own automaton shows any dependence on what the manager held
//! before), both strategies, with a formula in the middle whose node table outgrows the small
//! one (the workspace is then dropped and made anew), and a failed translation (its workspace
//! is dropped).

use bolt::export::to_json;
use bolt::syntax::random::{RandomConfig, random_formula};
use bolt::syntax::{Arena, Dialect, Formula, parse_formula, print};
use bolt::translate::{Strategy, TranslateConfig, TranslateError, Translator};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// What a translation gives that must not depend on history: the automaton as exported, and
/// the construction's counts (not its times).
fn outcome(t: &Translator, arena: &Arena, f: Formula) -> Result<(String, [usize; 3]), String> {
    match t.translate(arena, f) {
        Ok(t) => Ok((
            to_json(&t.dfa),
            [
                t.stats.raw_states,
                t.stats.peak_bdd_nodes,
                t.stats.obligations,
            ],
        )),
        Err(e) => Err(e.to_string()),
    }
}

/// "The `n`-th last letter has `p`": 2^n states, whose direct translation needs more than the
/// small node table from n = 15 on.
fn nth_last(arena: &mut Arena, n: usize) -> Formula {
    let text = format!("F(p & {}last{})", "X[!](".repeat(n - 1), ")".repeat(n - 1));
    parse(arena, &text)
}

fn parse(arena: &mut Arena, text: &str) -> Formula {
    parse_formula(arena, text, Dialect::Default).expect("a valid formula")
}

#[test]
fn a_kept_workspace_changes_no_result() {
    let mut rng = Pcg64::seed_from_u64(0x7e05e);
    for strategy in [Strategy::Direct, Strategy::Compositional] {
        for minimize in [true, false] {
            let config = TranslateConfig::new().strategy(strategy);
            let shared = Translator::new(config.clone()).minimize(minimize);
            for i in 0..160 {
                let mut arena = Arena::new();
                let f = if i == 80 {
                    nth_last(&mut arena, 15)
                } else {
                    let logic = rng.random_range(0..3);
                    let random = RandomConfig {
                        atoms: rng.random_range(1..7),
                        max_depth: rng.random_range(2..7),
                        future: logic != 2,
                        past: logic == 2 || rng.random_bool(0.2),
                        ldlf: logic == 1,
                    };
                    random_formula(&mut arena, &mut rng, &random)
                };
                let fresh = Translator::new(config.clone()).minimize(minimize);
                let expected = outcome(&fresh, &arena, f);
                let got = outcome(&shared, &arena, f);
                assert_eq!(
                    got,
                    expected,
                    "{strategy:?}, minimize {minimize}, formula {i}: {}",
                    print::display(&arena, f, Dialect::Default)
                );
            }
        }
    }
}

#[test]
fn a_failed_translation_leaves_the_translator_usable() {
    let shared = Translator::new(TranslateConfig::new().max_states(4));
    let mut arena = Arena::new();
    let big = nth_last(&mut arena, 5);
    assert!(matches!(
        shared.translate(&arena, big),
        Err(TranslateError::TooManyStates(_))
    ));
    let small = parse(&mut arena, "a U b");
    let fresh = Translator::new(TranslateConfig::new().max_states(4));
    assert_eq!(
        outcome(&shared, &arena, small),
        outcome(&fresh, &arena, small)
    );
}
