//! Minimization of DFAs by partition refinement on decision-diagram signatures.
//!
//! Minimization works on the shared transition diagram of
//! the crate-internal `SharedDfa` (one multi-terminal diagram per state, leaves are
//! targets, nodes hash-consed across states). The signature of a state under a partition is
//! its diagram with every leaf renamed to the leaf's class, rebuilt in a hash-consed table: two
//! states have the same signature iff they send every letter to the same class, and that test
//! is one integer comparison. Letters are never enumerated and no guard BDD is built.
//!
//! Two algorithms, selectable by [`Algorithm`], both giving the unique minimal complete DFA of the
//! reachable part (states renumbered breadth-first from the initial state):
//!
//! - **Moore**: every round relabels the whole shared table in one pass, children first
//!   (O(diagram nodes) per round); states with equal (class, signature) stay together; rounds
//!   stop when no class splits. Few rounds on most translations, up to `states` on chains.
//! - **Hopcroft**: a splitter worklist — only the classes that have a predecessor in a class that
//!   just split are re-examined, and only their states are re-signed (O(own diagram) each). Same
//!   result, less work on DFAs with long chains.

use rustc_hash::FxHashMap;

use crate::automaton::Dfa;
use crate::automaton::diagram::{Diagram, Ref, SharedDfa, Walk};

/// Which refinement algorithm to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Algorithm {
    /// Round-based refinement of all states (MONA, Spot); the default: on shared diagrams one
    /// round is one pass over the node table, which measured faster than the worklist on every
    /// family where minimization takes long (docs/scaling.md).
    #[default]
    Moore,
    /// Worklist refinement re-examining only the classes touched by a split (faster on long
    /// chains of states, such as `X[!]^n p`).
    Hopcroft,
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "moore" => Ok(Algorithm::Moore),
            "hopcroft" => Ok(Algorithm::Hopcroft),
            o => Err(format!(
                "unknown minimization `{o}` (expected moore or hopcroft)"
            )),
        }
    }
}

/// The minimal DFA equivalent to `dfa` (which must be valid).
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::minimize::{minimize, Algorithm};
/// // Two accepting states that behave alike collapse into one.
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::builder(ab.clone(), 3, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(1));
/// d.add_edge(StateId(1), ab.tt(), StateId(2));
/// d.add_edge(StateId(2), ab.tt(), StateId(1));
/// d.set_accepting(StateId(1), true);
/// d.set_accepting(StateId(2), true);
/// let d = d.build().unwrap();
/// assert_eq!(minimize(&d, Algorithm::Moore).num_states(), 2);
/// assert_eq!(minimize(&d, Algorithm::Hopcroft).num_states(), 2);
/// ```
pub fn minimize(dfa: &Dfa, algorithm: Algorithm) -> Dfa {
    minimize_shared(SharedDfa::from_dfa(dfa), algorithm).into_dfa(dfa.alphabet())
}

/// The minimal DFA of a shared-diagram DFA. Unreachable states may be present: they are
/// classified like the others, and [`SharedDfa::into_dfa`] keeps only what the initial state
/// reaches.
pub(crate) fn minimize_shared(dfa: SharedDfa, algorithm: Algorithm) -> SharedDfa {
    let class = match algorithm {
        Algorithm::Moore => moore(&dfa),
        Algorithm::Hopcroft => hopcroft(&dfa),
    };
    if distinct_count(&class) == dfa.num_states() {
        renumbered(dfa, &class)
    } else {
        quotient(&dfa, &class)
    }
}

/// How many distinct classes `class` uses.
fn distinct_count(class: &[u32]) -> usize {
    let mut seen = vec![false; class.len()];
    let mut count = 0;
    for &c in class {
        if let Some(slot) = seen.get_mut(c as usize)
            && !*slot
        {
            *slot = true;
            count += 1;
        }
    }
    count
}

