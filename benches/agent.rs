//! Agent-layer benchmarks: environment steps alone, the full product step (env + bolt +
//! learner) for every learner on a 10 × 10 grid world with a 30-state chain bolt, and CRM's
//! cost per real step against the number of DFA states.
//!
//! Throughputs are environment steps; CRM's extra work is its counterfactual updates, whose
//! count per real step is printed once per chain length.

use std::sync::Arc;

use bolt::agent::{Algorithm, Epsilon, LearnerConfig, RunConfig, StepSize, train};
use bolt::alphabet::Alphabet;
use bolt::bolt::{Bolt, BoltConfig, Rule, sequence_dfa};
use bolt::env::gridworld::{COLOURS, GridWorld};
use bolt::env::{ActionId, Environment};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

const SIZE: u32 = 10;
const EPISODES: u64 = 50;

/// A chain of `states` states: visit red, green, blue, red, … (`states − 1` visits).
fn chain_bolt(states: usize, world: &GridWorld) -> Bolt {
    let ab = Arc::new(Alphabet::new(COLOURS).unwrap());
    let order: Vec<&str> = (0..states - 1).map(|i| COLOURS[i % 3]).collect();
    let dfa = sequence_dfa(&ab, &order).unwrap();
    let config = BoltConfig {
        max_episode_steps: Some(1000),
        ..BoltConfig::default()
    };
    Bolt::new(
        vec![Rule {
            name: "chain".into(),
            dfa,
            reward: 1.0,
        }],
        config,
        &world.info().fluents,
    )
    .unwrap()
}

fn learner(algorithm: Algorithm) -> LearnerConfig {
    LearnerConfig {
        algorithm,
        gamma: 0.99,
        epsilon: Epsilon::Constant(0.2),
        step_size: StepSize::Constant(0.1),
        n: 20,
        ..LearnerConfig::default()
    }
}

fn run() -> RunConfig {
    RunConfig {
        episodes: EPISODES,
        seed: 1,
        eval_every: 0,
        ..RunConfig::default()
    }
}

fn env_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("agent/env");
    let mut world = GridWorld::new(SIZE);
    let mut fluents = [false; 3];
    const STEPS: u64 = 100_000;
    g.throughput(Throughput::Elements(STEPS));
    g.bench_function("gridworld step+sense", |b| {
        b.iter(|| {
            world.reset(0);
            for i in 0..STEPS {
                let r = world.step(ActionId(((i * 2_654_435_761) >> 7) as u32 & 3));
                world.sense(&mut fluents);
                std::hint::black_box((r, fluents));
            }
        })
    });
    g.finish();
}

fn product_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("agent/train-30-state-bolt");
    for algorithm in [
        Algorithm::QLearning,
        Algorithm::Sarsa,
        Algorithm::NStepSarsa,
        Algorithm::Crm,
    ] {
        let mut world = GridWorld::new(SIZE);
        let mut b = chain_bolt(30, &world);
        // Runs are deterministic, so one run gives the exact step count of every run.
        let probe = train(&mut world, &mut b, &learner(algorithm), &run(), None).unwrap();
        eprintln!(
            "{algorithm:?}: {} env steps, {} updates ({:.1} per step) per iteration",
            probe.env_steps,
            probe.updates,
            probe.updates as f64 / probe.env_steps as f64
        );
        g.throughput(Throughput::Elements(probe.env_steps));
        g.bench_function(format!("{algorithm:?}"), |bch| {
            bch.iter(|| {
                train(&mut world, &mut b, &learner(algorithm), &run(), None)
                    .unwrap()
                    .env_steps
            })
        });
    }
    g.finish();
}

fn crm_scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("agent/crm-vs-dfa-states");
    for states in [4usize, 8, 16, 32, 64] {
        let mut world = GridWorld::new(SIZE);
        let mut b = chain_bolt(states, &world);
        let probe = train(&mut world, &mut b, &learner(Algorithm::Crm), &run(), None).unwrap();
        eprintln!(
            "CRM, {states} DFA states: {:.1} updates per real step",
            probe.updates as f64 / probe.env_steps as f64
        );
        g.throughput(Throughput::Elements(probe.env_steps));
        g.bench_with_input(BenchmarkId::from_parameter(states), &states, |bch, _| {
            bch.iter(|| {
                train(&mut world, &mut b, &learner(Algorithm::Crm), &run(), None)
                    .unwrap()
                    .env_steps
            })
        });
    }
    g.finish();
}

criterion_group!(benches, env_steps, product_steps, crm_scaling);
criterion_main!(benches);
