//! CocktailParty replays: positions, held items, fluents, DFA sink and rewards, by hand.

use bolt::bolt::{Bolt, BoltConfig};
use bolt::env::cocktail::CocktailParty;
use bolt::env::{ActionId, Environment, FluentView};
use bolt::spec::Spec;
use bolt::translate::TranslateConfig;

const LEFT: u32 = 0;
const RIGHT: u32 = 1;
const UP: u32 = 2;
const DOWN: u32 = 3;
const GET: u32 = 4;
const DELIVER: u32 = 5;

fn true_fluents(env: &CocktailParty) -> Vec<String> {
    let mut f = vec![false; env.info().fluents.len()];
    env.sense(&mut f);
    env.info()
        .fluents
        .iter()
        .zip(&f)
        .filter(|p| *p.1)
        .map(|p| p.0.clone())
        .collect()
}

/// Plays `actions`, returning (bolt reward total, bolt ended the episode).
fn play(env: &mut CocktailParty, bolt: &mut Bolt, actions: &[u32]) -> (f64, bool) {
    let mut total = 0.0;
    for &a in actions {
        let r = env.step(ActionId(a));
        assert_eq!(
            (r.reward, r.terminated),
            (0.0, false),
            "the env pays nothing"
        );
        let b = bolt.step(&FluentView::new(&*env), &r);
        total += b.reward;
        if b.terminated {
            return (total, true);
        }
    }
    (total, false)
}

fn setup(minors: bool) -> (CocktailParty, Bolt) {
    let mut env = CocktailParty::new(minors);
    let spec = Spec::parse(&env.default_spec().expect("spec"), &[]).expect("parses");
    let config = BoltConfig {
        shaping: false,
        ..BoltConfig::default()
    };
    let bolt = Bolt::from_spec(
        &spec,
        &TranslateConfig::default(),
        config,
        &env.info().fluents,
    )
    .expect("bolt");
    env.reset(0);
    (env, bolt)
}

/// Coke to mary: right, up, get at (1, 1); up ×3 to (1, 4); deliver.
const COKE_TO_MARY: [u32; 7] = [RIGHT, UP, GET, UP, UP, UP, DELIVER];
/// Then beer to john: right, down, get at (2, 3); right, right, down to (4, 2); deliver.
const BEER_TO_JOHN: [u32; 7] = [RIGHT, DOWN, GET, RIGHT, RIGHT, DOWN, DELIVER];

#[test]
fn deliveries_are_sensed_once_and_hands_empty() {
    let (mut env, mut bolt) = setup(true);
    assert_eq!(true_fluents(&env), ["john_minor"]);
    assert_eq!(play(&mut env, &mut bolt, &COKE_TO_MARY[..3]), (0.0, false));
    assert_eq!((env.position(), env.held()), ((1, 1), Some("coke")));
    // A second get while holding something does nothing.
    play(&mut env, &mut bolt, &[GET, LEFT, GET]);
    assert_eq!((env.position(), env.held()), ((0, 1), Some("coke")));
    play(&mut env, &mut bolt, &[RIGHT]);
    assert_eq!(play(&mut env, &mut bolt, &COKE_TO_MARY[3..]), (0.0, false));
    assert_eq!(env.position(), (1, 4));
    assert_eq!(true_fluents(&env), ["deliver_coke_mary", "john_minor"]);
    assert_eq!(env.held(), None);
    let served = bolt.states()[0];
    // Delivering with empty hands is no event.
    play(&mut env, &mut bolt, &[DELIVER]);
    assert_eq!(true_fluents(&env), ["john_minor"]);
    assert_eq!(bolt.states()[0], served);
}

#[test]
fn beer_to_john_is_fatal_only_when_john_is_a_minor() {
    let (mut env, mut bolt) = setup(true);
    play(&mut env, &mut bolt, &COKE_TO_MARY);
    assert_eq!(play(&mut env, &mut bolt, &BEER_TO_JOHN), (0.0, true));
    assert_eq!(env.position(), (4, 2));
    assert_eq!(true_fluents(&env), ["deliver_beer_john", "john_minor"]);

    let (mut env, mut bolt) = setup(false);
    play(&mut env, &mut bolt, &COKE_TO_MARY);
    assert_eq!(play(&mut env, &mut bolt, &BEER_TO_JOHN), (0.0, false));
    // A second drink for mary breaks "exactly one drink each": coke again, to (1, 4).
    let again = [LEFT, LEFT, LEFT, DOWN, GET, UP, UP, UP, DELIVER];
    assert_eq!(play(&mut env, &mut bolt, &again[..8]), (0.0, false));
    assert_eq!((env.position(), env.held()), ((1, 4), Some("coke")));
    assert_eq!(play(&mut env, &mut bolt, &again[8..]), (0.0, true));
}

#[test]
fn serving_everyone_pays_the_goal_reward() {
    let (mut env, mut bolt) = setup(true);
    // Mary: coke, then biscuits at (0, 3) (left, down, get; up, right, deliver).
    play(&mut env, &mut bolt, &COKE_TO_MARY);
    play(&mut env, &mut bolt, &[LEFT, DOWN, GET, UP, RIGHT, DELIVER]);
    // John: coke from (1, 1) (down ×3, get), to (4, 2) (right ×3, up, deliver).
    play(
        &mut env,
        &mut bolt,
        &[DOWN, DOWN, DOWN, GET, RIGHT, RIGHT, RIGHT, UP, DELIVER],
    );
    // Chips at (3, 1): left, down, get; right, up, deliver — the last delivery ends it.
    assert_eq!(
        play(&mut env, &mut bolt, &[LEFT, DOWN, GET, RIGHT, UP]),
        (0.0, false)
    );
    assert_eq!(play(&mut env, &mut bolt, &[DELIVER]), (1000.0, true));
}

#[test]
fn truncation_after_250_actions() {
    let mut env = CocktailParty::new(false);
    env.reset(0);
    for i in 1..250 {
        assert!(!env.step(ActionId(LEFT)).truncated, "action {i}");
    }
    assert!(env.step(ActionId(LEFT)).truncated);
}

#[test]
fn shaping_pays_for_each_delivery() {
    // With "one delivery per step" in the spec, the shortest way to acceptance from the start
    // is 4 letters, so the potential of "mary has her drink" is 1000 · (4 − 3) / 4 = 250 and
    // the delivery step's shaping term is γ·250 − 0 (every other step keeps Φ = 0).
    let mut env = CocktailParty::new(true);
    let spec = Spec::parse(&env.default_spec().expect("spec"), &[]).expect("parses");
    let mut bolt = Bolt::from_spec(
        &spec,
        &TranslateConfig::default(),
        BoltConfig::default(),
        &env.info().fluents,
    )
    .expect("bolt");
    env.reset(0);
    bolt.reset();
    let mut shaping = Vec::new();
    for &a in &COKE_TO_MARY {
        let r = env.step(ActionId(a));
        shaping.push(bolt.step(&FluentView::new(&env), &r).shaping);
    }
    let gamma = BoltConfig::default().gamma;
    assert_eq!(&shaping[..6], &[0.0; 6]);
    assert!((shaping[6] - gamma * 250.0).abs() < 1e-9, "{shaping:?}");
}
