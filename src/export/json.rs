//! bolt's own JSON format for DFAs: the transition diagram itself, written by [`write_json`] and
//! read back by [`from_json`] into an equal [`Dfa`]; and documents of several named automata
//! ([`JsonSet`], read by [`read_automata`]). The format is described for users in
//! `docs/formats.md`; in short:
//!
//! ```json
//! {
//!   "format": "bolt-dfa",
//!   "version": 2,
//!   "fluents": ["a"],
//!   "initial": 0,
//!   "accepting": [false, true],
//!   "names": ["F a", "true"],
//!   "roots": [0, -2],
//!   "nodes": [
//!     [0, -1, -2]
//!   ]
//! }
//! ```
//!
//! `accepting` (and `names`, which is optional) has one entry per state, states numbered from 0.
//! A *reference* is an integer: `r ≥ 0` is node `r` (its index in `nodes`), `r < 0` is state
//! `−r − 1` (so `-1` is state 0). `roots[s]` is the reference where state `s`'s transition
//! function starts; a node `[v, lo, hi]` tests fluent `v` (its index in `fluents`) and continues
//! at `lo` when it is false and at `hi` when it is true, until a state is reached: the
//! successor. Nodes come children first (a node's children are states or earlier nodes) and
//! fluents increase along every path. bolt writes reduced, shared diagrams; a reader accepts any
//! diagram with these properties and reduces and shares it.
//!
//! A set: `{"format": "bolt-dfa-set", "version": 2, "automata": {"name": {"reward": 5.0, "dfa":
//! {…}}, …}}`, in document order (`reward` optional). Version 1 files (explicit edges with
//! guards as lists of cubes) are still read by [`from_json`] ([`super::json_v1`]).
//!
//! Reading checks everything and reports a typed [`ExportError`], never a panic. Writing is one
//! pass over the diagram: O(nodes + states), whatever the number of edges.

use std::fmt;
use std::io::{self, Write};
use std::sync::Arc;

use serde::Deserialize;
use serde::de::{Deserializer, MapAccess, Visitor};

use super::ExportError;
use super::text::push_num;
use crate::alphabet::Alphabet;
use crate::automaton::diagram::{Diagram, Ref};
use crate::automaton::{Dfa, InvalidDfa, StateId};

const FORMAT: &str = "bolt-dfa";
const SET_FORMAT: &str = "bolt-dfa-set";
const VERSION: u64 = 2;

/// The DFA in bolt's JSON format, as a string (see [`write_json`]).
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::export::{from_json, to_json};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let a = ab.literal(ab.fluent("a").unwrap(), true);
/// let mut b = Dfa::builder(ab.clone(), 2, StateId(0));
/// b.add_edge(StateId(0), a.not(), StateId(0));
/// b.add_edge(StateId(0), a.clone(), StateId(1));
/// b.add_edge(StateId(1), ab.tt(), StateId(1));
/// b.set_accepting(StateId(1), true);
/// let d = b.build().unwrap();
/// let text = to_json(&d);
/// assert!(text.contains("\"roots\": [0, -2]"));
/// assert_eq!(from_json(&text).unwrap(), d);
/// ```
pub fn to_json(dfa: &Dfa) -> String {
    let mut out = Vec::new();
    write_json(&mut out, dfa).expect("writing to a Vec does not fail");
    super::into_string(out)
}

/// Write the DFA in bolt's JSON format (version 2, see the module documentation) to `w`.
pub fn write_json<W: Write + ?Sized>(w: &mut W, dfa: &Dfa) -> io::Result<()> {
    write_document(w, dfa, "")?;
    w.write_all(b"\n")
}

fn json_string(text: &str) -> String {
    serde_json::to_string(text).expect("a string serializes")
}

/// A reference as written: node `i` is `i`, state `t` is `-t - 1`.
fn push_ref(buf: &mut Vec<u8>, r: Ref) {
    match r.target() {
        Some(t) => push_num(buf, -i64::from(t) - 1),
        None => push_num(buf, r.index()),
    }
}

