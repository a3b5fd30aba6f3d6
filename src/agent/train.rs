//! The training loop: episodes of an environment under a bolt, with greedy evaluations.
//!
//! Per step the loop hands the action to the environment through an [`AgentView`], lets the
//! bolt read the fluents through a [`FluentView`], encodes the product state and passes the
//! learner a [`Transition`] (and, for CRM, the bolt's [`crate::bolt::Replay`]). Only this loop
//! holds the environment; the learner never does.
//!
//! Determinism: one `Pcg64` seeded by [`RunConfig::seed`] draws every episode's reset seed and
//! every exploration choice, so two runs with one seed give the same curve (the wall-clock
//! column aside; a wall-clock budget can also stop two runs at different episodes).
//!
//! A run ends when its episode, step or time budget is spent, or, with
//! [`RunConfig::stop_on_goal`], right after its first greedy evaluation episode at the goal, or
//! when the observer given to [`train`] asks it to stop after an episode.

use std::ops::ControlFlow;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use super::{AgentError, Algorithm, Learner, LearnerConfig, Transition};
use crate::bolt::Bolt;
use crate::env::{AgentView, Environment, FluentView};

/// Budgets and evaluation of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunConfig {
    /// Training episodes.
    pub episodes: u64,
    /// Stop after this many wall-clock seconds (checked between episodes).
    pub max_seconds: Option<f64>,
    /// Stop after this many training environment steps (checked between episodes).
    pub max_env_steps: Option<u64>,
    /// The seed of every random choice.
    pub seed: u64,
    /// Run greedy evaluation episodes after every `eval_every` training episodes (0: never).
    pub eval_every: u64,
    /// How many greedy episodes per evaluation.
    pub eval_episodes: u64,
    /// End the run right after the first greedy evaluation episode that reaches the goal
    /// (every DFA accepting); `false` spends the whole budget. Absent from older policy files,
    /// which read as `false`.
    #[serde(default)]
    pub stop_on_goal: bool,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            episodes: 1000,
            max_seconds: None,
            max_env_steps: None,
            seed: 0,
            eval_every: 100,
            eval_episodes: 1,
            stop_on_goal: false,
        }
    }
}

impl RunConfig {
    /// The defaults: 1000 episodes, no time or step budget, seed 0, one greedy evaluation
    /// every 100 episodes, the whole budget spent.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set the number of training episodes.
    pub fn episodes(mut self, n: u64) -> Self {
        self.episodes = n;
        self
    }

    /// Set the wall-clock budget, seconds.
    pub fn max_seconds(mut self, seconds: f64) -> Self {
        self.max_seconds = Some(seconds);
        self
    }

    /// Set the budget of training environment steps.
    pub fn max_env_steps(mut self, steps: u64) -> Self {
        self.max_env_steps = Some(steps);
        self
    }

    /// Set the seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Evaluate greedily after every `n` training episodes (0: never).
    pub fn eval_every(mut self, n: u64) -> Self {
        self.eval_every = n;
        self
    }

    /// Set the number of greedy episodes per evaluation.
    pub fn eval_episodes(mut self, n: u64) -> Self {
        self.eval_episodes = n;
        self
    }

    /// End the run at the first greedy evaluation episode at the goal, or not.
    pub fn stop_on_goal(mut self, yes: bool) -> Self {
        self.stop_on_goal = yes;
        self
    }
}

/// One row of a learning curve: a training or a greedy evaluation episode.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurveRow {
    /// Training episodes completed so far (this one included, for training rows).
    pub episode: u64,
    /// True for a greedy evaluation episode (no learning, not counted in `env_steps`).
    pub greedy: bool,
    /// Training environment steps so far.
    pub env_steps: u64,
    /// Wall-clock seconds since the run started.
    pub seconds: f64,
    /// Length of this episode in steps.
    pub length: u64,
    /// Undiscounted environment + bolt reward of the episode (shaping excluded).
    pub episode_return: f64,
    /// The bolt's progress score (see [`crate::bolt::EpisodeSummary::score`]).
    pub score: u32,
    /// Every DFA accepted at the end.
    pub goal: bool,
    /// The DFA states at the end.
    pub dfa_states: Vec<u32>,
}

/// What [`train`] returns.
#[derive(Clone, Debug)]
pub struct TrainResult {
    /// Every training and evaluation episode, in order.
    pub curve: Vec<CurveRow>,
    /// The trained learner.
    pub learner: Learner,
    /// Training episodes run.
    pub episodes: u64,
    /// Training environment steps.
    pub env_steps: u64,
    /// Q-table updates, counterfactual ones included.
    pub updates: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
}

impl TrainResult {
    /// The best score of any greedy evaluation, if there was one.
    pub fn best_greedy_score(&self) -> Option<u32> {
        self.curve
            .iter()
            .filter(|r| r.greedy)
            .map(|r| r.score)
            .max()
    }
}

/// Called by [`train`] after every episode with its curve row; [`ControlFlow::Break`] ends the
/// run there.
pub type Observer<'a> = dyn FnMut(&CurveRow) -> ControlFlow<()> + 'a;

