//! Minimization of DFAs by partition refinement on shared decision diagrams.
//!
//! Minimization works on the shared transition diagram of the crate-internal `SharedDfa` (one
//! multi-terminal diagram per state, leaves are targets, nodes hash-consed across states).
//! Letters are never enumerated and no guard BDD is built: states are compared through
//! diagrams rebuilt with their leaves renamed, in hash-consed tables where equality is one
//! integer comparison.
//!
//! One entry point, [`minimize`], configured by a [`MinimizeConfig`]. Three algorithms,
//! selectable by [`Algorithm`], all giving the unique minimal complete DFA of
//! the reachable part (states renumbered breadth-first when converted back to a `Dfa`). With
//! `n` states and `N` diagram nodes:
//!
//! - **Moore** (`moore.rs`): rounds, each relabelling the whole shared table once: O(N) per
//!   round, as many rounds as the distinguishing depth plus one — up to `n` on chains and
//!   cycles, O(n·N) in all.
//! - **Hopcroft** (`hopcroft.rs`): a worklist of splitter blocks, "all parts but the largest".
//!   Splitting by a block `C` compares, for the predecessors of `C` only, the Boolean function
//!   "which letters lead into `C`" (`splitter.rs`), found by walking the inverse of the diagram
//!   (`inverse.rs`) upwards from `C`'s leaves. O(N + n) to build the inverse, then
//!   O(log n · Σ_t (|anc(t)| + |pred(t)|)) steps and at most as many hash-consed nodes, where
//!   anc(t) is the set of diagram nodes from which leaf `t` can be reached and pred(t) the
//!   states with a transition to `t`. The bound involves the predecessors' diagrams, not only
//!   the transitions: Σ_t |anc(t)| is the sum over nodes of the distinct leaves below each,
//!   about N when states have a few targets each (chains, cycles, counters), up to N × targets
//!   when diagrams reach thousands of them (a conjunction of k eventualities: 2^k per state).
//!   Independent of the distinguishing depth.
//! - **Auto** (the default): Moore's rounds while each round at least doubles the number of
//!   classes, then Hopcroft, its worklist seeded with the classes the last round split. Moore
//!   is kept where it is faster: DFAs told apart in one round (conjunctions of
//!   eventualities or responses, whose products are minimal: one pass over the table, where
//!   Hopcroft also builds the inverse first) and DFAs whose rounds double the classes
//!   (`F(p & X^n last)`: n + 1 rounds, against Hopcroft's log factor at a larger constant).
//!   Auto costs at most the rounds that doubled, one more, and Hopcroft from their partition.
//!   On tables with at least as many nodes as states, the doubling rounds are first done with
//!   fingerprints (`fingerprint.rs`), then one exact round from their partition: fingerprint
//!   rounds leave a partition coarser than language equivalence (colliding fingerprints only
//!   merge more), which the exact round and Hopcroft then refine.
//!
//! Before either, Moore and Auto check Moore's first round with 64-bit fingerprints of the
//! states' diagrams (`fingerprint.rs`): one pass over the table without hash-consing, which
//! proves a DFA minimal when it tells every state apart (products of conjunctions are, and
//! their tables reach 10^7 nodes), and otherwise costs a tenth of a round.
//!
//! The quotient (`quotient.rs`) keeps one state per class with its diagram relabelled.

mod fingerprint;
mod hopcroft;
mod inverse;
mod moore;
mod partition;
mod quotient;
mod splitter;

use crate::automaton::Dfa;
use crate::automaton::diagram::SharedDfa;

/// Which refinement algorithm to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Algorithm {
    /// Round-based refinement of all states (MONA, Spot): one round is one pass over the shared
    /// table, so it is fastest when few rounds are needed, and slow on DFAs whose states are
    /// told apart only far ahead (chains, cycles, counters: up to one round per state, seconds
    /// already at 10^4 states).
    Moore,
    /// Hopcroft's worklist with inverse transitions and "skip the largest part": cost
    /// independent of the distinguishing depth, but every splitter walks up through the
    /// diagram nodes above its states, so a node is paid for once per target below it (times
    /// log n), which is much when diagrams reach many targets (a conjunction of k
    /// eventualities: 2^k per state).
    Hopcroft,
    /// Moore's rounds while each round at least doubles the number of classes, then Hopcroft
    /// from the partition reached: Moore where a few rounds finish (conjunctions, responses,
    /// `F(p & X^n last)`), Hopcroft on chains and cycles.
    #[default]
    Auto,
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "moore" => Ok(Algorithm::Moore),
            "hopcroft" => Ok(Algorithm::Hopcroft),
            "auto" => Ok(Algorithm::Auto),
            o => Err(format!(
                "unknown minimization `{o}` (expected auto, moore or hopcroft)"
            )),
        }
    }
}