/// The document object, its lines after the first indented by `indent`, without a final newline.
fn write_document<W: Write + ?Sized>(w: &mut W, dfa: &Dfa, indent: &str) -> io::Result<()> {
    let ab = dfa.alphabet();
    let b = dfa.backing();
    let mut buf = Vec::new();
    let line = |buf: &mut Vec<u8>, key: &str| {
        buf.extend_from_slice(indent.as_bytes());
        buf.extend_from_slice(b"  \"");
        buf.extend_from_slice(key.as_bytes());
        buf.extend_from_slice(b"\": ");
    };
    buf.extend_from_slice(b"{\n");
    line(&mut buf, "format");
    buf.extend_from_slice(json_string(FORMAT).as_bytes());
    buf.extend_from_slice(b",\n");
    line(&mut buf, "version");
    push_num(&mut buf, VERSION);
    buf.extend_from_slice(b",\n");
    line(&mut buf, "fluents");
    buf.push(b'[');
    for (i, f) in ab.names().iter().enumerate() {
        if i > 0 {
            buf.extend_from_slice(b", ");
        }
        buf.extend_from_slice(json_string(f).as_bytes());
    }
    buf.extend_from_slice(b"],\n");
    line(&mut buf, "initial");
    push_num(&mut buf, dfa.initial().0);
    buf.extend_from_slice(b",\n");
    line(&mut buf, "accepting");
    buf.push(b'[');
    for s in dfa.states() {
        if s.0 > 0 {
            buf.extend_from_slice(b", ");
        }
        buf.extend_from_slice(if dfa.is_accepting(s) {
            b"true"
        } else {
            b"false"
        });
    }
    buf.extend_from_slice(b"],\n");
    if dfa.has_state_names() {
        line(&mut buf, "names");
        buf.push(b'[');
        for s in dfa.states() {
            if s.0 > 0 {
                buf.extend_from_slice(b", ");
            }
            buf.extend_from_slice(json_string(dfa.state_name(s).unwrap_or_default()).as_bytes());
        }
        buf.extend_from_slice(b"],\n");
    }
    line(&mut buf, "roots");
    buf.push(b'[');
    for (s, &r) in b.roots.iter().enumerate() {
        if s > 0 {
            buf.extend_from_slice(b", ");
        }
        push_ref(&mut buf, r);
    }
    buf.extend_from_slice(b"],\n");
    line(&mut buf, "nodes");
    let nodes = b.diagram.nodes();
    if nodes.is_empty() {
        buf.extend_from_slice(b"[]\n");
    } else {
        buf.extend_from_slice(b"[\n");
        for (i, n) in nodes.iter().enumerate() {
            buf.extend_from_slice(indent.as_bytes());
            buf.extend_from_slice(b"    [");
            push_num(&mut buf, n.var);
            buf.extend_from_slice(b", ");
            push_ref(&mut buf, n.lo);
            buf.extend_from_slice(b", ");
            push_ref(&mut buf, n.hi);
            buf.push(b']');
            if i + 1 < nodes.len() {
                buf.push(b',');
            }
            buf.push(b'\n');
            if buf.len() > 1 << 16 {
                w.write_all(&buf)?;
                buf.clear();
            }
        }
        buf.extend_from_slice(indent.as_bytes());
        buf.extend_from_slice(b"  ]\n");
    }
    buf.extend_from_slice(indent.as_bytes());
    buf.push(b'}');
    w.write_all(&buf)
}

/// Several named DFAs (with optional rewards) as one `bolt-dfa-set` document:
/// [`JsonSet::new`] writes the head, [`JsonSet::add`] one automaton, [`JsonSet::finish`] the
/// end. Names must be distinct for the document to read back.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::export::{JsonSet, read_automata};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut b = Dfa::builder(ab.clone(), 1, StateId(0));
/// b.add_edge(StateId(0), ab.tt(), StateId(0));
/// let d = b.build().unwrap();
/// let mut out = Vec::new();
/// let mut set = JsonSet::new(&mut out).unwrap();
/// set.add("never", Some(2.5), &d).unwrap();
/// set.add("again", None, &d.complement()).unwrap();
/// set.finish().unwrap();
/// let back = read_automata(std::str::from_utf8(&out).unwrap()).unwrap();
/// assert_eq!((back[0].name.as_str(), back[0].reward), ("never", Some(2.5)));
/// assert_eq!(back[1].dfa, d.complement());
/// ```
pub struct JsonSet<'w, W: Write + ?Sized> {
    w: &'w mut W,
    count: usize,
}

