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
//! The multi-terminal BDD of a state is built by walking all its guard BDDs at once: a tuple of
//! positions, one per edge, moves down on the smallest variable any of them tests; when one
//! guard reaches `true` the node is a leaf for its target. Nodes are shared (hash-consed) across
//! states. The cost is the size of the resulting MTBDD times the number of edges per state; no
//! letter is enumerated. On an overlapping DFA the first edge wins, as in
//! [`Dfa::step`](crate::automaton::Dfa::step); an incomplete state is an error.

use std::fmt::Write;

use biodivine_lib_bdd::BddPointer;
use rustc_hash::FxHashMap;

use super::ExportError;
use crate::automaton::{Dfa, InvalidDfa};

/// A node of the shared multi-terminal BDD.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Node {
    /// A MONA state.
    Leaf(u32),
    /// Test variable `var`; indices of the false and true children.
    Branch { var: u16, low: usize, high: usize },
}

/// Hash-consed multi-terminal BDD nodes.
#[derive(Default)]
struct Mtbdd {
    nodes: Vec<Node>,
    unique: FxHashMap<Node, usize>,
}

impl Mtbdd {
    fn make(&mut self, node: Node) -> usize {
        if let Node::Branch { low, high, .. } = node
            && low == high
        {
            return low;
        }
        if let Some(&i) = self.unique.get(&node) {
            return i;
        }
        self.nodes.push(node);
        self.unique.insert(node, self.nodes.len() - 1);
        self.nodes.len() - 1
    }

    /// The root of the MTBDD of one state of `dfa`, whose targets are shifted by one.
    fn state_root(
        &mut self,
        dfa: &Dfa,
        s: crate::automaton::StateId,
    ) -> Result<usize, ExportError> {
        let edges = dfa.edges(s);
        let guards: Vec<_> = edges.iter().map(|e| &e.guard).collect();
        let mut memo: FxHashMap<Vec<BddPointer>, usize> = FxHashMap::default();
        let root: Vec<BddPointer> = guards.iter().map(|g| g.root_pointer()).collect();
        // An explicit stack: the depth is the number of fluents, which may exceed what native
        // recursion can hold.
        let mut stack = vec![root.clone()];
        while let Some(key) = stack.pop() {
            if memo.contains_key(&key) {
                continue;
            }
            if let Some(i) = key.iter().position(|p| p.is_one()) {
                let leaf = self.make(Node::Leaf(edges[i].target.0 + 1));
                memo.insert(key, leaf);
                continue;
            }
            let top = key
                .iter()
                .zip(&guards)
                .filter(|(p, _)| !p.is_terminal())
                .map(|(&p, g)| g.var_of(p))
                .min()
                .ok_or(ExportError::Invalid(InvalidDfa::Incomplete(s.0)))?;
            let child = |high: bool| -> Vec<BddPointer> {
                key.iter()
                    .zip(&guards)
                    .map(|(&p, g)| {
                        if p.is_terminal() || g.var_of(p) != top {
                            p
                        } else if high {
                            g.high_link_of(p)
                        } else {
                            g.low_link_of(p)
                        }
                    })
                    .collect()
            };
            let (low, high) = (child(false), child(true));
            match (memo.get(&low), memo.get(&high)) {
                (Some(&l), Some(&h)) => {
                    let n = self.make(Node::Branch {
                        var: top.to_index() as u16,
                        low: l,
                        high: h,
                    });
                    memo.insert(key, n);
                }
                (l, h) => {
                    let (l_missing, h_missing) = (l.is_none(), h.is_none());
                    stack.push(key);
                    if l_missing {
                        stack.push(low);
                    }
                    if h_missing {
                        stack.push(high);
                    }
                }
            }
        }
        memo.get(&root)
            .copied()
            .ok_or(ExportError::Invalid(InvalidDfa::Incomplete(s.0)))
    }
}

/// The DFA in MONA's `.dfa` format, with MONA's dummy initial state (see the module
/// documentation). Fails on fluent names MONA cannot read and on incomplete states.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::new(ab.clone(), 1, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(0));
/// let mona = bolt::export::to_mona(&d).unwrap();
/// assert!(mona.starts_with("MONA DFA\n"));
/// assert!(mona.contains("final: 0 -1\n"));
/// ```
pub fn to_mona(dfa: &Dfa) -> Result<String, ExportError> {
    let ab = dfa.alphabet();
    if let Some(bad) = ab
        .names()
        .iter()
        .find(|n| n.is_empty() || n.chars().any(char::is_whitespace))
    {
        return Err(ExportError::MonaName(bad.clone()));
    }
    let mut mt = Mtbdd::default();
    let mut roots = vec![mt.make(Node::Leaf(dfa.initial().0 + 1))];
    for s in dfa.states() {
        roots.push(mt.state_root(dfa, s)?);
    }
    // Renumber in MONA's export order: preorder, true child before false child.
    let mut number = vec![usize::MAX; mt.nodes.len()];
    let mut order = Vec::with_capacity(mt.nodes.len());
    for &r in &roots {
        let mut stack = vec![r];
        while let Some(i) = stack.pop() {
            if number[i] != usize::MAX {
                continue;
            }
            number[i] = order.len();
            order.push(i);
            if let Node::Branch { low, high, .. } = mt.nodes[i] {
                stack.push(low);
                stack.push(high);
            }
        }
    }
    let mut out = String::new();
    out.push_str("MONA DFA\n");
    let _ = writeln!(out, "number of variables: {}", ab.len());
    out.push_str("variables:");
    for name in ab.names() {
        let _ = write!(out, " {name}");
    }
    out.push_str("\norders:");
    for _ in ab.names() {
        out.push_str(" 2");
    }
    let _ = write!(
        out,
        "\nstates: {}\ninitial: 0\nbdd nodes: {}\nfinal: 0",
        dfa.num_states() + 1,
        order.len()
    );
    for s in dfa.states() {
        out.push_str(if dfa.is_accepting(s) { " 1" } else { " -1" });
    }
    out.push_str("\nbehaviour:");
    for &r in &roots {
        let _ = write!(out, " {}", number[r]);
    }
    out.push_str("\nbdd:\n");
    for &i in &order {
        match mt.nodes[i] {
            Node::Leaf(s) => {
                let _ = writeln!(out, " -1 {s} 0");
            }
            Node::Branch { var, low, high } => {
                let _ = writeln!(out, " {var} {} {}", number[low], number[high]);
            }
        }
    }
    out.push_str("end\n");
    Ok(out)
}
