//! The restraining bolt: DFAs progressed on sensed fluents, paying rewards and ending episodes.
//!
//! A [`Bolt`] is a list of [`Rule`]s (name, [`Dfa`], reward). After every environment step it
//! reads the fluents through a [`FluentView`] (never the agent's observation), steps each DFA on
//! that letter and returns a [`BoltStep`]: the bolt's reward, the shaping term, and whether the
//! episode ends. The DFAs start in their initial states at [`Bolt::reset`] and read one letter
//! per environment step (the fluents of the state *after* the step), so the trace of an episode
//! of T steps has T letters.
//!
//! Semantics, each switchable in [`BoltConfig`]:
//! - reward ([`RewardMode`]): r_i when DFA i *enters* an accepting state (default); or on every
//!   step whose target is accepting; or once, at the episode's last step, if accepting then;
//! - shaping (default on): F = γΦ(q′) − Φ(q) with Φ(q) = Σ_i Φ_i(q_i) and
//!   Φ_i(q) = κ · r_i · (L_i(q0_i) − L_i(q)) / max(1, L_i(q0_i)), L_i the shortest distance (in
//!   letters) to acceptance; states that cannot reach acceptance get L = (largest finite
//!   distance) + 1, a finite penalty (temprl's choice, here with the γ that makes it exact).
//!   Φ is 0 at the initial states, κ·r_i at acceptance, and is taken as 0 at terminal steps,
//!   which makes the shaping potential-based (Ng et al. 1999): optimal policies do not change.
//!   Because Φ(q0) = 0, the shaped return of an episode that terminates equals its unshaped
//!   return; the alternative Φ = −(distance) would pay (1 − γ)·|Φ| for every step spent
//!   loitering and a bonus for dying, which slows learning. Rules with negative reward are
//!   shaped *away* from acceptance by the same formula;
//! - termination: when every DFA accepts, when any DFA is in a state that cannot reach
//!   acceptance, when the environment terminates; truncation when the environment truncates or
//!   at a step cap.
//!
//! The learner's state is the agent's observation and the DFA states in one dense index
//! (mixed radix): `obs + N_obs · (q_1 + |Q_1| · (q_2 + |Q_2| · …))`, see [`Bolt::encode`].
//!
//! Counterfactual experiences (CRM): [`Bolt::step`] also records an opaque [`Experience`] (the
//! letters read). [`Replay`] lets a learner ask what the bolt *would* have done from every
//! other combination of DFA states on the same letters, in terms of learner states and
//! rewards only: learner code never sees a fluent.
//!
//! Costs: every DFA is compiled once into the monitor's stepping form ([`CompiledDfa`], with the
//! default [`CompileConfig`] limits): a DFA whose diagram tests few enough fluents gets a dense
//! table, so a step costs one table read per DFA (the table index is gathered from the sensed
//! fluents once per step, and counterfactual replay reuses it for every combination of DFA
//! states); others step by walking their decision diagram. A DFA state "cannot reach
//! acceptance" exactly when its monitor verdict is permanently violated. Stepping allocates
//! nothing.

use std::sync::Arc;

mod spec;

pub use spec::rules_from_spec;

use crate::automaton::{Dfa, InvalidDfa, StateId};
use crate::env::{Environment, FluentView, Observation, StepResult};
use crate::monitor::{CompileConfig, CompileError, CompiledDfa, Verdict};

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

/// A learner state: (observation, q_1, …, q_m) as one dense index.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct AgentState(pub u64);

/// What the bolt did on one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoltStep {
    /// The bolt's reward (unshaped).
    pub reward: f64,
    /// The shaping term F (0 when shaping is off).
    pub shaping: f64,
    /// The episode ends in a terminal state.
    pub terminated: bool,
    /// The episode is cut short (not terminal).
    pub truncated: bool,
}

/// The letters one step read, kept so that [`Replay`] can re-run them from other DFA states.
/// Its contents are private: learner code can hand it on but not look inside.
#[derive(Clone, Debug, Default)]
pub struct Experience {
    sensed: Vec<bool>,
    codes: Vec<u32>,
    letters: Vec<Vec<bool>>,
    env_reward: f64,
    env_terminated: bool,
    env_truncated: bool,
    step: u64,
}

