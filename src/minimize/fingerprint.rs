//! A cheap proof that a DFA is minimal, and a cheap start for minimizing it: Moore's rounds done
//! with fingerprints instead of hash-consed tables.
//!
//! Moore's first round compares the states' diagrams with every leaf renamed to its target's
//! acceptance. Here each node gets a 64-bit fingerprint of that relabelled function, children
//! first: a leaf's is one of two constants, a node's mixes its variable and its children's,
//! except that a node whose children have equal fingerprints takes theirs (as reduction removes
//! a node with equal children). By induction over the nodes, the fingerprint of a node depends
//! only on the Boolean function it computes (letters to accepting or not), not on how the
//! diagram writes it, so two states with the same acceptance and the same relabelled function
//! always get equal keys. Hence when every state's key differs, Moore's first round puts every
//! state alone in its class, nothing can split further, and the DFA is minimal: an exact
//! answer, whatever the hash. Equal keys prove nothing (the states may differ further ahead,
//! or the hashes collide); the caller then runs the exact refinement.
//!
//! Cost: one pass over the node table, reading children and writing one word per node (no
//! hashing into a table, no allocation per node), and a sort of one key per state unless
//! equal keys show among the first few thousand states (as on DFAs that are not minimal). Products of
//! conjunctions (conj_f, gf_resp) are minimal and told apart in one round; this replaces the
//! round's hash-consed rebuild of a table of 10^6–10^7 nodes.
//!
//! [`rounds`] goes on the same way past the first round, with leaves fingerprinted by their
//! target's class: Auto's doubling rounds on tables with many nodes per state, whose partition
//! the exact refinements then finish.

use crate::automaton::diagram::{Ref, SharedDfa};

