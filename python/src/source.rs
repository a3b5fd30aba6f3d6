//! What the package reads: formulas (`bolt.parse`), spec documents (`bolt.Spec`), and the
//! resolution of "a formula or a spec" shared by `translate`, `Monitor`, `check` and `Bolt`.
//!
//! A `str` is formula text; an `os.PathLike` is a file, read as a spec document when its name
//! ends in `.bolt` and as one formula otherwise (as the `bolt` command reads its inputs); a
//! `Formula` or `Spec` object is used as it is. Parsing is linear in the text; errors are
//! raised with the command's located rendering.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use bolt::alphabet::Alphabet;
use bolt::automaton::Dfa;
use bolt::budget::MemoryBudget;
use bolt::scale::{Family, emit};
use bolt::semantics::EmptyTrace;
use bolt::spec::Spec;
use bolt::syntax::{Arena, Dialect, Formula, parse_formula, print};
use bolt::translate::{Strategy, TranslateConfig, Translator, VariableOrder};

use crate::errors::{self, ParseError, SpecError, TranslateError};

/// A parsed formula: `str(f)` prints it in the default dialect with explicit `X[!]` / `WX`,
/// which parses back to the same formula.
#[pyclass(module = "bolt", name = "Formula", frozen)]
pub struct PyFormula {
    pub arena: Arena,
    pub formula: Formula,
}

#[pymethods]
impl PyFormula {
    fn __str__(&self) -> String {
        print::to_string(&self.arena, self.formula, Dialect::Default)
    }

    fn __repr__(&self) -> String {
        format!("bolt.parse({:?})", self.__str__())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyFormula>()
            .is_ok_and(|o| o.get().__str__() == self.__str__())
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.__str__().hash(&mut h);
        h.finish()
    }

    /// The formula as text in `dialect` (`"ltlf2dfa"` writes strong next as plain `X`, as
    /// LTLf2DFA and flloat read it).
    #[pyo3(signature = (dialect = "default"))]
    fn to_string(&self, dialect: &str) -> PyResult<String> {
        Ok(emit(&self.arena, self.formula, parse_dialect(dialect)?))
    }

    /// The atoms (fluents) of the formula, in order of first appearance.
    #[getter]
    fn atoms(&self) -> Vec<String> {
        atoms(&self.arena, self.formula)
    }

    /// Number of operators and leaves of the formula as a tree.
    #[getter]
    fn size(&self) -> u64 {
        self.arena.size(self.formula)
    }
}

/// A spec document (`.bolt`): parameters, fluents, `let` definitions and named formulas with
/// rewards, expanded.
#[pyclass(module = "bolt", name = "Spec", frozen)]
pub struct PySpec {
    pub spec: Spec,
    text: String,
    name: String,
    overrides: Vec<(String, i64)>,
}

impl PySpec {
    fn parse(
        py: Python<'_>,
        text: String,
        name: String,
        overrides: Vec<(String, i64)>,
    ) -> PyResult<Self> {
        let spec = Spec::parse(&text, &overrides).map_err(|e| {
            errors::located::<SpecError>(py, &name, &text, e.span, &e.message, &e.expected)
        })?;
        Ok(PySpec {
            spec,
            text,
            name,
            overrides,
        })
    }
}

fn overrides(params: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, i64)>> {
    let mut out = Vec::new();
    if let Some(params) = params {
        for (k, v) in params.iter() {
            out.push((k.extract::<String>()?, v.extract::<i64>()?));
        }
    }
    Ok(out)
}

#[pymethods]
impl PySpec {
    /// Parse and expand a spec document; `params` override its parameters' defaults (as
    /// `-D name=value` does on the command line).
    #[new]
    #[pyo3(signature = (text, *, params = None, name = "<spec>"))]
    fn new(
        py: Python<'_>,
        text: String,
        params: Option<&Bound<'_, PyDict>>,
        name: &str,
    ) -> PyResult<Self> {
        PySpec::parse(py, text, name.to_owned(), overrides(params)?)
    }

    /// Read a spec document from a file.
    #[staticmethod]
    #[pyo3(signature = (path, *, params = None))]
    fn load(py: Python<'_>, path: PathBuf, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path)?;
        PySpec::parse(py, text, path.display().to_string(), overrides(params)?)
    }

