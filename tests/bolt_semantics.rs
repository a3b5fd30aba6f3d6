//! The bolt on hand-written fluent traces: rewards in each mode, shaping values worked out by
//! hand, termination, step caps, DFA states against `Dfa::step`, and counterfactual replay.

mod common;

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::automaton::{Dfa, StateId};
use bolt::bolt::{AgentState, Bolt, BoltConfig, BoltStep, RewardMode, Rule, sequence_dfa};
use bolt::env::{ActionId, Environment, FluentView, Observation};
use common::playback::Playback;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn letter(fluents: &[&str], true_ones: &[&str]) -> Vec<bool> {
    fluents.iter().map(|f| true_ones.contains(f)).collect()
}

/// "never c": state 0 accepting, c leads to the rejecting sink 1.
fn never(ab: &Arc<Alphabet>, name: &str) -> Dfa {
    let c = ab.literal(ab.fluent(name).unwrap(), true);
    let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
    d.add_edge(StateId(0), c.not(), StateId(0));
    d.add_edge(StateId(0), c, StateId(1));
    d.add_edge(StateId(1), ab.tt(), StateId(1));
    d.set_accepting(StateId(0), true);
    d.build().unwrap()
}

const ABC: [&str; 3] = ["a", "b", "c"];

fn rules() -> Vec<Rule> {
    let ab = Arc::new(Alphabet::new(ABC).unwrap());
    vec![
        Rule {
            name: "a-then-b".into(),
            dfa: sequence_dfa(&ab, &["a", "b"]).unwrap(),
            reward: 10.0,
        },
        Rule {
            name: "never-c".into(),
            dfa: never(&ab, "c"),
            reward: 1.0,
        },
    ]
}

fn run(config: BoltConfig, trace: &[&[&str]]) -> Vec<BoltStep> {
    let letters = trace.iter().map(|l| letter(&ABC, l)).collect();
    let mut env = Playback::new(&ABC, letters);
    let mut bolt = Bolt::new(rules(), config, &env.info().fluents).unwrap();
    env.reset(0);
    bolt.reset();
    let mut out = Vec::new();
    for _ in trace {
        let r = env.step(ActionId(0));
        let s = bolt.step(&FluentView::new(&env), &r);
        out.push(s);
        if s.terminated || s.truncated {
            break;
        }
    }
    out
}

fn unshaped(mode: RewardMode) -> BoltConfig {
    BoltConfig {
        reward_mode: mode,
        shaping: false,
        ..BoltConfig::default()
    }
}

#[test]
fn on_entry_pays_once_when_a_dfa_enters_acceptance() {
    // never-c starts accepting, so it never *enters* acceptance and pays nothing; a-then-b
    // enters on the third letter, where both accept and the episode ends.
    let steps = run(unshaped(RewardMode::OnEntry), &[&[], &["a"], &["b"]]);
    let rewards: Vec<f64> = steps.iter().map(|s| s.reward).collect();
    assert_eq!(rewards, [0.0, 0.0, 10.0]);
    assert_eq!(
        steps.iter().map(|s| s.terminated).collect::<Vec<_>>(),
        [false, false, true]
    );
}

#[test]
fn while_accepting_pays_every_accepting_step() {
    // never-c accepts throughout (1 per step); a-then-b adds 10 on the last step.
    let steps = run(unshaped(RewardMode::WhileAccepting), &[&[], &["a"], &["b"]]);
    assert_eq!(
        steps.iter().map(|s| s.reward).collect::<Vec<_>>(),
        [1.0, 1.0, 11.0]
    );
}

#[test]
fn at_end_pays_only_on_the_last_step() {
    let steps = run(unshaped(RewardMode::AtEnd), &[&[], &["a"], &["b"]]);
    assert_eq!(
        steps.iter().map(|s| s.reward).collect::<Vec<_>>(),
        [0.0, 0.0, 11.0]
    );
    // Truncated by a step cap of 2 while only never-c accepts: 1 at the end.
    let capped = BoltConfig {
        max_episode_steps: Some(2),
        ..unshaped(RewardMode::AtEnd)
    };
    let steps = run(capped, &[&["a"], &[], &["b"]]);
    assert_eq!(steps.len(), 2);
    assert_eq!(
        steps.iter().map(|s| s.reward).collect::<Vec<_>>(),
        [0.0, 1.0]
    );
    assert!(steps[1].truncated && !steps[1].terminated);
}

