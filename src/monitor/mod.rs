//! Runtime monitoring: step several DFAs on a stream of letters and report RV-LTL verdicts.
//!
//! A [`Monitor`] holds one [`CompiledDfa`] per formula (all over one alphabet), the current
//! state of each, its [`Verdict`] and the step at which the verdict became permanent. Steps are
//! counted in letters read: "step k" is the prefix of length k, so step 0 is the empty prefix and
//! the letter that produced step k is the k-th letter (1-based).
//!
//! Costs: [`Monitor::step`] does one table lookup per group of small formulas (see
//! [`MonitorConfig::group_max_entries`]) and one compiled step per other formula (see
//! [`compiled`]); formulas whose state is a sink are not stepped at all. It allocates nothing.
//! With explanations on ([`MonitorConfig::explain`], see `explanation.rs`) it also copies the
//! letter and keeps, per formula, a ring buffer of the last [`MonitorConfig::path_limit`] segments of the state
//! path; all buffers are allocated up front, so stepping still allocates nothing.
//!
//! Verdict classes are per state (accepting sink → permanently satisfied, rejecting region →
//! permanently violated, else by acceptance), so they are exact for any DFA, minimal or not.

pub mod compiled;
mod config;
mod explanation;
mod grouped;
mod verdict;

use std::collections::VecDeque;
use std::sync::Arc;

use crate::alphabet::Alphabet;
use crate::automaton::{Dfa, StateId};

use grouped::{Limits, Plan};

pub use compiled::{CompileConfig, CompileError, CompiledDfa};
pub use config::{MonitorConfig, MonitorError};
pub use explanation::{Explanation, FluentValue, PathSegment};
pub use verdict::Verdict;

use explanation::Recorder;

/// A runtime monitor of several formulas over one alphabet.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::monitor::{Monitor, MonitorConfig, Verdict};
/// // G !a over fluents a, b: q0 (accepting) until an a, then the rejecting sink q1.
/// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
/// let a = ab.literal(ab.fluent("a").unwrap(), true);
/// let mut dfa = Dfa::builder(ab.clone(), 2, StateId(0));
/// dfa.add_edge(StateId(0), a.not(), StateId(0));
/// dfa.add_edge(StateId(0), a, StateId(1));
/// dfa.add_edge(StateId(1), ab.tt(), StateId(1));
/// dfa.set_accepting(StateId(0), true);
/// let dfa = dfa.build().unwrap();
/// let mut m = Monitor::new([&dfa], &MonitorConfig::default().explain(true)).unwrap();
/// m.step(&[false, true]);
/// assert_eq!(m.verdicts(), &[Verdict::CurrentlySatisfied]);
/// m.step(&[true, false]);
/// m.step(&[false, false]);
/// assert_eq!(m.verdicts(), &[Verdict::PermanentlyViolated]);
/// assert_eq!(m.permanent_at(), &[Some(2)]);
/// let why = m.explain(0).unwrap();
/// assert_eq!(why.violating_prefix, 2);
/// assert_eq!(why.to_string(), "permanently violated after 2 letter(s); path: q0 (steps 0–1) → q1 (step 2); letter 2 decided by a=true");
/// ```
#[derive(Clone, Debug)]
pub struct Monitor {
    alphabet: Arc<Alphabet>,
    dfas: Vec<CompiledDfa>,
    states: Vec<StateId>,
    verdicts: Vec<Verdict>,
    permanent_at: Vec<Option<u64>>,
    steps: u64,
    recorder: Option<Recorder>,
    plan: Plan,
}

