//! Minecraft replays: events only at the right cells, and task rewards, by hand.

use bolt::bolt::{Bolt, BoltConfig};
use bolt::env::minecraft::Minecraft;
use bolt::env::{ActionId, Environment, FluentView};
use bolt::spec::Spec;
use bolt::translate::TranslateConfig;

const RIGHT: u32 = 1;
const UP: u32 = 2;
const GET: u32 = 4;
const USE: u32 = 5;
const USE_BRIDGE: u32 = 6;

fn event(env: &Minecraft) -> Vec<&'static str> {
    let mut f = [false; 8];
    env.sense(&mut f);
    bolt::env::minecraft::FLUENTS
        .iter()
        .zip(f)
        .filter(|p| p.1)
        .map(|p| *p.0)
        .collect()
}

#[test]
fn events_happen_at_their_cells_and_tasks_pay() {
    let mut env = Minecraft::new();
    let spec = Spec::parse(&env.default_spec().expect("spec"), &[]).expect("parses");
    let config = BoltConfig {
        shaping: false,
        ..BoltConfig::default()
    };
    let mut bolt = Bolt::from_spec(
        &spec,
        &TranslateConfig::default(),
        config,
        &env.info().fluents,
    )
    .expect("bolt");
    env.reset(0);
    let mut play = |env: &mut Minecraft, actions: &[u32]| {
        let mut total = 0.0;
        for &a in actions {
            let r = env.step(ActionId(a));
            assert_eq!(r.reward, 0.0);
            total += bolt.step(&FluentView::new(&*env), &r).reward;
        }
        total
    };
    // get and use on a cell without anything are no events.
    assert_eq!(play(&mut env, &[GET, USE]), 0.0);
    assert!(event(&env).is_empty());
    // (1, 1) is wood.
    assert_eq!(play(&mut env, &[RIGHT, UP, GET]), 0.0);
    assert_eq!(env.position(), (1, 1));
    assert_eq!(event(&env), ["get_wood"]);
    // To the toolshed (2, 4): right, up ×3; use completes make_plank (50).
    assert_eq!(play(&mut env, &[RIGHT, UP, UP, UP]), 0.0);
    assert!(event(&env).is_empty(), "events last one step");
    assert_eq!(play(&mut env, &[USE]), 50.0);
    assert_eq!(event(&env), ["use_toolshed"]);
    // The bridge may be used anywhere, but get_gold needs iron, wood and the factory first.
    assert_eq!(play(&mut env, &[USE_BRIDGE]), 0.0);
    assert_eq!(event(&env), ["use_bridge"]);
}

#[test]
fn truncation_pays_minus_one() {
    let mut env = Minecraft::new();
    env.reset(0);
    for _ in 1..1000 {
        assert!(!env.step(ActionId(0)).truncated);
    }
    let r = env.step(ActionId(0));
    assert_eq!((r.reward, r.truncated), (-1.0, true));
}
