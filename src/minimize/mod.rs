//! Minimization of DFAs by partition refinement on BDD signatures.
//!
//! Two algorithms, selectable by [`Algorithm`], both giving the unique minimal complete DFA of the
//! reachable part (states renumbered breadth-first from the initial state):
//!
//! - **Moore**: every round, the signature of a state is its class plus, for every class it can
//!   reach, the union of the guards leading there (one canonical BDD per target class, interned
//!   to a small id). States with equal signatures stay together; rounds stop when no class
//!   splits. Cost per round O(edges × guard size); at most `states` rounds, usually few.
//! - **Hopcroft**: a splitter worklist — only the classes that have a predecessor in a class that
//!   just split are re-examined, and only their states are re-signed. Same result, less work on
//!   DFAs with many states and long chains.
//!
//! Guards are compared by identity of interned BDDs, never by enumerating letters.

use biodivine_lib_bdd::Bdd;
use rustc_hash::FxHashMap;

use crate::automaton::{Dfa, Edge, StateId};

/// Which refinement algorithm to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Algorithm {
    /// Round-based refinement of all states (MONA, Spot).
    Moore,
    /// Worklist refinement re-examining only the classes touched by a split.
    #[default]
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

/// Interns guards so signatures compare by small ids.
#[derive(Default)]
struct GuardTable {
    ids: FxHashMap<Bdd, u32>,
}

impl GuardTable {
    fn id(&mut self, g: Bdd) -> u32 {
        let next = self.ids.len() as u32;
        *self.ids.entry(g).or_insert(next)
    }
}

/// The signature of `s` under `class`: its own class and the interned union of guards per
/// target class, sorted by class.
fn signature(
    dfa: &Dfa,
    s: StateId,
    class: &[u32],
    guards: &mut GuardTable,
) -> (u32, Vec<(u32, u32)>) {
    let mut by_class: Vec<(u32, Bdd)> = Vec::new();
    for e in dfa.edges(s) {
        let c = class[e.target.index()];
        match by_class.iter_mut().find(|(k, _)| *k == c) {
            Some((_, g)) => *g = g.or(&e.guard),
            None => by_class.push((c, e.guard.clone())),
        }
    }
    by_class.sort_by_key(|(c, _)| *c);
    let sig = by_class
        .into_iter()
        .map(|(c, g)| (c, guards.id(g)))
        .collect();
    (class[s.index()], sig)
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
/// let mut d = Dfa::new(ab.clone(), 3, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(1));
/// d.add_edge(StateId(1), ab.tt(), StateId(2));
/// d.add_edge(StateId(2), ab.tt(), StateId(1));
/// d.set_accepting(StateId(1), true);
/// d.set_accepting(StateId(2), true);
/// assert_eq!(minimize(&d, Algorithm::Moore).num_states(), 2);
/// assert_eq!(minimize(&d, Algorithm::Hopcroft).num_states(), 2);
/// ```
pub fn minimize(dfa: &Dfa, algorithm: Algorithm) -> Dfa {
    let dfa = dfa.reachable_part();
    let class = match algorithm {
        Algorithm::Moore => moore(&dfa),
        Algorithm::Hopcroft => hopcroft(&dfa),
    };
    quotient(&dfa, &class)
}

fn initial_partition(dfa: &Dfa) -> (Vec<u32>, usize) {
    let any_acc = dfa.states().any(|s| dfa.is_accepting(s));
    let any_rej = dfa.states().any(|s| !dfa.is_accepting(s));
    let class: Vec<u32> = dfa
        .states()
        .map(|s| if dfa.is_accepting(s) && any_rej { 1 } else { 0 })
        .collect();
    (class, usize::from(any_acc) + usize::from(any_rej))
}

fn moore(dfa: &Dfa) -> Vec<u32> {
    let (mut class, mut count) = initial_partition(dfa);
    let mut guards = GuardTable::default();
    loop {
        let mut ids: FxHashMap<(u32, Vec<(u32, u32)>), u32> = FxHashMap::default();
        let mut next = Vec::with_capacity(class.len());
        for s in dfa.states() {
            let sig = signature(dfa, s, &class, &mut guards);
            let n = ids.len() as u32;
            next.push(*ids.entry(sig).or_insert(n));
        }
        let new_count = ids.len();
        class = next;
        if new_count == count {
            return class;
        }
        count = new_count;
    }
}

fn hopcroft(dfa: &Dfa) -> Vec<u32> {
    let n = dfa.num_states();
    let (mut class, count) = initial_partition(dfa);
    let mut preds: Vec<Vec<u32>> = vec![Vec::new(); n];
    for s in dfa.states() {
        for e in dfa.edges(s) {
            preds[e.target.index()].push(s.0);
        }
    }
    for p in &mut preds {
        p.sort_unstable();
        p.dedup();
    }
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); count];
    for s in 0..n {
        members[class[s] as usize].push(s as u32);
    }
    let mut guards = GuardTable::default();
    // Every class is examined once; afterwards a class is examined again only when a class it
    // points into has split, because only then can the signatures of its states change.
    let mut queued = vec![true; count];
    let mut work: Vec<u32> = (0..count as u32).collect();
    while let Some(c) = work.pop() {
        queued[c as usize] = false;
        if members[c as usize].len() < 2 {
            continue;
        }
        let mut groups: FxHashMap<Vec<(u32, u32)>, Vec<u32>> = FxHashMap::default();
        let mut order: Vec<Vec<(u32, u32)>> = Vec::new();
        for &s in &members[c as usize] {
            let (_, sig) = signature(dfa, StateId(s), &class, &mut guards);
            let entry = groups.entry(sig.clone()).or_default();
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

/// Build the quotient DFA of a partition and renumber it breadth-first.
fn quotient(dfa: &Dfa, class: &[u32]) -> Dfa {
    let count = class.iter().copied().max().map_or(0, |m| m as usize + 1);
    let mut representative: Vec<Option<StateId>> = vec![None; count];
    for s in dfa.states() {
        representative[class[s.index()] as usize].get_or_insert(s);
    }
    let initial = StateId(class[dfa.initial().index()]);
    let mut q = Dfa::new(dfa.alphabet().clone(), count, initial);
    let mut names = Vec::with_capacity(count);
    for (c, rep) in representative.iter().enumerate() {
        let Some(rep) = *rep else { continue };
        q.set_accepting(StateId(c as u32), dfa.is_accepting(rep));
        let mut out: Vec<Edge> = Vec::new();
        for e in dfa.edges(rep) {
            let t = StateId(class[e.target.index()]);
            match out.iter_mut().find(|x| x.target == t) {
                Some(x) => x.guard = x.guard.or(&e.guard),
                None => out.push(Edge {
                    guard: e.guard.clone(),
                    target: t,
                }),
            }
        }
        q.set_edges(StateId(c as u32), out);
        names.push(dfa.state_name(rep).map(str::to_owned));
    }
    if names.iter().all(Option::is_some) && names.len() == count {
        q.set_state_names(names.into_iter().flatten().collect());
    }
    q.reachable_part()
}