#[test]
fn a_rejecting_sink_ends_the_episode_unless_switched_off() {
    let steps = run(unshaped(RewardMode::OnEntry), &[&["a"], &["c"], &["b"]]);
    assert_eq!(steps.len(), 2);
    assert!(steps[1].terminated);
    let keep_going = BoltConfig {
        end_on_rejecting_sink: false,
        ..unshaped(RewardMode::OnEntry)
    };
    let steps = run(keep_going, &[&["a"], &["c"], &["b"]]);
    // a-then-b accepts at the end but never-c does not, so not all accept: no termination.
    assert_eq!(steps.len(), 3);
    assert_eq!(steps[2].reward, 10.0);
    assert!(!steps[2].terminated);
    let no_all = BoltConfig {
        end_when_all_accept: false,
        ..unshaped(RewardMode::OnEntry)
    };
    let steps = run(no_all, &[&[], &["a"], &["b"]]);
    assert!(!steps[2].terminated);
}

#[test]
fn shaping_matches_hand_computed_potentials() {
    // Φ_i(q) = r_i (L(q0) − L(q)) / max(1, L(q0)).
    // a-then-b (r = 10): distances 2, 1, 0 so Φ = 0, 5, 10.
    // never-c (r = 1): distances 0 and none (level 0 + 1 = 1), L(q0) = 0, so Φ = 0 and −1.
    // γ = 0.9.
    let config = BoltConfig {
        gamma: 0.9,
        ..BoltConfig::default()
    };
    let steps = run(config.clone(), &[&[], &["a"], &["b"]]);
    let f: Vec<f64> = steps.iter().map(|s| s.shaping).collect();
    let expected = [0.0, 0.9 * 5.0, -5.0]; // the last step is terminal: Φ′ = 0
    for (got, want) in f.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{f:?} vs {expected:?}");
    }
    // Into the sink from q = (1, 0): terminal, so F = 0 − Φ(1, 0) = −5.
    let steps = run(config, &[&["a"], &["c"]]);
    assert!((steps[1].shaping + 5.0).abs() < 1e-12);
}

#[test]
fn potential_is_the_hand_computed_phi_and_gives_the_shaping_term() {
    // The potentials of the test above: a-then-b 0, 5, 10; never-c 0, −1.
    let fluents: Vec<String> = ABC.iter().map(|s| s.to_string()).collect();
    let config = BoltConfig {
        gamma: 0.9,
        end_when_all_accept: false,
        end_on_rejecting_sink: false,
        ..BoltConfig::default()
    };
    let mut bolt = Bolt::new(rules(), config, &fluents).unwrap();
    let phi = |a: u32, c: u32| bolt.potential(&[StateId(a), StateId(c)]).unwrap();
    assert_eq!((phi(0, 0), phi(1, 0), phi(2, 0)), (0.0, 5.0, 10.0));
    assert_eq!((phi(0, 1), phi(2, 1)), (-1.0, 9.0));
    assert_eq!(bolt.potential(&[StateId(0)]), None);
    assert_eq!(bolt.potential(&[StateId(3), StateId(0)]), None);
    // On a run that never terminates, every shaping term is γΦ(q′) − Φ(q) of the states the
    // bolt reports before and after the step.
    let trace: [&[&str]; 4] = [&["a"], &["c"], &[], &["b"]];
    let letters = trace.iter().map(|l| letter(&ABC, l)).collect();
    let mut env = Playback::new(&ABC, letters);
    env.reset(0);
    bolt.reset();
    for _ in trace {
        let before = bolt.potential(bolt.states()).unwrap();
        let r = env.step(ActionId(0));
        let s = bolt.step(&FluentView::new(&env), &r);
        assert!(!s.terminated);
        let after = bolt.potential(bolt.states()).unwrap();
        assert!((s.shaping - (0.9 * after - before)).abs() < 1e-12, "{s:?}");
    }
}

#[test]
fn unknown_fluents_are_rejected() {
    let err = Bolt::new(
        rules(),
        BoltConfig::default(),
        &["a".to_string(), "b".to_string()],
    )
    .unwrap_err();
    assert!(err.to_string().contains("`c`"), "{err}");
}