    /// The document's text.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The name errors are reported under (the path, or `<spec>`).
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The parameter overrides given (for pickling).
    #[getter]
    fn overrides(&self) -> Vec<(String, i64)> {
        self.overrides.clone()
    }

    /// Every parameter with its value, in declaration order.
    #[getter]
    fn params(&self) -> Vec<(String, i64)> {
        self.spec.params.clone()
    }

    /// Every declared fluent, family members included, in declaration order.
    #[getter]
    fn fluents(&self) -> Vec<String> {
        self.spec.fluents.clone()
    }

    /// The named formulas in document order, as (name, reward, formula).
    #[getter]
    fn formulas(&self) -> Vec<(String, f64, PyFormula)> {
        self.spec
            .formulas
            .iter()
            .map(|f| {
                (
                    f.name.clone(),
                    f.reward,
                    PyFormula {
                        arena: self.spec.arena.clone(),
                        formula: f.formula,
                    },
                )
            })
            .collect()
    }

    /// The dialect the document's formulas are written in.
    #[getter]
    fn dialect(&self) -> &'static str {
        self.spec.dialect.name()
    }

    fn __repr__(&self) -> String {
        let names: Vec<&str> = self.spec.formulas.iter().map(|f| f.name.as_str()).collect();
        format!("<bolt.Spec {}: formulas {}>", self.name, names.join(", "))
    }
}

/// Parse `text` as one formula written in `dialect`.
#[pyfunction]
#[pyo3(signature = (text, *, dialect = "default"))]
pub fn parse(py: Python<'_>, text: &str, dialect: &str) -> PyResult<PyFormula> {
    let dialect = parse_dialect(dialect)?;
    parse_text(py, text, "<formula>", dialect)
}

fn parse_text(py: Python<'_>, text: &str, name: &str, dialect: Dialect) -> PyResult<PyFormula> {
    let mut arena = Arena::new();
    let formula = parse_formula(&mut arena, text, dialect).map_err(|e| {
        errors::located::<ParseError>(py, name, text, e.span, &e.message, &e.expected)
    })?;
    Ok(PyFormula { arena, formula })
}

/// The text of member `n` of a scaling family of `bolt scale` (`conj_f`, `gf_resp`,
/// `nested_until`, `xn`, `nth_last`, `breakout_r2`, `breakout_r3`, `breakout_ev_r2`,
/// `sapientino`, …), in `dialect`.
#[pyfunction]
#[pyo3(signature = (name, n, *, dialect = "default", seed = 0))]
pub fn family(name: &str, n: usize, dialect: &str, seed: u64) -> PyResult<String> {
    let family = Family::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
        errors::bad_option(format!(
            "unknown family `{name}` (known: {})",
            known.join(", ")
        ))
    })?;
    let mut arena = Arena::new();
    let f = family.build(&mut arena, n, seed);
    Ok(emit(&arena, f, parse_dialect(dialect)?))
}

pub fn parse_dialect(text: &str) -> PyResult<Dialect> {
    text.parse().map_err(errors::bad_option)
}

fn atoms(arena: &Arena, f: Formula) -> Vec<String> {
    arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect()
}

/// Formulas sharing one arena, with the fluents they are read over: a spec document's
/// declared fluents, or a formula's own atoms.
pub struct Loaded {
    pub arena: Arena,
    /// (name, formula, reward), in order; a formula alone is named `formula`, reward 0.
    pub formulas: Vec<(String, Formula, f64)>,
    pub fluents: Vec<String>,
    pub is_spec: bool,
}

/// Resolve a formula-or-spec argument (see the module documentation).
pub fn load(py: Python<'_>, obj: &Bound<'_, PyAny>, dialect: &str) -> PyResult<Loaded> {
    let dialect = parse_dialect(dialect)?;
    if let Ok(spec) = obj.cast::<PySpec>() {
        return Ok(from_spec(&spec.get().spec));
    }
    let formula = if let Ok(f) = obj.cast::<PyFormula>() {
        let f = f.get();
        PyFormula {
            arena: f.arena.clone(),
            formula: f.formula,
        }
    } else if let Ok(text) = obj.extract::<String>() {
        parse_text(py, &text, "<formula>", dialect)?
    } else if let Ok(path) = obj.extract::<PathBuf>() {
        let text = std::fs::read_to_string(&path)?;
        let name = path.display().to_string();
        if path.extension().is_some_and(|e| e == "bolt") {
            return Ok(from_spec(&PySpec::parse(py, text, name, Vec::new())?.spec));
        }
        parse_text(py, text.trim_end(), &name, dialect)?
    } else {
        return Err(pyo3::exceptions::PyTypeError::new_err(
            "expected a formula (str or bolt.Formula), a bolt.Spec, or a path to a formula or .bolt file",
        ));
    };
    let fluents = atoms(&formula.arena, formula.formula);
    Ok(Loaded {
        formulas: vec![("formula".to_owned(), formula.formula, 0.0)],
        arena: formula.arena,
        fluents,
        is_spec: false,
    })
}

