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

mod builtin;
mod config;
mod machine;
mod replay;
mod spec;
mod transition;

pub use builtin::{builtin_rules, sequence_dfa};
pub use config::{BoltConfig, BoltError, RewardMode, Rule};
pub use machine::Experience;
pub use replay::{Counterfactual, Replay};
pub use spec::rules_from_spec;

use crate::automaton::StateId;
use crate::env::{Environment, FluentView, Observation, StepResult};
use machine::Machine;
use transition::transition;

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
