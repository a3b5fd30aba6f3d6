//! Recipes: what `bolt train ENV` does when the user says nothing else — the learner, the
//! bolt's shaping, the budget and the greedy evaluation an environment declares for itself
//! (see [`crate::env::Environment::recipe`]).
//!
//! A recipe is chosen so that its run reaches the goal (a greedy evaluation episode with every
//! DFA accepting) on seed 0 well within a minute on one core, and stops there
//! ([`RunConfig::stop_on_goal`]). `tests/train_defaults.rs` runs every registered environment's
//! recipe. Building one costs nothing; [`Recipe::describe`] is one line for the user.

use super::{Algorithm, Epsilon, LearnerConfig, RunConfig, StepSize};

/// A learner, shaping, budget and evaluation that reach an environment's goal.
///
/// ```
/// use bolt::agent::{Algorithm, Recipe};
/// use bolt::env::{make_env, EnvOptions};
/// let env = make_env("sapientino", &EnvOptions::new()).unwrap();
/// let recipe = env.recipe();
/// assert_eq!(recipe.learner.algorithm, Algorithm::Crm);
/// assert!(recipe.run.stop_on_goal);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Recipe {
    /// The learner and its parameters.
    pub learner: LearnerConfig,
    /// Potential-based shaping of the bolt's rewards.
    pub shaping: bool,
    /// Episode budget, greedy evaluation, stop-on-goal (the seed is the caller's).
    pub run: RunConfig,
    /// Why this learner, in a few words, for the summary line.
    pub reason: &'static str,
}

impl Default for Recipe {
    /// The paper's learner (n-step SARSA, γ = 0.999, ε = 0.2, n = 100, α = 1/N) with shaping,
    /// 1,000 episodes, a greedy evaluation every 100, stopping at the goal.
    fn default() -> Self {
        Recipe {
            learner: LearnerConfig::default(),
            shaping: true,
            run: RunConfig {
                stop_on_goal: true,
                ..RunConfig::default()
            },
            reason: "the paper's learner",
        }
    }
}

impl Recipe {
    /// Counterfactual Q-learning (CRM) with shaping, `episodes` episodes, a greedy evaluation
    /// every `eval_every`: the fastest learner wherever the bolt's DFA-state combinations are
    /// few enough to replay.
    pub fn crm(episodes: u64, eval_every: u64) -> Self {
        Recipe {
            learner: LearnerConfig::with_algorithm(Algorithm::Crm),
            shaping: true,
            run: RunConfig {
                episodes,
                eval_every,
                stop_on_goal: true,
                ..RunConfig::default()
            },
            reason: "counterfactual replay over the few DFA-state combinations",
        }
    }

    /// One line stating every choice, e.g. `crm (gamma 0.999, epsilon 0.2, alpha 1/N), shaping
    /// on; up to 20000 episodes, greedy evaluation every 20, stop at the goal`.
    ///
    /// ```
    /// let line = bolt::agent::Recipe::default().describe();
    /// assert!(line.starts_with("nsarsa (gamma 0.999, epsilon 0.2, alpha 1/N, n 100)"));
    /// ```
    pub fn describe(&self) -> String {
        let l = &self.learner;
        let algo = l.algorithm.name();
        let epsilon = match l.epsilon {
            Epsilon::Constant(e) => format!("{e}"),
            Epsilon::Linear {
                start,
                end,
                episodes,
            } => format!("{start} to {end} over {episodes} episodes"),
            Epsilon::PerState {
                start,
                end,
                half_visits,
            } => format!("{start} to {end} per state, halfway at {half_visits} updates"),
        };
        let alpha = match l.step_size {
            StepSize::Constant(a) => format!("{a}"),
            StepSize::InverseVisits => "1/N".into(),
        };
        let n = if matches!(l.algorithm, Algorithm::NStepSarsa | Algorithm::NStepQ) {
            format!(", n {}", l.n)
        } else {
            String::new()
        };
        let q_init = if l.q_init == 0.0 {
            String::new()
        } else {
            format!(", initial Q {}", l.q_init)
        };
        let r = &self.run;
        let mut budget = match r.episodes {
            u64::MAX => "no episode limit".to_owned(),
            e => format!("up to {e} episodes"),
        };
        if let Some(s) = r.max_seconds {
            budget.push_str(&format!(", {s} s"));
        }
        let eval = match r.eval_every {
            0 => "no greedy evaluation".to_owned(),
            e => format!("greedy evaluation every {e}"),
        };
        format!(
            "{algo} (gamma {}, epsilon {epsilon}, alpha {alpha}{n}{q_init}), shaping {}; {budget}, \
             {eval}, {}",
            l.gamma,
            if self.shaping { "on" } else { "off" },
            if r.stop_on_goal {
                "stop at the goal"
            } else {
                "no stop at the goal"
            }
        )
    }
}