impl Monitor {
    /// A monitor of these DFAs (one per formula, in this order), all over the same alphabet,
    /// positioned on the empty prefix.
    pub fn new<'a>(
        dfas: impl IntoIterator<Item = &'a Dfa>,
        config: &MonitorConfig,
    ) -> Result<Monitor, MonitorError> {
        let mut compiled = Vec::new();
        let mut alphabet: Option<Arc<Alphabet>> = None;
        for (index, dfa) in dfas.into_iter().enumerate() {
            match &alphabet {
                None => alphabet = Some(dfa.alphabet().clone()),
                Some(ab) if !ab.same_as(dfa.alphabet()) => {
                    return Err(MonitorError::AlphabetMismatch { index });
                }
                Some(_) => {}
            }
            compiled.push(
                CompiledDfa::new(dfa, &config.compile)
                    .map_err(|source| MonitorError::Compile { index, source })?,
            );
        }
        let alphabet = alphabet.ok_or(MonitorError::NoFormulas)?;
        let k = compiled.len();
        let recorder = config.explain.then(|| Recorder {
            path_limit: config.path_limit,
            paths: (0..k)
                .map(|_| VecDeque::with_capacity(config.path_limit))
                .collect(),
            elided: vec![0; k],
            previous: compiled.iter().map(CompiledDfa::initial).collect(),
            last_letter: vec![false; alphabet.len()],
            tested: compiled
                .iter()
                .map(|c| Vec::with_capacity(c.support().len()))
                .collect(),
            decisive: compiled
                .iter()
                .map(|c| Vec::with_capacity(c.support().len()))
                .collect(),
        });
        let limits = Limits {
            max_fluents: config.compile.table_fluent_limit(),
            max_entries: config.group_max_entries,
        };
        let plan = Plan::new(&compiled, alphabet.len(), &limits);
        let mut m = Monitor {
            plan,
            alphabet,
            states: vec![StateId(0); k],
            verdicts: vec![Verdict::CurrentlyViolated; k],
            permanent_at: vec![None; k],
            dfas: compiled,
            steps: 0,
            recorder,
        };
        m.reset();
        Ok(m)
    }

    /// Go back to the empty prefix (every DFA in its initial state). Allocates nothing.
    pub fn reset(&mut self) {
        self.steps = 0;
        for (i, dfa) in self.dfas.iter().enumerate() {
            let s = dfa.initial();
            self.states[i] = s;
            self.verdicts[i] = dfa.verdict_of(s);
            self.permanent_at[i] = self.verdicts[i].is_permanent().then_some(0);
        }
        self.plan.reset(&self.dfas);
        if let Some(rec) = &mut self.recorder {
            for (i, dfa) in self.dfas.iter().enumerate() {
                rec.paths[i].clear();
                rec.paths[i].push_back((dfa.initial(), 1));
                rec.elided[i] = 0;
                rec.previous[i] = dfa.initial();
                rec.tested[i].clear();
                rec.decisive[i].clear();
            }
            rec.last_letter.fill(false);
        }
    }

    /// Read one letter (one bool per fluent in alphabet order; missing fluents are false, extra
    /// values ignored). Allocates nothing.
    #[inline]
    pub fn step(&mut self, letter: &[bool]) {
        self.steps += 1;
        let now = self.steps;
        if let Some(rec) = &mut self.recorder {
            rec.previous.copy_from_slice(&self.states);
            let n = rec.last_letter.len().min(letter.len());
            rec.last_letter[..n].copy_from_slice(&letter[..n]);
            rec.last_letter[n..].fill(false);
        }
        self.plan.step(
            letter,
            &self.dfas,
            &mut self.states,
            &mut self.verdicts,
            &mut self.permanent_at,
            now,
        );
        if let Some(rec) = &mut self.recorder {
            rec.record(&self.dfas, &self.states, &self.permanent_at, now);
        }
    }

    /// Reset, then read every letter of `word`; returns the verdicts at its end.
    pub fn run<L: AsRef<[bool]>>(&mut self, word: &[L]) -> &[Verdict] {
        self.reset();
        for letter in word {
            self.step(letter.as_ref());
        }
        &self.verdicts
    }

    /// The verdict of every formula on the prefix read so far.
    pub fn verdicts(&self) -> &[Verdict] {
        &self.verdicts
    }

    /// The current DFA state of every formula.
    pub fn states(&self) -> &[StateId] {
        &self.states
    }

    /// For every formula, the step (prefix length) at which its verdict became permanent, if it
    /// has.
    pub fn permanent_at(&self) -> &[Option<u64>] {
        &self.permanent_at
    }

    /// The number of letters read since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Number of formulas.
    pub fn len(&self) -> usize {
        self.dfas.len()
    }

    /// Always false: a monitor has at least one formula.
    pub fn is_empty(&self) -> bool {
        self.dfas.is_empty()
    }

    /// How many product tables step groups of formulas together (each formula not in a group is
    /// stepped by its own compiled DFA); 0 when [`MonitorConfig::group_max_entries`] is 0.
    pub fn num_groups(&self) -> usize {
        self.plan.num_groups()
    }

    /// The compiled DFA of formula `i`.
    pub fn dfa(&self, i: usize) -> &CompiledDfa {
        &self.dfas[i]
    }

    /// The shared alphabet.
    pub fn alphabet(&self) -> &Arc<Alphabet> {
        &self.alphabet
    }

    /// The length of the shortest violating prefix of formula `i`: the step at which it became
    /// permanently violated, or the whole prefix when it is currently violated; `None` when the
    /// formula is satisfied.
    pub fn violating_prefix(&self, i: usize) -> Option<u64> {
        match self.verdicts[i] {
            Verdict::PermanentlyViolated => self.permanent_at[i],
            Verdict::CurrentlyViolated => Some(self.steps),
            Verdict::PermanentlySatisfied | Verdict::CurrentlySatisfied => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alphabet::FluentId;

    /// `F a` over {a, b}: q0 waits (rejecting), q1 the accepting sink.
    fn eventually_a() -> Dfa {
        let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
        let a = ab.literal(FluentId(0), true);
        let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
        d.add_edge(StateId(0), a.not(), StateId(0));
        d.add_edge(StateId(0), a, StateId(1));
        d.add_edge(StateId(1), ab.tt(), StateId(1));
        d.set_accepting(StateId(1), true);
        d.build().unwrap()
    }

    #[test]
    fn currently_violated_explanation_names_the_last_letter() {
        let d = eventually_a();
        let mut m = Monitor::new([&d], &MonitorConfig::default().explain(true)).unwrap();
        m.run(&[[false, true], [false, false], [false, true]]);
        // No a yet: currently violated, the whole 3-letter prefix violates, and the last letter's
        // transition from q0 only looked at a.
        assert_eq!(m.verdicts(), &[Verdict::CurrentlyViolated]);
        let why = m.explain(0).unwrap();
        assert_eq!(why.violating_prefix, 3);
        assert_eq!(
            why.tested, why.decisive,
            "from q0 only a is tested, and flipping it moves"
        );
        assert_eq!(
            why.path,
            vec![PathSegment {
                state: StateId(0),
                name: None,
                from: 0,
                repeat: 4
            }]
        );
        assert_eq!(
            why.decisive,
            vec![FluentValue {
                fluent: "a".into(),
                value: false
            }]
        );
        m.step(&[true, true]);
        assert_eq!(m.verdicts(), &[Verdict::PermanentlySatisfied]);
        assert_eq!(m.permanent_at(), &[Some(4)]);
        assert_eq!(m.explain(0), None);
    }

    #[test]
    fn empty_prefix_explanation_has_no_letter() {
        let d = eventually_a();
        let m = Monitor::new([&d], &MonitorConfig::default().explain(true)).unwrap();
        let why = m.explain(0).unwrap();
        assert_eq!(
            (why.violating_prefix, why.decisive.len(), why.path.len()),
            (0, 0, 1)
        );
        assert_eq!(
            why.to_string(),
            "currently violated after 0 letter(s); path: q0 (step 0)"
        );
    }

    #[test]
    fn path_ring_buffer_keeps_the_latest_segments() {
        // Alternate between q0 and q1 of a two-state toggle on a: 6 letters, 7 segments of one
        // position each; with room for 3, the first 4 are elided.
        let ab = Arc::new(Alphabet::new(["a"]).unwrap());
        let a = ab.literal(FluentId(0), true);
        let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
        d.add_edge(StateId(0), a.clone(), StateId(1));
        d.add_edge(StateId(0), a.not(), StateId(0));
        d.add_edge(StateId(1), a.clone(), StateId(0));
        d.add_edge(StateId(1), a.not(), StateId(1));
        d.set_accepting(StateId(1), true);
        let d = d.build().unwrap();
        let mut m =
            Monitor::new([&d], &MonitorConfig::default().explain(true).path_limit(3)).unwrap();
        m.run(&[[true]; 6]);
        let why = m.explain(0).unwrap();
        assert_eq!(why.elided_segments, 4);
        let states: Vec<u32> = why.path.iter().map(|p| p.state.0).collect();
        assert_eq!(states, vec![0, 1, 0]);
        let froms: Vec<u64> = why.path.iter().map(|p| p.from).collect();
        assert_eq!(froms, vec![4, 5, 6]);
        assert_eq!(
            why.path_to_string(),
            "… (4 earlier runs) → q0 (step 4) → q1 (step 5) → q0 (step 6)"
        );
    }

    #[test]
    fn mismatched_alphabets_and_no_formulas_are_errors() {
        let d = eventually_a();
        let ba = Arc::new(Alphabet::new(["b", "a"]).unwrap());
        let mut other = Dfa::builder(ba.clone(), 1, StateId(0));
        other.add_edge(StateId(0), ba.tt(), StateId(0));
        let other = other.build().unwrap();
        assert_eq!(
            Monitor::new([&d, &other], &MonitorConfig::default()).unwrap_err(),
            MonitorError::AlphabetMismatch { index: 1 }
        );
        assert_eq!(
            Monitor::new([], &MonitorConfig::default()).unwrap_err(),
            MonitorError::NoFormulas
        );
    }
}
