//! The `bolt._bolt` extension module: Python bindings of the bolt crate.
//!
//! The Python package `bolt` re-exports everything here and adds the pure-Python parts
//! (`bolt.gym`, `bolt.agents`, pickling). Modules: [`source`] (formulas, specs, translation
//! inputs), [`automaton`] (the `Dfa` class: the only module that calls the Rust `Dfa` and
//! export APIs), [`monitor`] (`Monitor`, `check`), [`restraining`] (`Bolt`), [`agents`]
//! (tabular learners), [`letters`] (letters and traces from Python values), [`errors`]
//! (exceptions with the command's located messages).

mod agents;
mod automaton;
mod errors;
mod letters;
mod monitor;
mod restraining;
mod source;

use pyo3::prelude::*;

/// The extension's own Rust allocations of 2 MiB or more on transparent huge pages, as in the
/// `bolt` command (see `bolt::platform::HugePageAlloc`): the engine's large tables fault in
/// with a fraction of the page faults. Python's objects and other extensions' memory are not
/// affected (they have allocators of their own).
#[global_allocator]
static ALLOC: bolt::platform::HugePageAlloc = bolt::platform::HugePageAlloc::new();

/// Translate a formula (text, `Formula`, or a path) into its minimal DFA, or every formula of a
/// spec document (a `Spec`, or a `.bolt` path) into a dict of name → Dfa over the spec's
/// fluents. `fluents` fixes the alphabet (order and extra fluents), for example to compare two
/// formulas with `Dfa.equivalent`.
#[pyfunction]
#[pyo3(signature = (formula_or_spec, *, dialect = "default", empty_trace = "exclude",
    strategy = "compositional", fluents = None, minimization = "auto", max_states = 4_000_000))]
#[allow(clippy::too_many_arguments)]
fn translate<'py>(
    py: Python<'py>,
    formula_or_spec: &Bound<'py, PyAny>,
    dialect: &str,
    empty_trace: &str,
    strategy: &str,
    fluents: Option<Vec<String>>,
    minimization: &str,
    max_states: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let loaded = source::load(py, formula_or_spec, dialect)?;
    let config = source::config(empty_trace, strategy, minimization, max_states)?;
    let mut translated = source::translate_all(py, &loaded, &config, fluents)?;
    if loaded.is_spec {
        let d = pyo3::types::PyDict::new(py);
        for t in translated {
            d.set_item(t.name, automaton::wrap(t.dfa, t.seconds))?;
        }
        Ok(d.into_any())
    } else {
        let t = translated.remove(0);
        Ok(Bound::new(py, automaton::wrap(t.dfa, t.seconds))?.into_any())
    }
}

#[pymodule]
fn _bolt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(translate, m)?)?;
    m.add_function(wrap_pyfunction!(source::parse, m)?)?;
    m.add_function(wrap_pyfunction!(source::family, m)?)?;
    m.add_function(wrap_pyfunction!(monitor::check, m)?)?;
    m.add_class::<source::PyFormula>()?;
    m.add_class::<source::PySpec>()?;
    m.add_class::<automaton::PyDfa>()?;
    m.add_class::<monitor::PyMonitor>()?;
    m.add_class::<restraining::PyBolt>()?;
    m.add_class::<agents::PyLearner>()?;
    m.add("VERDICTS", monitor::VERDICTS.to_vec())?;
    m.add("BoltError", py.get_type::<errors::BoltError>())?;
    m.add("ParseError", py.get_type::<errors::ParseError>())?;
    m.add("SpecError", py.get_type::<errors::SpecError>())?;
    m.add("TranslateError", py.get_type::<errors::TranslateError>())?;
    m.add("TraceError", py.get_type::<errors::TraceError>())?;
    m.add("AutomatonError", py.get_type::<errors::AutomatonError>())?;
    Ok(())
}
