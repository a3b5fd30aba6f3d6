//! The fluent universe of a reader and the one valuation buffer every step is written into.
//!
//! Invariants: `values.len() == stamps.len() ==` the number of known fluents; a fluent is set
//! at most once per step, which `stamps` checks in O(1) without clearing a set per step
//! (a step is one `epoch`; the stamps are cleared only when the epoch counter wraps).
//! Costs per step: one `fill` of the buffer, one hash lookup per mentioned name.

use rustc_hash::FxHashMap;

use super::UnknownFluents;
use super::error::TraceErrorKind;

/// Where a name of the trace goes.
pub(crate) enum Slot {
    /// The known fluent with this index.
    Known(usize),
    /// An unknown fluent, ignored by policy.
    Ignored,
}

/// The known fluents, the policy for the others, and the current step's valuation.
pub(crate) struct Valuation {
    index: FxHashMap<Box<str>, usize>,
    unknown: UnknownFluents,
    values: Vec<bool>,
    stamps: Vec<u32>,
    epoch: u32,
}

impl Valuation {
    /// A valuation over `fluents`, numbered in order. A name listed twice keeps its first index
    /// (the spec layer never lists a name twice; this keeps `new` total).
    pub(crate) fn new<S: AsRef<str>>(fluents: &[S], unknown: UnknownFluents) -> Self {
        let mut index = FxHashMap::default();
        for (i, name) in fluents.iter().enumerate() {
            index.entry(name.as_ref().into()).or_insert(i);
        }
        Valuation {
            index,
            unknown,
            values: vec![false; fluents.len()],
            stamps: vec![0; fluents.len()],
            epoch: 0,
        }
    }

    /// Start a new step: every fluent false, none set yet.
    pub(crate) fn begin(&mut self) {
        self.values.fill(false);
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamps.fill(0);
            self.epoch = 1;
        }
    }

    /// Where `name` goes, or why it may not appear.
    pub(crate) fn slot(&self, name: &str) -> Result<Slot, TraceErrorKind> {
        match self.index.get(name) {
            Some(&i) => Ok(Slot::Known(i)),
            None => match self.unknown {
                UnknownFluents::Ignore => Ok(Slot::Ignored),
                UnknownFluents::Error => Err(TraceErrorKind::UnknownFluent(name.to_owned())),
            },
        }
    }

    /// Set fluent `i` (whose name is `name`, for the error) in this step, once.
    pub(crate) fn set(&mut self, i: usize, name: &str, value: bool) -> Result<(), TraceErrorKind> {
        if self.stamps[i] == self.epoch {
            return Err(TraceErrorKind::DuplicateFluent(name.to_owned()));
        }
        self.stamps[i] = self.epoch;
        self.values[i] = value;
        Ok(())
    }

    /// Set fluent `i` without the duplicate check (CSV columns are unique by construction).
    pub(crate) fn set_unchecked(&mut self, i: usize, value: bool) {
        self.values[i] = value;
    }

    /// The current step.
    pub(crate) fn values(&self) -> &[bool] {
        &self.values
    }
}
