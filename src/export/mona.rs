//! MONA's `.dfa` text format (what `mona -w` and `dfaExport` write, and Syft / LydiaSyft read).
//!
//! ```text
//! MONA DFA
//! number of variables: 1
//! variables: a
//! orders: 2
//! states: 3
//! initial: 0
//! bdd nodes: 3
//! final: 0 -1 1
//! behaviour: 0 1 2
//! bdd:
//!  -1 1 0
//!  0 0 2
//!  -1 2 0
//! end
//! ```
//!
//! MONA keeps one shared multi-terminal BDD: `behaviour` gives each state's root, and each line
//! after `bdd:` is a node `var low high` (variable index, then the node numbers of its false and
//! true children) or a leaf `-1 state 0`. Nodes are numbered the way MONA numbers them on
//! export: states in order, each root visited depth-first, a node before its true child and its
//! true child before its false child, each node once. `final` gives each state's status, `1`
//! accepting, `-1` rejecting, `0` "don't care".
//!
//! What bolt emits, following LTLf2DFA's MONA output for LTLf: every fluent is a second-order
//! variable (`orders: 2`) with its bolt name (so names must be non-empty and free of white
//! space), in alphabet order, so fluent `i` is BDD index `i`. State 0 is MONA's dummy initial
//! state, with status `0` and every letter leading to bolt's initial state; bolt's state `s` is
//! MONA state `s + 1`. So MONA reads one arbitrary letter before the trace, as in LTLf2DFA.
//!
//! bolt's transition diagram is already such a shared multi-terminal BDD, so it is written as it
//! is (renumbered in MONA's order, with one leaf node per state reached): O(nodes + states).
//! MONA's format holds one automaton; a spec document's formulas go to one file each.

use std::io::Write;

use super::ExportError;
use super::text::push_num;
use crate::automaton::Dfa;
use crate::automaton::diagram::Ref;

/// The DFA in MONA's `.dfa` format, as a string (see [`write_mona`]).
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// let mona = bolt::export::to_mona(&d.build().unwrap()).unwrap();
/// assert!(mona.starts_with("MONA DFA\n"));
/// assert!(mona.contains("final: 0 -1\n"));
/// ```
pub fn to_mona(dfa: &Dfa) -> Result<String, ExportError> {
    let mut out = Vec::new();
    write_mona(&mut out, dfa)?;
    Ok(super::into_string(out))
}

/// A node of MONA's table: a leaf (MONA state) or one of bolt's diagram nodes.
#[derive(Clone, Copy)]
enum Entry {
    Leaf(u32),
    Node(u32),
}

/// Write the DFA in MONA's `.dfa` format, with MONA's dummy initial state (see the module
/// documentation). Fails on fluent names MONA cannot read, before writing anything.
pub fn write_mona<W: Write + ?Sized>(w: &mut W, dfa: &Dfa) -> Result<(), ExportError> {
    let ab = dfa.alphabet();
    if let Some(bad) = ab
        .names()
        .iter()
        .find(|n| n.is_empty() || n.chars().any(char::is_whitespace))
    {
        return Err(ExportError::MonaName(bad.clone()));
    }
    let b = dfa.backing();
    // MONA's roots: the dummy state's leaf (bolt's initial state), then every state's root;
    // leaves name MONA states (bolt's + 1).
    let leaf = |t: u32| Ref::leaf(t + 1);
    let roots: Vec<Ref> = std::iter::once(leaf(dfa.initial().0))
        .chain(b.roots.iter().map(|&r| r.target().map_or(r, leaf)))
        .collect();
    let child = |r: Ref| r.target().map_or(r, leaf);
    // Number in MONA's export order: preorder, true child before false child.
    let mut node_number = vec![u32::MAX; b.diagram.len()];
    let mut leaf_number = vec![u32::MAX; dfa.num_states() + 1];
    let mut order: Vec<Entry> = Vec::with_capacity(b.diagram.len() + dfa.num_states() + 1);
    let mut stack = Vec::new();
    for &r in &roots {
        stack.push(r);
        while let Some(r) = stack.pop() {
            let slot = match r.target() {
                Some(t) => &mut leaf_number[t as usize],
                None => &mut node_number[r.index()],
            };
            if *slot != u32::MAX {
                continue;
            }
            *slot = order.len() as u32;
            match r.target() {
                Some(t) => order.push(Entry::Leaf(t)),
                None => {
                    order.push(Entry::Node(r.index() as u32));
                    let n = b.diagram.node(r);
                    stack.push(child(n.lo));
                    stack.push(child(n.hi));
                }
            }
        }
    }
    let number = |r: Ref| match r.target() {
        Some(t) => leaf_number[t as usize],
        None => node_number[r.index()],
    };
    let mut buf = Vec::new();
    buf.extend_from_slice(b"MONA DFA\nnumber of variables: ");
    push_num(&mut buf, ab.len());
    buf.extend_from_slice(b"\nvariables:");
    for name in ab.names() {
        buf.push(b' ');
        buf.extend_from_slice(name.as_bytes());
    }
    buf.extend_from_slice(b"\norders:");
    for _ in ab.names() {
        buf.extend_from_slice(b" 2");
    }
    buf.extend_from_slice(b"\nstates: ");
    push_num(&mut buf, dfa.num_states() + 1);
    buf.extend_from_slice(b"\ninitial: 0\nbdd nodes: ");
    push_num(&mut buf, order.len());
    buf.extend_from_slice(b"\nfinal: 0");
    for s in dfa.states() {
        buf.extend_from_slice(if dfa.is_accepting(s) { b" 1" } else { b" -1" });
    }
    buf.extend_from_slice(b"\nbehaviour:");
    for &r in &roots {
        buf.push(b' ');
        push_num(&mut buf, number(r));
    }
    buf.extend_from_slice(b"\nbdd:\n");
    for e in &order {
        match *e {
            Entry::Leaf(s) => {
                buf.extend_from_slice(b" -1 ");
                push_num(&mut buf, s);
                buf.extend_from_slice(b" 0\n");
            }
            Entry::Node(i) => {
                let n = b.diagram.node(Ref::node(i));
                buf.push(b' ');
                push_num(&mut buf, n.var);
                buf.push(b' ');
                push_num(&mut buf, number(child(n.lo)));
                buf.push(b' ');
                push_num(&mut buf, number(child(n.hi)));
                buf.push(b'\n');
            }
        }
        if buf.len() > 1 << 16 {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    buf.extend_from_slice(b"end\n");
    w.write_all(&buf)?;
    Ok(())
}