impl<'w, W: Write + ?Sized> JsonSet<'w, W> {
    /// Start the document.
    pub fn new(w: &'w mut W) -> io::Result<Self> {
        write!(
            w,
            "{{\n  \"format\": {},\n  \"version\": {VERSION},\n  \"automata\": {{",
            json_string(SET_FORMAT)
        )?;
        Ok(JsonSet { w, count: 0 })
    }

    /// Add one automaton under `name`, with its reward if it has one.
    pub fn add(&mut self, name: &str, reward: Option<f64>, dfa: &Dfa) -> io::Result<()> {
        let sep = if self.count == 0 { "" } else { "," };
        self.count += 1;
        write!(self.w, "{sep}\n    {}: {{\n", json_string(name))?;
        if let Some(r) = reward {
            let r = serde_json::to_string(&r).map_err(io::Error::other)?;
            writeln!(self.w, "      \"reward\": {r},")?;
        }
        self.w.write_all(b"      \"dfa\": ")?;
        write_document(self.w, dfa, "      ")?;
        self.w.write_all(b"\n    }")
    }

    /// End the document.
    pub fn finish(self) -> io::Result<()> {
        if self.count == 0 {
            self.w.write_all(b"}\n}\n")
        } else {
            self.w.write_all(b"\n  }\n}\n")
        }
    }
}

/// One automaton of a document: its name, reward (a spec's formulas have one) and DFA.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedDfa {
    /// The name (`formula` for a document of one bare DFA).
    pub name: String,
    /// The reward, when the document gives one.
    pub reward: Option<f64>,
    /// The DFA.
    pub dfa: Dfa,
}

/// The `format` and `version` fields, read before the rest so that a file of another kind or
/// version gets that error rather than a complaint about its shape.
#[derive(Deserialize)]
struct Head {
    #[serde(default)]
    format: Option<serde_json::Value>,
    #[serde(default)]
    version: Option<serde_json::Value>,
}

fn head(text: &str, formats: &[&str]) -> Result<(String, u64), ExportError> {
    let head: Head = serde_json::from_str(text).map_err(|e| ExportError::Json(e.to_string()))?;
    let format = match head.format {
        Some(serde_json::Value::String(f)) => f,
        _ => return Err(ExportError::Json("missing string field `format`".into())),
    };
    if !formats.contains(&format.as_str()) {
        return Err(ExportError::Format(format));
    }
    match head.version.as_ref().and_then(serde_json::Value::as_u64) {
        Some(v) => Ok((format, v)),
        None => Err(ExportError::Json("missing integer field `version`".into())),
    }
}

/// Read a `bolt-dfa` document, version 2 (as [`write_json`] writes it) or version 1, checking
/// it completely.
///
/// ```
/// use bolt::export::{from_json, ExportError};
/// let text = r#"{"format": "bolt-dfa", "version": 2, "fluents": ["a"], "initial": 0,
///   "accepting": [false], "roots": [0], "nodes": [[1, -1, -1]]}"#;
/// assert!(matches!(from_json(text), Err(ExportError::BadNode { node: 0, .. })));
/// ```
pub fn from_json(text: &str) -> Result<Dfa, ExportError> {
    match head(text, &[FORMAT])? {
        (_, 1) => {
            let file: super::json_v1::FileDfa =
                serde_json::from_str(text).map_err(|e| ExportError::Json(e.to_string()))?;
            super::json_v1::build(file)
        }
        (_, VERSION) => {
            let file: FileDfa =
                serde_json::from_str(text).map_err(|e| ExportError::Json(e.to_string()))?;
            build(file)
        }
        (_, v) => Err(ExportError::Version(v)),
    }
}