struct Machine {
    rule: Rule,
    compiled: CompiledDfa,
    /// The sensor index of each fluent of the DFA's alphabet.
    fluent_map: Vec<usize>,
    /// With a table: the sensor index of each bit of the table index.
    table_fluents: Option<Vec<usize>>,
    accepting: Vec<bool>,
    dead: Vec<bool>,
    potential: Vec<f64>,
    reachable: Vec<StateId>,
}

impl Machine {
    #[inline]
    fn next(&self, q: StateId, i: usize, exp: &Experience) -> StateId {
        match self.table_fluents {
            Some(_) => self.compiled.step_table(q, exp.codes[i] as usize).0,
            None => self.compiled.step(q, &exp.letters[i]),
        }
    }
}

/// Summary of the current episode, for learning curves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EpisodeSummary {
    /// Progress: the number of distinct DFA states (over all DFAs) entered this episode, other
    /// than the initial ones and those that cannot reach acceptance. For a DFA that advances
    /// one state per achieved sub-goal (bricks columns, colours) it counts sub-goals; it is not
    /// the distance to acceptance, which counts *letters* and so treats sub-goals that one
    /// letter could achieve together as one step.
    pub score: u32,
    /// Every DFA accepts now.
    pub goal: bool,
    /// The DFA states now.
    pub states: Vec<StateId>,
}

/// A restraining bolt over an environment's sensed fluents.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::bolt::{Bolt, BoltConfig, Rule, sequence_dfa};
/// use bolt::env::{Environment, FluentView, ActionId, gridworld::GridWorld};
/// let mut world = GridWorld::new(2);
/// let ab = Arc::new(Alphabet::new(["red", "blue"]).unwrap());
/// let dfa = sequence_dfa(&ab, &["red", "blue"]).unwrap(); // red, then blue
/// let rule = Rule { name: "red-blue".into(), dfa, reward: 10.0 };
/// let config = BoltConfig { shaping: false, ..BoltConfig::default() };
/// let mut bolt = Bolt::new(vec![rule], config, &world.info().fluents).unwrap();
/// world.reset(0);
/// bolt.reset();
/// let r = world.step(ActionId(3)); // right: onto red (1, 0)
/// let s = bolt.step(&FluentView::new(&world), &r);
/// assert_eq!((s.reward, s.terminated), (0.0, false));
/// let r = world.step(ActionId(0)); // up: onto blue (1, 1)
/// let s = bolt.step(&FluentView::new(&world), &r);
/// assert_eq!((s.reward, s.terminated), (10.0, true));
/// ```
pub struct Bolt {
    machines: Vec<Machine>,
    config: BoltConfig,
    fluents: Vec<String>,
    radix: Vec<u64>,
    dfa_space: u64,
    current: Vec<StateId>,
    next: Vec<StateId>,
    visited: Vec<Vec<u64>>,
    episode: u64,
    progress: Vec<u32>,
    exp: Experience,
    combos: Option<Vec<StateId>>,
}

impl std::fmt::Debug for Bolt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bolt")
            .field(
                "rules",
                &self
                    .machines
                    .iter()
                    .map(|m| &m.rule.name)
                    .collect::<Vec<_>>(),
            )
            .field("config", &self.config)
            .finish()
    }
}

