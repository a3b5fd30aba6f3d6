//! Tabular learners: Q-learning, SARSA, n-step SARSA, n-step Q-learning and counterfactual
//! Q-learning (CRM).
//!
//! A [`Learner`] sees learner states ([`AgentState`]), actions and rewards, and for CRM a
//! [`Replay`] of the bolt's last step — never the environment or its fluents. The loop is:
//! [`Learner::act`] picks the first action, then each [`Learner::update`] takes the observed
//! [`Transition`] and returns the next action (ε-greedy at the new state), which SARSA-style
//! learners also bootstrap from.
//!
//! Update rules (Sutton & Barto 2018): Q-learning bootstraps max_a Q(s′, a); SARSA Q(s′, a′)
//! with a′ the action actually taken next; n-step SARSA updates the pair n steps back with
//! G = Σ_{i<n} γ^i r + γ^n Q(s_n, a_n) and, at the episode's end, every pending pair with its
//! truncated return; n-step Q-learning (with the cut of Watkins's Q(λ), Sutton & Barto §12.10) is the
//! same with max_a Q(s_n, a) in place of Q(s_n, a_n), and a non-greedy next action ends every
//! pending return at that state, bootstrapped from its max (what follows belongs to another
//! policy than the greedy one). Terminal steps never bootstrap; truncated ones (step caps) do. (The
//! original code's SARSA bootstraps from a fresh ε-greedy sample instead of the next action,
//! and bootstraps past terminal steps; both are deliberately not reproduced.) CRM applies the
//! Q-learning update to the real transition and to every counterfactual one.
//!
//! Costs per step: O(actions) for ε-greedy and one-step updates, O(n) for the n-step learners
//! (O(n²) at the step that ends an episode or, for n-step Q-learning, that explores),
//! O(combinations × (DFAs + actions)) for CRM.

use std::collections::VecDeque;

use rand::Rng;
use rand_pcg::Pcg64;

use super::{AgentError, Algorithm, Epsilon, LearnerConfig, QTable, StepSize};
use crate::bolt::{AgentState, Replay};
use crate::env::ActionId;

/// One real step as the learner sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// The state acted in.
    pub state: AgentState,
    /// The action taken.
    pub action: ActionId,
    /// Environment reward + bolt reward + shaping.
    pub reward: f64,
    /// The state reached.
    pub next_state: AgentState,
    /// The episode ended in a terminal state (no bootstrap).
    pub terminated: bool,
    /// The episode was cut short (bootstrap, then end).
    pub truncated: bool,
}

/// A tabular learner. Build with [`Learner::new`].
///
/// ```
/// use bolt::agent::{Learner, LearnerConfig, Transition};
/// use bolt::bolt::AgentState;
/// use rand::SeedableRng;
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
/// let mut l = Learner::new(&LearnerConfig::default(), 4, 2).unwrap();
/// let a = l.act(AgentState(0), &mut rng);
/// let t = Transition { state: AgentState(0), action: a, reward: 1.0, next_state: AgentState(1),
///                      terminated: true, truncated: false };
/// l.update(&t, None, &mut rng);
/// assert_eq!(l.table().get(AgentState(0), a), 1.0); // 1/N step with N = 1 on a terminal step
/// ```
#[derive(Clone, Debug)]
pub struct Learner {
    config: LearnerConfig,
    table: QTable,
    epsilon: f64,
    alpha: Option<f64>,
    pending: VecDeque<(AgentState, ActionId, f64)>,
    powers: Vec<f64>,
    updates: u64,
}

impl Learner {
    /// A learner over `states` learner states and `actions` actions, all values `q_init`.
    pub fn new(config: &LearnerConfig, states: u64, actions: usize) -> Result<Self, AgentError> {
        config.check()?;
        if actions == 0 {
            return Err(AgentError::BadConfig(
                "the environment has no actions".into(),
            ));
        }
        let alpha = match config.step_size {
            StepSize::Constant(a) => Some(a),
            StepSize::InverseVisits => None,
        };
        let per_state = matches!(config.epsilon, Epsilon::PerState { .. });
        let table = QTable::new(
            states,
            actions,
            config.q_init,
            alpha.is_none() || per_state,
            config.dense_limit,
        );
        let n = if matches!(config.algorithm, Algorithm::NStepSarsa | Algorithm::NStepQ) {
            config.n
        } else {
            1
        };
        let powers = (0..=n).map(|i| config.gamma.powi(i as i32)).collect();
        let mut l = Learner {
            config: config.clone(),
            table,
            epsilon: 0.0,
            alpha,
            pending: VecDeque::new(),
            powers,
            updates: 0,
        };
        l.begin_episode(0);
        Ok(l)
    }

    /// The configuration.
    pub fn config(&self) -> &LearnerConfig {
        &self.config
    }

    /// The Q-table.
    pub fn table(&self) -> &QTable {
        &self.table
    }

    /// Q-table updates so far, counterfactual ones included.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The exploration rate in force (for [`Epsilon::PerState`], that of an unseen state).
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Start training episode number `episode` (0-based): sets ε from its schedule and drops
    /// any pending n-step pairs of an episode that was abandoned.
    pub fn begin_episode(&mut self, episode: u64) {
        self.epsilon = match self.config.epsilon {
            Epsilon::Constant(e) => e,
            Epsilon::Linear {
                start,
                end,
                episodes,
            } => {
                let t = if episodes == 0 {
                    1.0
                } else {
                    (episode as f64 / episodes as f64).min(1.0)
                };
                start + (end - start) * t
            }
            Epsilon::PerState { start, .. } => start,
        };
        self.pending.clear();
    }

