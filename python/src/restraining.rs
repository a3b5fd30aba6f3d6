//! `bolt.Bolt`: a restraining bolt stepped on letters given from Python.
//!
//! The engine's bolt reads fluents through an environment's sensor; here the sensor is a
//! letter buffer that `step` fills from the Python letter (see [`LetterSensor`]), so any
//! Python environment can be restrained. One `step` reads the letter, steps every DFA (a table
//! lookup each for DFAs testing at most 12 fluents), and returns the reward to add, whether
//! the episode ends, and the DFA states, as one tuple, so that a Gymnasium wrapper costs one
//! call into Rust per environment step. The DFA states are a new NumPy int64 vector every
//! step (an element of the `MultiDiscrete` space of the wrapper's observations; Gymnasium
//! requires fresh observation data per step).

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use bolt::automaton::StateId;
use bolt::bolt::{Bolt, BoltConfig, BoltStep, RewardMode, Rule};
use bolt::env::{ActionId, EnvInfo, Environment, FluentView, Observation, StepResult};

use crate::automaton::{self, PyDfa};
use crate::errors::{self, BoltError};
use crate::letters::Fluents;
use crate::monitor::named_dfas;

/// An "environment" whose sensor reports the letter last given to it.
struct LetterSensor {
    info: EnvInfo,
    letter: Vec<bool>,
}

impl Environment for LetterSensor {
    fn info(&self) -> &EnvInfo {
        &self.info
    }
    fn reset(&mut self, _seed: u64) -> Observation {
        Observation(0)
    }
    fn step(&mut self, _action: ActionId) -> StepResult {
        StepResult {
            observation: Observation(0),
            reward: 0.0,
            terminated: false,
            truncated: false,
        }
    }
    fn sense(&self, fluents: &mut [bool]) {
        fluents.copy_from_slice(&self.letter);
    }
    fn render(&self) -> String {
        String::new()
    }
}

/// A restraining bolt: one DFA per rule (named formula of a spec, with its reward).
#[pyclass(module = "bolt", name = "Bolt")]
pub struct PyBolt {
    pub(crate) bolt: Bolt,
    sensor: LetterSensor,
    fluents: Fluents,
    names: Vec<String>,
    rewards: Vec<f64>,
    dfas: Vec<Py<PyDfa>>,
    sizes: Vec<usize>,
    rejecting: Vec<Vec<bool>>,
    last: BoltStep,
    reward_mode: String,
    violation_reward: f64,
    /// Whether some DFA is in its rejecting region now.
    in_violation: bool,
}

fn reward_mode(text: &str) -> PyResult<RewardMode> {
    match text {
        "on-entry" => Ok(RewardMode::OnEntry),
        "while-accepting" => Ok(RewardMode::WhileAccepting),
        "at-end" => Ok(RewardMode::AtEnd),
        other => Err(errors::bad_option(format!(
            "unknown reward mode `{other}` (expected on-entry, while-accepting or at-end)"
        ))),
    }
}

/// (name, Dfa, reward) rules from a rules list or anything `Monitor` takes.
fn rules_of(
    py: Python<'_>,
    spec: &Bound<'_, PyAny>,
    dialect: &str,
    empty_trace: &str,
) -> PyResult<Vec<(String, Py<PyDfa>, f64)>> {
    if let Ok(list) = spec.cast::<PyList>()
        && !list.is_empty()
        && list
            .iter()
            .all(|x| x.cast::<PyTuple>().is_ok_and(|t| t.len() == 3))
    {
        return list.iter().map(|x| x.extract()).collect();
    }
    named_dfas(py, spec, dialect, empty_trace)
}

impl PyBolt {
    fn states_array<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        // Copied into an array NumPy allocates (a Vec handed over would need a capsule
        // object as its owner on every step).
        let mut buf = [0i64; 8];
        let states = self.bolt.states();
        if states.len() <= buf.len() {
            for (slot, q) in buf.iter_mut().zip(states) {
                *slot = i64::from(q.0);
            }
            return PyArray1::from_slice(py, &buf[..states.len()]);
        }
        let all: Vec<i64> = states.iter().map(|q| i64::from(q.0)).collect();
        PyArray1::from_slice(py, &all)
    }
}