/// Train a learner configured by `config` on `env` restrained by `bolt`, with the budgets and
/// evaluations of `run`. `on_row`, when given, is called after every episode (for progress
/// bars); when it returns [`ControlFlow::Break`] the run ends there, with that episode in the
/// curve (for Ctrl-C).
///
/// ```
/// use bolt::agent::{train, Algorithm, LearnerConfig, RunConfig};
/// use bolt::bolt::{builtin_rules, Bolt, BoltConfig};
/// use bolt::env::{Environment, gridworld::GridWorld};
/// let mut world = GridWorld::new(3);
/// let mut bolt = Bolt::new(builtin_rules("rgb").unwrap(), BoltConfig::default(), &world.info().fluents).unwrap();
/// let learner = LearnerConfig::with_algorithm(Algorithm::Crm);
/// let run = RunConfig::new().episodes(200).eval_every(50);
/// let result = train(&mut world, &mut bolt, &learner, &run, None).unwrap();
/// assert!(result.curve.iter().any(|r| r.greedy && r.goal));
/// ```
pub fn train<E: Environment + ?Sized>(
    env: &mut E,
    bolt: &mut Bolt,
    config: &LearnerConfig,
    run: &RunConfig,
    mut on_row: Option<&mut Observer<'_>>,
) -> Result<TrainResult, AgentError> {
    let mut on_row = |row: &CurveRow| {
        on_row
            .as_mut()
            .map_or(ControlFlow::Continue(()), |f| f(row))
    };
    if bolt.config().max_episode_steps.is_none() && !bolt.config().end_with_env {
        return Err(AgentError::BadConfig(
            "with no step cap and environment endings ignored, episodes could run forever".into(),
        ));
    }
    let n_obs = env.info().num_observations;
    let states = bolt.num_agent_states(n_obs)?;
    bolt.set_gamma(config.gamma);
    let crm = config.algorithm == Algorithm::Crm;
    if crm {
        bolt.prepare_counterfactuals(config.crm_limit)?;
    }
    let mut learner = Learner::new(config, states, env.info().num_actions)?;
    let mut rng = Pcg64::seed_from_u64(run.seed);
    let start = Instant::now();
    let mut curve = Vec::new();
    let mut env_steps = 0u64;
    let mut episodes = 0u64;
    let mut reached = false;
    let mut stopped = false;
    while episodes < run.episodes && !reached && !stopped {
        if run
            .max_seconds
            .is_some_and(|s| start.elapsed().as_secs_f64() >= s)
            || run.max_env_steps.is_some_and(|s| env_steps >= s)
        {
            break;
        }
        learner.begin_episode(episodes);
        let seed = rng.random::<u64>();
        let obs = AgentView::new(&mut *env).reset(seed);
        bolt.reset();
        let mut s = bolt.encode(obs, n_obs);
        let mut a = learner.act(s, &mut rng);
        let mut ret = 0.0;
        let mut length = 0u64;
        loop {
            let res = AgentView::new(&mut *env).step(a);
            let b = bolt.step(&FluentView::new(&*env), &res);
            let s2 = bolt.encode(res.observation, n_obs);
            ret += res.reward + b.reward;
            let t = Transition {
                state: s,
                action: a,
                reward: res.reward + b.reward + b.shaping,
                next_state: s2,
                terminated: b.terminated,
                truncated: b.truncated,
            };
            let replay = bolt.replay(n_obs);
            a = learner.update(&t, crm.then_some(&replay), &mut rng);
            length += 1;
            if b.terminated || b.truncated {
                break;
            }
            s = s2;
        }
        env_steps += length;
        episodes += 1;
        let summary = bolt.summary();
        let row = CurveRow {
            episode: episodes,
            greedy: false,
            env_steps,
            seconds: start.elapsed().as_secs_f64(),
            length,
            episode_return: ret,
            score: summary.score,
            goal: summary.goal,
            dfa_states: summary.states.iter().map(|q| q.0).collect(),
        };
        stopped = on_row(&row).is_break();
        curve.push(row);
        if !stopped && run.eval_every > 0 && episodes.is_multiple_of(run.eval_every) {
            for _ in 0..run.eval_episodes {
                let seed = rng.random::<u64>();
                let mut row = evaluate(env, bolt, &learner, seed);
                row.episode = episodes;
                row.env_steps = env_steps;
                row.seconds = start.elapsed().as_secs_f64();
                stopped = on_row(&row).is_break();
                reached = run.stop_on_goal && row.goal;
                curve.push(row);
                if reached || stopped {
                    break;
                }
            }
        }
    }
    Ok(TrainResult {
        curve,
        updates: learner.updates(),
        learner,
        episodes,
        env_steps,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// One greedy episode (no exploration, no learning) from reset seed `seed`; the row's
/// `episode`, `env_steps` and `seconds` are left 0 for the caller to fill.
pub fn evaluate<E: Environment + ?Sized>(
    env: &mut E,
    bolt: &mut Bolt,
    learner: &Learner,
    seed: u64,
) -> CurveRow {
    let n_obs = env.info().num_observations;
    let obs = AgentView::new(&mut *env).reset(seed);
    bolt.reset();
    let mut s = bolt.encode(obs, n_obs);
    let mut ret = 0.0;
    let mut length = 0;
    loop {
        let res = AgentView::new(&mut *env).step(learner.greedy(s));
        let b = bolt.step(&FluentView::new(&*env), &res);
        ret += res.reward + b.reward;
        length += 1;
        if b.terminated || b.truncated {
            break;
        }
        s = bolt.encode(res.observation, n_obs);
    }
    let summary = bolt.summary();
    CurveRow {
        episode: 0,
        greedy: true,
        env_steps: 0,
        seconds: 0.0,
        length,
        episode_return: ret,
        score: summary.score,
        goal: summary.goal,
        dfa_states: summary.states.iter().map(|q| q.0).collect(),
    }
}