impl Bolt {
    /// A bolt of these rules over an environment sensing `fluents` (in sensor order). Each
    /// DFA's fluents are looked up by name, so a DFA may read any subset of them.
    pub fn new(
        rules: Vec<Rule>,
        config: BoltConfig,
        fluents: &[String],
    ) -> Result<Self, BoltError> {
        let mut machines = Vec::with_capacity(rules.len());
        let mut radix = Vec::with_capacity(rules.len());
        let mut dfa_space: u64 = 1;
        for rule in rules {
            if !rule.reward.is_finite() || !config.shaping_scale.is_finite() {
                return Err(BoltError::BadReward(rule.name));
            }
            rule.dfa
                .validate()
                .map_err(|source| BoltError::InvalidDfa {
                    rule: rule.name.clone(),
                    source,
                })?;
            radix.push(dfa_space);
            dfa_space = dfa_space
                .checked_mul(rule.dfa.num_states() as u64)
                .ok_or(BoltError::TooManyStates)?;
            machines.push(Machine::compile(rule, fluents, config.shaping_scale)?);
        }
        let current: Vec<StateId> = machines.iter().map(|m| m.rule.dfa.initial()).collect();
        let n = machines.len();
        let mut bolt = Bolt {
            config,
            fluents: fluents.to_vec(),
            radix,
            dfa_space,
            next: current.clone(),
            current,
            visited: machines
                .iter()
                .map(|m| vec![0; m.rule.dfa.num_states()])
                .collect(),
            episode: 0,
            progress: vec![0; n],
            exp: Experience {
                sensed: vec![false; fluents.len()],
                codes: vec![0; n],
                letters: machines
                    .iter()
                    .map(|m| vec![false; m.rule.dfa.alphabet().len()])
                    .collect(),
                ..Experience::default()
            },
            machines,
            combos: None,
        };
        bolt.reset();
        Ok(bolt)
    }

    /// The configuration.
    pub fn config(&self) -> &BoltConfig {
        &self.config
    }

    /// Set the discount used by shaping (the learner's γ).
    pub fn set_gamma(&mut self, gamma: f64) {
        self.config.gamma = gamma;
    }

    /// The rules, in order.
    pub fn rules(&self) -> impl Iterator<Item = &Rule> {
        self.machines.iter().map(|m| &m.rule)
    }

    /// The fluents this bolt senses, in sensor order.
    pub fn fluents(&self) -> &[String] {
        &self.fluents
    }

    /// Number of combinations of DFA states, Π |Q_i|.
    pub fn dfa_space(&self) -> u64 {
        self.dfa_space
    }

    /// Number of learner states for an environment with `num_observations` observations.
    pub fn num_agent_states(&self, num_observations: u64) -> Result<u64, BoltError> {
        num_observations
            .checked_mul(self.dfa_space)
            .ok_or(BoltError::TooManyStates)
    }

    /// The current DFA states.
    pub fn states(&self) -> &[StateId] {
        &self.current
    }

    /// The shaping potential Φ(q) = Σ_i Φ_i(q_i) of a combination of DFA states (one per rule,
    /// in rule order; see the module documentation for Φ_i), or `None` when `states` does not
    /// name one state of each DFA. It does not depend on [`BoltConfig::shaping`]: with shaping
    /// on, [`BoltStep::shaping`] is γΦ(q′) − Φ(q).
    ///
    /// ```
    /// use std::sync::Arc;
    /// use bolt::alphabet::Alphabet;
    /// use bolt::automaton::StateId;
    /// use bolt::bolt::{Bolt, BoltConfig, Rule, sequence_dfa};
    /// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    /// let dfa = sequence_dfa(&ab, &["a", "b"]).unwrap(); // states 0 → 1 → 2 (accepting)
    /// let rule = Rule { name: "ab".into(), dfa, reward: 10.0 };
    /// let fluents = ["a".to_owned(), "b".to_owned()];
    /// let bolt = Bolt::new(vec![rule], BoltConfig::default(), &fluents).unwrap();
    /// // Φ = r · (L(q0) − L(q)) / L(q0) with L the distance to acceptance (2, 1, 0).
    /// let phi: Vec<_> = (0..3).map(|q| bolt.potential(&[StateId(q)])).collect();
    /// assert_eq!(phi, [Some(0.0), Some(5.0), Some(10.0)]);
    /// assert_eq!(bolt.potential(&[StateId(3)]), None);
    /// assert_eq!(bolt.potential(&[]), None);
    /// ```
    pub fn potential(&self, states: &[StateId]) -> Option<f64> {
        if states.len() != self.machines.len() {
            return None;
        }
        self.machines
            .iter()
            .zip(states)
            .map(|(m, q)| m.potential.get(q.index()).copied())
            .sum()
    }

    /// Put every DFA in its initial state and start a new episode.
    pub fn reset(&mut self) {
        // Stamping visited states with the episode number avoids clearing them every episode.
        self.episode += 1;
        for (i, m) in self.machines.iter().enumerate() {
            let q0 = m.rule.dfa.initial();
            self.current[i] = q0;
            self.visited[i][q0.index()] = self.episode;
            self.progress[i] = 0;
        }
        self.exp.step = 0;
    }

