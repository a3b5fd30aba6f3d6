//! Greedy policies saved as JSON (`policy.json`), with everything needed to replay them.
//!
//! A [`Policy`] holds the greedy action of every learner state the training wrote (states
//! never updated are absent and replay as action 0), the sizes needed to decode states, and a
//! [`PolicyMeta`]: environment name and options, where the bolt came from, and the bolt,
//! learner and run configurations (the seed among them). Loading checks the format version.

use std::collections::BTreeMap;
use std::path::Path;

use rustc_hash::FxHashMap;

use super::{AgentError, Learner, LearnerConfig, RunConfig};
use crate::bolt::{AgentState, BoltConfig};
use crate::env::ActionId;

/// The `format` field of files this version writes.
pub const FORMAT: &str = "bolt-policy-1";

/// Where a run's bolt came from: a spec document, kept whole so a replay needs no other file.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoltSource {
    /// The file it was read from (or `<env default>`).
    pub path: String,
    /// Its full text.
    pub text: String,
    /// The `-D name=value` overrides of its parameters.
    pub overrides: Vec<(String, i64)>,
}

/// How a policy was made.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PolicyMeta {
    /// The environment's registry name.
    pub env: String,
    /// Its options.
    pub env_options: BTreeMap<String, String>,
    /// The bolt's origin.
    pub bolt_source: BoltSource,
    /// The bolt's configuration.
    pub bolt: BoltConfig,
    /// The learner's configuration.
    pub learner: LearnerConfig,
    /// The run's configuration (with the seed).
    pub run: RunConfig,
    /// The rule names and their DFA sizes.
    pub rules: Vec<(String, usize)>,
    /// Training episodes and environment steps actually run.
    pub trained: (u64, u64),
}

/// A greedy policy over learner states.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Policy {
    /// Always [`FORMAT`].
    pub format: String,
    /// Provenance.
    pub meta: PolicyMeta,
    /// Observations of the environment (the first radix of a learner state).
    pub num_observations: u64,
    /// Actions of the environment.
    pub num_actions: usize,
    /// (learner state, greedy action) for every state the training wrote, increasing.
    pub actions: Vec<(u64, u32)>,
    #[serde(skip)]
    lookup: FxHashMap<u64, u32>,
}

impl Policy {
    /// The greedy policy of a trained learner.
    pub fn from_learner(learner: &Learner, meta: PolicyMeta, num_observations: u64) -> Self {
        let actions: Vec<(u64, u32)> = learner
            .table()
            .greedy_actions()
            .into_iter()
            .map(|(s, a)| (s.0, a.0))
            .collect();
        let lookup = actions.iter().copied().collect();
        Policy {
            format: FORMAT.into(),
            meta,
            num_observations,
            num_actions: learner.table().num_actions(),
            actions,
            lookup,
        }
    }

    /// The action at `s`, or `None` when training never wrote that state.
    pub fn action(&self, s: AgentState) -> Option<ActionId> {
        self.lookup.get(&s.0).map(|&a| ActionId(a))
    }

    /// Write as pretty JSON.
    pub fn save(&self, path: &Path) -> Result<(), AgentError> {
        let name = path.display().to_string();
        let text = serde_json::to_string_pretty(self).map_err(|source| AgentError::Json {
            path: name.clone(),
            source,
        })?;
        std::fs::write(path, text).map_err(|source| AgentError::Io { path: name, source })
    }

    /// Read a policy written by [`Policy::save`].
    pub fn load(path: &Path) -> Result<Self, AgentError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| AgentError::Io {
            path: name.clone(),
            source,
        })?;
        let mut p: Policy = serde_json::from_str(&text).map_err(|source| AgentError::Json {
            path: name.clone(),
            source,
        })?;
        if p.format != FORMAT {
            return Err(AgentError::BadConfig(format!(
                "{name}: format `{}` is not `{FORMAT}`",
                p.format
            )));
        }
        if let Some(&(s, a)) = p
            .actions
            .iter()
            .find(|&&(_, a)| a as usize >= p.num_actions)
        {
            return Err(AgentError::BadConfig(format!(
                "{name}: state {s} has action {a} of {} actions",
                p.num_actions
            )));
        }
        p.lookup = p.actions.iter().copied().collect();
        Ok(p)
    }
}
