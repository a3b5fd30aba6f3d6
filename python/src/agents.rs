//! `bolt._bolt.Learner`: the engine's tabular learners (Q-learning, SARSA, n-step SARSA,
//! n-step Q-learning, CRM), driven from Python one transition at a time.
//!
//! A learner sees learner states (dense indices, `Bolt.encode`), actions and rewards; CRM also
//! replays the restraining bolt's last step from every other combination of DFA states, which
//! is why `update` takes the bolt. All randomness comes from one PCG generator seeded at
//! construction. Costs per update: O(actions), O(n) for the n-step learners, O(combinations ×
//! (rules + actions)) for CRM.

use pyo3::prelude::*;
use rand::SeedableRng;
use rand_pcg::Pcg64;

use bolt::agent::{Algorithm, Epsilon, Learner, LearnerConfig, StepSize, Transition};
use bolt::bolt::AgentState;
use bolt::env::ActionId;

use crate::errors::{self, BoltError};
use crate::restraining::PyBolt;

/// A tabular learner over `num_states` learner states and `num_actions` actions.
#[pyclass(module = "bolt.agents", name = "Learner")]
pub struct PyLearner {
    learner: Learner,
    rng: Pcg64,
    states: u64,
    actions: usize,
    algorithm: Algorithm,
}

impl PyLearner {
    fn check(&self, state: u64, what: &str) -> PyResult<AgentState> {
        if state < self.states {
            Ok(AgentState(state))
        } else {
            Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "{what} {state} is not below num_states {}",
                self.states
            )))
        }
    }
}

#[pymethods]
impl PyLearner {
    /// `algorithm`: "q", "sarsa", "nsarsa", "nq" or "crm"; `alpha` None is the 1/N step size;
    /// ε falls linearly from `epsilon` to `epsilon_end` over `epsilon_episodes` episodes when
    /// both are given, else stays `epsilon`.
    #[new]
    #[pyo3(signature = (algorithm, num_states, num_actions, *, gamma = 0.99, epsilon = 0.1,
        epsilon_end = None, epsilon_episodes = None, alpha = Some(0.1), n = 8, q_init = 0.0, seed = 0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        algorithm: &str,
        num_states: u64,
        num_actions: usize,
        gamma: f64,
        epsilon: f64,
        epsilon_end: Option<f64>,
        epsilon_episodes: Option<u64>,
        alpha: Option<f64>,
        n: usize,
        q_init: f64,
        seed: u64,
    ) -> PyResult<Self> {
        let algorithm: Algorithm = algorithm
            .parse()
            .map_err(|e: bolt::agent::AgentError| errors::bad_option(e.to_string()))?;
        let epsilon = match (epsilon_end, epsilon_episodes) {
            (Some(end), Some(episodes)) => Epsilon::Linear {
                start: epsilon,
                end,
                episodes,
            },
            (None, None) => Epsilon::Constant(epsilon),
            _ => {
                return Err(errors::bad_option(
                    "give both epsilon_end and epsilon_episodes, or neither".into(),
                ));
            }
        };
        let config = LearnerConfig {
            algorithm,
            gamma,
            epsilon,
            step_size: alpha.map_or(StepSize::InverseVisits, StepSize::Constant),
            n,
            q_init,
            ..LearnerConfig::default()
        };
        let learner = Learner::new(&config, num_states, num_actions)
            .map_err(|e| errors::bad_option(e.to_string()))?;
        Ok(PyLearner {
            learner,
            rng: Pcg64::seed_from_u64(seed),
            states: num_states,
            actions: num_actions,
            algorithm,
        })
    }

    /// Start training episode number `episode` (0-based): sets ε from its schedule.
    fn begin_episode(&mut self, episode: u64) {
        self.learner.begin_episode(episode);
    }

    /// An ε-greedy action at `state`.
    fn act(&mut self, state: u64) -> PyResult<u32> {
        let s = self.check(state, "state")?;
        Ok(self.learner.act(s, &mut self.rng).0)
    }

    /// The greedy action at `state` (lowest-numbered among the best).
    fn greedy(&self, state: u64) -> PyResult<u32> {
        Ok(self.learner.greedy(self.check(state, "state")?).0)
    }

    /// Learn from one transition and return the next action (ε-greedy at `next_state`). CRM
    /// needs `bolt`, the bolt that made the step (after `prepare_counterfactuals`).
    #[pyo3(signature = (state, action, reward, next_state, terminated, truncated, bolt = None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        state: u64,
        action: u32,
        reward: f64,
        next_state: u64,
        terminated: bool,
        truncated: bool,
        bolt: Option<PyRef<'_, PyBolt>>,
    ) -> PyResult<u32> {
        let t = Transition {
            state: self.check(state, "state")?,
            action: ActionId(action),
            reward,
            next_state: self.check(next_state, "next_state")?,
            terminated,
            truncated,
        };
        if action as usize >= self.actions {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "action {action} is not below num_actions {}",
                self.actions
            )));
        }
        if self.algorithm == Algorithm::Crm && bolt.is_none() {
            return Err(BoltError::new_err(
                "CRM learns from the bolt's counterfactuals: pass bolt=",
            ));
        }
        let observations = self.states / bolt.as_ref().map_or(1, |b| b.bolt.dfa_space().max(1));
        let replay = bolt.as_ref().map(|b| b.bolt.replay(observations));
        Ok(self.learner.update(&t, replay.as_ref(), &mut self.rng).0)
    }

    /// The action values at `state`.
    fn q_values(&self, state: u64) -> PyResult<Vec<f64>> {
        let s = self.check(state, "state")?;
        Ok((0..self.actions as u32)
            .map(|a| self.learner.table().get(s, ActionId(a)))
            .collect())
    }

    /// Q-table updates so far, counterfactual ones included.
    #[getter]
    fn updates(&self) -> u64 {
        self.learner.updates()
    }

    /// The exploration rate in force.
    #[getter]
    fn epsilon(&self) -> f64 {
        self.learner.epsilon()
    }

    /// Number of learner states.
    #[getter]
    fn num_states(&self) -> u64 {
        self.states
    }

    /// Number of actions.
    #[getter]
    fn num_actions(&self) -> usize {
        self.actions
    }
}
