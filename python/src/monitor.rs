//! `bolt.Monitor` and `bolt.check`: RV-LTL verdicts of several formulas on streams of letters.
//!
//! A monitor holds one compiled DFA per formula (all over one alphabet) and steps them
//! together; `step_many` reads a whole NumPy bool array (steps × fluents) in one call with the
//! GIL released, so its rate is the engine's (tens of millions of letters per second for a few
//! small formulas), not Python's. `check` runs every trace of a collection or of a trace file
//! (`.jsonl`, `.csv`, `.json`, as `bolt check` reads them) and returns the final verdicts.
//!
//! Verdicts are the strings `permanently_satisfied`, `permanently_violated`,
//! `currently_satisfied` and `currently_violated` (the `bolt check --format json` names);
//! `step_many(…, out=…)` writes them as codes, indices into `bolt.VERDICTS`.

use std::fs::File;
use std::io::BufReader;
use std::path::PathBuf;

use numpy::{PyReadonlyArray2, PyReadwriteArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use bolt::automaton::Dfa;
use bolt::monitor::{Monitor, MonitorConfig, Verdict};
use bolt::trace::{TraceEvent, TraceFormat, TraceReader, UnknownFluents};

use crate::automaton::{self, PyDfa};
use crate::errors::{self, TraceError};
use crate::letters::Fluents;
use crate::source;

/// The verdict names, in code order (`bolt.VERDICTS`).
pub const VERDICTS: [&str; 4] = [
    "permanently_satisfied",
    "permanently_violated",
    "currently_satisfied",
    "currently_violated",
];

pub fn code(v: Verdict) -> u8 {
    match v {
        Verdict::PermanentlySatisfied => 0,
        Verdict::PermanentlyViolated => 1,
        Verdict::CurrentlySatisfied => 2,
        Verdict::CurrentlyViolated => 3,
    }
}

pub fn verdict_str<'py>(py: Python<'py>, v: Verdict) -> Bound<'py, PyString> {
    match v {
        Verdict::PermanentlySatisfied => pyo3::intern!(py, "permanently_satisfied").clone(),
        Verdict::PermanentlyViolated => pyo3::intern!(py, "permanently_violated").clone(),
        Verdict::CurrentlySatisfied => pyo3::intern!(py, "currently_satisfied").clone(),
        Verdict::CurrentlyViolated => pyo3::intern!(py, "currently_violated").clone(),
    }
}

/// Named DFAs from a monitor-or-bolt argument: a dict of name → Dfa, one Dfa, a list of Dfas
/// (named by position), or a formula or spec (translated).
pub fn named_dfas(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    dialect: &str,
    empty_trace: &str,
) -> PyResult<Vec<(String, Py<PyDfa>, f64)>> {
    if let Ok(dict) = obj.cast::<PyDict>() {
        return dict
            .iter()
            .map(|(k, v)| Ok((k.extract::<String>()?, v.extract::<Py<PyDfa>>()?, 0.0)))
            .collect();
    }
    if let Ok(dfa) = obj.extract::<Py<PyDfa>>() {
        return Ok(vec![("formula".to_owned(), dfa, 0.0)]);
    }
    if let Ok(list) = obj.cast::<PyList>()
        && !list.is_empty()
        && list.iter().all(|x| x.extract::<Py<PyDfa>>().is_ok())
    {
        return list
            .iter()
            .enumerate()
            .map(|(i, v)| Ok((i.to_string(), v.extract::<Py<PyDfa>>()?, 0.0)))
            .collect();
    }
    let loaded = source::load(py, obj, dialect)?;
    let config = source::config(empty_trace, "compositional", "auto", 4_000_000)?;
    source::translate_all(py, &loaded, &config, None)?
        .into_iter()
        .map(|t| {
            Ok((
                t.name,
                Py::new(py, automaton::wrap(t.dfa, t.seconds))?,
                t.reward,
            ))
        })
        .collect()
}

/// A runtime monitor of one formula or of every formula of a spec document.
#[pyclass(module = "bolt", name = "Monitor")]
pub struct PyMonitor {
    monitor: Monitor,
    names: Vec<String>,
    dfas: Vec<Py<PyDfa>>,
    fluents: Fluents,
    buf: Vec<bool>,
    explain: bool,
}

impl PyMonitor {
    pub fn build(
        py: Python<'_>,
        named: Vec<(String, Py<PyDfa>, f64)>,
        ignore_unknown: bool,
        explain: bool,
    ) -> PyResult<Self> {
        let config = MonitorConfig::default().explain(explain);
        let borrowed: Vec<&Dfa> = named.iter().map(|(_, d, _)| &d.get().dfa).collect();
        let monitor = Monitor::new(borrowed, &config)
            .map_err(|e| errors::AutomatonError::new_err(e.to_string()))?;
        let fluents = Fluents::new(monitor.alphabet().names().to_vec(), ignore_unknown);
        let _ = py;
        Ok(PyMonitor {
            buf: vec![false; fluents.len()],
            names: named.iter().map(|(n, _, _)| n.clone()).collect(),
            dfas: named.into_iter().map(|(_, d, _)| d).collect(),
            monitor,
            fluents,
            explain,
        })
    }

