//! Why a formula is violated: the [`Explanation`] of [`super::Monitor::explain`] (the state
//! path as [`PathSegment`]s, the fluents tested and decisive on the letter that decided it) and
//! the per-formula [`Recorder`] the monitor keeps while stepping with explanations on.
//!
//! Invariant: a formula's recorded path is contiguous and ends at the current step (or at the
//! step it became permanent), holding at most `path_limit` segments, older ones counted in
//! `elided`. Recording costs O(formulas) per step into buffers allocated up front; explaining
//! allocates the explanation.

use std::collections::VecDeque;
use std::fmt;

use super::{CompiledDfa, Monitor, Verdict};
use crate::alphabet::FluentId;
use crate::automaton::StateId;

/// One run of a state path: the prefixes of lengths `from .. from + repeat` all end in `state`.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct PathSegment {
    /// The state.
    pub state: StateId,
    /// Its name in the DFA, when the DFA names its states.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The first step (prefix length) of the run.
    pub from: u64,
    /// How many consecutive prefixes ended in this state (at least 1).
    pub repeat: u64,
}

/// A fluent and its value in a letter.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct FluentValue {
    /// The fluent's name.
    pub fluent: String,
    /// Its value.
    pub value: bool,
}

/// Why a formula is violated on the prefix read so far.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Explanation {
    /// The verdict explained (one of the two violations).
    pub verdict: Verdict,
    /// Length of the shortest violating prefix: where the DFA entered its rejecting region for
    /// a permanent violation, the whole prefix read for a current one.
    pub violating_prefix: u64,
    /// The state path from the empty prefix to the violating prefix, as runs of one state;
    /// the earliest `elided_segments` runs are left out when the path was longer than the limit.
    pub path: Vec<PathSegment>,
    /// Runs of the path left out at its start.
    pub elided_segments: u64,
    /// The fluents of the last letter of the violating prefix that its transition tested (on
    /// the decision path from the state before), in alphabet order; empty for the empty prefix.
    pub tested: Vec<FluentValue>,
    /// Those of `tested` whose value alone decided the transition: flipping one of them would
    /// have led to another state.
    pub decisive: Vec<FluentValue>,
}

impl Explanation {
    /// The state path as text: `q0 (steps 0–1) → q1 (step 2)`, with state names when the DFA
    /// has them, each run of one state shown once with its steps, elided runs as a leading
    /// `… (N earlier runs) →`.
    pub fn path_to_string(&self) -> String {
        let mut out = String::new();
        if self.elided_segments > 0 {
            out.push_str(&format!("… ({} earlier runs) → ", self.elided_segments));
        }
        for (i, seg) in self.path.iter().enumerate() {
            if i > 0 {
                out.push_str(" → ");
            }
            match &seg.name {
                Some(n) => out.push_str(n),
                None => out.push_str(&format!("q{}", seg.state.0)),
            }
            let last = seg.from + seg.repeat - 1;
            if seg.repeat > 1 {
                out.push_str(&format!(" (steps {}–{last})", seg.from));
            } else {
                out.push_str(&format!(" (step {last})"));
            }
        }
        out
    }

    /// The decisive fluents as text: `a=true, b=false`, or `no single fluent` when no flip of
    /// one tested fluent changes the transition.
    pub fn decisive_to_string(&self) -> String {
        fluents_to_string(&self.decisive, "no single fluent")
    }

    /// The tested fluents as text: `a=true, b=false`, or `no fluent` when the transition
    /// tested none (every letter goes the same way).
    pub fn tested_to_string(&self) -> String {
        fluents_to_string(&self.tested, "no fluent")
    }
}

fn fluents_to_string(fluents: &[FluentValue], none: &str) -> String {
    if fluents.is_empty() {
        return none.to_owned();
    }
    let parts: Vec<String> = fluents
        .iter()
        .map(|fv| format!("{}={}", fv.fluent, fv.value))
        .collect();
    parts.join(", ")
}

