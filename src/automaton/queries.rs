//! Graph queries on a [`Dfa`]: sinks, distances to acceptance, emptiness, shortest witnesses.
//!
//! They run on the transition diagram read backwards: a vertex per node and per state, an arc
//! from each child to its node and from each root to its state. A node can reach acceptance
//! in as many letters as its best leaf, and a state in one more letter than its root (or none,
//! if accepting), so distances are a breadth-first search with 0/1 arc weights (0 inside the
//! diagram, 1 into a state). Cost: O(nodes + states) time and memory; no edge is listed and no
//! letter enumerated. A witness letter is read off one path of a state's diagram.

use std::collections::VecDeque;

use rustc_hash::FxHashSet;

use super::diagram::Ref;
use super::{Dfa, StateId};

/// Shortest number of letters from each state to an accepting state (`None`: acceptance is
/// unreachable, the state is a rejecting sink region).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Distances(pub Vec<Option<u32>>);

impl Distances {
    /// The distance of one state.
    pub fn of(&self, s: StateId) -> Option<u32> {
        self.0[s.index()]
    }
}

/// The diagram read backwards, as compressed adjacency lists: vertices `0 .. nodes` are the
/// nodes, `nodes + s` is state `s` (as a state and as a leaf).
struct Reverse {
    nodes: usize,
    start: Vec<u32>,
    preds: Vec<u32>,
}

impl Reverse {
    fn of(dfa: &Dfa) -> Reverse {
        let b = dfa.backing();
        let nodes = b.diagram.nodes();
        let n = nodes.len();
        let vertex = |r: Ref| match r.target() {
            Some(t) => n + t as usize,
            None => r.index(),
        };
        let arcs = || {
            let inner = nodes
                .iter()
                .enumerate()
                .flat_map(move |(i, node)| [(vertex(node.lo), i), (vertex(node.hi), i)]);
            let roots = b
                .roots
                .iter()
                .enumerate()
                .map(move |(s, &r)| (vertex(r), n + s));
            inner.chain(roots)
        };
        let mut start = vec![0u32; n + b.roots.len() + 1];
        for (to, _) in arcs() {
            start[to + 1] += 1;
        }
        for v in 0..n + b.roots.len() {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut preds = vec![0u32; start[n + b.roots.len()] as usize];
        for (to, from) in arcs() {
            preds[fill[to] as usize] = from as u32;
            fill[to] += 1;
        }
        Reverse {
            nodes: n,
            start,
            preds,
        }
    }

    fn preds(&self, v: usize) -> &[u32] {
        &self.preds[self.start[v] as usize..self.start[v + 1] as usize]
    }

    /// Which states reach one of `from` (themselves included).
    fn reaching(&self, states: usize, from: impl Iterator<Item = StateId>) -> Vec<bool> {
        let mut seen = vec![false; self.nodes + states];
        let mut stack: Vec<usize> = from.map(|s| self.nodes + s.index()).collect();
        for &v in &stack {
            seen[v] = true;
        }
        while let Some(v) = stack.pop() {
            for &u in self.preds(v) {
                if !seen[u as usize] {
                    seen[u as usize] = true;
                    stack.push(u as usize);
                }
            }
        }
        seen.split_off(self.nodes)
    }
}

impl Dfa {
    /// Shortest distance (in letters) from every state to acceptance.
    ///
    /// ```
    /// # use std::sync::Arc;
    /// # use bolt::{alphabet::Alphabet, automaton::{Dfa, StateId}};
    /// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    /// let mut b = Dfa::builder(ab.clone(), 2, StateId(0));
    /// b.add_edge(StateId(0), ab.tt(), StateId(1));
    /// b.add_edge(StateId(1), ab.tt(), StateId(1));
    /// b.set_accepting(StateId(1), true);
    /// let d = b.build().unwrap();
    /// assert_eq!(d.distances_to_acceptance().0, vec![Some(1), Some(0)]);
    /// ```
    pub fn distances_to_acceptance(&self) -> Distances {
        let rev = Reverse::of(self);
        let n = rev.nodes;
        let mut dist = vec![u32::MAX; n + self.num_states()];
        let mut queue = VecDeque::new();
        for s in self.states().filter(|&s| self.is_accepting(s)) {
            dist[n + s.index()] = 0;
            queue.push_back(n + s.index());
        }
        while let Some(v) = queue.pop_front() {
            let d = dist[v];
            for &u in rev.preds(v) {
                let u = u as usize;
                let into_state = u >= n;
                let du = d + u32::from(into_state);
                if du < dist[u] {
                    dist[u] = du;
                    if into_state {
                        queue.push_back(u);
                    } else {
                        queue.push_front(u);
                    }
                }
            }
        }
        Distances(
            dist[n..]
                .iter()
                .map(|&d| (d != u32::MAX).then_some(d))
                .collect(),
        )
    }