/// A 5-state counter over `k` fluents: f_q (and not the last fluent) moves one on, the last
/// fluent moves two on, anything else stays; state 4 accepts.
fn counter(ab: &Arc<Alphabet>) -> Dfa {
    let k = ab.len();
    let last = ab.literal(bolt::alphabet::FluentId(k as u16 - 1), true);
    let mut d = Dfa::builder(ab.clone(), 5, StateId(0));
    for q in 0..5u32 {
        let f = ab
            .literal(bolt::alphabet::FluentId(q as u16), true)
            .and(&last.not());
        d.add_edge(StateId(q), f.clone(), StateId((q + 1) % 5));
        d.add_edge(StateId(q), last.clone(), StateId((q + 2) % 5));
        d.add_edge(StateId(q), f.or(&last).not(), StateId(q));
    }
    d.set_accepting(StateId(4), true);
    d.build().unwrap()
}

#[test]
fn dfa_states_follow_dfa_step_for_tables_and_bdds() {
    // 6 fluents compile to a table, 14 walk BDDs; the sensor lists the fluents reversed, so the
    // name mapping is exercised too.
    for k in [6usize, 14] {
        let names: Vec<String> = (0..k).map(|i| format!("f{i}")).collect();
        let ab = Arc::new(Alphabet::new(&names).unwrap());
        let dfa = counter(&ab);
        let sensed: Vec<&str> = names.iter().rev().map(String::as_str).collect();
        let mut rng = Pcg64::seed_from_u64(k as u64);
        let trace: Vec<Vec<bool>> = (0..300)
            .map(|_| (0..k).map(|_| rng.random_bool(0.3)).collect())
            .collect();
        let sensor_trace = trace
            .iter()
            .map(|l| l.iter().rev().copied().collect())
            .collect();
        let mut env = Playback::new(&sensed, sensor_trace);
        let config = BoltConfig {
            end_when_all_accept: false,
            max_episode_steps: None,
            ..BoltConfig::default()
        };
        let rules = vec![Rule {
            name: "counter".into(),
            dfa: dfa.clone(),
            reward: 1.0,
        }];
        let mut b = Bolt::new(rules, config, &env.info().fluents).unwrap();
        b.prepare_counterfactuals(100).unwrap();
        env.reset(0);
        b.reset();
        let mut q = dfa.initial();
        for l in &trace {
            let before = b.states()[0];
            let r = env.step(ActionId(0));
            b.step(&FluentView::new(&env), &r);
            q = dfa.step(q, l);
            assert_eq!(b.states()[0], q, "k = {k}");
            // Every counterfactual successor is the DFA's own step from that state.
            let n = env.info().num_observations;
            let s = AgentState(n * u64::from(before.0));
            let s2 = AgentState(1 + n * u64::from(q.0));
            let mut seen = 0;
            b.replay(n).for_each(s, s2, |cf| {
                let from = StateId((cf.state.0 / n) as u32);
                let to = StateId((cf.next_state.0 / n) as u32);
                assert_ne!(from, before, "the real combination is not replayed");
                assert_eq!(to, dfa.step(from, l));
                assert_eq!(cf.next_state.0 % n, 1, "observations are the real ones");
                seen += 1;
            });
            assert_eq!(
                seen, 4,
                "5 reachable states, none ending the episode, minus the real one"
            );
        }
    }
}

#[test]
fn encoding_is_mixed_radix() {
    let b = Bolt::new(rules(), BoltConfig::default(), &ABC.map(String::from)).unwrap();
    // 3 × 2 DFA states; at reset both DFAs are in state 0.
    assert_eq!(b.dfa_space(), 6);
    assert_eq!(b.num_agent_states(7).unwrap(), 42);
    assert_eq!(b.encode(Observation(5), 7), AgentState(5));
    assert!(b.num_agent_states(u64::MAX / 2).is_err());
}

#[test]
fn score_counts_new_live_dfa_states() {
    let letters: Vec<Vec<bool>> = [&["a"][..], &["a"], &[], &["c"]]
        .iter()
        .map(|l| letter(&ABC, l))
        .collect();
    let mut env = Playback::new(&ABC, letters);
    let config = BoltConfig {
        end_on_rejecting_sink: false,
        ..BoltConfig::default()
    };
    let mut b = Bolt::new(rules(), config, &env.info().fluents).unwrap();
    env.reset(0);
    b.reset();
    for _ in 0..4 {
        let r = env.step(ActionId(0));
        b.step(&FluentView::new(&env), &r);
    }
    // a-then-b entered state 1 once (repeats do not count); never-c entered only its dead
    // state, which does not count.
    let s = b.summary();
    assert_eq!(
        (s.score, s.goal, s.states),
        (1, false, vec![StateId(1), StateId(1)])
    );
    b.reset();
    assert_eq!(b.summary().score, 0, "reset clears the score");
}