impl fmt::Display for Explanation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} after {} letter(s); path: {}",
            self.verdict,
            self.violating_prefix,
            self.path_to_string()
        )?;
        if self.violating_prefix > 0 {
            write!(
                f,
                "; letter {} decided by {}",
                self.violating_prefix,
                self.decisive_to_string()
            )?;
        }
        Ok(())
    }
}

/// The per-formula records behind [`Monitor::explain`], all allocated up front.
#[derive(Clone, Debug)]
pub(super) struct Recorder {
    pub(super) path_limit: usize,
    pub(super) paths: Vec<VecDeque<(StateId, u64)>>,
    pub(super) elided: Vec<u64>,
    pub(super) previous: Vec<StateId>,
    pub(super) last_letter: Vec<bool>,
    /// For a formula that became permanently violated: the tested and the decisive fluents of
    /// the letter that entered the rejecting region.
    pub(super) tested: Vec<Vec<(FluentId, bool)>>,
    pub(super) decisive: Vec<Vec<(FluentId, bool)>>,
}

impl Monitor {
    /// Why formula `i` is violated: `None` when it is satisfied, or when the monitor was built
    /// without [`MonitorConfig::explain`]. Allocates the explanation.
    pub fn explain(&self, i: usize) -> Option<Explanation> {
        let rec = self.recorder.as_ref()?;
        let violating_prefix = self.violating_prefix(i)?;
        let dfa = &self.dfas[i];
        let (tested, decisive) = if violating_prefix == 0 {
            (Vec::new(), Vec::new())
        } else if self.verdicts[i] == Verdict::PermanentlyViolated {
            (rec.tested[i].clone(), rec.decisive[i].clone())
        } else {
            let (mut tested, mut decisive) = (Vec::new(), Vec::new());
            let mut letter = rec.last_letter.clone();
            dfa.step_explained(rec.previous[i], &letter, &mut tested);
            dfa.decisive_fluents(rec.previous[i], &mut letter, &tested, &mut decisive);
            (tested, decisive)
        };
        let named = |fluents: Vec<(FluentId, bool)>| -> Vec<FluentValue> {
            fluents
                .into_iter()
                .map(|(f, value)| FluentValue {
                    fluent: self.alphabet.name(f).to_owned(),
                    value,
                })
                .collect()
        };
        // The path is contiguous and ends at the violating prefix, which fixes where it starts.
        let recorded: u64 = rec.paths[i].iter().map(|&(_, repeat)| repeat).sum();
        let mut from = (violating_prefix + 1).saturating_sub(recorded);
        let path = rec.paths[i]
            .iter()
            .map(|&(state, repeat)| {
                let seg = PathSegment {
                    state,
                    name: dfa.state_name(state).map(str::to_owned),
                    from,
                    repeat,
                };
                from += repeat;
                seg
            })
            .collect();
        Some(Explanation {
            verdict: self.verdicts[i],
            violating_prefix,
            path,
            elided_segments: rec.elided[i],
            tested: named(tested),
            decisive: named(decisive),
        })
    }
}

impl Recorder {
    /// Extend the paths of the formulas that were not yet permanent before step `now`; note the
    /// decisive fluents of those that have just become permanently violated.
    pub(super) fn record(
        &mut self,
        dfas: &[CompiledDfa],
        states: &[StateId],
        permanent_at: &[Option<u64>],
        now: u64,
    ) {
        for i in 0..dfas.len() {
            if permanent_at[i].is_some_and(|p| p < now) {
                continue;
            }
            let s = states[i];
            let path = &mut self.paths[i];
            match path.back_mut() {
                Some((last, repeat)) if *last == s => *repeat += 1,
                _ => {
                    if path.len() == self.path_limit {
                        path.pop_front();
                        self.elided[i] += 1;
                    }
                    path.push_back((s, 1));
                }
            }
            if permanent_at[i] == Some(now) && dfas[i].verdict_of(s) == Verdict::PermanentlyViolated
            {
                let (prev, tested) = (self.previous[i], &mut self.tested[i]);
                dfas[i].step_explained(prev, &self.last_letter, tested);
                dfas[i].decisive_fluents(
                    prev,
                    &mut self.last_letter,
                    tested,
                    &mut self.decisive[i],
                );
            }
        }
    }
}
