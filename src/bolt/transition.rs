//! The bolt's semantics of one step, shared by the real step and counterfactual replay: from
//! the DFA states before and the letters read, the states after, the reward ([`RewardMode`]),
//! the shaping term γΦ(q′) − Φ(q) (Φ taken as 0 at terminal steps) and whether the episode
//! terminates or is truncated. Cost: O(rules), no allocation.

use super::machine::{Experience, Machine};
use super::{BoltConfig, BoltStep, RewardMode};
use crate::automaton::StateId;

/// One step of every machine from `from` on the letters of `exp`, writing the targets to `to`:
/// the rewards, shaping and endings of the module documentation of [`super`].
pub(super) fn transition(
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
