//! Environments: what an agent acts in, and what a restraining bolt senses.
//!
//! The interface follows Gymnasium: [`Environment::reset`] with a seed, [`Environment::step`]
//! returning a [`StepResult`] (observation, reward, `terminated`, `truncated`). Observations are
//! dense indices `0..num_observations()` so tabular learners can index tables directly.
//!
//! An environment also carries a *bolt sensor*: [`Environment::sense`] writes the truth value of
//! each fluent it declares in [`EnvInfo::fluents`]. The paper's point is that the agent never sees
//! these fluents and the bolt never sees the agent's features. The separation is made by the
//! two views the training loop hands out:
//! - [`AgentView`]: reset, step, action and observation counts — nothing that reads fluents;
//! - [`FluentView`]: fluent names and the sensor — no observation, no stepping.
//!
//! Learner code receives neither the environment nor a [`FluentView`]; it sees only states,
//! actions and rewards (see [`crate::agent`]). A learner that holds an [`AgentView`] cannot
//! reach the sensor:
//!
//! ```compile_fail
//! use bolt::env::{AgentView, gridworld::GridWorld};
//! let mut world = GridWorld::default();
//! let view = AgentView::new(&mut world);
//! let mut fluents = [false; 3];
//! view.sense(&mut fluents); // no such method: the agent's view has no sensor
//! ```
//!
//! and the bolt's view cannot see observations or step the world:
//!
//! ```compile_fail
//! use bolt::env::{FluentView, ActionId, gridworld::GridWorld};
//! let world = GridWorld::default();
//! let view = FluentView::new(&world);
//! view.step(ActionId(0)); // no such method: the bolt's view only senses
//! ```
//!
//! New environments implement [`Environment`] and register a constructor in [`make_env`].
//! Costs: the views are zero-cost wrappers around a reference; `sense` should write into the
//! caller's buffer without allocating, because it runs on every environment step.

pub mod breakout;
pub mod cocktail;
pub mod gridworld;
pub mod minecraft;
pub mod sapientino;

use std::collections::BTreeMap;
use std::fmt;

/// An action of an environment: `0..num_actions`.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct ActionId(pub u32);

impl ActionId {
    /// The index as a `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An observation of the agent's features, as a dense index `0..num_observations`.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Observation(pub u64);

/// What one environment step returns (Gymnasium's 5-tuple, without `info`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult {
    /// The agent's observation after the step.
    pub observation: Observation,
    /// The environment's own reward (a bolt adds its rewards on top).
    pub reward: f64,
    /// The episode ended in a terminal state of the environment (no bootstrapping past it).
    pub terminated: bool,
    /// The episode was cut short (time limit): the state is not terminal.
    pub truncated: bool,
}

/// Static facts about an environment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EnvInfo {
    /// The registry name (`gridworld`, …).
    pub name: String,
    /// Number of actions; actions are `ActionId(0..num_actions)`.
    pub num_actions: usize,
    /// Human-readable action names, `num_actions` of them.
    pub action_names: Vec<String>,
    /// Number of distinct observations; observations are `Observation(0..num_observations)`.
    pub num_observations: u64,
    /// The fluents the bolt sensor reports, in the order of [`Environment::sense`]'s buffer.
    pub fluents: Vec<String>,
}

/// A world an agent acts in, with a separate sensor for a restraining bolt.
///
/// Implementors must be deterministic given the seed of [`Environment::reset`] and the action
/// sequence (draw randomness only from a generator seeded there).
///
/// ```
/// use bolt::env::{ActionId, Environment, gridworld::GridWorld};
/// let mut world = GridWorld::default();
/// let start = world.reset(7);
/// let step = world.step(ActionId(1));
/// assert!(!step.terminated);
/// let mut fluents = vec![false; world.info().fluents.len()];
/// world.sense(&mut fluents);
/// # let _ = start;
/// ```
pub trait Environment {
    /// Names and sizes.
    fn info(&self) -> &EnvInfo;
    /// Start an episode; the seed fixes every random choice until the next reset.
    fn reset(&mut self, seed: u64) -> Observation;
    /// Take one action. Calling it after the episode ended is allowed and keeps the world
    /// where it is (environments must not panic on it).
    fn step(&mut self, action: ActionId) -> StepResult;
    /// Write the current truth value of each fluent of [`EnvInfo::fluents`] into `fluents`
    /// (exactly that many entries).
    fn sense(&self, fluents: &mut [bool]);
    /// A one-line description of the current state, for replays (`bolt run`).
    fn render(&self) -> String;
    /// A spec document to use when the user gives none, if the environment has one.
    fn default_spec(&self) -> Option<String> {
        None
    }
}

/// The agent's side of an environment: reset, step and sizes. It holds no way to the sensor.
pub struct AgentView<'e, E: Environment + ?Sized> {
    env: &'e mut E,
}

impl<'e, E: Environment + ?Sized> AgentView<'e, E> {
    /// The agent's view of `env`.
    pub fn new(env: &'e mut E) -> Self {
        AgentView { env }
    }

    /// Number of actions.
    pub fn num_actions(&self) -> usize {
        self.env.info().num_actions
    }