/// The quotient of a partition with one state per class (the DFA was minimal already): state
/// `s` becomes state `class[s]`, and the shared table is kept with its leaves renamed in place
/// (an injective renaming keeps it reduced and hash-consed), where [`quotient`] would rebuild it
/// node by node through a unique table — a whole pass over tables of 10^8 nodes on the
/// conjunction families, whose products are all minimal.
fn renumbered(dfa: SharedDfa, class: &[u32]) -> SharedDfa {
    let n = dfa.num_states();
    let leaf = |r: Ref| r.target().map_or(r, |t| Ref::leaf(class[t as usize]));
    let mut roots = vec![Ref::leaf(0); n];
    let mut accepting = vec![false; n];
    for s in 0..n {
        roots[class[s] as usize] = leaf(dfa.roots[s]);
        accepting[class[s] as usize] = dfa.accepting[s];
    }
    let names = dfa.names.map(|names| {
        let mut out = vec![String::new(); n];
        for (s, name) in names.into_iter().enumerate() {
            out[class[s] as usize] = name;
        }
        out
    });
    SharedDfa {
        diagram: dfa.diagram.with_leaves_renamed(|t| class[t as usize]),
        roots,
        accepting,
        initial: class[dfa.initial as usize],
        names,
    }
}

fn initial_partition(dfa: &SharedDfa) -> (Vec<u32>, usize) {
    let any_acc = dfa.accepting.iter().any(|&a| a);
    let any_rej = dfa.accepting.iter().any(|&a| !a);
    let class: Vec<u32> = dfa
        .accepting
        .iter()
        .map(|&a| if a && any_rej { 1 } else { 0 })
        .collect();
    (class, usize::from(any_acc) + usize::from(any_rej))
}

/// A child under the current classes: a leaf renamed to its class, or a node's relabelling.
fn relabel(mapped: &[Ref], class: &[u32], r: Ref) -> Ref {
    match r.target() {
        Some(t) => Ref::leaf(class[t as usize]),
        None => mapped[r.index()],
    }
}

/// The whole shared table with leaves renamed to classes, into `table` (emptied first), in one
/// pass, children first (so sub-diagrams shared by several states are relabelled once);
/// `mapped[i]` receives node `i`'s relabelling.
fn relabel_all(dfa: &SharedDfa, class: &[u32], mapped: &mut [Ref], table: &mut Diagram) {
    table.clear();
    for (i, n) in dfa.diagram.nodes().iter().enumerate() {
        let lo = relabel(mapped, class, n.lo);
        let hi = relabel(mapped, class, n.hi);
        mapped[i] = table.mk(n.var, lo, hi);
    }
}

fn moore(dfa: &SharedDfa) -> Vec<u32> {
    let (mut class, mut count) = initial_partition(dfa);
    let nodes = dfa.diagram.nodes();
    let mut mapped: Vec<Ref> = vec![Ref::leaf(0); nodes.len()];
    // Reused by every round: memory allocated afresh is page-faulted in again (see
    // `translate::pages`); a class vector allocated per round was a fifth of the page faults of
    // nth_last n = 22 (25 rounds). The table is not reserved at the shared table's size, which
    // a round can reach: on conj_f n = 22 that cost 0.5 GB more (a round's table there ends at
    // one node per state, a twelfth of the shared table).
    let mut table = Diagram::default();
    let mut ids = Signatures::with_capacity(nodes.len() + class.len(), class.len());
    let mut next = Vec::with_capacity(class.len());
    loop {
        // One pass over the shared table, children first, relabels every state's diagram at
        // once: equal relabelled roots mean equal transitions up to the current classes.
        // Only equality of the relabelled roots matters, so the table itself is not kept.
        relabel_all(dfa, &class, &mut mapped, &mut table);
        ids.reset(table.len() + count);
        next.clear();
        for (s, &root) in dfa.roots.iter().enumerate() {
            // A relabelled root is a node of `table` or a leaf naming a class (< count).
            let r = relabel(&mapped, &class, root);
            let slot = r.target().map_or(r.index(), |c| table.len() + c as usize);
            next.push(ids.id(slot, class[s]));
        }
        let new_count = ids.len();
        std::mem::swap(&mut class, &mut next);
        // Stable when no class split, or when every state is alone in its class (nothing is
        // left to split: this saves the confirming round on DFAs that were minimal already).
        if new_count == count || new_count == class.len() {
            return class;
        }
        count = new_count;
    }
}

/// The numbering of one Moore round: (class, relabelled root) pairs get ids in order of first
/// appearance. Roots index a dense head array (they are nodes of the round's table or class
/// leaves), each the start of a chain of the classes seen with that root. A chain holds at most
/// two classes: states split by an earlier round's signatures have different signatures under
/// every finer partition, so states with one relabelled root were only ever told apart by the
/// initial partition, acceptance. No hashing: on the 8·10^6 states of nth_last n = 22 the hash
/// map it replaces was most of minimization.
struct Signatures {
    head: Vec<u32>,
    /// Entry `i` is the pair with id `i`: its class and the next entry of its root's chain.
    entries: Vec<(u32, u32)>,
}