    fn verdict_list<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyString>> {
        self.monitor
            .verdicts()
            .iter()
            .map(|&v| verdict_str(py, v))
            .collect()
    }

    fn verdict_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, &v) in self.names.iter().zip(self.monitor.verdicts()) {
            d.set_item(name, verdict_str(py, v))?;
        }
        Ok(d)
    }

    /// Reset, then read every letter of `trace`.
    fn run_trace(&mut self, py: Python<'_>, trace: &Bound<'_, PyAny>) -> PyResult<()> {
        self.monitor.reset();
        if let Ok(array) = trace.extract::<PyReadonlyArray2<'_, bool>>() {
            return self.step_array(py, &array, None);
        }
        for letter in trace.try_iter()? {
            self.fluents.read(&letter?, &mut self.buf)?;
            self.monitor.step(&self.buf);
        }
        Ok(())
    }

    fn step_array(
        &mut self,
        py: Python<'_>,
        array: &PyReadonlyArray2<'_, bool>,
        out: Option<&mut PyReadwriteArray2<'_, u8>>,
    ) -> PyResult<()> {
        let (steps, width) = (array.shape()[0], array.shape()[1]);
        if width != self.fluents.len() {
            return Err(TraceError::new_err(format!(
                "the array has {width} columns but the monitor has {} fluents ({})",
                self.fluents.len(),
                self.fluents.names().join(", ")
            )));
        }
        let owned;
        // Rows must be contiguous (`as_slice` also accepts Fortran order, read column-wise).
        let data: &[bool] = match array.as_slice() {
            Ok(s) if array.is_c_contiguous() => s,
            _ => {
                owned = array.as_array().iter().copied().collect::<Vec<bool>>();
                &owned
            }
        };
        let monitor = &mut self.monitor;
        match out {
            None => py.detach(|| {
                if width == 0 {
                    (0..steps).for_each(|_| monitor.step(&[]));
                } else {
                    data.chunks_exact(width).for_each(|row| monitor.step(row));
                }
            }),
            Some(out) => {
                let k = monitor.len();
                if out.shape() != [steps, k] {
                    return Err(pyo3::exceptions::PyValueError::new_err(format!(
                        "out must have shape ({steps}, {k}), not {:?}",
                        out.shape()
                    )));
                }
                let codes = out.as_slice_mut().map_err(|_| {
                    pyo3::exceptions::PyValueError::new_err("out must be C-contiguous")
                })?;
                py.detach(|| {
                    for (i, row) in codes.chunks_exact_mut(k).enumerate() {
                        monitor.step(&data[i * width..(i + 1) * width]);
                        for (c, &v) in row.iter_mut().zip(monitor.verdicts()) {
                            *c = code(v);
                        }
                    }
                });
            }
        }
        Ok(())
    }
}

#[pymethods]
impl PyMonitor {
    /// A monitor of `spec` (a formula, a `Spec`, a path, a `Dfa`, a list of `Dfa`s or a dict
    /// of name → `Dfa`), positioned on the empty prefix. With `explain`, `explain(name)` says
    /// why a formula is violated (state path, deciding fluents), at a few times the cost per
    /// step.
    #[new]
    #[pyo3(signature = (spec, *, dialect = "default", empty_trace = "exclude", ignore_unknown = false, explain = false))]
    fn new(
        py: Python<'_>,
        spec: &Bound<'_, PyAny>,
        dialect: &str,
        empty_trace: &str,
        ignore_unknown: bool,
        explain: bool,
    ) -> PyResult<Self> {
        let named = named_dfas(py, spec, dialect, empty_trace)?;
        PyMonitor::build(py, named, ignore_unknown, explain)
    }