/// Options of a minimization: plain data, with builder-style setters.
///
/// ```
/// use bolt::minimize::{Algorithm, MinimizeConfig};
/// let config = MinimizeConfig::new().algorithm(Algorithm::Hopcroft);
/// assert_eq!(config.algorithm, Algorithm::Hopcroft);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct MinimizeConfig {
    /// Which refinement algorithm.
    pub algorithm: Algorithm,
}

impl MinimizeConfig {
    /// The defaults: [`Algorithm::Auto`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Set the refinement algorithm.
    pub fn algorithm(mut self, algorithm: Algorithm) -> Self {
        self.algorithm = algorithm;
        self
    }
}

/// The minimal DFA equivalent to `dfa` (which must be valid), numbered breadth-first.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::minimize::{minimize, Algorithm, MinimizeConfig};
/// // Two accepting states that behave alike collapse into one.
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut d = Dfa::builder(ab.clone(), 3, StateId(0));
/// d.add_edge(StateId(0), ab.tt(), StateId(1));
/// d.add_edge(StateId(1), ab.tt(), StateId(2));
/// d.add_edge(StateId(2), ab.tt(), StateId(1));
/// d.set_accepting(StateId(1), true);
/// d.set_accepting(StateId(2), true);
/// let d = d.build().unwrap();
/// for algorithm in [Algorithm::Moore, Algorithm::Hopcroft, Algorithm::Auto] {
///     let config = MinimizeConfig::new().algorithm(algorithm);
///     assert_eq!(minimize(&d, &config).num_states(), 2);
/// }
/// ```
pub fn minimize(dfa: &Dfa, config: &MinimizeConfig) -> Dfa {
    minimize_shared(SharedDfa::from_dfa(dfa), config.algorithm).into_dfa(dfa.alphabet())
}

/// The minimal DFA of a shared-diagram DFA. Unreachable states may be present: they are
/// classified like the others, and [`SharedDfa::into_dfa`] keeps only what the initial state
/// reaches. Moore and Auto first try the fingerprints of Moore's first round
/// (`fingerprint.rs`): when they tell every state apart the DFA is returned as it is.
pub(crate) fn minimize_shared(dfa: SharedDfa, algorithm: Algorithm) -> SharedDfa {
    if algorithm != Algorithm::Hopcroft && fingerprint::minimal_after_one_round(&dfa) {
        return dfa;
    }
    let class = classes(&dfa, algorithm);
    if quotient::distinct_count(&class) == dfa.num_states() {
        quotient::renumbered(dfa, &class)
    } else {
        quotient::quotient(&dfa, &class)
    }
}

/// Language equivalence of the states of `dfa`, as dense class ids.
fn classes(dfa: &SharedDfa, algorithm: Algorithm) -> Vec<u32> {
    let (mut class, mut count) = acceptance(dfa);
    match algorithm {
        Algorithm::Moore => {
            moore::refine(dfa, &mut class, &mut count, |_, _| true);
            class
        }
        Algorithm::Hopcroft => hopcroft::refine(dfa, &class, count, None),
        Algorithm::Auto => {
            if fingerprints_pay(dfa) && fingerprint::rounds(dfa, &mut class, &mut count, moore_pays)
            {
                return class;
            }
            match moore::refine(dfa, &mut class, &mut count, moore_pays) {
                None => class,
                Some(previous) => hopcroft::refine(dfa, &class, count, Some(&previous)),
            }
        }
    }
}

/// Auto's rule for one more Moore round: the last round at least doubled the number of
/// classes. A round is a pass over the whole table; rounds that double the classes finish
/// within log2(states) of them, the order of Hopcroft's log factor at a smaller constant (nth_last
/// splits every class in two per round), while rounds that split off a few states each (chains,
/// cycles, counters) may number as many as the states, where Hopcroft pays only for what each
/// split touches.
fn moore_pays(before: usize, after: usize) -> bool {
    after >= 2 * before
}

