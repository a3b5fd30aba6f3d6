//! Reading version 1 of bolt's JSON format: explicit edges with guards as lists of cubes.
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
//! value they must have (its conjunction), `{}` being `true`. `name` is present on every state
//! or on none. Reading checks everything: fluent names, state numbering and ids, empty guards,
//! and finally the DFA invariants (disjoint, complete guards) through [`DfaBuilder`]; any input
//! yields a typed error, never a panic. bolt writes version 2 ([`super::json`]).
//!
//! [`DfaBuilder`]: crate::automaton::DfaBuilder

use std::fmt;

use serde::Deserialize;
use serde::de::{Deserializer, MapAccess, Visitor};

use super::ExportError;
use crate::alphabet::Alphabet;
use crate::automaton::{Dfa, InvalidDfa, StateId};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileDfa {
    #[serde(rename = "format")]
    _format: serde::de::IgnoredAny,
    #[serde(rename = "version")]
    _version: serde::de::IgnoredAny,
    fluents: Vec<String>,
    initial: u64,
    accepting: Vec<u64>,
    states: Vec<FileState>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileState {
    id: u64,
    #[serde(default)]
    name: Option<String>,
    edges: Vec<FileEdge>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileEdge {
    target: u64,
    guard: Vec<Cube>,
}

/// A conjunction of literals, kept in the order written (fluent order when bolt writes it).
struct Cube(Vec<(String, bool)>);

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

/// The DFA of a parsed version-1 document.
pub(super) fn build(file: FileDfa) -> Result<Dfa, ExportError> {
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
    let mut dfa = Dfa::builder(ab.clone(), n, state(file.initial)?);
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
    Ok(dfa.build()?)
}
