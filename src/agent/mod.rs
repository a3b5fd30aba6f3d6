//! Tabular learning agents restrained by a bolt: learners, Q-tables, the training loop,
//! learning curves and greedy policies.
//!
//! The learner's state is the product (agent observation, q_1, …, q_m) that [`crate::bolt`]
//! encodes as one dense index; the learner never sees fluents ([`Learner`]'s API only takes
//! states, actions, rewards and an opaque [`crate::bolt::Replay`]). [`train`] runs episodes
//! of an [`crate::env::Environment`] under a [`crate::bolt::Bolt`], with greedy evaluation
//! episodes every so often, and returns the learning curve and the learner; [`curve`] writes
//! it as CSV and PNG; [`policy`] saves and replays greedy policies. An environment's
//! [`Recipe`] is how `bolt train` trains on it by default; [`run_seeds`] runs a study over
//! seeds on several cores.
//!
//! All randomness comes from one `Pcg64` seeded by [`RunConfig::seed`], so a run is a
//! function of its seed and configuration (wall-clock budgets aside).

pub mod curve;
mod learner;
pub mod policy;
mod qtable;
mod recipe;
mod seeds;
mod train;

pub use learner::{Learner, Transition};
pub use qtable::QTable;
pub use recipe::Recipe;
pub use seeds::{GoalReached, SeedOutcome, Spread, all_cores, run_seeds};
pub use train::{CurveRow, Observer, RunConfig, TrainResult, evaluate, train};

/// Which learning rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Q-learning over the product.
    QLearning,
    /// One-step SARSA.
    Sarsa,
    /// n-step SARSA (the paper's learner).
    NStepSarsa,
    /// Watkins-style n-step Q-learning: n-step returns bootstrapped from max_a Q, cut short
    /// at the first exploratory (non-greedy) action, so that it learns the greedy policy's
    /// values whatever ε is.
    NStepQ,
    /// Q-learning with counterfactual experiences over DFA states (Icarte et al., JAIR 2022).
    Crm,
}

impl Algorithm {
    /// The name `--algo` takes: `q`, `sarsa`, `nsarsa`, `nq` or `crm`.
    ///
    /// ```
    /// use bolt::agent::Algorithm;
    /// assert_eq!(Algorithm::Crm.name().parse::<Algorithm>().unwrap(), Algorithm::Crm);
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::QLearning => "q",
            Algorithm::Sarsa => "sarsa",
            Algorithm::NStepSarsa => "nsarsa",
            Algorithm::NStepQ => "nq",
            Algorithm::Crm => "crm",
        }
    }
}

impl std::str::FromStr for Algorithm {
    type Err = AgentError;
    fn from_str(s: &str) -> Result<Self, AgentError> {
        match s {
            "q" | "qlearning" | "q-learning" => Ok(Algorithm::QLearning),
            "sarsa" => Ok(Algorithm::Sarsa),
            "nsarsa" | "n-step-sarsa" => Ok(Algorithm::NStepSarsa),
            "nq" | "n-step-q" => Ok(Algorithm::NStepQ),
            "crm" => Ok(Algorithm::Crm),
            _ => Err(AgentError::BadConfig(format!(
                "unknown algorithm `{s}` (q, sarsa, nsarsa, nq, crm)"
            ))),
        }
    }
}

/// Step size α.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepSize {
    /// A constant in (0, 1].
    Constant(f64),
    /// 1/N(s, a), N the number of updates of the pair so far (the original code's default).
    InverseVisits,
}

/// Exploration rate ε of ε-greedy action selection.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Epsilon {
    /// A constant in [0, 1].
    Constant(f64),
    /// From `start` to `end` linearly over the first `episodes` training episodes, then `end`.
    Linear {
        /// ε of the first episode.
        start: f64,
        /// ε from episode `episodes` on.
        end: f64,
        /// Length of the schedule.
        episodes: u64,
    },
    /// Per learner state s: ε(s) = end + (start − end) · h / (h + N(s)), N(s) the updates of
    /// s's actions so far and h = `half_visits` (ε is halfway at N = h). Often-seen states
    /// (the start of a deterministic game) are then acted on nearly greedily, so that
    /// episodes reach the rarely seen states, where exploration stays high.
    PerState {
        /// ε of a state never updated.
        start: f64,
        /// ε of a state updated infinitely often.
        end: f64,
        /// h: updates at which ε(s) is halfway from `start` to `end` (at least 1).
        half_visits: u64,
    },
}

/// A learner's parameters. The defaults are the paper's: n-step SARSA, γ = 0.999, ε = 0.2,
/// n = 100, α = 1/N, values initialised to 0.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LearnerConfig {
    /// The learning rule.
    pub algorithm: Algorithm,
    /// Discount γ in [0, 1].
    pub gamma: f64,
    /// Exploration.
    pub epsilon: Epsilon,
    /// Step size.
    pub step_size: StepSize,
    /// n of n-step SARSA and n-step Q-learning (at least 1).
    pub n: usize,
    /// Initial value of every entry (optimistic when above the best return).
    pub q_init: f64,
    /// Largest states × actions held in a dense table; larger tables are hashed.
    pub dense_limit: u64,
    /// Largest number of DFA-state combinations CRM replays per step.
    pub crm_limit: usize,
}

impl Default for LearnerConfig {
    fn default() -> Self {
        LearnerConfig {
            algorithm: Algorithm::NStepSarsa,
            gamma: 0.999,
            epsilon: Epsilon::Constant(0.2),
            step_size: StepSize::InverseVisits,
            n: 100,
            q_init: 0.0,
            dense_limit: 50_000_000,
            crm_limit: 1 << 16,
        }
    }
}

impl LearnerConfig {
    /// The defaults with another algorithm.
    pub fn with_algorithm(algorithm: Algorithm) -> Self {
        LearnerConfig {
            algorithm,
            ..LearnerConfig::default()
        }
    }

    fn check(&self) -> Result<(), AgentError> {
        let unit = |x: f64| (0.0..=1.0).contains(&x);
        if !unit(self.gamma) {
            return Err(AgentError::BadConfig(format!(
                "gamma {} is not in [0, 1]",
                self.gamma
            )));
        }
        let eps_ok = match self.epsilon {
            Epsilon::Constant(e) => unit(e),
            Epsilon::Linear { start, end, .. } => unit(start) && unit(end),
            Epsilon::PerState {
                start,
                end,
                half_visits,
            } => unit(start) && unit(end) && half_visits >= 1,
        };
        if !eps_ok {
            return Err(AgentError::BadConfig(
                "epsilon must be in [0, 1] (and half_visits at least 1)".into(),
            ));
        }
        if let StepSize::Constant(a) = self.step_size
            && !(a > 0.0 && a <= 1.0)
        {
            return Err(AgentError::BadConfig(format!(
                "step size {a} is not in (0, 1]"
            )));
        }
        if self.n == 0 {
            return Err(AgentError::BadConfig("n must be at least 1".into()));
        }
        if !self.q_init.is_finite() {
            return Err(AgentError::BadConfig("q_init must be finite".into()));
        }
        Ok(())
    }
}

/// An error of the agent layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AgentError {
    /// A parameter is out of range.
    #[error("{0}")]
    BadConfig(String),
    /// The bolt rejected the run (state space too large, too many CRM combinations…).
    #[error(transparent)]
    Bolt(#[from] crate::bolt::BoltError),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A policy file is malformed.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// Why.
        source: serde_json::Error,
    },
}
