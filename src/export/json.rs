//! bolt's own JSON format for DFAs, written by [`to_json`] and read back by [`from_json`].
//!
//! ```json
//! {
//!   "format": "bolt-dfa",
//!   "version": 1,
//!   "fluents": ["a", "b"],
//!   "initial": 0,
//!   "accepting": [1],
//!   "states": [
//!     { "id": 0, "name": "F a", "edges": [ { "target": 0, "guard": [ { "a": false } ] },
//!                                         { "target": 1, "guard": [ { "a": true } ] } ] },
//!     { "id": 1, "name": "tt", "edges": [ { "target": 1, "guard": [ {} ] } ] }
//!   ]
//! }
//! ```
//!
//! A guard is a list of cubes (its disjunction); a cube is an object from fluent names to the
//! value they must have (its conjunction), `{}` being `true`. Cubes come from the guard's
//! optimized DNF, so they are readable and the BDD rebuilt by or-ing them is the same function
//! (and, biodivine BDDs being canonical, the same BDD). `name` is present on every state or on
//! none. Reading checks everything: the format tag and version, fluent names, state numbering
//! and ids, empty guards, and finally the DFA invariants (disjoint, complete guards); any input
//! yields a typed error, never a panic.

use std::fmt;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{ExportError, cubes};
use crate::alphabet::Alphabet;
use crate::automaton::{Dfa, InvalidDfa, StateId};

const FORMAT: &str = "bolt-dfa";
const VERSION: u64 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDfa {
    format: String,
    version: u64,
    fluents: Vec<String>,
    initial: u64,
    accepting: Vec<u64>,
    states: Vec<FileState>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileState {
    id: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    edges: Vec<FileEdge>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileEdge {
    target: u64,
    guard: Vec<Cube>,
}

/// A conjunction of literals, kept in the order written (fluent order when bolt writes it).
struct Cube(Vec<(String, bool)>);

impl Serialize for Cube {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Cube {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct CubeVisitor;
        impl<'de> Visitor<'de> for CubeVisitor {
            type Value = Cube;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object from fluent names to booleans")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Cube, A::Error> {
                let mut lits = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, bool>()? {
                    lits.push((k, v));
                }
                Ok(Cube(lits))
            }
        }
        deserializer.deserialize_map(CubeVisitor)
    }
}

/// The DFA in bolt's JSON format (pretty-printed; see the module documentation).
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::export::{from_json, to_json};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let a = ab.literal(ab.fluent("a").unwrap(), true);
/// let mut d = Dfa::new(ab.clone(), 2, StateId(0));
/// d.add_edge(StateId(0), a.not(), StateId(0));
/// d.add_edge(StateId(0), a.clone(), StateId(1));
/// d.add_edge(StateId(1), ab.tt(), StateId(1));
/// d.set_accepting(StateId(1), true);
/// let back = from_json(&to_json(&d)).unwrap();
/// assert_eq!(back.edges(StateId(0)), d.edges(StateId(0)));
/// assert!(back.is_accepting(StateId(1)));
/// ```
pub fn to_json(dfa: &Dfa) -> String {
    let ab = dfa.alphabet();
    let file = FileDfa {
        format: FORMAT.into(),
        version: VERSION,
        fluents: ab.names().to_vec(),
        initial: dfa.initial().0.into(),
        accepting: dfa
            .states()
            .filter(|&s| dfa.is_accepting(s))
            .map(|s| s.0.into())
            .collect(),
        states: dfa
            .states()
            .map(|s| FileState {
                id: s.0.into(),
                name: dfa.state_name(s).map(str::to_owned),
                edges: dfa
                    .edges(s)
                    .iter()
                    .map(|e| FileEdge {
                        target: e.target.0.into(),
                        guard: cubes(&e.guard)
                            .into_iter()
                            .map(|c| {
                                Cube(
                                    c.into_iter()
                                        .map(|(f, v)| (ab.name(f).to_owned(), v))
                                        .collect(),
                                )
                            })
                            .collect(),
                    })
                    .collect(),
            })
            .collect(),
    };
    let mut text = serde_json::to_string_pretty(&file)
        .expect("a DFA document has string keys only, so it serializes");
    text.push('\n');
    text
}

/// Read a DFA written by [`to_json`] (or by hand in the same format), checking it completely.
///
/// ```
/// use bolt::export::{from_json, ExportError};
/// let text = r#"{"format": "bolt-dfa", "version": 1, "fluents": ["a"], "initial": 0,
///   "accepting": [0], "states": [{"id": 0, "edges": [{"target": 0, "guard": [{"b": true}]}]}]}"#;
/// assert!(matches!(from_json(text), Err(ExportError::UnknownFluent { .. })));
/// ```
pub fn from_json(text: &str) -> Result<Dfa, ExportError> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| ExportError::Json(e.to_string()))?;
    // The tag and version are checked first so that a file of another kind or version gets
    // that error rather than a complaint about its shape.
    match value.get("format").and_then(serde_json::Value::as_str) {
        Some(FORMAT) => {}
        Some(other) => return Err(ExportError::Format(other.to_owned())),
        None => return Err(ExportError::Json("missing string field `format`".into())),
    }
    match value.get("version").and_then(serde_json::Value::as_u64) {
        Some(VERSION) => {}
        Some(v) => return Err(ExportError::Version(v)),
        None => return Err(ExportError::Json("missing integer field `version`".into())),
    }
    let file: FileDfa =
        serde_json::from_value(value).map_err(|e| ExportError::Json(e.to_string()))?;
    build(file)
}

fn build(file: FileDfa) -> Result<Dfa, ExportError> {
    let ab = std::sync::Arc::new(Alphabet::new(&file.fluents)?);
    let n = file.states.len();
    if n == 0 {
        return Err(ExportError::Invalid(InvalidDfa::NoStates));
    }
    let state = |id: u64| -> Result<StateId, ExportError> {
        if id < n as u64 {
            Ok(StateId(id as u32))
        } else {
            Err(ExportError::BadState(id))
        }
    };
    let mut dfa = Dfa::new(ab.clone(), n, state(file.initial)?);
    for &a in &file.accepting {
        dfa.set_accepting(state(a)?, true);
    }
    let named = file.states.iter().filter(|s| s.name.is_some()).count();
    if named != 0 && named != n {
        return Err(ExportError::PartialNames);
    }
    let mut names = Vec::with_capacity(named);
    for (i, st) in file.states.into_iter().enumerate() {
        if st.id != i as u64 {
            return Err(ExportError::BadState(st.id));
        }
        let from = StateId(i as u32);
        for edge in st.edges {
            let target = state(edge.target)?;
            let mut guard = ab.ff();
            for Cube(lits) in edge.guard {
                let mut cube = ab.tt();
                for (name, v) in lits {
                    let f = ab.fluent(&name).ok_or(ExportError::UnknownFluent {
                        state: st.id,
                        fluent: name,
                    })?;
                    cube = cube.and(&ab.literal(f, v));
                }
                guard = guard.or(&cube);
            }
            if guard.is_false() {
                return Err(ExportError::EmptyGuard(st.id));
            }
            dfa.add_edge(from, guard, target);
        }
        names.extend(st.name);
    }
    if named == n {
        dfa.set_state_names(names);
    }
    dfa.validate()?;
    Ok(dfa)
}
