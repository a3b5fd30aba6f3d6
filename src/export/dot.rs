//! Graphviz DOT output.
//!
//! Layout: left to right, one circle per state labelled with its number (doublecircle when
//! accepting), the state's name (when the DFA has names) as its tooltip, an invisible `init`
//! node with an arrow to the initial state, and one edge per (state, target) labelled with a
//! disjunction of cubes read off the transition diagram (`a & !b | c`, `true`). Strings are
//! escaped for DOT's double-quoted strings, where a backslash starts an escape sequence.
//!
//! Several automata ([`DotSet`]) are one `digraph` with one `cluster_K` subgraph per automaton,
//! labelled with its name; node ids are then `"K.s"` (automaton K, state s) and `"K.init"`, so
//! one `dot` run renders every graph.

use std::io::{self, Write};

use super::text::{LabelStyle, push_num, quoted};
use crate::automaton::Dfa;
use crate::automaton::labels::Labeller;

/// The DFA as a Graphviz `digraph`, as a string (see [`write_dot`]).
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// let dot = bolt::export::to_dot(&d.build().unwrap());
/// assert!(dot.contains("0 -> 0 [label=\"true\"];"));
/// ```
pub fn to_dot(dfa: &Dfa) -> String {
    let mut out = Vec::new();
    write_dot(&mut out, dfa).expect("writing to a Vec does not fail");
    super::into_string(out)
}

/// Write the DFA as a Graphviz `digraph` to `w`, in one pass over its diagram.
pub fn write_dot<W: Write + ?Sized>(w: &mut W, dfa: &Dfa) -> io::Result<()> {
    w.write_all(b"digraph \"dfa\" {\n  rankdir=LR;\n  node [shape=circle];\n")?;
    body(w, dfa, None, "  ")?;
    w.write_all(b"}\n")
}

/// Several DFAs as one `digraph`, one cluster each: [`DotSet::new`] writes the header,
/// [`DotSet::add`] one automaton, [`DotSet::finish`] the end.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::export::DotSet;
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut b = Dfa::builder(ab.clone(), 1, StateId(0));
/// b.add_edge(StateId(0), ab.tt(), StateId(0));
/// let d = b.build().unwrap();
/// let mut out = Vec::new();
/// let mut set = DotSet::new(&mut out).unwrap();
/// set.add("first", &d).unwrap();
/// set.add("second", &d).unwrap();
/// set.finish().unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.contains("subgraph \"cluster_1\" {"));
/// assert!(text.contains("\"1.0\" -> \"1.0\" [label=\"true\"];"));
/// ```
pub struct DotSet<'w, W: Write + ?Sized> {
    w: &'w mut W,
    count: usize,
}

impl<'w, W: Write + ?Sized> DotSet<'w, W> {
    /// Start the graph.
    pub fn new(w: &'w mut W) -> io::Result<Self> {
        w.write_all(b"digraph \"dfas\" {\n  rankdir=LR;\n  node [shape=circle];\n")?;
        Ok(DotSet { w, count: 0 })
    }

    /// Add one automaton as a cluster labelled `name`.
    pub fn add(&mut self, name: &str, dfa: &Dfa) -> io::Result<()> {
        let k = self.count;
        self.count += 1;
        writeln!(self.w, "  subgraph \"cluster_{k}\" {{")?;
        writeln!(self.w, "    label={};", quoted(name, true))?;
        body(self.w, dfa, Some(k), "    ")?;
        self.w.write_all(b"  }\n")
    }

    /// End the graph.
    pub fn finish(self) -> io::Result<()> {
        self.w.write_all(b"}\n")
    }
}

/// The init node, states and edges, with node ids prefixed by the automaton's number.
fn body<W: Write + ?Sized>(
    w: &mut W,
    dfa: &Dfa,
    cluster: Option<usize>,
    indent: &str,
) -> io::Result<()> {
    let id = |buf: &mut Vec<u8>, s: Option<u32>| match (cluster, s) {
        (None, Some(s)) => push_num(buf, s),
        (None, None) => buf.extend_from_slice(b"init"),
        (Some(k), s) => {
            buf.push(b'"');
            push_num(buf, k);
            buf.push(b'.');
            match s {
                Some(s) => push_num(buf, s),
                None => buf.extend_from_slice(b"init"),
            }
            buf.push(b'"');
        }
    };
    let mut buf = Vec::new();
    buf.extend_from_slice(indent.as_bytes());
    id(&mut buf, None);
    buf.extend_from_slice(b" [label=\"\", shape=point, style=invis];\n");
    buf.extend_from_slice(indent.as_bytes());
    id(&mut buf, None);
    buf.extend_from_slice(b" -> ");
    id(&mut buf, Some(dfa.initial().0));
    buf.extend_from_slice(b";\n");
    for s in dfa.states() {
        buf.extend_from_slice(indent.as_bytes());
        id(&mut buf, Some(s.0));
        buf.extend_from_slice(b" [label=\"");
        push_num(&mut buf, s.0);
        buf.push(b'"');
        if dfa.is_accepting(s) {
            buf.extend_from_slice(b", shape=doublecircle");
        }
        if let Some(name) = dfa.state_name(s) {
            buf.extend_from_slice(b", tooltip=");
            buf.extend_from_slice(quoted(name, true).as_bytes());
        }
        buf.extend_from_slice(b"];\n");
        if buf.len() > 1 << 16 {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    let ab = dfa.alphabet();
    let spell = |v: usize, value: bool| {
        let name = quoted(ab.name(crate::alphabet::FluentId(v as u16)), true);
        let bare = &name[1..name.len() - 1];
        if value {
            bare.to_owned()
        } else {
            format!("!{bare}")
        }
    };
    let style = LabelStyle::new(ab.len(), spell, " & ", " | ", "true");
    let b = dfa.backing();
    let mut labeller = Labeller::new(b.diagram.len());
    for s in dfa.states() {
        labeller.state(&b.diagram, b.roots[s.index()], |t, cubes| {
            buf.extend_from_slice(indent.as_bytes());
            id(&mut buf, Some(s.0));
            buf.extend_from_slice(b" -> ");
            id(&mut buf, Some(t));
            buf.extend_from_slice(b" [label=\"");
            style.push(&mut buf, &cubes);
            buf.extend_from_slice(b"\"];\n");
            Ok::<(), io::Error>(())
        })?;
        w.write_all(&buf)?;
        buf.clear();
    }
    w.write_all(&buf)
}