/// Auto's rule for Moore's rounds by fingerprints before the exact ones: the table has at
/// least as many nodes as there are states. A fingerprint round is a pass over the table
/// without hashing plus a hash-map probe per state, an exact round a unique-table probe per
/// node plus a dense numbering of the states, so fingerprints pay where nodes outnumber states
/// (a counter's 16 per state: its first exact round costs 4× its two fingerprint rounds) and
/// not where states outnumber nodes (nth_last, half a node per state: fingerprint rounds 2–3×
/// its exact rounds).
fn fingerprints_pay(dfa: &SharedDfa) -> bool {
    dfa.diagram.len() >= dfa.num_states()
}

/// The partition by acceptance: dense ids, one class when all states agree.
fn acceptance(dfa: &SharedDfa) -> (Vec<u32>, usize) {
    let any_acc = dfa.accepting.iter().any(|&a| a);
    let any_rej = dfa.accepting.iter().any(|&a| !a);
    let class: Vec<u32> = dfa
        .accepting
        .iter()
        .map(|&a| u32::from(a && any_rej))
        .collect();
    (class, usize::from(any_acc) + usize::from(any_rej))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::automaton::diagram::{Diagram, Ref};

    /// `copies` copies of a chain of `n` states over one fluent: state i of a copy goes to
    /// i + 1 on `a` and to the rejecting sink (the last state) otherwise; the last state of
    /// each chain accepts. States at the same place of different copies are equivalent; states
    /// of one chain are told apart only by their distance to its end.
    fn chains(n: u32, copies: u32) -> SharedDfa {
        let sink = n * copies;
        let mut diagram = Diagram::default();
        let mut roots = Vec::new();
        let mut accepting = Vec::new();
        for c in 0..copies {
            for i in 0..n {
                let next = if i + 1 < n { c * n + i + 1 } else { sink };
                roots.push(diagram.mk(0, Ref::leaf(sink), Ref::leaf(next)));
                accepting.push(i + 1 == n);
            }
        }
        roots.push(Ref::leaf(sink));
        accepting.push(false);
        SharedDfa {
            diagram,
            roots,
            accepting,
            initial: 0,
            names: None,
            numbered: false,
        }
    }

    /// Class ids renumbered by first appearance, so that equal partitions compare equal.
    fn canonical(class: &[u32]) -> Vec<u32> {
        let mut ids = rustc_hash::FxHashMap::default();
        class
            .iter()
            .map(|c| {
                let next = ids.len() as u32;
                *ids.entry(*c).or_insert(next)
            })
            .collect()
    }

    #[test]
    fn auto_switches_to_hopcroft_on_chains_and_all_three_agree() {
        let dfa = chains(40, 3);
        let (mut class, mut count) = acceptance(&dfa);
        assert!(moore::refine(&dfa, &mut class, &mut count, moore_pays).is_some());
        let partitions: Vec<Vec<u32>> = [Algorithm::Moore, Algorithm::Hopcroft, Algorithm::Auto]
            .into_iter()
            .map(|a| canonical(&classes(&dfa, a)))
            .collect();
        assert_eq!(quotient::distinct_count(&partitions[0]), 41);
        assert_eq!(partitions[0], partitions[1]);
        assert_eq!(partitions[0], partitions[2]);
        // The copies merge: state i of every copy in one class.
        for i in 0..40 {
            assert_eq!(partitions[1][i], partitions[1][40 + i]);
            assert_eq!(partitions[1][i], partitions[1][80 + i]);
        }
        assert_eq!(minimize_shared(dfa, Algorithm::Auto).num_states(), 41);
    }

    #[test]
    fn algorithm_names_parse() {
        assert_eq!("auto".parse(), Ok(Algorithm::Auto));
        assert_eq!("moore".parse(), Ok(Algorithm::Moore));
        assert_eq!("hopcroft".parse(), Ok(Algorithm::Hopcroft));
        assert!(
            "fast"
                .parse::<Algorithm>()
                .unwrap_err()
                .contains("auto, moore or hopcroft")
        );
    }
}
