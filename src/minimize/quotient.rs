//! Diagrams under a partition, and the quotient DFA of a stable partition.
//!
//! A state's diagram *under* a partition is its diagram with every leaf renamed to the leaf's
//! class, rebuilt reduced in a hash-consed table: equal references mean the states send every
//! letter to the same class. [`relabel_all`] builds it for every state in one pass over the
//! shared table, children first, so a sub-diagram shared by several states is relabelled once:
//! O(nodes) hash-consing steps. Moore's rounds compare states this way, and the quotient keeps
//! the relabelled table as the minimal DFA's.
//!
//! [`quotient`] takes one representative per class (all members agree once the partition is
//! stable); [`renumbered`] handles a partition with one state per class without rebuilding the
//! table, renaming leaves in place (an injective renaming keeps nodes distinct and reduced).

use crate::automaton::diagram::{Diagram, Ref, SharedDfa};

/// How many distinct classes `class` uses.
pub(super) fn distinct_count(class: &[u32]) -> usize {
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

/// A child under the current classes: a leaf renamed to its class, or a node's relabelling.
pub(super) fn relabel(mapped: &[Ref], class: &[u32], r: Ref) -> Ref {
    match r.target() {
        Some(t) => Ref::leaf(class[t as usize]),
        None => mapped[r.index()],
    }
}

/// The whole shared table with leaves renamed to classes, into `table` (emptied first), in one
/// pass, children first; `mapped[i]` receives node `i`'s relabelling.
pub(super) fn relabel_all(dfa: &SharedDfa, class: &[u32], mapped: &mut [Ref], table: &mut Diagram) {
    table.clear();
    for (i, n) in dfa.diagram.nodes().iter().enumerate() {
        let lo = relabel(mapped, class, n.lo);
        let hi = relabel(mapped, class, n.hi);
        mapped[i] = table.mk(n.var, lo, hi);
    }
}

/// The quotient of a stable partition with one state per class (the DFA was minimal already):
/// state `s` becomes state `class[s]`, and the shared table is kept with its leaves renamed in
/// place, where [`quotient`] would rebuild it node by node through a unique table — a whole
/// pass over tables of 10^8 nodes on the conjunction families, whose products are all minimal.
pub(super) fn renumbered(dfa: SharedDfa, class: &[u32]) -> SharedDfa {
    if class.iter().enumerate().all(|(s, &c)| c as usize == s) {
        // The identity (Moore's numbering of a minimal DFA): nothing to rename.
        return dfa;
    }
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
        numbered: false,
    }
}

/// The quotient of a stable partition: one state per class, its diagram that of any member with
/// leaves renamed to classes (all members agree, the partition being stable). The relabelled
/// table may keep nodes that only states of merged classes used; they are never visited.
pub(super) fn quotient(dfa: &SharedDfa, class: &[u32]) -> SharedDfa {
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
    use crate::automaton::diagram::SharedDfa;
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
            // A reversed numbering, so that the renaming is not the identity.
            let n = shared.num_states() as u32;
            let class: Vec<u32> = (0..n).rev().collect();
            let alphabet = dfa.alphabet();
            let rebuilt = quotient(&shared, &class).into_dfa(alphabet);
            let renamed = renumbered(shared, &class).into_dfa(alphabet);
            assert_eq!(renamed.num_states(), rebuilt.num_states(), "{text}");
            assert_eq!(renamed.num_states(), dfa.num_states(), "{text}");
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