/// Read a `bolt-dfa-set` document (every automaton, in document order), or a single `bolt-dfa`
/// document as one automaton named `formula` without reward.
pub fn read_automata(text: &str) -> Result<Vec<NamedDfa>, ExportError> {
    let (format, version) = head(text, &[FORMAT, SET_FORMAT])?;
    if format == FORMAT {
        return Ok(vec![NamedDfa {
            name: "formula".into(),
            reward: None,
            dfa: from_json(text)?,
        }]);
    }
    if version != VERSION {
        return Err(ExportError::Version(version));
    }
    let file: FileSet = serde_json::from_str(text).map_err(|e| ExportError::Json(e.to_string()))?;
    let mut out: Vec<NamedDfa> = Vec::with_capacity(file.automata.0.len());
    for (name, entry) in file.automata.0 {
        if out.iter().any(|d| d.name == name) {
            return Err(ExportError::DuplicateName(name));
        }
        if entry.dfa.format != FORMAT {
            return Err(ExportError::Format(entry.dfa.format));
        }
        if entry.dfa.version != VERSION {
            return Err(ExportError::Version(entry.dfa.version));
        }
        out.push(NamedDfa {
            name,
            reward: entry.reward,
            dfa: build(entry.dfa)?,
        });
    }
    Ok(out)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDfa {
    format: String,
    version: u64,
    fluents: Vec<String>,
    initial: u64,
    accepting: Vec<bool>,
    #[serde(default)]
    names: Option<Vec<String>>,
    roots: Vec<i64>,
    nodes: Vec<(u64, i64, i64)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSet {
    #[serde(rename = "format")]
    _format: serde::de::IgnoredAny,
    #[serde(rename = "version")]
    _version: serde::de::IgnoredAny,
    automata: Entries,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileEntry {
    #[serde(default)]
    reward: Option<f64>,
    dfa: FileDfa,
}

/// The automata of a set, in document order.
struct Entries(Vec<(String, FileEntry)>);

impl<'de> Deserialize<'de> for Entries {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct EntriesVisitor;
        impl<'de> Visitor<'de> for EntriesVisitor {
            type Value = Entries;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object from automaton names to automata")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entries, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry::<String, FileEntry>()? {
                    entries.push(entry);
                }
                Ok(Entries(entries))
            }
        }
        deserializer.deserialize_map(EntriesVisitor)
    }
}

/// The DFA of a parsed version-2 document: every reference and variable checked, nodes reduced
/// and shared as they are read (children first).
fn build(file: FileDfa) -> Result<Dfa, ExportError> {
    let ab = Arc::new(Alphabet::new(&file.fluents)?);
    let n = file.accepting.len();
    if n == 0 {
        return Err(ExportError::Invalid(InvalidDfa::NoStates));
    }
    if file.initial >= n as u64 {
        return Err(ExportError::BadState(file.initial));
    }
    let length = |field, found| ExportError::Length {
        field,
        found,
        states: n,
    };
    if file.roots.len() != n {
        return Err(length("roots", file.roots.len()));
    }
    if let Some(names) = &file.names
        && names.len() != n
    {
        return Err(length("names", names.len()));
    }
    let mut diagram = Diagram::default();
    let mut refs: Vec<Ref> = Vec::with_capacity(file.nodes.len());
    let mut vars: Vec<u16> = Vec::with_capacity(file.nodes.len());
    let resolve = |r: i64, refs: &[Ref]| -> Option<(Ref, Option<usize>)> {
        if r >= 0 {
            let i = usize::try_from(r).ok()?;
            refs.get(i).map(|&x| (x, Some(i)))
        } else {
            let t = u64::try_from(-(r + 1)).ok()?;
            (t < n as u64).then(|| (Ref::leaf(t as u32), None))
        }
    };
    for (i, &(var, lo, hi)) in file.nodes.iter().enumerate() {
        let bad = |problem| ExportError::BadNode {
            node: i as u64,
            problem,
        };
        if var >= ab.len() as u64 {
            return Err(bad("tests a variable that is not a fluent"));
        }
        let var = var as u16;
        let mut children = [Ref::leaf(0); 2];
        for (slot, r) in children.iter_mut().zip([lo, hi]) {
            let (child, node) = resolve(r, &refs)
                .ok_or(bad("a child names neither an earlier node nor a state"))?;
            if let Some(node) = node
                && vars[node] <= var
            {
                return Err(bad("a child does not test a later fluent"));
            }
            *slot = child;
        }
        vars.push(var);
        refs.push(diagram.mk(var, children[0], children[1]));
    }
    let mut roots = Vec::with_capacity(n);
    for (s, &r) in file.roots.iter().enumerate() {
        let (root, _) = resolve(r, &refs).ok_or(ExportError::BadRoot {
            state: s as u64,
            root: r,
        })?;
        roots.push(root);
    }
    let diagram = diagram.reachable_from(&mut roots);
    let dfa = Dfa::from_parts(
        ab,
        diagram,
        roots,
        file.accepting,
        StateId(file.initial as u32),
        file.names,
    );
    Ok(dfa)
}
