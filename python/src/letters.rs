//! Letters and traces from Python values.
//!
//! A letter is the set of fluents that are true at one step. From Python it may be a `set`,
//! `frozenset`, `list` or `tuple` of fluent names (every other fluent is false), a `dict` from
//! fluent names to truth values, or a sequence of booleans in fluent order (a NumPy bool vector
//! included). A trace is a sequence of letters, or a 2-D NumPy bool array (steps × fluents).
//!
//! Names are looked up in one hash map built once per object. The stable ABI of Python 3.9
//! has no borrowed view of a `str`'s UTF-8 text (each read copies it into a `bytes`), so the
//! `str` objects met are remembered by identity: labelling functions return the same string
//! objects step after step (literals and dict keys are interned), and a letter of known names
//! then costs one pointer-keyed lookup per name and allocates nothing.

use numpy::{PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFrozenSet, PyList, PySet, PyString, PyTuple};
use rustc_hash::FxHashMap;
use std::sync::Mutex;

use crate::errors::TraceError;

/// `str` objects seen, by address: the object (kept alive) and its fluent, if any.
type Seen = FxHashMap<usize, (Py<PyString>, Option<usize>)>;

/// The fluents of an alphabet, in order, with a name → index map.
#[derive(Debug)]
pub struct Fluents {
    names: Vec<String>,
    index: FxHashMap<String, usize>,
    ignore_unknown: bool,
    /// `str` objects seen, by address, with their fluent (None: unknown and ignored). The
    /// strong references keep the addresses valid; cleared when it grows past `cache_limit`.
    seen: Mutex<Seen>,
    cache_limit: usize,
}

impl Fluents {
    /// The fluents `names`, in this order; with `ignore_unknown`, names outside them are
    /// skipped instead of rejected.
    pub fn new(names: Vec<String>, ignore_unknown: bool) -> Self {
        let index = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let cache_limit = 4 * names.len() + 64;
        Fluents {
            names,
            index,
            ignore_unknown,
            seen: Mutex::new(FxHashMap::default()),
            cache_limit,
        }
    }

    /// The names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of fluents.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether unknown names are skipped.
    pub fn ignores_unknown(&self) -> bool {
        self.ignore_unknown
    }

    fn set(&self, name: &Bound<'_, PyAny>, value: bool, out: &mut [bool]) -> PyResult<()> {
        let Ok(text) = name.cast::<PyString>() else {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "a fluent name must be a str, found {}",
                type_name(name)
            )));
        };
        let key = text.as_ptr() as usize;
        let mut seen = self.seen.lock().unwrap_or_else(|e| e.into_inner());
        let slot = match seen.get(&key) {
            Some(&(_, slot)) => slot,
            None => {
                let owned = text.to_cow()?;
                let slot = match self.index.get(owned.as_ref()) {
                    Some(&i) => Some(i),
                    None if self.ignore_unknown => None,
                    None => {
                        return Err(TraceError::new_err(format!(
                            "unknown fluent `{owned}` (the fluents are: {}; pass ignore_unknown=True to skip names outside them)",
                            self.names.join(", ")
                        )));
                    }
                };
                if seen.len() >= self.cache_limit {
                    seen.clear();
                }
                seen.insert(key, (text.clone().unbind(), slot));
                slot
            }
        };
        if let Some(i) = slot {
            out[i] = value;
        }
        Ok(())
    }

    /// Read one letter into `out` (one entry per fluent).
    pub fn read(&self, letter: &Bound<'_, PyAny>, out: &mut [bool]) -> PyResult<()> {
        out.fill(false);
        if let Ok(set) = letter.cast::<PySet>() {
            for name in set.iter() {
                self.set(&name, true, out)?;
            }
        } else if let Ok(set) = letter.cast::<PyFrozenSet>() {
            for name in set.iter() {
                self.set(&name, true, out)?;
            }
        } else if let Ok(dict) = letter.cast::<PyDict>() {
            for (name, value) in dict.iter() {
                self.set(&name, value.is_truthy()?, out)?;
            }
        } else if let Ok(list) = letter.cast::<PyList>() {
            self.sequence(list.iter(), list.len(), letter, out)?;
        } else if let Ok(tuple) = letter.cast::<PyTuple>() {
            self.sequence(tuple.iter(), tuple.len(), letter, out)?;
        } else if let Ok(array) = letter.extract::<PyReadonlyArray1<'_, bool>>() {
            if array.len() != out.len() {
                return Err(width_error(array.len(), out.len()));
            }
            for (slot, &v) in out.iter_mut().zip(array.as_array().iter()) {
                *slot = v;
            }
        } else if letter.is_instance_of::<PyString>() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "a letter is a set of fluent names (e.g. {\"a\"}), a dict or a sequence of booleans, not a str",
            ));
        } else {
            let items: Vec<Bound<'_, PyAny>> = letter
                .try_iter()
                .map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(format!(
                        "a letter is a set of fluent names, a dict or a sequence of booleans, found {}",
                        type_name(letter)
                    ))
                })?
                .collect::<PyResult<_>>()?;
            let n = items.len();
            self.sequence(items.into_iter(), n, letter, out)?;
        }
        Ok(())
    }

    /// A list or tuple: of names (each true), or of booleans in fluent order.
    fn sequence<'py>(
        &self,
        items: impl Iterator<Item = Bound<'py, PyAny>>,
        len: usize,
        whole: &Bound<'py, PyAny>,
        out: &mut [bool],
    ) -> PyResult<()> {
        let mut positional = None;
        for (i, item) in items.enumerate() {
            let is_name = item.is_instance_of::<PyString>();
            match positional {
                None => positional = Some(!is_name),
                Some(p) if p == is_name => {
                    return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                        "a letter mixes fluent names and booleans: {whole}"
                    )));
                }
                Some(_) => {}
            }
            if is_name {
                self.set(&item, true, out)?;
            } else {
                if len != out.len() {
                    return Err(width_error(len, out.len()));
                }
                out[i] = item.is_truthy()?;
            }
        }
        Ok(())
    }

    /// Every letter of a trace, one `Vec<bool>` each.
    pub fn read_trace(&self, trace: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<bool>>> {
        if let Ok(array) = trace.extract::<numpy::PyReadonlyArray2<'_, bool>>() {
            let view = array.as_array();
            if view.ncols() != self.len() {
                return Err(width_error(view.ncols(), self.len()));
            }
            return Ok(view.rows().into_iter().map(|r| r.to_vec()).collect());
        }
        let mut out = Vec::new();
        for letter in trace.try_iter()? {
            let mut buf = vec![false; self.len()];
            self.read(&letter?, &mut buf)?;
            out.push(buf);
        }
        Ok(out)
    }

    /// A letter as the frozenset of its true fluents.
    pub fn to_py<'py>(
        &self,
        py: Python<'py>,
        letter: &[bool],
    ) -> PyResult<Bound<'py, PyFrozenSet>> {
        let names = self
            .names
            .iter()
            .zip(letter)
            .filter(|&(_, &v)| v)
            .map(|(n, _)| n.as_str());
        PyFrozenSet::new(py, names)
    }
}

fn width_error(found: usize, expected: usize) -> PyErr {
    TraceError::new_err(format!(
        "a letter of booleans must have one value per fluent: found {found}, expected {expected}"
    ))
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".to_owned())
}
