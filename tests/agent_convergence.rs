//! Every learner converges to an optimal greedy policy on a small grid × bolt, where the
//! optimum is computed here by value iteration over the product, independently of the
//! learners; shaping leaves the optimal policy's value unchanged; runs are reproducible.

use std::sync::Arc;

use bolt::agent::{Algorithm, Epsilon, Learner, LearnerConfig, RunConfig, StepSize, train};
use bolt::alphabet::Alphabet;
use bolt::automaton::{Dfa, StateId};
use bolt::bolt::{AgentState, Bolt, BoltConfig, Rule, sequence_dfa};
use bolt::env::{ActionId, EnvInfo, Environment, Observation, StepResult};
use rand::SeedableRng;

const N: u32 = 4;
const GAMMA: f64 = 0.9;
const REWARD: f64 = 10.0;
const FLUENTS: [&str; 3] = ["a", "b", "trap"];
const A_CELL: (u32, u32) = (3, 0);
const B_CELL: (u32, u32) = (0, 3);
const TRAPS: [(u32, u32); 2] = [(1, 1), (2, 2)];
const CAP: u64 = 40;

/// A 4 × 4 grid: `a` at (3, 0), `b` at (0, 3), two trap cells; the agent sees only its cell.
struct Grid {
    info: EnvInfo,
    pos: (u32, u32),
}

fn moved((x, y): (u32, u32), a: u32) -> (u32, u32) {
    match a {
        0 => (x, (y + 1).min(N - 1)),
        1 => (x, y.saturating_sub(1)),
        2 => (x.saturating_sub(1), y),
        _ => ((x + 1).min(N - 1), y),
    }
}

fn fluents_at(p: (u32, u32)) -> [bool; 3] {
    [p == A_CELL, p == B_CELL, TRAPS.contains(&p)]
}

impl Grid {
    fn new() -> Self {
        Grid {
            info: EnvInfo {
                name: "test-grid".into(),
                num_actions: 4,
                action_names: ["up", "down", "left", "right"].map(String::from).to_vec(),
                num_observations: u64::from(N * N),
                fluents: FLUENTS.map(String::from).to_vec(),
            },
            pos: (0, 0),
        }
    }
}

impl Environment for Grid {
    fn info(&self) -> &EnvInfo {
        &self.info
    }
    fn reset(&mut self, _seed: u64) -> Observation {
        self.pos = (0, 0);
        Observation(0)
    }
    fn step(&mut self, action: ActionId) -> StepResult {
        self.pos = moved(self.pos, action.0);
        let obs = Observation(u64::from(self.pos.0 + N * self.pos.1));
        StepResult {
            observation: obs,
            reward: 0.0,
            terminated: false,
            truncated: false,
        }
    }
    fn sense(&self, out: &mut [bool]) {
        out.copy_from_slice(&fluents_at(self.pos));
    }
    fn render(&self) -> String {
        format!("{:?}", self.pos)
    }
}

fn dfas() -> (Dfa, Dfa) {
    let ab = Arc::new(Alphabet::new(FLUENTS).unwrap());
    let seq = sequence_dfa(&ab, &["a", "b"]).unwrap();
    let trap = ab.literal(ab.fluent("trap").unwrap(), true);
    let mut safe = Dfa::builder(ab.clone(), 2, StateId(0));
    safe.add_edge(StateId(0), trap.not(), StateId(0));
    safe.add_edge(StateId(0), trap, StateId(1));
    safe.add_edge(StateId(1), ab.tt(), StateId(1));
    safe.set_accepting(StateId(0), true);
    let safe = safe.build().unwrap();
    (seq, safe)
}

fn make_bolt(shaping: bool) -> Bolt {
    let (seq, safe) = dfas();
    let rules = vec![
        Rule {
            name: "a-then-b".into(),
            dfa: seq,
            reward: REWARD,
        },
        Rule {
            name: "avoid-traps".into(),
            dfa: safe,
            reward: 0.0,
        },
    ];
    let config = BoltConfig {
        shaping,
        gamma: GAMMA,
        max_episode_steps: Some(CAP),
        ..BoltConfig::default()
    };
    Bolt::new(rules, config, &FLUENTS.map(String::from)).unwrap()
}