const NONE: u32 = u32::MAX;

impl Signatures {
    /// Signatures for rounds of at most `slots` roots and `states` states, without growing.
    fn with_capacity(slots: usize, states: usize) -> Signatures {
        Signatures {
            head: Vec::with_capacity(slots),
            entries: Vec::with_capacity(states),
        }
    }

    fn reset(&mut self, slots: usize) {
        self.head.clear();
        self.head.resize(slots, NONE);
        self.entries.clear();
    }

    fn id(&mut self, slot: usize, class: u32) -> u32 {
        let mut e = self.head[slot];
        while e != NONE {
            let (c, next) = self.entries[e as usize];
            if c == class {
                return e;
            }
            e = next;
        }
        let id = self.entries.len() as u32;
        self.entries.push((class, self.head[slot]));
        self.head[slot] = id;
        id
    }

    fn len(&self) -> usize {
        self.entries.len()
    }
}

/// Signs states: the signature of a state under `class` is its diagram with leaves renamed to
/// classes, as a reference into a table kept across calls (class ids never change meaning for
/// the states that keep them, and equal references mean equal signatures). The memo of one
/// call is a stamped array over the diagram's nodes, so starting a call costs nothing.
struct Signer {
    memo: Vec<Ref>,
    stamp: Vec<u32>,
    generation: u32,
    stack: Vec<(Ref, bool)>,
}

impl Signer {
    fn new(nodes: usize) -> Signer {
        Signer {
            memo: vec![Ref::leaf(0); nodes],
            stamp: vec![0; nodes],
            generation: 0,
            stack: Vec::new(),
        }
    }

    fn sign(&mut self, dfa: &SharedDfa, s: usize, class: &[u32], table: &mut Diagram) -> Ref {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|x| *x = 0);
            self.generation = 1;
        }
        let g = self.generation;
        let leaf = |r: Ref| r.target().map(|t| Ref::leaf(class[t as usize]));
        if let Some(v) = leaf(dfa.roots[s]) {
            return v;
        }
        self.stack.clear();
        self.stack.push((dfa.roots[s], false));
        let mut result = Ref::leaf(0);
        while let Some((r, expanded)) = self.stack.pop() {
            let i = r.index();
            if self.stamp[i] == g {
                result = self.memo[i];
                continue;
            }
            let n = dfa.diagram.node(r);
            if !expanded {
                self.stack.push((r, true));
                for c in [n.hi, n.lo] {
                    if c.target().is_none() && self.stamp[c.index()] != g {
                        self.stack.push((c, false));
                    }
                }
                continue;
            }
            let get = |c: Ref, this: &Signer| leaf(c).unwrap_or_else(|| this.memo[c.index()]);
            let (lo, hi) = (get(n.lo, self), get(n.hi, self));
            let v = table.mk(n.var, lo, hi);
            self.memo[i] = v;
            self.stamp[i] = g;
            result = v;
        }
        result
    }
}

fn hopcroft(dfa: &SharedDfa) -> Vec<u32> {
    let n = dfa.num_states();
    let (mut class, count) = initial_partition(dfa);
    let mut preds: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut walk = Walk::new(dfa.diagram.len());
    for s in 0..n {
        for t in dfa.targets(s, &mut walk) {
            preds[t as usize].push(s as u32);
        }
    }
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); count];
    for s in 0..n {
        members[class[s] as usize].push(s as u32);
    }
    let mut table = Diagram::default();
    let mut signer = Signer::new(dfa.diagram.len());
    // Every class is examined once; afterwards a class is examined again only when a class it
    // points into has split, because only then can the signatures of its states change.
    let mut queued = vec![true; count];
    let mut work: Vec<u32> = (0..count as u32).collect();
    while let Some(c) = work.pop() {
        queued[c as usize] = false;
        if members[c as usize].len() < 2 {
            continue;
        }
        let mut groups: FxHashMap<Ref, Vec<u32>> = FxHashMap::default();
        let mut order: Vec<Ref> = Vec::new();
        for &s in &members[c as usize] {
            let sig = signer.sign(dfa, s as usize, &class, &mut table);
            let entry = groups.entry(sig).or_default();
            if entry.is_empty() {
                order.push(sig);
            }
            entry.push(s);
        }
        if groups.len() < 2 {
            continue;
        }
        let mut parts = order.into_iter().filter_map(|sig| groups.remove(&sig));
        let Some(keep) = parts.next() else { continue };
        members[c as usize] = keep;
        let mut touched: Vec<u32> = Vec::new();
        for part in parts {
            let new_c = members.len() as u32;
            for &s in &part {
                class[s as usize] = new_c;
            }
            members.push(part);
            queued.push(false);
            touched.push(new_c);
        }
        touched.push(c);
        for t in touched {
            for &s in &members[t as usize] {
                for &p in &preds[s as usize] {
                    let pc = class[p as usize] as usize;
                    if !queued[pc] {
                        queued[pc] = true;
                        work.push(pc as u32);
                    }
                }
            }
        }
    }
    class
}