    /// The learner state of an observation with the current DFA states.
    pub fn encode(&self, obs: Observation, num_observations: u64) -> AgentState {
        AgentState(obs.0 + num_observations * self.dfa_code(&self.current))
    }

    fn dfa_code(&self, qs: &[StateId]) -> u64 {
        qs.iter()
            .zip(&self.radix)
            .map(|(q, r)| u64::from(q.0) * r)
            .sum()
    }

    /// Read the fluents after an environment step, step every DFA and decide reward and ending.
    pub fn step<E: Environment + ?Sized>(
        &mut self,
        sensor: &FluentView<'_, E>,
        env: &StepResult,
    ) -> BoltStep {
        sensor.sense(&mut self.exp.sensed);
        for (i, m) in self.machines.iter().enumerate() {
            if let Some(table_fluents) = &m.table_fluents {
                let mut code = 0u32;
                for (bit, &f) in table_fluents.iter().enumerate() {
                    code |= u32::from(self.exp.sensed[f]) << bit;
                }
                self.exp.codes[i] = code;
            } else {
                for (slot, &f) in self.exp.letters[i].iter_mut().zip(&m.fluent_map) {
                    *slot = self.exp.sensed[f];
                }
            }
        }
        self.exp.env_reward = env.reward;
        self.exp.env_terminated = env.terminated;
        self.exp.env_truncated = env.truncated;
        let out = transition(
            &self.machines,
            &self.config,
            &self.current,
            &self.exp,
            &mut self.next,
        );
        std::mem::swap(&mut self.current, &mut self.next);
        for (i, m) in self.machines.iter().enumerate() {
            let q = self.current[i].index();
            if self.visited[i][q] != self.episode {
                self.visited[i][q] = self.episode;
                if !m.dead[q] {
                    self.progress[i] += 1;
                }
            }
        }
        self.exp.step += 1;
        out
    }

    /// The letters of the last step, for [`Replay`].
    pub fn experience(&self) -> &Experience {
        &self.exp
    }

    /// What the bolt would do from DFA states `from` on the letters of `exp`: writes the
    /// successor states into `to` and returns reward, shaping and ending.
    pub fn what_if(&self, from: &[StateId], exp: &Experience, to: &mut [StateId]) -> BoltStep {
        transition(&self.machines, &self.config, from, exp, to)
    }

    /// The current episode's summary.
    pub fn summary(&self) -> EpisodeSummary {
        let score = self.progress.iter().sum();
        let goal = self
            .machines
            .iter()
            .zip(&self.current)
            .all(|(m, q)| m.accepting[q.index()]);
        EpisodeSummary {
            score,
            goal,
            states: self.current.clone(),
        }
    }

    /// The combinations of DFA states counterfactual replay visits: the product of each DFA's
    /// reachable states, less those where this bolt would already have ended the episode.
    /// Computed once; fails when there are more than `limit`.
    pub fn prepare_counterfactuals(&mut self, limit: usize) -> Result<usize, BoltError> {
        let count: u128 = self
            .machines
            .iter()
            .map(|m| m.reachable.len() as u128)
            .product();
        if count > limit as u128 {
            return Err(BoltError::TooManyCombinations { count, limit });
        }
        let m = self.machines.len();
        let mut combos = Vec::new();
        let mut digits = vec![0usize; m];
        let mut qs = vec![StateId(0); m];
        for _ in 0..count {
            for (i, mach) in self.machines.iter().enumerate() {
                qs[i] = mach.reachable[digits[i]];
            }
            let all_accept = self
                .machines
                .iter()
                .zip(&qs)
                .all(|(mc, q)| mc.accepting[q.index()]);
            let dead = self
                .machines
                .iter()
                .zip(&qs)
                .any(|(mc, q)| mc.dead[q.index()]);
            let ended = (self.config.end_when_all_accept && all_accept)
                || (self.config.end_on_rejecting_sink && dead);
            if !ended {
                combos.extend_from_slice(&qs);
            }
            for (i, mach) in self.machines.iter().enumerate() {
                digits[i] += 1;
                if digits[i] < mach.reachable.len() {
                    break;
                }
                digits[i] = 0;
            }
        }
        let n = combos.len().checked_div(m).unwrap_or(0);
        self.combos = Some(combos);
        Ok(n)
    }