fn from_spec(spec: &Spec) -> Loaded {
    Loaded {
        arena: spec.arena.clone(),
        formulas: spec
            .formulas
            .iter()
            .map(|f| (f.name.clone(), f.formula, f.reward))
            .collect(),
        fluents: spec.fluents.clone(),
        is_spec: true,
    }
}

/// Options of a translation from Python keywords.
pub fn config(
    empty_trace: &str,
    strategy: &str,
    minimization: &str,
    max_states: usize,
) -> PyResult<TranslateConfig> {
    Ok(TranslateConfig {
        strategy: strategy.parse::<Strategy>().map_err(errors::bad_option)?,
        empty_trace: empty_trace
            .parse::<EmptyTrace>()
            .map_err(errors::bad_option)?,
        minimization: minimization.parse().map_err(errors::bad_option)?,
        order: VariableOrder::FirstAppearance,
        max_states,
        max_memory: machine_budget(),
    })
}

/// The memory budget of the command line's default, half the machine's or cgroup's memory: read
/// from /proc and the cgroup files once per process, not on every call (reading them costs more
/// than translating a small formula).
fn machine_budget() -> MemoryBudget {
    static BUDGET: std::sync::OnceLock<MemoryBudget> = std::sync::OnceLock::new();
    *BUDGET.get_or_init(MemoryBudget::of_machine)
}

/// The translator whose BDD workspace `bolt.translate`, `bolt.check` and the classes built from
/// formulas share for the life of the process: a translation then does not start a new BDD
/// manager and its threads (about 0.15 ms, more than a small formula's whole translation).
/// Results do not depend on it (the crate's tests compare a kept workspace with new ones);
/// calls from several Python threads at once each get a workspace of their own.
fn kept_translator() -> &'static Translator {
    static KEPT: std::sync::OnceLock<Translator> = std::sync::OnceLock::new();
    KEPT.get_or_init(Translator::default)
}

/// One translated formula.
pub struct Translated {
    pub name: String,
    pub dfa: Dfa,
    pub reward: f64,
    /// Wall time of the translation to the minimal DFA.
    pub seconds: f64,
}

/// Translate every formula of `loaded` over one alphabet: `fluents` when given (in that order,
/// a superset of the formulas' atoms), else the loaded fluents. The GIL is released while the
/// engine runs.
pub fn translate_all(
    py: Python<'_>,
    loaded: &Loaded,
    config: &TranslateConfig,
    fluents: Option<Vec<String>>,
) -> PyResult<Vec<Translated>> {
    let names = fluents.unwrap_or_else(|| loaded.fluents.clone());
    let alphabet =
        Arc::new(Alphabet::new(&names).map_err(|e| TranslateError::new_err(e.to_string()))?);
    let mut out = Vec::with_capacity(loaded.formulas.len());
    for (name, formula, reward) in &loaded.formulas {
        let (result, seconds) = py.detach(|| {
            let start = std::time::Instant::now();
            let r = kept_translator()
                .with_config(config.clone())
                .alphabet(alphabet.clone())
                .translate(&loaded.arena, *formula)
                .map(|t| t.dfa);
            (r, start.elapsed().as_secs_f64())
        });
        let dfa = result.map_err(|e| {
            let message = if loaded.is_spec {
                format!("formula `{name}`: {e}")
            } else {
                e.to_string()
            };
            TranslateError::new_err(message)
        })?;
        out.push(Translated {
            name: name.clone(),
            dfa,
            reward: *reward,
            seconds,
        });
    }
    Ok(out)
}
