//! The bolts of the environments' default specs: fluents equal to what each environment
//! senses, and minimal DFA sizes derived by hand (the reasons are in `docs/environments.md`).

use bolt::automaton::Dfa;
use bolt::bolt::rules_from_spec;
use bolt::env::Environment;
use bolt::env::breakout::Breakout;
use bolt::env::cocktail::CocktailParty;
use bolt::env::minecraft::Minecraft;
use bolt::env::sapientino::{Agent, Sapientino};
use bolt::spec::Spec;
use bolt::translate::TranslateConfig;

fn dfas(env: &dyn Environment) -> Vec<(String, Dfa)> {
    let spec = Spec::parse(&env.default_spec().expect("spec"), &[]).expect("parses");
    assert_eq!(
        spec.fluents,
        env.info().fluents,
        "the spec's fluents are the sensor's"
    );
    rules_from_spec(&spec, &TranslateConfig::default())
        .expect("translates")
        .into_iter()
        .map(|r| (r.name, r.dfa))
        .collect()
}

fn sizes(env: &dyn Environment) -> Vec<usize> {
    dfas(env).iter().map(|(_, d)| d.num_states()).collect()
}

#[test]
fn sapientino_token_aware_specs_have_30_and_51_states() {
    // Per colour: nothing bipped yet, plus one state per set of cells bipped short of the
    // colour's quota (S2: 3 singletons; S3: 3 singletons and 3 pairs); then goal and sink.
    assert_eq!(sizes(&Sapientino::new(Agent::Omni, 2)), [7 * (1 + 3) + 2]);
    assert_eq!(
        sizes(&Sapientino::new(Agent::Differential, 3)),
        [7 * (1 + 3 + 3) + 2]
    );
}

#[test]
fn cocktail_spec_has_17_states() {
    // Which of the four deliveries (drink/snack × john/mary) happened: 2^4, plus the sink.
    assert_eq!(sizes(&CocktailParty::new(true)), [17]);
    assert_eq!(sizes(&CocktailParty::new(false)), [17]);
}

#[test]
fn minecraft_tasks_have_one_state_per_prefix() {
    // A task of k events: progress 0..k (the last accepting for good), no sink.
    let got = sizes(&Minecraft::new());
    assert_eq!(got, [3, 3, 3, 3, 4, 5, 5, 5, 5, 6]);
    let product: usize = got.iter().product();
    assert_eq!(
        product, 1_215_000,
        "the original's product of task counters"
    );
}

#[test]
fn breakout_main_formula_has_c_plus_2_states_and_columns_2() {
    for (rows, cols) in [(1, 2), (2, 2), (2, 3), (3, 4), (4, 5), (4, 6)] {
        let env = Breakout::new(rows, cols, false);
        let d = dfas(&env);
        assert_eq!(d.len(), 1 + cols as usize, "{rows}×{cols}");
        assert_eq!(d[0].0, "left_to_right");
        assert_eq!(
            d[0].1.num_states(),
            cols as usize + 2,
            "{rows}×{cols}: next column, goal, fail"
        );
        for (k, (name, dfa)) in d[1..].iter().enumerate() {
            assert_eq!(name, &format!("column_{}", k + 1));
            assert_eq!(dfa.num_states(), 2, "{name}: F of a conjunction");
        }
    }
}

#[test]
fn breakout_rewards_are_the_originals() {
    let spec = Spec::parse(&Breakout::new(4, 6, false).spec(), &[]).expect("parses");
    let rewards: Vec<f64> = spec.formulas.iter().map(|f| f.reward).collect();
    let total: f64 = rewards.iter().sum();
    // Goal 1000 plus 1000·k/6 for k = 1..6: 1000 + 1000·21/6 = 4500 = 1000 (C+1)/2 + 1000.
    assert!((total - 4500.0).abs() < 1e-9, "{rewards:?}");
    assert!((rewards[1] - 1000.0 / 6.0).abs() < 1e-9);
}

#[test]
fn breakout_order_is_enforced_on_letters() {
    // 2 × 2: letters over brick_1_1, brick_1_2, brick_2_1, brick_2_2.
    let env = Breakout::new(2, 2, false);
    let d = dfas(&env);
    let main = &d[0].1;
    let none = [false; 4];
    let col1 = [true, false, true, false];
    let all = [true; 4];
    let col2_touched = [false, true, false, false];
    let col2_done = [false, true, false, true];
    assert!(main.accepts(&[none, col1, all]));
    assert!(
        main.accepts(&[none, col2_touched, all]),
        "column 2 may be hit before column 1 is done (the original's rule)"
    );
    assert!(
        !main.accepts(&[none, col2_done, all]),
        "column 2 emptied before column 1"
    );
    assert!(main.accepts(&[all]), "both columns at once is in order");
    let column_1 = &d[1].1;
    assert!(column_1.accepts(&[none, col1]));
}
