//! Sapientino replays: fixed action sequences, with positions, fluents, DFA states and rewards
//! worked out by hand from the map of `docs/environments.md`.

use bolt::bolt::{Bolt, BoltConfig};
use bolt::env::sapientino::{Agent, Sapientino};
use bolt::env::{ActionId, Environment, FluentView, StepResult};
use bolt::spec::Spec;
use bolt::translate::TranslateConfig;

const LEFT: ActionId = ActionId(0);
const RIGHT: ActionId = ActionId(1);
const DOWN: ActionId = ActionId(3);
const BIP: ActionId = ActionId(4);
const TURN_LEFT: ActionId = ActionId(0);
const FORWARD: ActionId = ActionId(2);
const BACKWARD: ActionId = ActionId(3);

fn true_fluents(env: &Sapientino) -> Vec<String> {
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

fn bolt_for(env: &Sapientino) -> Bolt {
    let spec = Spec::parse(&env.default_spec().expect("spec"), &[]).expect("parses");
    let config = BoltConfig {
        shaping: false,
        ..BoltConfig::default()
    };
    Bolt::from_spec(
        &spec,
        &TranslateConfig::default(),
        config,
        &env.info().fluents,
    )
    .expect("bolt")
}

#[test]
fn omni_moves_clamp_and_bips_name_the_cell() {
    let mut env = Sapientino::new(Agent::Omni, 2);
    assert_eq!(env.reset(0).0, 3 + 7 * 2, "start (3, 2)");
    assert!(true_fluents(&env).is_empty(), "(3, 2) is blank");
    let mut bolt = bolt_for(&env);
    let step = |env: &mut Sapientino, bolt: &mut Bolt, a| -> (StepResult, f64, bool) {
        let r = env.step(a);
        let b = bolt.step(&FluentView::new(&*env), &r);
        (r, b.reward, b.terminated)
    };
    // left, left, down: (1, 1), red's second cell.
    for a in [LEFT, LEFT, DOWN] {
        let (r, reward, end) = step(&mut env, &mut bolt, a);
        assert_eq!((r.reward, reward, end), (0.0, 0.0, false));
    }
    assert_eq!(env.position(), (1, 1));
    assert_eq!(true_fluents(&env), ["red_2"]);
    let q0 = bolt.states()[0];
    step(&mut env, &mut bolt, BIP);
    assert_eq!(true_fluents(&env), ["bip", "red_2"]);
    let after_first = bolt.states()[0];
    assert_ne!(after_first, q0, "the first red bip is progress");
    // Left, down: (0, 0), red_1; bipping it completes red.
    step(&mut env, &mut bolt, LEFT);
    step(&mut env, &mut bolt, DOWN);
    assert_eq!(env.position(), (0, 0));
    step(&mut env, &mut bolt, BIP);
    assert_eq!(true_fluents(&env), ["bip", "red_1"]);
    let green_start = bolt.states()[0];
    assert!(green_start != after_first && green_start != q0);
    // Down and left at the corner stay put; a third red bip fails the spec for good.
    step(&mut env, &mut bolt, DOWN);
    step(&mut env, &mut bolt, LEFT);
    assert_eq!(env.position(), (0, 0));
    assert_eq!(
        bolt.states()[0],
        green_start,
        "moves without a bip change nothing"
    );
    let (r, reward, end) = step(&mut env, &mut bolt, BIP);
    assert_eq!(
        (r.reward, r.terminated),
        (0.0, false),
        "the env does not know the order"
    );
    assert_eq!(
        (reward, end),
        (0.0, true),
        "the bolt ends the episode in its sink"
    );
}

#[test]
fn a_blank_bip_ends_the_episode_with_minus_ten() {
    let mut env = Sapientino::new(Agent::Omni, 3);
    env.reset(0);
    let r = env.step(BIP);
    assert_eq!((r.reward, r.terminated), (-10.0, true));
    // Stepping after the end keeps the world where it is.
    let r = env.step(RIGHT);
    assert!(r.terminated);
    assert_eq!(env.position(), (3, 2));
}

#[test]
fn differential_turns_and_the_four_turn_rule() {
    let mut env = Sapientino::new(Agent::Differential, 2);
    let start = env.reset(0).0;
    assert_eq!(start, 4 * (3 + 7 * 2) + 1, "heading north = 1");
    env.step(FORWARD);
    assert_eq!(env.position(), (3, 3));
    env.step(TURN_LEFT);
    assert_eq!(env.heading(), 2, "west");
    env.step(FORWARD);
    assert_eq!(env.position(), (2, 3));
    assert_eq!(true_fluents(&env), ["pink_2"]);
    env.step(BACKWARD);
    assert_eq!(env.position(), (3, 3));
    for (i, a) in [TURN_LEFT, TURN_LEFT, ActionId(1)].into_iter().enumerate() {
        let r = env.step(a);
        assert!(!r.terminated, "turn {} of a run", i + 1);
    }
    // west → south → east, then a right turn back to south: three turns; the fourth ends it.
    assert_eq!(env.heading(), 3);
    let r = env.step(TURN_LEFT);
    assert_eq!((r.reward, r.terminated), (-10.0, true));
}

#[test]
fn the_episode_is_truncated_after_350_actions() {
    let mut env = Sapientino::new(Agent::Omni, 2);
    env.reset(0);
    for i in 1..350 {
        let r = env.step(if i % 2 == 0 { LEFT } else { RIGHT });
        assert!(!r.truncated && !r.terminated, "action {i}");
    }
    let r = env.step(LEFT);
    assert_eq!((r.reward, r.truncated, r.terminated), (-10.0, true, false));
}

#[test]
fn options_select_agent_and_level() {
    let mut o = bolt::env::EnvOptions::new();
    o.insert("agent".into(), "1".into());
    o.insert("level".into(), "3".into());
    let env = bolt::env::make_env("sapientino", &o).expect("builds");
    assert_eq!(env.info().num_observations, 140);
    assert!(env.default_spec().expect("spec").contains("formula s3"));
    o.insert("agent".into(), "sideways".into());
    assert!(bolt::env::make_env("sapientino", &o).is_err());
}