#[pymethods]
impl PyBolt {
    /// A bolt of every formula of `spec` (a formula, a `Spec`, a path), or of `rules`, a list
    /// of (name, Dfa, reward). `fluents` are the fluents letters are read over (default: the
    /// spec's, or every fluent the DFAs read). Rewards are paid on entering acceptance
    /// (`reward_mode`), shaped by potentials from the distance to acceptance (`shaping`, with
    /// the learner's discount `gamma`); an episode ends when a DFA can no longer accept
    /// (`terminate_on_violation`; `violation_reward` is added on that step), when every DFA
    /// accepts (`terminate_on_acceptance`), when the environment ends it, or after
    /// `max_episode_steps`.
    #[new]
    #[pyo3(signature = (spec, *, fluents = None, dialect = "default", empty_trace = "exclude",
        reward_mode = "on-entry", shaping = true, shaping_scale = 1.0, gamma = 0.99,
        terminate_on_violation = true, terminate_on_acceptance = false,
        max_episode_steps = None, violation_reward = 0.0, ignore_unknown = false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        spec: &Bound<'_, PyAny>,
        fluents: Option<Vec<String>>,
        dialect: &str,
        empty_trace: &str,
        reward_mode: &str,
        shaping: bool,
        shaping_scale: f64,
        gamma: f64,
        terminate_on_violation: bool,
        terminate_on_acceptance: bool,
        max_episode_steps: Option<u64>,
        violation_reward: f64,
        ignore_unknown: bool,
    ) -> PyResult<Self> {
        let rules = rules_of(py, spec, dialect, empty_trace)?;
        if rules.is_empty() {
            return Err(BoltError::new_err(
                "a bolt needs at least one rule (formula)",
            ));
        }
        if !(0.0..=1.0).contains(&gamma) {
            return Err(errors::bad_option(format!(
                "gamma {gamma} is not in [0, 1]"
            )));
        }
        let sensed = match fluents {
            Some(f) => f,
            None => {
                let mut all: Vec<String> = Vec::new();
                for (_, dfa, _) in &rules {
                    for name in automaton::fluent_names(&dfa.get().dfa) {
                        if !all.contains(&name) {
                            all.push(name);
                        }
                    }
                }
                all
            }
        };
        let config = BoltConfig {
            reward_mode: self::reward_mode(reward_mode)?,
            shaping,
            shaping_scale,
            gamma,
            end_when_all_accept: terminate_on_acceptance,
            end_on_rejecting_sink: terminate_on_violation,
            end_with_env: true,
            max_episode_steps,
        };
        let engine_rules = rules
            .iter()
            .map(|(name, dfa, reward)| Rule {
                name: name.clone(),
                dfa: dfa.get().dfa.clone(),
                reward: *reward,
            })
            .collect();
        let bolt = Bolt::new(engine_rules, config, &sensed)
            .map_err(|e| BoltError::new_err(e.to_string()))?;
        let sizes = rules
            .iter()
            .map(|(_, d, _)| automaton::num_states(&d.get().dfa))
            .collect();
        let rejecting = rules
            .iter()
            .map(|(_, d, _)| automaton::rejecting_region(&d.get().dfa))
            .collect();
        Ok(PyBolt {
            bolt,
            sensor: LetterSensor {
                info: EnvInfo {
                    name: "python".into(),
                    num_actions: 1,
                    action_names: vec!["step".into()],
                    num_observations: 1,
                    fluents: sensed.clone(),
                },
                letter: vec![false; sensed.len()],
            },
            fluents: Fluents::new(sensed, ignore_unknown),
            names: rules.iter().map(|(n, _, _)| n.clone()).collect(),
            rewards: rules.iter().map(|(_, _, r)| *r).collect(),
            dfas: rules.into_iter().map(|(_, d, _)| d).collect(),
            sizes,
            rejecting,
            last: BoltStep {
                reward: 0.0,
                shaping: 0.0,
                terminated: false,
                truncated: false,
            },
            reward_mode: reward_mode.to_owned(),
            violation_reward,
            in_violation: false,
        })
    }

    /// Start an episode: every DFA in its initial state. Returns the DFA states.
    fn reset<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<i64>>> {
        self.bolt.reset();
        self.in_violation = self.violated();
        self.last = BoltStep {
            reward: 0.0,
            shaping: 0.0,
            terminated: false,
            truncated: false,
        };
        Ok(self.states_array(py))
    }

    /// Read the letter of the state an environment step reached, with that step's `reward`,
    /// `terminated` and `truncated`; returns (reward + the bolt's reward + shaping, terminated,
    /// truncated, DFA states as an int64 vector).
    #[pyo3(signature = (letter, reward = 0.0, terminated = false, truncated = false))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        letter: &Bound<'py, PyAny>,
        reward: f64,
        terminated: bool,
        truncated: bool,
    ) -> PyResult<(f64, bool, bool, Bound<'py, PyArray1<i64>>)> {
        self.fluents.read(letter, &mut self.sensor.letter)?;
        let env = StepResult {
            observation: Observation(0),
            reward,
            terminated,
            truncated,
        };
        let mut s = self.bolt.step(&FluentView::new(&self.sensor), &env);
        let violated = self.violated();
        if violated && !self.in_violation {
            s.reward += self.violation_reward;
        }
        self.in_violation = violated;
        self.last = s;
        let states = self.states_array(py);
        Ok((
            reward + s.reward + s.shaping,
            s.terminated,
            s.truncated,
            states,
        ))
    }

    /// The DFA states now, one per rule.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        self.states_array(py)
    }

    /// Number of states of each rule's DFA (the `nvec` of the DFA part of an observation).
    #[getter]
    fn num_states(&self) -> Vec<usize> {
        self.sizes.clone()
    }

    /// The rule names, in order.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The rules' rewards, in order.
    #[getter]
    fn rewards(&self) -> Vec<f64> {
        self.rewards.clone()
    }

    /// The fluents letters are read over.
    #[getter]
    fn fluents(&self) -> Vec<String> {
        self.fluents.names().to_vec()
    }

    /// The rules as (name, Dfa, reward), the form `Bolt` also takes.
    #[getter]
    fn rules<'py>(&self, py: Python<'py>) -> Vec<(String, Py<PyDfa>, f64)> {
        self.names
            .iter()
            .zip(&self.dfas)
            .zip(&self.rewards)
            .map(|((n, d), r)| (n.clone(), d.clone_ref(py), *r))
            .collect()
    }

    /// The options the bolt was built with (keywords of `Bolt`).
    #[getter]
    fn options<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.bolt.config();
        let d = PyDict::new(py);
        d.set_item("fluents", self.fluents.names().to_vec())?;
        d.set_item("reward_mode", &self.reward_mode)?;
        d.set_item("shaping", c.shaping)?;
        d.set_item("shaping_scale", c.shaping_scale)?;
        d.set_item("gamma", c.gamma)?;
        d.set_item("terminate_on_violation", c.end_on_rejecting_sink)?;
        d.set_item("terminate_on_acceptance", c.end_when_all_accept)?;
        d.set_item("max_episode_steps", c.max_episode_steps)?;
        d.set_item("violation_reward", self.violation_reward)?;
        d.set_item("ignore_unknown", self.fluents.ignores_unknown())?;
        Ok(d)
    }

    /// The bolt's own reward on the last step (without shaping; `violation_reward` included).
    #[getter]
    fn last_reward(&self) -> f64 {
        self.last.reward
    }

    /// The shaping term of the last step, γΦ(q′) − Φ(q) (0 with shaping off).
    #[getter]
    fn last_shaping(&self) -> f64 {
        self.last.shaping
    }

    /// Whether the last step ended the episode (terminated or truncated).
    #[getter]
    fn done(&self) -> bool {
        self.last.terminated || self.last.truncated
    }

    /// The shaping potential Φ of the current DFA states (0 at the initial states, the sum of
    /// the rewards when every DFA accepts).
    #[getter]
    fn potential(&self) -> f64 {
        self.bolt.potential(self.bolt.states()).unwrap_or(0.0)
    }

    /// Φ of a combination of DFA states, one per rule.
    fn potential_of(&self, states: Vec<u32>) -> PyResult<f64> {
        let states: Vec<StateId> = states.into_iter().map(StateId).collect();
        self.bolt.potential(&states).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "expected one state per rule, each below {:?}",
                self.sizes
            ))
        })
    }

    /// Whether some rule can no longer be satisfied (its DFA is in its rejecting region).
    #[getter]
    fn violated(&self) -> bool {
        self.bolt
            .states()
            .iter()
            .zip(&self.rejecting)
            .any(|(q, dead)| dead[q.index()])
    }

    /// Whether every rule's DFA accepts now.
    #[getter]
    fn accepting(&self) -> bool {
        self.bolt.summary().goal
    }

    /// The learner state of a discrete observation with the current DFA states:
    /// `observation + num_observations · (q_1 + |Q_1| · (q_2 + …))`.
    fn encode(&self, observation: u64, num_observations: u64) -> PyResult<u64> {
        if observation >= num_observations {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "observation {observation} is not below num_observations {num_observations}"
            )));
        }
        self.bolt
            .num_agent_states(num_observations)
            .map_err(|e| BoltError::new_err(e.to_string()))?;
        Ok(self
            .bolt
            .encode(Observation(observation), num_observations)
            .0)
    }

    /// Number of learner states for `num_observations` observations (observations × Π |Q_i|).
    fn num_agent_states(&self, num_observations: u64) -> PyResult<u64> {
        self.bolt
            .num_agent_states(num_observations)
            .map_err(|e| BoltError::new_err(e.to_string()))
    }

    /// Prepare counterfactual replay (CRM) over at most `limit` combinations of DFA states;
    /// returns how many it replays per step.
    #[pyo3(signature = (limit = 65536))]
    fn prepare_counterfactuals(&mut self, limit: usize) -> PyResult<usize> {
        self.bolt
            .prepare_counterfactuals(limit)
            .map_err(|e| BoltError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!(
            "<bolt.Bolt: rules [{}], states {:?}>",
            self.names.join(", "),
            self.bolt.states().iter().map(|s| s.0).collect::<Vec<_>>()
        )
    }
}