    /// A replay of the last step for counterfactual updates (see [`Replay`]).
    pub fn replay(&self, num_observations: u64) -> Replay<'_> {
        Replay {
            bolt: self,
            num_observations,
        }
    }
}

/// One counterfactual transition: what the learner would have experienced from another
/// combination of DFA states, with the same observations and action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Counterfactual {
    /// The learner state before.
    pub state: AgentState,
    /// The learner state after.
    pub next_state: AgentState,
    /// Environment reward + bolt reward + shaping.
    pub reward: f64,
    /// The episode would have ended in a terminal state.
    pub terminated: bool,
}

/// The last step of a bolt, replayable from other DFA states. It exposes learner states and
/// rewards only.
#[derive(Clone, Copy)]
pub struct Replay<'b> {
    bolt: &'b Bolt,
    num_observations: u64,
}

impl Replay<'_> {
    /// Call `f` on the counterfactual of the real transition `state → next_state` from every
    /// combination prepared by [`Bolt::prepare_counterfactuals`] other than the real one.
    /// Does nothing when none were prepared. Costs O(combinations × DFAs).
    pub fn for_each(
        &self,
        state: AgentState,
        next_state: AgentState,
        mut f: impl FnMut(Counterfactual),
    ) {
        let b = self.bolt;
        let Some(combos) = &b.combos else { return };
        let m = b.machines.len();
        if m == 0 {
            return;
        }
        let n = self.num_observations;
        let (obs, obs_next) = (state.0 % n, next_state.0 % n);
        let real = state.0 / n;
        let mut to = [StateId(0); 8];
        let mut heap;
        let to: &mut [StateId] = if m <= to.len() {
            &mut to[..m]
        } else {
            heap = vec![StateId(0); m];
            &mut heap
        };
        for from in combos.chunks_exact(m) {
            let code = b.dfa_code(from);
            if code == real {
                continue;
            }
            let out = transition(&b.machines, &b.config, from, &b.exp, to);
            f(Counterfactual {
                state: AgentState(obs + n * code),
                next_state: AgentState(obs_next + n * b.dfa_code(to)),
                reward: b.exp.env_reward + out.reward + out.shaping,
                terminated: out.terminated,
            });
        }
    }
}

fn transition(
    machines: &[Machine],
    config: &BoltConfig,
    from: &[StateId],
    exp: &Experience,
    to: &mut [StateId],
) -> BoltStep {
    let mut all_accept = true;
    let mut dead = false;
    let mut entered = 0.0;
    let mut accepting_reward = 0.0;
    let mut phi_from = 0.0;
    let mut phi_to = 0.0;
    for (i, m) in machines.iter().enumerate() {
        let q = from[i];
        let q2 = m.next(q, i, exp);
        to[i] = q2;
        let acc2 = m.accepting[q2.index()];
        all_accept &= acc2;
        dead |= m.dead[q2.index()];
        if acc2 {
            accepting_reward += m.rule.reward;
            if !m.accepting[q.index()] {
                entered += m.rule.reward;
            }
        }
        phi_from += m.potential[q.index()];
        phi_to += m.potential[q2.index()];
    }
    let terminated = (config.end_when_all_accept && all_accept && !machines.is_empty())
        || (config.end_on_rejecting_sink && dead)
        || (config.end_with_env && exp.env_terminated);
    let truncated = !terminated
        && ((config.end_with_env && exp.env_truncated)
            || config
                .max_episode_steps
                .is_some_and(|cap| exp.step + 1 >= cap));
    let reward = match config.reward_mode {
        RewardMode::OnEntry => entered,
        RewardMode::WhileAccepting => accepting_reward,
        RewardMode::AtEnd if terminated || truncated => accepting_reward,
        RewardMode::AtEnd => 0.0,
    };
    let shaping = if config.shaping {
        let next = if terminated { 0.0 } else { phi_to };
        config.gamma * next - phi_from
    } else {
        0.0
    };
    BoltStep {
        reward,
        shaping,
        terminated,
        truncated,
    }
}