/// The quotient of a partition: one state per class, its diagram that of any member with
/// leaves renamed to classes (all members agree, the partition being stable). The relabelled
/// table may keep nodes that only states of merged classes used; they are never visited.
fn quotient(dfa: &SharedDfa, class: &[u32]) -> SharedDfa {
    let count = class.iter().copied().max().map_or(0, |m| m as usize + 1);
    let mut representative: Vec<Option<usize>> = vec![None; count];
    for s in 0..dfa.num_states() {
        representative[class[s] as usize].get_or_insert(s);
    }
    let mut mapped = vec![Ref::leaf(0); dfa.diagram.len()];
    let mut out = SharedDfa {
        initial: class[dfa.initial as usize],
        ..SharedDfa::default()
    };
    relabel_all(dfa, class, &mut mapped, &mut out.diagram);
    let mut names = Vec::with_capacity(count);
    for rep in representative.into_iter().flatten() {
        out.roots.push(relabel(&mapped, class, dfa.roots[rep]));
        out.accepting.push(dfa.accepting[rep]);
        if let Some(n) = &dfa.names {
            names.push(n[rep].clone());
        }
    }
    if dfa.names.is_some() {
        out.names = Some(names);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::automaton::StateId;
    use crate::syntax::{Arena, Dialect, parse_formula};
    use crate::translate::{TranslateConfig, translate};

    /// On a minimal DFA (one class per state), renaming the leaves in place must give the very
    /// DFA that rebuilding the table through the unique table gives: same states, same
    /// acceptance, same successor on every letter, whatever the numbering of the classes.
    #[test]
    fn renaming_a_minimal_dfa_in_place_equals_rebuilding_its_quotient() {
        for text in [
            "F a & G(b -> X[!] c)",
            "a U (b U c)",
            "G(a -> F b) & G(b -> F c)",
            "F(a & X[!] X[!] b) | G c",
        ] {
            let mut arena = Arena::new();
            let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
            let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
            let shared = SharedDfa::from_dfa(&dfa);
            assert_eq!(
                distinct_count(&moore(&shared)),
                shared.num_states(),
                "{text}"
            );
            // Moore numbers a discrete partition in state order; reversed, the renaming is
            // not the identity (Hopcroft's numbering need not be either).
            let n = shared.num_states() as u32;
            let class: Vec<u32> = (0..n).rev().collect();
            let alphabet = dfa.alphabet();
            let rebuilt = quotient(&shared, &class).into_dfa(alphabet);
            let renamed = renumbered(shared, &class).into_dfa(alphabet);
            assert_eq!(renamed.num_states(), rebuilt.num_states(), "{text}");
            assert_eq!(renamed.initial(), rebuilt.initial());
            let k = alphabet.len();
            for s in 0..renamed.num_states() {
                let s = StateId(s as u32);
                assert_eq!(renamed.is_accepting(s), rebuilt.is_accepting(s), "{text}");
                for bits in 0..1u32 << k {
                    let letter: Vec<bool> = (0..k).map(|i| bits >> i & 1 == 1).collect();
                    assert_eq!(
                        renamed.step(s, &letter),
                        rebuilt.step(s, &letter),
                        "{text}: state {s:?}, letter {letter:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn distinct_count_counts_each_class_once() {
        assert_eq!(distinct_count(&[0, 2, 2, 1, 0]), 3);
        assert_eq!(distinct_count(&[]), 0);
    }
}