/// The product model, written independently of the bolt: (cell, q_seq, q_safe) → successor,
/// reward on entering acceptance of a-then-b, terminal when both accept or safe is dead.
struct Model {
    seq: Dfa,
    safe: Dfa,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct S {
    pos: (u32, u32),
    q1: u32,
    q2: u32,
}

impl Model {
    fn step(&self, s: S, a: u32) -> (S, f64, bool) {
        let pos = moved(s.pos, a);
        let l = fluents_at(pos);
        let q1 = self.seq.step(StateId(s.q1), &l).0;
        let q2 = self.safe.step(StateId(s.q2), &l).0;
        let r = if !self.seq.is_accepting(StateId(s.q1)) && self.seq.is_accepting(StateId(q1)) {
            REWARD
        } else {
            0.0
        };
        let terminal =
            (self.seq.is_accepting(StateId(q1)) && self.safe.is_accepting(StateId(q2))) || q2 == 1;
        (S { pos, q1, q2 }, r, terminal)
    }

    fn all(&self) -> Vec<S> {
        let mut v = Vec::new();
        for q2 in 0..2 {
            for q1 in 0..3 {
                for y in 0..N {
                    for x in 0..N {
                        v.push(S {
                            pos: (x, y),
                            q1,
                            q2,
                        });
                    }
                }
            }
        }
        v
    }

    fn index(s: S) -> usize {
        (s.pos.0 + N * s.pos.1) as usize + 16 * (s.q1 as usize + 3 * s.q2 as usize)
    }

    /// Optimal values by value iteration (discounted, no step cap: the optimum reaches the goal
    /// in 9 steps, far below the cap).
    fn values(&self) -> Vec<f64> {
        let states = self.all();
        let mut v = vec![0.0; states.len()];
        for _ in 0..500 {
            for &s in &states {
                let best = (0..4)
                    .map(|a| {
                        let (s2, r, t) = self.step(s, a);
                        r + if t { 0.0 } else { GAMMA * v[Self::index(s2)] }
                    })
                    .fold(f64::NEG_INFINITY, f64::max);
                v[Self::index(s)] = best;
            }
        }
        v
    }