/// One well-mixed word from `x` (the SplitMix64 finalizer).
fn mix(mut x: u64) -> u64 {
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The fingerprint of every node's function with each leaf `t` replaced by `leaf(t)`,
/// children first (a node whose children agree takes their fingerprint, as reduction would
/// remove it).
fn prints(dfa: &SharedDfa, leaf: impl Fn(u32) -> u64) -> Vec<u64> {
    let nodes = dfa.diagram.nodes();
    let mut print: Vec<u64> = Vec::with_capacity(nodes.len());
    for node in nodes {
        let lo = of(node.lo, &print, &leaf);
        let hi = of(node.hi, &print, &leaf);
        let p = if lo == hi {
            lo
        } else {
            mix(lo.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ hi.rotate_left(29) ^ u64::from(node.var))
        };
        print.push(p);
    }
    print
}

/// The fingerprint of a reference: its leaf's, or its node's from `print`.
fn of(r: Ref, print: &[u64], leaf: impl Fn(u32) -> u64) -> u64 {
    match r.target() {
        Some(t) => leaf(t),
        None => print[r.index()],
    }
}

/// True when Moore's first round (acceptance, then the diagram under acceptance) gives every
/// state a class of its own, which makes the DFA minimal; false when it may not.
pub(super) fn minimal_after_one_round(dfa: &SharedDfa) -> bool {
    let n = dfa.num_states();
    if n <= 1 {
        return true;
    }
    let leaves = [mix(0x5ee0_0000_0000_0001), mix(0x5ee0_0000_0000_0002)];
    let leaf = |t: u32| leaves[usize::from(dfa.accepting[t as usize])];
    let print = prints(dfa, leaf);
    let key =
        |s: usize| of(dfa.roots[s], &print, leaf).rotate_left(1) ^ u64::from(dfa.accepting[s]);
    // A DFA that the first round does not tell apart usually has few classes then (nth_last:
    // 4 of 2·10^6 states), so equal keys show among the first states: look there before
    // collecting and sorting every key.
    let mut first = rustc_hash::FxHashSet::default();
    for s in 0..n.min(PEEK) {
        if !first.insert(key(s)) {
            return false;
        }
    }
    let mut keys: Vec<u64> = (0..n).map(key).collect();
    drop(print);
    keys.sort_unstable();
    keys.windows(2).all(|w| w[0] != w[1])
}

/// Moore's rounds from the partition `class` (dense ids below `*count`, refining acceptance),
/// with fingerprints in place of hash-consed tables: a state's new class is that of its pair
/// (class, fingerprint of its diagram with each leaf replaced by a fingerprint of the target's
/// class). The rounds go on while `go_on(classes before, classes after)` holds after a round
/// that split some class. True when every state ends alone in its class.
///
/// Equivalent states get equal pairs in every round (the fingerprint depends only on the
/// function under the classes, as in [`minimal_after_one_round`]), so `class` stays coarser
/// than language equivalence or equal to it, as well as finer than the partition it started
/// from; colliding fingerprints only leave it coarser. Hence every state alone is a proof of
/// minimality, and otherwise `class` is a valid start for the exact refinements (an exact
/// Moore round, then Hopcroft). One round costs a pass over the node table without hashing
/// and one hash-map probe per state, where an exact round probes a unique table once per node:
/// a tenth of the time on tables of many nodes per state (a counter's 16 per state).
pub(super) fn rounds(
    dfa: &SharedDfa,
    class: &mut Vec<u32>,
    count: &mut usize,
    mut go_on: impl FnMut(usize, usize) -> bool,
) -> bool {
    let n = dfa.num_states();
    let mut ids: rustc_hash::FxHashMap<(u32, u64), u32> = rustc_hash::FxHashMap::default();
    let mut next = Vec::with_capacity(n);
    loop {
        let leaf = |t: u32| mix(u64::from(class[t as usize]) ^ 0x5ee0_0000_0000_0000);
        let print = prints(dfa, leaf);
        ids.clear();
        next.clear();
        for (&c, &root) in class.iter().zip(&dfa.roots) {
            let key = (c, of(root, &print, leaf));
            let fresh = ids.len() as u32;
            next.push(*ids.entry(key).or_insert(fresh));
        }
        let (before, after) = (*count, ids.len());
        if after == before {
            return after == n;
        }
        std::mem::swap(class, &mut next);
        *count = after;
        if after == n || !go_on(before, after) {
            return after == n;
        }
    }
}

/// States whose keys are compared in a hash set before all are sorted.
const PEEK: usize = 4096;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::MinimizeConfig;
    use crate::minimize::{Algorithm, minimize_shared};
    use crate::syntax::{Arena, Dialect, parse_formula};
    use crate::translate::{TranslateConfig, Translator};

    /// Two accepting states over one fluent, both accepting every word: state 0 branches on
    /// `a` to 0 or 1, state 1 goes to 0. Their diagrams differ, but under acceptance both are
    /// "always accepting", so the fingerprints must agree (a node whose children agree takes
    /// their fingerprint) and the DFA is not minimal (one state suffices).
    #[test]
    fn a_node_whose_children_agree_has_their_fingerprint() {
        let mut diagram = crate::automaton::diagram::Diagram::default();
        let root = diagram.mk(0, Ref::leaf(0), Ref::leaf(1));
        let dfa = SharedDfa {
            diagram,
            roots: vec![root, Ref::leaf(0)],
            accepting: vec![true, true],
            initial: 0,
            names: None,
            numbered: false,
        };
        assert!(!minimal_after_one_round(&dfa));
        assert_eq!(minimize_shared(dfa, Algorithm::Auto).num_states(), 1);
    }

    /// The fingerprints never claim minimality wrongly: whenever they say "minimal", exact
    /// Moore refinement finds as many classes as states; and they do say so on minimal DFAs
    /// that one round tells apart (products of eventualities), so the fast path is taken.
    #[test]
    fn fingerprints_prove_minimality_only_of_minimal_dfas() {
        let texts = [
            "F a & F b & F c",
            "G(a -> F b) & G(c -> F d)",
            "a U (b U c)",
            "F(a & X[!] X[!] b)",
            "G(a -> X[!] b) & F c",
            "(a U b) | G c",
            "X[!] X[!] a",
            "F a | F b",
        ];
        let (mut claimed, mut refused) = (0, 0);
        for text in texts {
            let mut arena = Arena::new();
            let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
            let names = crate::translate::VariableOrder::default()
                .arrange(&arena, f)
                .unwrap();
            let ab = std::sync::Arc::new(crate::alphabet::Alphabet::new(names).unwrap());
            let raw = Translator::new(TranslateConfig::default())
                .alphabet(ab)
                .minimize(false)
                .translate(&arena, f)
                .unwrap()
                .dfa;
            for dfa in [
                SharedDfa::from_dfa(&raw),
                SharedDfa::from_dfa(&crate::minimize::minimize(
                    &raw,
                    &MinimizeConfig::new().algorithm(Algorithm::Hopcroft),
                )),
            ] {
                let minimal = minimize_shared(dfa.clone(), Algorithm::Hopcroft).num_states()
                    == dfa.num_states();
                if minimal_after_one_round(&dfa) {
                    assert!(minimal, "{text}: claimed minimal wrongly");
                    claimed += 1;
                } else {
                    refused += 1;
                }
            }
        }
        assert!(claimed >= 3, "only {claimed} DFAs were proved minimal");
        assert!(refused >= 3, "only {refused} DFAs were refused");
    }

    /// A random DFA whose states each read up to three fluents: a random decision tree with
    /// random targets, mostly the next state (so that states form long chains, told apart far
    /// ahead), few accepting states.
    fn random_shared(rng: &mut rand_pcg::Pcg64, n: u32) -> SharedDfa {
        use rand::Rng;
        fn tree(
            rng: &mut rand_pcg::Pcg64,
            d: &mut crate::automaton::diagram::Diagram,
            var: u16,
            s: u32,
            n: u32,
        ) -> Ref {
            if var == 3 || rng.random_bool(0.3) {
                let t = if rng.random_bool(0.7) {
                    (s + 1) % n
                } else {
                    rng.random_range(0..n)
                };
                return Ref::leaf(t);
            }
            let lo = tree(rng, d, var + 1, s, n);
            let hi = tree(rng, d, var + 1, s, n);
            d.mk(var, lo, hi)
        }
        let mut diagram = crate::automaton::diagram::Diagram::default();
        let roots = (0..n).map(|s| tree(rng, &mut diagram, 0, s, n)).collect();
        SharedDfa {
            diagram,
            roots,
            accepting: (0..n).map(|_| rng.random_bool(0.1)).collect(),
            initial: 0,
            names: None,
            numbered: false,
        }
    }

    /// Fingerprint rounds run to the end give a partition that refines acceptance and that
    /// language equivalence (the exact refinement) refines: the two properties that make it a
    /// valid start for the exact algorithms. Without collisions (64-bit fingerprints on small
    /// DFAs) it is language equivalence itself, which shows that the rounds do refine.
    #[test]
    fn fingerprint_rounds_stop_between_acceptance_and_language_equivalence() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(22);
        let mut refined = 0;
        for _ in 0..200 {
            let n = rng.random_range(2..60);
            let dfa = random_shared(&mut rng, n);
            let exact = crate::minimize::classes(&dfa, Algorithm::Moore);
            let (mut class, mut count) = crate::minimize::acceptance(&dfa);
            let mut splits = 0;
            let alone = rounds(&dfa, &mut class, &mut count, |_, _| {
                splits += 1;
                true
            });
            assert_eq!(alone, count == dfa.num_states());
            for s in 0..dfa.num_states() {
                for t in 0..dfa.num_states() {
                    if class[s] == class[t] {
                        assert_eq!(dfa.accepting[s], dfa.accepting[t]);
                    }
                    if exact[s] == exact[t] {
                        assert_eq!(class[s], class[t], "equivalent states apart");
                    }
                }
            }
            assert_eq!(count, super::super::quotient::distinct_count(&exact));
            refined += usize::from(splits >= 2);
        }
        assert!(refined >= 50, "only {refined} DFAs took several rounds");
    }
}