    /// Number of observations.
    pub fn num_observations(&self) -> u64 {
        self.env.info().num_observations
    }

    /// Start an episode.
    pub fn reset(&mut self, seed: u64) -> Observation {
        self.env.reset(seed)
    }

    /// Take one action.
    pub fn step(&mut self, action: ActionId) -> StepResult {
        self.env.step(action)
    }
}

/// The bolt's side of an environment: the fluent names and the sensor, nothing else.
pub struct FluentView<'e, E: Environment + ?Sized> {
    env: &'e E,
}

impl<'e, E: Environment + ?Sized> FluentView<'e, E> {
    /// The bolt's view of `env`.
    pub fn new(env: &'e E) -> Self {
        FluentView { env }
    }

    /// The fluent names, in sensor order.
    pub fn fluents(&self) -> &[String] {
        &self.env.info().fluents
    }

    /// Read the sensor into `fluents` (one entry per fluent name).
    pub fn sense(&self, fluents: &mut [bool]) {
        self.env.sense(fluents)
    }
}

/// Options for building an environment: `name=value` pairs (from `-D name=value`).
pub type EnvOptions = BTreeMap<String, String>;

/// An error building an environment.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EnvError {
    /// No environment of that name is registered.
    #[error("unknown environment `{name}` (known: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The registered names, comma-separated.
        known: String,
    },
    /// An option has a value the environment cannot use.
    #[error("environment option `{key}`: {message}")]
    BadOption {
        /// The option name.
        key: String,
        /// Why the value is wrong.
        message: String,
    },
}

/// One registered environment.
pub struct EnvEntry {
    /// The name used on the command line.
    pub name: &'static str,
    /// One line describing it and its options.
    pub about: &'static str,
    /// The `-D` option names it reads.
    pub options: &'static [&'static str],
    /// The constructor.
    pub make: fn(&EnvOptions) -> Result<Box<dyn Environment>, EnvError>,
}

impl fmt::Debug for EnvEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("EnvEntry")
            .field("name", &self.name)
            .finish()
    }
}

/// Every registered environment. To add one, append an entry here.
pub fn registry() -> Vec<EnvEntry> {
    vec![
        EnvEntry {
            name: "gridworld",
            about: "a grid with coloured cells (options: size, seed-free); fluents red, green, blue",
            options: &["size"],
            make: |o| Ok(Box::new(gridworld::GridWorld::from_options(o)?)),
        },
        EnvEntry {
            name: "breakout",
            about: "Breakout with rows × cols bricks (options: rows, cols, fire 0 / 1); fluents brick_r_c (removed)",
            options: &["rows", "cols", "fire"],
            make: |o| Ok(Box::new(breakout::Breakout::from_options(o)?)),
        },
        EnvEntry {
            name: "sapientino",
            about: "7 × 5 board with 21 coloured cells (options: agent 0 omni / 1 differential, level 2 / 3); fluents bip, red_1 … purple_3",
            options: &["agent", "level"],
            make: |o| Ok(Box::new(sapientino::Sapientino::from_options(o)?)),
        },
        EnvEntry {
            name: "cocktail",
            about: "5 × 5 CocktailParty (option: minors 0 / 1); fluents deliver_ITEM_PERSON, PERSON_minor",
            options: &["minors"],
            make: |o| Ok(Box::new(cocktail::CocktailParty::from_options(o)?)),
        },
        EnvEntry {
            name: "minecraft",
            about: "10 × 10 Minecraft with ten crafting tasks; fluents get_wood … use_axe",
            options: &[],
            make: |o| Ok(Box::new(minecraft::Minecraft::from_options(o)?)),
        },
    ]
}

/// Build a registered environment by name. Options an environment does not know are ignored
/// (they may be meant for the spec document).
///
/// ```
/// use bolt::env::{make_env, EnvOptions};
/// let env = make_env("gridworld", &EnvOptions::new()).unwrap();
/// assert_eq!(env.info().num_actions, 4);
/// assert!(make_env("nowhere", &EnvOptions::new()).is_err());
/// ```
pub fn make_env(name: &str, options: &EnvOptions) -> Result<Box<dyn Environment>, EnvError> {
    let reg = registry();
    match reg.iter().find(|e| e.name == name) {
        Some(e) => (e.make)(options),
        None => Err(EnvError::Unknown {
            name: name.to_owned(),
            known: reg.iter().map(|e| e.name).collect::<Vec<_>>().join(", "),
        }),
    }
}

/// Parse an integer option, falling back to `default` when absent.
pub fn int_option(
    options: &EnvOptions,
    key: &str,
    default: u64,
    range: std::ops::RangeInclusive<u64>,
) -> Result<u64, EnvError> {
    let Some(text) = options.get(key) else {
        return Ok(default);
    };
    let v: u64 = text.parse().map_err(|_| EnvError::BadOption {
        key: key.to_owned(),
        message: format!("`{text}` is not a non-negative integer"),
    })?;
    if !range.contains(&v) {
        return Err(EnvError::BadOption {
            key: key.to_owned(),
            message: format!("{v} is outside {}..={}", range.start(), range.end()),
        });
    }
    Ok(v)
}