    /// The discounted return of following `policy` from the start for at most CAP steps.
    fn rollout(&self, policy: impl Fn(S) -> u32) -> f64 {
        let mut s = S {
            pos: (0, 0),
            q1: 0,
            q2: 0,
        };
        let mut g = 0.0;
        let mut disc = 1.0;
        for _ in 0..CAP {
            let (s2, r, t) = self.step(s, policy(s));
            g += disc * r;
            disc *= GAMMA;
            if t {
                break;
            }
            s = s2;
        }
        g
    }
}

fn model() -> Model {
    let (seq, safe) = dfas();
    Model { seq, safe }
}

/// The learner state of a model state, by the bolt's documented mixed radix.
fn agent_state(s: S) -> AgentState {
    AgentState(u64::from(s.pos.0 + N * s.pos.1) + 16 * (u64::from(s.q1) + 3 * u64::from(s.q2)))
}

#[test]
fn value_iteration_matches_the_hand_count() {
    // Shortest plan: 3 steps right to a, then 6 steps to b avoiding the diagonal traps: the
    // reward arrives on step 9, discounted by γ^8.
    let v = model().values()[Model::index(S {
        pos: (0, 0),
        q1: 0,
        q2: 0,
    })];
    assert!((v - REWARD * GAMMA.powi(8)).abs() < 1e-9, "{v}");
}

/// ε decays to 0 over the whole run: on-policy learners (SARSA) value cells next to traps by
/// the ε-greedy policy that sometimes falls in, and only a slowly vanishing ε (GLIE) lets them
/// settle on the shortest path; a run that stops exploring early keeps a detour (seen with a
/// 1500-episode schedule).
fn config(algorithm: Algorithm) -> LearnerConfig {
    LearnerConfig {
        algorithm,
        gamma: GAMMA,
        epsilon: Epsilon::Linear {
            start: 0.6,
            end: 0.0,
            episodes: 6000,
        },
        step_size: StepSize::Constant(0.5),
        n: 3,
        ..LearnerConfig::default()
    }
}

fn trained(algorithm: Algorithm, shaping: bool, seed: u64) -> Learner {
    let mut env = Grid::new();
    let mut b = make_bolt(shaping);
    let run = RunConfig {
        episodes: 6000,
        seed,
        eval_every: 0,
        ..RunConfig::default()
    };
    train(&mut env, &mut b, &config(algorithm), &run, None)
        .unwrap()
        .learner
}

fn check_optimal(algorithm: Algorithm, shaping: bool) {
    let m = model();
    let optimum = m.values()[Model::index(S {
        pos: (0, 0),
        q1: 0,
        q2: 0,
    })];
    let learner = trained(algorithm, shaping, 11);
    let got = m.rollout(|s| learner.greedy(agent_state(s)).0);
    assert!(
        (got - optimum).abs() < 1e-9,
        "{algorithm:?} shaping={shaping}: greedy return {got}, optimum {optimum}"
    );
}

#[test]
fn q_learning_converges() {
    check_optimal(Algorithm::QLearning, false);
}

#[test]
fn sarsa_converges() {
    check_optimal(Algorithm::Sarsa, false);
}

#[test]
fn n_step_sarsa_converges() {
    check_optimal(Algorithm::NStepSarsa, false);
}

#[test]
fn n_step_q_learning_converges() {
    check_optimal(Algorithm::NStepQ, false);
}

#[test]
fn crm_converges() {
    check_optimal(Algorithm::Crm, false);
}

#[test]
fn learners_with_shaping_reach_the_same_optimum() {
    for a in [
        Algorithm::QLearning,
        Algorithm::Sarsa,
        Algorithm::NStepSarsa,
        Algorithm::NStepQ,
        Algorithm::Crm,
    ] {
        check_optimal(a, true);
    }
}

#[test]
fn shaping_does_not_change_the_optimal_policy() {
    // Value iteration with the shaped reward r + γΦ(q′) − Φ(q) (Φ′ = 0 at terminal steps),
    // Φ written out by hand: a-then-b distances 2, 1, 0 → r(2 − d)/2 = 0, 5, 10; avoid-traps
    // has reward 0, so Φ = 0. Its greedy policy must earn the unshaped optimum.
    let m = model();
    let phi = |s: S| REWARD * f64::from([0, 1, 2][s.q1 as usize]) / 2.0;
    let states = m.all();
    let mut v = vec![0.0; states.len()];
    let q = |v: &[f64], s: S, a: u32| {
        let (s2, r, t) = m.step(s, a);
        let f = if t { 0.0 } else { GAMMA * phi(s2) } - phi(s);
        r + f + if t { 0.0 } else { GAMMA * v[Model::index(s2)] }
    };
    for _ in 0..500 {
        for &s in &states {
            v[Model::index(s)] = (0..4)
                .map(|a| q(&v, s, a))
                .fold(f64::NEG_INFINITY, f64::max);
        }
    }
    let greedy = |s: S| {
        (0..4)
            .max_by(|&a, &b| q(&v, s, a).total_cmp(&q(&v, s, b)))
            .unwrap_or(0)
    };
    let optimum = m.values()[Model::index(S {
        pos: (0, 0),
        q1: 0,
        q2: 0,
    })];
    assert!((m.rollout(greedy) - optimum).abs() < 1e-9);
}

#[test]
fn one_seed_one_curve() {
    let curve = |seed| {
        let mut env = Grid::new();
        let mut b = make_bolt(true);
        let run = RunConfig {
            episodes: 300,
            seed,
            eval_every: 50,
            ..RunConfig::default()
        };
        let mut rows = train(&mut env, &mut b, &config(Algorithm::NStepSarsa), &run, None)
            .unwrap()
            .curve;
        for r in &mut rows {
            r.seconds = 0.0;
        }
        rows
    };
    let (a, b, c) = (curve(5), curve(5), curve(6));
    assert_eq!(a, b);
    assert_ne!(a, c, "another seed explores differently");
    assert_eq!(a.iter().filter(|r| r.greedy).count(), 6);
}

#[test]
fn stop_on_goal_ends_right_after_the_first_greedy_success() {
    // Two evaluation episodes per evaluation, so the run must also stop in the middle of one.
    let run = |stop_on_goal| {
        let mut env = Grid::new();
        let mut b = make_bolt(false);
        let run = RunConfig {
            episodes: 3000,
            seed: 4,
            eval_every: 20,
            eval_episodes: 2,
            stop_on_goal,
            ..RunConfig::default()
        };
        let mut result =
            train(&mut env, &mut b, &config(Algorithm::QLearning), &run, None).unwrap();
        for r in &mut result.curve {
            r.seconds = 0.0;
        }
        result
    };
    let full = run(false);
    let stopped = run(true);
    assert_eq!(full.episodes, 3000);
    let first = full
        .curve
        .iter()
        .position(|r| r.greedy && r.goal)
        .expect("the full run reaches the goal");
    assert!(
        full.curve[first].episode < 3000,
        "the goal must come before the budget ends for the test to mean anything"
    );
    // The stopped run is the full run's curve cut right after that row: same seed, same
    // choices up to it, and nothing after it.
    assert_eq!(stopped.curve, full.curve[..=first]);
    assert_eq!(stopped.episodes, full.curve[first].episode);
    assert_eq!(stopped.env_steps, full.curve[first].env_steps);
}

#[test]
fn per_state_epsilon_falls_with_the_updates_of_each_state() {
    // ε(s) = end + (start − end) · h / (h + N(s)) with start 0.5, end 0.1, h 2: N = 0 → 0.5,
    // N = 2 → 0.1 + 0.4 · 2/4 = 0.3, N = 6 → 0.1 + 0.4 · 2/8 = 0.2. Counts are kept even with a
    // constant step size, and only the updated state's rate moves.
    let config = LearnerConfig {
        algorithm: Algorithm::QLearning,
        epsilon: Epsilon::PerState {
            start: 0.5,
            end: 0.1,
            half_visits: 2,
        },
        step_size: StepSize::Constant(0.5),
        ..LearnerConfig::default()
    };
    let mut learner = Learner::new(&config, 4, 2).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    let (s, other) = (AgentState(2), AgentState(3));
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(close(learner.epsilon_at(s), 0.5));
    for (k, expected) in [(2, 0.3), (4, 0.2)] {
        for i in 0..k {
            let t = bolt::agent::Transition {
                state: s,
                action: ActionId(i % 2),
                reward: 1.0,
                next_state: other,
                terminated: true,
                truncated: false,
            };
            learner.update(&t, None, &mut rng);
        }
        assert!(
            close(learner.epsilon_at(s), expected),
            "{}",
            learner.epsilon_at(s)
        );
    }
    assert!(close(learner.epsilon_at(other), 0.5));
    // Action 0 took three steps of 0.5 toward 1: 0.5, 0.75, 0.875 (1/N would give 1).
    assert!(close(learner.table().get(s, ActionId(0)), 0.875));
}

#[test]
fn n_step_sarsa_with_per_state_epsilon_converges() {
    // ε(s) → 0 as the updates of s grow, a per-state GLIE schedule.
    let mut config = config(Algorithm::NStepSarsa);
    config.epsilon = Epsilon::PerState {
        start: 0.6,
        end: 0.0,
        half_visits: 200,
    };
    let m = model();
    let optimum = m.values()[Model::index(S {
        pos: (0, 0),
        q1: 0,
        q2: 0,
    })];
    let mut env = Grid::new();
    let mut b = make_bolt(false);
    let run = RunConfig {
        episodes: 6000,
        seed: 11,
        eval_every: 0,
        ..RunConfig::default()
    };
    let learner = train(&mut env, &mut b, &config, &run, None)
        .unwrap()
        .learner;
    let got = m.rollout(|s| learner.greedy(agent_state(s)).0);
    assert!(
        (got - optimum).abs() < 1e-9,
        "greedy return {got}, optimum {optimum}"
    );
}
