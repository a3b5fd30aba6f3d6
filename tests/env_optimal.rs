//! Exact breadth-first search over (environment state × DFA states) for the small
//! environments: the shortest action sequence after which every DFA of the default spec
//! accepts. The expected lengths are computed by hand, independently of the search (Manhattan
//! tours plus one action per bip, get and deliver; see docs/environments.md); the plan found is then replayed through a [`Bolt`] (whose compiled tables are
//! another implementation of the DFA step) and must end the episode with the goal reward.

use std::collections::VecDeque;
use std::hash::Hash;

use bolt::automaton::StateId;
use bolt::bolt::{Bolt, BoltConfig, Rule, rules_from_spec};
use bolt::env::cocktail::CocktailParty;
use bolt::env::sapientino::{Agent, Sapientino};
use bolt::env::{ActionId, Environment, FluentView};
use bolt::spec::Spec;
use bolt::translate::TranslateConfig;
use rustc_hash::FxHashMap;

fn rules_of(env: &dyn Environment) -> Vec<Rule> {
    let spec = Spec::parse(&env.default_spec().expect("has a spec"), &[]).expect("spec parses");
    assert_eq!(spec.fluents, env.info().fluents, "spec fluents = sensor");
    rules_from_spec(&spec, &TranslateConfig::default()).expect("translates")
}

/// Shortest plan to acceptance of every rule; `key` must capture every part of the
/// environment's state that its future depends on.
fn shortest_plan<E, K>(start: &E, rules: &[Rule], key: impl Fn(&E) -> K) -> Option<Vec<ActionId>>
where
    E: Environment + Clone,
    K: Hash + Eq,
{
    let dist: Vec<_> = rules
        .iter()
        .map(|r| r.dfa.distances_to_acceptance())
        .collect();
    let q0: Vec<StateId> = rules.iter().map(|r| r.dfa.initial()).collect();
    let mut env = start.clone();
    env.reset(0);
    let mut parent: Vec<(usize, ActionId)> = vec![(usize::MAX, ActionId(0))];
    let mut seen = FxHashMap::default();
    seen.insert((key(&env), q0.clone()), 0usize);
    let mut queue = VecDeque::from([(env, q0, 0usize)]);
    let mut letter = vec![false; start.info().fluents.len()];
    while let Some((env, qs, node)) = queue.pop_front() {
        for a in 0..env.info().num_actions as u32 {
            let mut next = env.clone();
            let res = next.step(ActionId(a));
            next.sense(&mut letter);
            let q2: Vec<StateId> = rules
                .iter()
                .zip(&qs)
                .map(|(r, &q)| r.dfa.step(q, &letter))
                .collect();
            if q2.iter().zip(&dist).any(|(&q, d)| d.of(q).is_none()) {
                continue;
            }
            let id = parent.len();
            if rules.iter().zip(&q2).all(|(r, &q)| r.dfa.is_accepting(q)) {
                parent.push((node, ActionId(a)));
                let mut plan = Vec::new();
                let mut at = id;
                while at != 0 {
                    plan.push(parent[at].1);
                    at = parent[at].0;
                }
                plan.reverse();
                return Some(plan);
            }
            if res.terminated || res.truncated {
                continue;
            }
            if seen.insert((key(&next), q2.clone()), id).is_none() {
                parent.push((node, ActionId(a)));
                queue.push_back((next, q2, id));
            }
        }
    }
    None
}

/// Replay `plan` under a bolt without shaping: returns (bolt reward, ended on the last step).
fn replay(env: &mut dyn Environment, rules: Vec<Rule>, plan: &[ActionId]) -> (f64, bool) {
    let config = BoltConfig {
        shaping: false,
        ..BoltConfig::default()
    };
    let mut bolt = Bolt::new(rules, config, &env.info().fluents).expect("bolt");
    env.reset(0);
    bolt.reset();
    let mut total = 0.0;
    for (i, &a) in plan.iter().enumerate() {
        let res = env.step(a);
        let b = bolt.step(&FluentView::new(&*env), &res);
        total += b.reward;
        if b.terminated {
            return (total, i + 1 == plan.len());
        }
    }
    (total, false)
}

fn sapientino(agent: Agent, level: u32, expected: usize) {
    let env = Sapientino::new(agent, level);
    let rules = rules_of(&env);
    let plan = shortest_plan(&env, &rules, |s: &Sapientino| {
        (s.position(), s.heading(), s.consecutive_turns())
    })
    .expect("the task is solvable");
    assert_eq!(plan.len(), expected, "{agent:?} S{level}");
    let bips = plan
        .iter()
        .filter(|&&a| a == bolt::env::sapientino::BIP)
        .count();
    assert_eq!(bips, 7 * level as usize, "one bip per required cell");
    let mut env = env;
    assert_eq!(replay(&mut env, rules, &plan), (1000.0, true));
}

#[test]
fn sapientino_s2_omni_needs_54_actions() {
    sapientino(Agent::Omni, 2, 54);
}

#[test]
fn sapientino_s2_differential_needs_66_actions() {
    sapientino(Agent::Differential, 2, 66);
}

#[test]
fn sapientino_s3_omni_needs_92_actions() {
    sapientino(Agent::Omni, 3, 92);
}

#[test]
fn sapientino_s3_differential_needs_110_actions() {
    sapientino(Agent::Differential, 3, 110);
}

fn cocktail(minors: bool, expected: usize) {
    let env = CocktailParty::new(minors);
    let rules = rules_of(&env);
    let plan = shortest_plan(&env, &rules, |p: &CocktailParty| (p.position(), p.held()))
        .expect("solvable");
    assert_eq!(plan.len(), expected, "minors {minors}");
    let mut env = env;
    assert_eq!(replay(&mut env, rules, &plan), (1000.0, true));
}

#[test]
fn cocktail_needs_26_actions_without_minors() {
    cocktail(false, 26);
}

#[test]
fn cocktail_needs_27_actions_with_the_minors_rule() {
    cocktail(true, 27);
}
