//! `bolt.Dfa`: a minimal complete DFA with BDD-labelled transitions, as the engine returns it.
//!
//! This is the one module of the binding that calls the Rust `Dfa` and `export` APIs (queries,
//! stepping, exports, JSON); the other modules only pass `Dfa` values along and ask this one.
//! Stepping follows the DFA's shared transition diagram (one node per tested fluent), exports
//! cost the size of the DFA plus its guards' cubes, `equivalent` explores the product lazily
//! and stops at the first disagreement.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFrozenSet};

use bolt::automaton::{Dfa, StateId};
use bolt::export;
use bolt::product;

use crate::errors::AutomatonError;
use crate::letters::Fluents;

/// A minimal, complete DFA over named fluents. States are numbered `0 .. num_states`
/// breadth-first from the initial state; a trace is accepted when the state it leads to is
/// accepting.
#[pyclass(module = "bolt", name = "Dfa", frozen)]
pub struct PyDfa {
    pub dfa: Dfa,
    fluents: Fluents,
    seconds: f64,
}

/// Wrap a translated DFA; `seconds` is what its translation took (0 for one read from JSON).
pub fn wrap(dfa: Dfa, seconds: f64) -> PyDfa {
    let fluents = Fluents::new(fluent_names(&dfa), false);
    PyDfa {
        dfa,
        fluents,
        seconds,
    }
}

/// The fluents of a DFA, in alphabet order.
pub fn fluent_names(dfa: &Dfa) -> Vec<String> {
    dfa.alphabet().names().to_vec()
}

/// Number of states of each DFA.
pub fn num_states(dfa: &Dfa) -> usize {
    dfa.num_states()
}

/// For every state: whether no accepting state can be reached from it any more.
pub fn rejecting_region(dfa: &Dfa) -> Vec<bool> {
    let d = dfa.distances_to_acceptance();
    dfa.states().map(|s| d.of(s).is_none()).collect()
}

impl PyDfa {
    fn state(&self, state: usize) -> PyResult<StateId> {
        if state < self.dfa.num_states() {
            Ok(StateId(state as u32))
        } else {
            Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "state {state} does not exist (the DFA has {} states)",
                self.dfa.num_states()
            )))
        }
    }

    fn word<'py>(
        &self,
        py: Python<'py>,
        word: &[Vec<bool>],
    ) -> PyResult<Vec<Bound<'py, PyFrozenSet>>> {
        word.iter().map(|l| self.fluents.to_py(py, l)).collect()
    }
}

#[pymethods]
impl PyDfa {
    /// Number of states, the rejecting sink included.
    #[getter]
    fn num_states(&self) -> usize {
        self.dfa.num_states()
    }

    /// The initial state (the state of the empty trace).
    #[getter]
    fn initial(&self) -> u32 {
        self.dfa.initial().0
    }

    /// The accepting states, in increasing order.
    #[getter]
    fn accepting(&self) -> Vec<u32> {
        self.dfa
            .states()
            .filter(|&s| self.dfa.is_accepting(s))
            .map(|s| s.0)
            .collect()
    }

    /// The fluents, in the order of the BDD variables.
    #[getter]
    fn fluents(&self) -> Vec<String> {
        self.fluents.names().to_vec()
    }

    /// Is `state` accepting?
    fn is_accepting(&self, state: usize) -> PyResult<bool> {
        Ok(self.dfa.is_accepting(self.state(state)?))
    }

    /// The successor of `state` on `letter` (a set of true fluent names, a dict, or booleans
    /// in fluent order).
    fn step(&self, state: usize, letter: &Bound<'_, PyAny>) -> PyResult<u32> {
        let s = self.state(state)?;
        let mut buf = vec![false; self.fluents.len()];
        self.fluents.read(letter, &mut buf)?;
        Ok(self.dfa.step(s, &buf).0)
    }

    /// The state reached from the initial state on `trace` (a sequence of letters or a 2-D
    /// NumPy bool array, steps × fluents).
    fn run(&self, trace: &Bound<'_, PyAny>) -> PyResult<u32> {
        let word = self.fluents.read_trace(trace)?;
        Ok(self.dfa.run(&word).0)
    }

    /// Is `trace` in the language?
    fn accepts(&self, trace: &Bound<'_, PyAny>) -> PyResult<bool> {
        let word = self.fluents.read_trace(trace)?;
        Ok(self.dfa.accepts(&word))
    }

    /// True when the DFA accepts no trace at all.
    fn is_empty(&self) -> bool {
        self.dfa.is_empty()
    }

    /// A shortest accepted trace (one frozenset of true fluents per letter), or None when the
    /// language is empty.
    fn witness<'py>(&self, py: Python<'py>) -> PyResult<Option<Vec<Bound<'py, PyFrozenSet>>>> {
        self.dfa
            .shortest_accepted_word()
            .map(|w| self.word(py, &w))
            .transpose()
    }

    /// None when both DFAs accept the same traces, else a shortest trace on which they
    /// disagree. Both must be over the same fluents in the same order (translate with
    /// `fluents=[…]` to put them on one alphabet).
    fn equivalent<'py>(
        &self,
        py: Python<'py>,
        other: &PyDfa,
    ) -> PyResult<Option<Vec<Bound<'py, PyFrozenSet>>>> {
        let answer = product::equivalent(&self.dfa, &other.dfa).map_err(|e| {
            AutomatonError::new_err(format!("{e} (translate both with the same fluents=[...])"))
        })?;
        answer.map(|w| self.word(py, &w)).transpose()
    }

    /// bolt's JSON form (`bolt translate --format json`); `Dfa.from_json` reads it back.
    fn to_json(&self) -> String {
        export::to_json(&self.dfa)
    }

    /// Hanoi Omega-Automata text, finite-word reading.
    fn to_hoa(&self) -> String {
        export::to_hoa(&self.dfa)
    }

    /// Graphviz DOT text.
    fn to_dot(&self) -> String {
        export::to_dot(&self.dfa)
    }

    /// MONA's `.dfa` text format.
    fn to_mona(&self) -> PyResult<String> {
        export::to_mona(&self.dfa).map_err(|e| AutomatonError::new_err(e.to_string()))
    }

    /// Read bolt's JSON form; every malformation is an `AutomatonError`.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<PyDfa> {
        let dfa = export::from_json(text).map_err(|e| AutomatonError::new_err(e.to_string()))?;
        Ok(wrap(dfa, 0.0))
    }

    /// Sizes, as `bolt translate --format stats` prints them: states, accepting, edges (counted
    /// on the shared transition diagram; None past the counting budget), diagram_nodes (the
    /// diagram's inner nodes), fluents, seconds (the translation's).
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = export::stats(&self.dfa, self.seconds);
        let d = PyDict::new(py);
        d.set_item("states", s.states)?;
        d.set_item("accepting", s.accepting)?;
        d.set_item("edges", s.edges)?;
        d.set_item("diagram_nodes", s.diagram_nodes)?;
        d.set_item("fluents", s.fluents)?;
        d.set_item("seconds", s.seconds)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "<bolt.Dfa: {} states, {} accepting, fluents [{}]>",
            self.dfa.num_states(),
            self.dfa.num_accepting(),
            self.fluents.names().join(", ")
        )
    }
}