    /// States from which no accepting state is reachable (rejecting sinks, in the broad sense
    /// of a region that can never accept again).
    pub fn rejecting_sinks(&self) -> Vec<StateId> {
        let can = Reverse::of(self).reaching(
            self.num_states(),
            self.states().filter(|&s| self.is_accepting(s)),
        );
        self.states().filter(|s| !can[s.index()]).collect()
    }

    /// States from which every continuation is accepted (no rejecting state is reachable).
    pub fn accepting_sinks(&self) -> Vec<StateId> {
        let can = Reverse::of(self).reaching(
            self.num_states(),
            self.states().filter(|&s| !self.is_accepting(s)),
        );
        self.states().filter(|s| !can[s.index()]).collect()
    }

    /// Per state, whether its verdict can no longer change, and to what: `Some(false)` when
    /// no accepting state is reachable, `Some(true)` when no rejecting one is. One backward
    /// pass for each.
    pub(crate) fn decided_verdicts(&self) -> Vec<Option<bool>> {
        let rev = Reverse::of(self);
        let n = self.num_states();
        let can_accept = rev.reaching(n, self.states().filter(|&s| self.is_accepting(s)));
        let can_reject = rev.reaching(n, self.states().filter(|&s| !self.is_accepting(s)));
        (0..n)
            .map(|s| match (can_accept[s], can_reject[s]) {
                (false, _) => Some(false),
                (true, false) => Some(true),
                (true, true) => None,
            })
            .collect()
    }

    /// True when the DFA accepts no word at all.
    pub fn is_empty(&self) -> bool {
        self.distances_to_acceptance().of(self.initial()).is_none()
    }

    /// A shortest accepted word (one valuation per letter), or `None` when the language is empty.
    ///
    /// ```
    /// # use std::sync::Arc;
    /// # use bolt::{alphabet::Alphabet, automaton::{Dfa, StateId}};
    /// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    /// let a = ab.literal(ab.fluent("a").unwrap(), true);
    /// let mut b = Dfa::builder(ab.clone(), 2, StateId(0));
    /// b.add_edge(StateId(0), a.not(), StateId(0));
    /// b.add_edge(StateId(0), a, StateId(1));
    /// b.add_edge(StateId(1), ab.tt(), StateId(1));
    /// b.set_accepting(StateId(1), true);
    /// assert_eq!(b.build().unwrap().shortest_accepted_word(), Some(vec![vec![true]]));
    /// ```
    pub fn shortest_accepted_word(&self) -> Option<Vec<Vec<bool>>> {
        let d = self.distances_to_acceptance();
        let mut s = self.initial();
        let mut word = Vec::new();
        let mut left = d.of(s)?;
        while left > 0 {
            let (letter, t) = self.letter_to(s, |t| d.of(t) == Some(left - 1))?;
            word.push(letter);
            s = t;
            left -= 1;
        }
        Some(word)
    }