    /// The exploration rate at state `s`: [`Learner::epsilon`] except for
    /// [`Epsilon::PerState`], whose rate falls with the updates of `s`.
    ///
    /// ```
    /// use bolt::agent::{Epsilon, Learner, LearnerConfig, Transition};
    /// use bolt::bolt::AgentState;
    /// use bolt::env::ActionId;
    /// use rand::SeedableRng;
    /// let epsilon = Epsilon::PerState { start: 0.2, end: 0.0, half_visits: 1 };
    /// let config = LearnerConfig { epsilon, ..LearnerConfig::default() };
    /// let mut l = Learner::new(&config, 2, 3).unwrap();
    /// assert_eq!(l.epsilon_at(AgentState(0)), 0.2);
    /// let t = Transition { state: AgentState(0), action: ActionId(1), reward: 0.0,
    ///                      next_state: AgentState(1), terminated: true, truncated: false };
    /// l.update(&t, None, &mut rand_pcg::Pcg64::seed_from_u64(0));
    /// assert_eq!(l.epsilon_at(AgentState(0)), 0.1); // one update: halfway to `end`
    /// assert_eq!(l.epsilon_at(AgentState(1)), 0.2);
    /// ```
    pub fn epsilon_at(&self, s: AgentState) -> f64 {
        match self.config.epsilon {
            Epsilon::PerState {
                start,
                end,
                half_visits,
            } => {
                let h = half_visits as f64;
                end + (start - end) * h / (h + self.table.visits(s) as f64)
            }
            _ => self.epsilon,
        }
    }

    /// An ε-greedy action at `s` (ties among the best actions broken uniformly at random).
    pub fn act(&self, s: AgentState, rng: &mut Pcg64) -> ActionId {
        let k = self.table.num_actions();
        if rng.random::<f64>() < self.epsilon_at(s) {
            return ActionId(rng.random_range(0..k as u32));
        }
        let Some(row) = self.table.row(s) else {
            return ActionId(rng.random_range(0..k as u32));
        };
        let mut best = f32::NEG_INFINITY;
        let mut chosen = 0;
        let mut ties = 0u32;
        for (i, &v) in row.iter().enumerate() {
            if v > best {
                best = v;
                chosen = i;
                ties = 1;
            } else if v == best {
                ties += 1;
                if rng.random_range(0..ties) == 0 {
                    chosen = i;
                }
            }
        }
        ActionId(chosen as u32)
    }

    /// The greedy action at `s` (lowest-numbered among the best), for evaluation.
    pub fn greedy(&self, s: AgentState) -> ActionId {
        self.table.greedy(s)
    }

    /// Learn from one real step and return the next action (ε-greedy at `t.next_state`;
    /// meaningless once the episode ended). `replay` is used by CRM only.
    pub fn update(
        &mut self,
        t: &Transition,
        replay: Option<&Replay<'_>>,
        rng: &mut Pcg64,
    ) -> ActionId {
        let gamma = self.config.gamma;
        match self.config.algorithm {
            Algorithm::QLearning | Algorithm::Crm => {
                let boot = if t.terminated {
                    0.0
                } else {
                    gamma * self.table.max(t.next_state)
                };
                self.table
                    .update(t.state, t.action, t.reward + boot, self.alpha);
                self.updates += 1;
                if self.config.algorithm == Algorithm::Crm
                    && let Some(r) = replay
                {
                    let (table, alpha, updates) = (&mut self.table, self.alpha, &mut self.updates);
                    r.for_each(t.state, t.next_state, |cf| {
                        let boot = if cf.terminated {
                            0.0
                        } else {
                            gamma * table.max(cf.next_state)
                        };
                        table.update(cf.state, t.action, cf.reward + boot, alpha);
                        *updates += 1;
                    });
                }
                self.act(t.next_state, rng)
            }
            Algorithm::Sarsa => {
                let next = self.act(t.next_state, rng);
                let boot = if t.terminated {
                    0.0
                } else {
                    gamma * self.table.get(t.next_state, next)
                };
                self.table
                    .update(t.state, t.action, t.reward + boot, self.alpha);
                self.updates += 1;
                next
            }
            Algorithm::NStepSarsa | Algorithm::NStepQ => {
                let next = self.act(t.next_state, rng);
                self.pending.push_back((t.state, t.action, t.reward));
                let ended = t.terminated || t.truncated;
                let watkins = self.config.algorithm == Algorithm::NStepQ;
                let boot = if t.terminated {
                    0.0
                } else if watkins {
                    self.table.max(t.next_state)
                } else {
                    self.table.get(t.next_state, next)
                };
                // Watkins: rewards after an exploratory action belong to another policy than
                // the greedy one, so every pending return ends here, bootstrapped from the max.
                let explores = watkins && !ended && self.table.get(t.next_state, next) < boot;
                if ended || explores {
                    while !self.pending.is_empty() {
                        self.update_oldest(boot);
                    }
                } else if self.pending.len() >= self.config.n {
                    self.update_oldest(boot);
                }
                next
            }
        }
    }

    /// Update the oldest pending pair with the return of every pending reward, then
    /// γ^len · `boot` (Q of the newest state-action, or 0 past a terminal step).
    fn update_oldest(&mut self, boot: f64) {
        let mut g = 0.0;
        for (i, &(_, _, r)) in self.pending.iter().enumerate() {
            g += self.powers[i] * r;
        }
        g += self.powers[self.pending.len()] * boot;
        if let Some((s, a, _)) = self.pending.pop_front() {
            self.table.update(s, a, g, self.alpha);
            self.updates += 1;
        }
    }
}
