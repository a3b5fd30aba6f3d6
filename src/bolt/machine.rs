//! One rule of a bolt in stepping form ([`Machine`]) and the letters one step read
//! ([`Experience`]).
//!
//! A machine holds the rule's DFA compiled for the monitor ([`CompiledDfa`]: a dense table when
//! its diagram tests few fluents, a diagram walk otherwise), the map from its fluents to the
//! environment's sensors, and per-state tables (accepting, cannot reach acceptance, potential)
//! so that a step reads arrays only. Invariant: every table has one entry per DFA state.
//! Building costs one compilation and one breadth-first distance computation per rule;
//! stepping allocates nothing.

use super::{BoltError, Rule};
use crate::automaton::StateId;
use crate::monitor::{CompileConfig, CompiledDfa, Verdict};

/// The letters one step read, kept so that [`Replay`] can re-run them from other DFA states.
/// Its contents are private: learner code can hand it on but not look inside.
#[derive(Clone, Debug, Default)]
pub struct Experience {
    pub(super) sensed: Vec<bool>,
    pub(super) codes: Vec<u32>,
    pub(super) letters: Vec<Vec<bool>>,
    pub(super) env_reward: f64,
    pub(super) env_terminated: bool,
    pub(super) env_truncated: bool,
    pub(super) step: u64,
}

/// One rule in stepping form, with the per-state tables the bolt reads on every step.
pub(super) struct Machine {
    pub(super) rule: Rule,
    pub(super) compiled: CompiledDfa,
    /// The sensor index of each fluent of the DFA's alphabet.
    pub(super) fluent_map: Vec<usize>,
    /// With a table: the sensor index of each bit of the table index.
    pub(super) table_fluents: Option<Vec<usize>>,
    pub(super) accepting: Vec<bool>,
    pub(super) dead: Vec<bool>,
    pub(super) potential: Vec<f64>,
    pub(super) reachable: Vec<StateId>,
}

impl Machine {
    #[inline]
    pub(super) fn next(&self, q: StateId, i: usize, exp: &Experience) -> StateId {
        match self.table_fluents {
            Some(_) => self.compiled.step_table(q, exp.codes[i] as usize).0,
            None => self.compiled.step(q, &exp.letters[i]),
        }
    }
}

impl Machine {
    /// Compile `rule` for an environment sensing `fluents`, its potential scaled by `scale`.
    pub(super) fn compile(rule: Rule, fluents: &[String], scale: f64) -> Result<Self, BoltError> {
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
