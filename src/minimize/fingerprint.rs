//! A cheap proof that a DFA is minimal: Moore's first round done with fingerprints instead of a
//! hash-consed table.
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

use crate::automaton::diagram::{Ref, SharedDfa};

/// One well-mixed word from `x` (the SplitMix64 finalizer).
fn mix(mut x: u64) -> u64 {
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// True when Moore's first round (acceptance, then the diagram under acceptance) gives every
/// state a class of its own, which makes the DFA minimal; false when it may not.
pub(super) fn minimal_after_one_round(dfa: &SharedDfa) -> bool {
    let n = dfa.num_states();
    if n <= 1 {
        return true;
    }
    let leaf = [mix(0x5ee0_0000_0000_0001), mix(0x5ee0_0000_0000_0002)];
    let nodes = dfa.diagram.nodes();
    let mut print: Vec<u64> = Vec::with_capacity(nodes.len());
    let of = |r: Ref, print: &[u64]| match r.target() {
        Some(t) => leaf[usize::from(dfa.accepting[t as usize])],
        None => print[r.index()],
    };
    for node in nodes {
        let lo = of(node.lo, &print);
        let hi = of(node.hi, &print);
        let p = if lo == hi {
            lo
        } else {
            mix(lo.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ hi.rotate_left(29) ^ u64::from(node.var))
        };
        print.push(p);
    }
    let key = |s: usize| of(dfa.roots[s], &print).rotate_left(1) ^ u64::from(dfa.accepting[s]);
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
}
