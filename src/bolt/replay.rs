//! Counterfactual experiences (CRM): the bolt's last step re-run from every other prepared
//! combination of DFA states, reported in learner states and rewards only ([`Replay`]), so
//! learner code never sees a fluent. Cost: O(combinations × rules) per replayed step, no
//! allocation for up to eight rules.

use super::transition::transition;
use super::{AgentState, Bolt};
use crate::automaton::StateId;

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
    pub(super) bolt: &'b Bolt,
    pub(super) num_observations: u64,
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