impl Machine {
    fn compile(rule: Rule, fluents: &[String], scale: f64) -> Result<Self, BoltError> {
        let dfa = &rule.dfa;
        let mut fluent_map = Vec::with_capacity(dfa.alphabet().len());
        for name in dfa.alphabet().names() {
            match fluents.iter().position(|f| f == name) {
                Some(i) => fluent_map.push(i),
                None => {
                    return Err(BoltError::UnknownFluent {
                        rule: rule.name.clone(),
                        fluent: name.clone(),
                        sensed: fluents.join(", "),
                    });
                }
            }
        }
        let compiled = CompiledDfa::new(dfa, &CompileConfig::default()).map_err(|source| {
            BoltError::Compile {
                rule: rule.name.clone(),
                source,
            }
        })?;
        // Tables range over the fluents the diagram actually tests, which for DFAs translated
        // over a whole spec's alphabet is often far fewer than the alphabet.
        let table_fluents = compiled
            .table_fluents()
            .map(|fs| fs.iter().map(|f| fluent_map[f.index()]).collect());
        let distance = dfa.distances_to_acceptance().0;
        let max_finite = distance.iter().flatten().copied().max().unwrap_or(0);
        let level = |d: Option<u32>| f64::from(d.unwrap_or(max_finite + 1));
        let start = level(distance[dfa.initial().index()]).max(1.0);
        let l0 = level(distance[dfa.initial().index()]);
        let potential = distance
            .iter()
            .map(|&d| scale * rule.reward * (l0 - level(d)) / start)
            .collect();
        let accepting = dfa.states().map(|q| dfa.is_accepting(q)).collect();
        let dead = dfa
            .states()
            .map(|q| compiled.verdict_of(q) == Verdict::PermanentlyViolated)
            .collect();
        let reachable = dfa.bfs_order();
        Ok(Machine {
            compiled,
            fluent_map,
            table_fluents,
            accepting,
            dead,
            potential,
            reachable,
            rule,
        })
    }
}

/// A DFA for "`f_1`, then later `f_2`, …, then later `f_n`" over `alphabet`: state i waits
/// for fluent i, state n accepts forever. n + 1 states; fails when a name is not a fluent.
///
/// ```
/// use std::sync::Arc;
/// use bolt::{alphabet::Alphabet, bolt::sequence_dfa};
/// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
/// let d = sequence_dfa(&ab, &["a", "b"]).unwrap();
/// assert!(d.accepts(&[vec![true, false], vec![false, false], vec![false, true]]));
/// assert!(!d.accepts(&[vec![false, true], vec![true, false]]));
/// ```
pub fn sequence_dfa(alphabet: &Arc<crate::alphabet::Alphabet>, order: &[&str]) -> Option<Dfa> {
    let mut dfa = Dfa::builder(alphabet.clone(), order.len() + 1, StateId(0));
    for (i, name) in order.iter().enumerate() {
        let g = alphabet.literal(alphabet.fluent(name)?, true);
        dfa.add_edge(StateId(i as u32), g.not(), StateId(i as u32));
        dfa.add_edge(StateId(i as u32), g, StateId(i as u32 + 1));
    }
    let last = StateId(order.len() as u32);
    dfa.add_edge(last, alphabet.tt(), last);
    dfa.set_accepting(last, true);
    dfa.build().ok()
}

/// Built-in bolts for environments whose spec documents cannot be compiled yet: `rgb` is the
/// grid world's "visit red, then green, then blue", reward 1.
pub fn builtin_rules(name: &str) -> Option<Vec<Rule>> {
    match name {
        "rgb" => {
            let ab = Arc::new(crate::alphabet::Alphabet::new(crate::env::gridworld::COLOURS).ok()?);
            let dfa = sequence_dfa(&ab, &crate::env::gridworld::COLOURS)?;
            Some(vec![Rule {
                name: "rgb".into(),
                dfa,
                reward: 1.0,
            }])
        }
        _ => None,
    }
}
