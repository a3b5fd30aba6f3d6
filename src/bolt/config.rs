//! What a bolt is made of and how it behaves: its [`Rule`]s, the [`BoltConfig`] of reward,
//! shaping and termination, and the [`BoltError`]s of building one. Plain data; building a bolt
//! from them is [`super::Bolt::new`].

use crate::automaton::{Dfa, InvalidDfa};
use crate::monitor::CompileError;

/// One restraining specification: a DFA and the reward for satisfying it.
#[derive(Clone, Debug)]
pub struct Rule {
    /// A name for reports.
    pub name: String,
    /// The DFA (its alphabet's fluent names must all be sensed by the environment).
    pub dfa: Dfa,
    /// The reward r_i.
    pub reward: f64,
}

/// When a rule's reward is paid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardMode {
    /// When the DFA moves from a non-accepting to an accepting state.
    #[default]
    OnEntry,
    /// On every step whose target state is accepting.
    WhileAccepting,
    /// At the last step of the episode, if the DFA accepts then.
    AtEnd,
}

/// Options of a [`Bolt`]. `BoltConfig::default()` is the documented default.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoltConfig {
    /// When rewards are paid.
    pub reward_mode: RewardMode,
    /// Potential-based shaping from the distance to acceptance.
    pub shaping: bool,
    /// κ, the scale of the potential (1: the potential at acceptance is r_i).
    pub shaping_scale: f64,
    /// γ used by the shaping term; must be the learner's discount (`train` sets it).
    pub gamma: f64,
    /// End the episode when every DFA accepts.
    pub end_when_all_accept: bool,
    /// End the episode when a DFA is in a state from which acceptance is unreachable.
    pub end_on_rejecting_sink: bool,
    /// End the episode when the environment terminates or truncates it.
    pub end_with_env: bool,
    /// Truncate an episode after this many steps.
    pub max_episode_steps: Option<u64>,
}

impl Default for BoltConfig {
    fn default() -> Self {
        BoltConfig {
            reward_mode: RewardMode::OnEntry,
            shaping: true,
            shaping_scale: 1.0,
            gamma: 0.999,
            end_when_all_accept: true,
            end_on_rejecting_sink: true,
            end_with_env: true,
            max_episode_steps: Some(1000),
        }
    }
}

/// An error building a bolt.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BoltError {
    /// A DFA reads a fluent the environment does not sense.
    #[error(
        "rule `{rule}` reads fluent `{fluent}`, which the environment does not sense (it senses: {sensed})"
    )]
    UnknownFluent {
        /// The rule.
        rule: String,
        /// The fluent.
        fluent: String,
        /// The sensed fluents, comma-separated.
        sensed: String,
    },
    /// A DFA breaks an invariant.
    #[error("rule `{rule}`: {source}")]
    InvalidDfa {
        /// The rule.
        rule: String,
        /// The broken invariant.
        source: InvalidDfa,
    },
    /// A DFA could not be compiled for stepping.
    #[error("rule `{rule}`: {source}")]
    Compile {
        /// The rule.
        rule: String,
        /// Why.
        source: CompileError,
    },
    /// A reward or scale is not a finite number.
    #[error("rule `{0}`: the reward must be a finite number")]
    BadReward(String),
    /// The product of observations and DFA states does not fit the index type.
    #[error("observations × DFA states overflows a 64-bit index")]
    TooManyStates,
    /// Counterfactual replay would visit too many DFA-state combinations.
    #[error(
        "counterfactual replay needs {count} DFA-state combinations, more than the limit {limit}"
    )]
    TooManyCombinations {
        /// The number needed.
        count: u128,
        /// The limit.
        limit: usize,
    },
    /// A spec document failed to load or translate.
    #[error("{0}")]
    Spec(String),
}