    /// A letter leading from `s` to a target satisfying `wanted` (the first in a low-first
    /// walk of `s`'s diagram), with that target; fluents the path does not test are false.
    /// O(nodes of the state's diagram).
    pub(crate) fn letter_to(
        &self,
        s: StateId,
        wanted: impl Fn(StateId) -> bool,
    ) -> Option<(Vec<bool>, StateId)> {
        let diagram = &self.backing().diagram;
        let mut path: Vec<(u16, bool)> = Vec::new();
        // A node to visit, the path length above it, and the literal taken to reach it.
        type Visit = (Ref, usize, Option<(u16, bool)>);
        let mut stack: Vec<Visit> = vec![(self.backing().roots[s.index()], 0, None)];
        let mut failed: FxHashSet<Ref> = FxHashSet::default();
        while let Some((r, depth, literal)) = stack.pop() {
            path.truncate(depth);
            path.extend(literal);
            if let Some(t) = r.target() {
                if wanted(StateId(t)) {
                    let mut letter = vec![false; self.alphabet().len()];
                    for &(v, b) in &path {
                        letter[v as usize] = b;
                    }
                    return Some((letter, StateId(t)));
                }
                continue;
            }
            // A node walked before led to no wanted leaf (else the walk would have ended).
            if !failed.insert(r) {
                continue;
            }
            let n = diagram.node(r);
            stack.push((n.hi, path.len(), Some((n.var, true))));
            stack.push((n.lo, path.len(), Some((n.var, false))));
        }
        None
    }

    /// The complement: same transitions, acceptance flipped (valid because DFAs are complete).
    pub fn complement(&self) -> Dfa {
        let mut c = self.clone();
        for s in self.states() {
            c.set_accepting(s, !self.is_accepting(s));
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use std::collections::VecDeque;

    use super::*;

    /// Distances and sinks from the diagram agree with a breadth-first search over the
    /// successor lists, on translated DFAs with every state made initial in turn.
    #[test]
    fn diagram_queries_agree_with_the_target_graph() {
        use crate::syntax::{Arena, Dialect, parse_formula};
        use crate::translate::{TranslateConfig, translate};
        for text in [
            "G(a -> F b) & F(c & X[!] a)",
            "(a U b) | G c",
            "X[!] X[!] a & G(b -> X c)",
            "F a & F b & F c",
            "G !a",
        ] {
            let mut arena = Arena::new();
            let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
            let d = translate(&arena, f, &TranslateConfig::default()).unwrap();
            let n = d.num_states();
            let preds: Vec<Vec<usize>> = {
                let mut p = vec![Vec::new(); n];
                for s in d.states() {
                    for t in d.successors(s) {
                        p[t.index()].push(s.index());
                    }
                }
                p
            };
            let mut want = vec![None; n];
            let mut queue = VecDeque::new();
            for s in d.states().filter(|&s| d.is_accepting(s)) {
                want[s.index()] = Some(0u32);
                queue.push_back(s.index());
            }
            while let Some(t) = queue.pop_front() {
                for &s in &preds[t] {
                    if want[s].is_none() {
                        want[s] = Some(want[t].unwrap() + 1);
                        queue.push_back(s);
                    }
                }
            }
            assert_eq!(d.distances_to_acceptance().0, want, "{text}");
            let rejecting: Vec<StateId> =
                d.states().filter(|s| want[s.index()].is_none()).collect();
            assert_eq!(d.rejecting_sinks(), rejecting, "{text}");
            let accepting = d.complement().rejecting_sinks();
            assert_eq!(d.accepting_sinks(), accepting, "{text}");
            for s in d.states() {
                let v = d.decided_verdicts()[s.index()];
                let expected = if rejecting.contains(&s) {
                    Some(false)
                } else if accepting.contains(&s) {
                    Some(true)
                } else {
                    None
                };
                assert_eq!(v, expected, "{text}");
                let mut moved = d.clone();
                moved.set_initial(s);
                match moved.shortest_accepted_word() {
                    Some(w) => {
                        assert!(moved.accepts(&w));
                        assert_eq!(Some(w.len() as u32), want[s.index()]);
                    }
                    None => assert!(want[s.index()].is_none()),
                }
            }
        }
    }
}