    /// Read one letter; returns the verdict of every formula, in order.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        letter: &Bound<'py, PyAny>,
    ) -> PyResult<Vec<Bound<'py, PyString>>> {
        self.fluents.read(letter, &mut self.buf)?;
        self.monitor.step(&self.buf);
        Ok(self.verdict_list(py))
    }

    /// Read every row of a 2-D NumPy bool array (steps × fluents, columns in `fluents` order)
    /// as one letter, with the GIL released; returns the verdicts after the last row. With
    /// `out`, a C-contiguous uint8 array of shape (steps, formulas), the verdict codes after
    /// every step are written into it (indices into `bolt.VERDICTS`).
    #[pyo3(signature = (letters, *, out = None))]
    fn step_many<'py>(
        &mut self,
        py: Python<'py>,
        letters: PyReadonlyArray2<'py, bool>,
        out: Option<PyReadwriteArray2<'py, u8>>,
    ) -> PyResult<Vec<Bound<'py, PyString>>> {
        let mut out = out;
        self.step_array(py, &letters, out.as_mut())?;
        Ok(self.verdict_list(py))
    }

    /// Reset, read `trace` (letters, or a 2-D NumPy bool array), and return the verdicts.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        trace: &Bound<'py, PyAny>,
    ) -> PyResult<Vec<Bound<'py, PyString>>> {
        self.run_trace(py, trace)?;
        Ok(self.verdict_list(py))
    }

    /// Go back to the empty prefix.
    fn reset(&mut self) {
        self.monitor.reset();
    }

    /// The verdict of every formula on the prefix read so far.
    #[getter]
    fn verdicts<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyString>> {
        self.verdict_list(py)
    }

    /// Formula name → verdict, in formula order.
    fn results<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.verdict_dict(py)
    }

    /// The current DFA state of every formula.
    #[getter]
    fn states(&self) -> Vec<u32> {
        self.monitor.states().iter().map(|s| s.0).collect()
    }

    /// The number of letters read since the last reset.
    #[getter]
    fn steps(&self) -> u64 {
        self.monitor.steps()
    }

    /// For every formula, the step at which its verdict became permanent (None if not yet).
    #[getter]
    fn permanent_at(&self) -> Vec<Option<u64>> {
        self.monitor.permanent_at().to_vec()
    }

    /// The formula names, in order.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The fluents, in the column order of `step_many`.
    #[getter]
    fn fluents(&self) -> Vec<String> {
        self.fluents.names().to_vec()
    }

    /// Whether letters may name fluents outside `fluents` (they are skipped).
    #[getter]
    fn ignore_unknown(&self) -> bool {
        self.fluents.ignores_unknown()
    }

    /// Whether explanations are recorded.
    #[getter]
    fn explains(&self) -> bool {
        self.explain
    }

    /// Formula name → Dfa.
    #[getter]
    fn dfas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, dfa) in self.names.iter().zip(&self.dfas) {
            d.set_item(name, dfa.clone_ref(py))?;
        }
        Ok(d)
    }

    /// Why formula `name` is violated on the prefix read (state path, deciding fluents), as
    /// `bolt check` prints it; None when it is satisfied. Needs `explain=True`.
    fn explain(&self, name: &str) -> PyResult<Option<String>> {
        if !self.explain {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "this monitor records no explanations: build it with explain=True",
            ));
        }
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name.to_owned()))?;
        Ok(self.monitor.explain(i).map(|e| e.to_string()))
    }

    fn __len__(&self) -> usize {
        self.names.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<bolt.Monitor: formulas [{}], {} steps>",
            self.names.join(", "),
            self.monitor.steps()
        )
    }
}

/// The final verdicts of every trace: a list with one dict (formula name → verdict) per trace.
/// `traces` is a sequence of traces (each a sequence of letters or a 2-D NumPy bool array),
/// or the path of a trace file (`.jsonl`/`.ndjson`, `.csv`, `.json`; `trace_format` when the
/// extension does not tell). `spec` is anything `Monitor` takes, or a `Monitor` (reset first).
#[pyfunction]
#[pyo3(signature = (spec, traces, *, dialect = "default", empty_trace = "exclude", ignore_unknown = false, trace_format = None))]
pub fn check<'py>(
    py: Python<'py>,
    spec: &Bound<'py, PyAny>,
    traces: &Bound<'py, PyAny>,
    dialect: &str,
    empty_trace: &str,
    ignore_unknown: bool,
    trace_format: Option<&str>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let mut owned;
    let mut borrowed;
    let monitor: &mut PyMonitor = if let Ok(m) = spec.cast::<PyMonitor>() {
        borrowed = m.borrow_mut();
        &mut borrowed
    } else {
        owned = PyMonitor::build(
            py,
            named_dfas(py, spec, dialect, empty_trace)?,
            ignore_unknown,
            false,
        )?;
        &mut owned
    };
    let mut out = Vec::new();
    if traces.is_instance_of::<PyString>() || traces.hasattr("__fspath__")? {
        let path: PathBuf = traces.extract()?;
        let format = match trace_format {
            Some(f) => f.parse::<TraceFormat>().map_err(|e| errors::bad_option(e.to_string()))?,
            None => TraceFormat::from_path(&path).ok_or_else(|| {
                errors::bad_option(format!(
                    "{}: cannot tell the trace format from the extension; give trace_format=\"jsonl\", \"csv\" or \"json\"",
                    path.display()
                ))
            })?,
        };
        let shown = path.display().to_string();
        let file = File::open(&path)?;
        let unknown = if monitor.fluents.ignores_unknown() {
            UnknownFluents::Ignore
        } else {
            UnknownFluents::Error
        };
        let names = monitor.fluents.names().to_vec();
        let mut reader = TraceReader::new(BufReader::new(file), &shown, format, &names, unknown);
        monitor.monitor.reset();
        loop {
            match reader
                .next_event()
                .map_err(|e| errors::trace_file(py, &e))?
            {
                Some(TraceEvent::Step(letter)) => monitor.monitor.step(letter),
                Some(TraceEvent::EndOfTrace) => {
                    out.push(monitor.verdict_dict(py)?);
                    monitor.monitor.reset();
                }
                None => break,
            }
        }
        return Ok(out);
    }
    for trace in traces.try_iter()? {
        monitor.run_trace(py, &trace?)?;
        out.push(monitor.verdict_dict(py)?);
    }
    Ok(out)
}
