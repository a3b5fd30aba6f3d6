//! Compositional translation: split the Boolean structure above the temporal operators,
//! translate each temporal part directly and minimize it, and combine the parts by products,
//! smallest first, minimizing after every product and stopping as soon as a conjunction is empty
//! (Lydia's and Spot's default approach).
//!
//! Empty-trace handling: every part is translated with the empty trace decided by the table
//! (`include`), because the value of a Boolean combination on ε is the same combination of the
//! parts' values; the required mode is imposed once at the end on a fresh initial state.
//!
//! Parts are read where the whole formula is read: at position 0 for a future formula, at the
//! last position when the whole formula is pure past (`F(last ∧ ·)` distributes over the Boolean
//! connectives on non-empty traces, and ε is fixed at the end).

mod pool;

use std::sync::Arc;

use self::pool::{Pool, union};
use super::direct::{Construction, Workspace, translate_direct};
use super::{TranslateConfig, TranslateError};
use crate::alphabet::Alphabet;
use crate::automaton::diagram::{Ref, SharedDfa};
use crate::minimize::minimize_shared;
use crate::product::BoolOp;
use crate::product::shared::product_shared;
use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Formula, Node};

struct Parts<'a> {
    /// One copy of the caller's arena for the whole translation, in which the parts' direct
    /// translations intern what they derive.
    arena: Arena,
    /// One BDD manager for the progressions of all parts.
    ws: &'a mut Workspace,
    alphabet: &'a Arc<Alphabet>,
    config: TranslateConfig,
    at_last: bool,
    construction: Construction,
}

impl Parts<'_> {
    fn reduce(&self, d: SharedDfa) -> SharedDfa {
        minimize_shared(d, self.config.minimization)
    }

    fn combine(
        &self,
        a: &SharedDfa,
        b: &SharedDfa,
        op: BoolOp,
    ) -> Result<SharedDfa, TranslateError> {
        let p = product_shared(a, b, op, self.config.max_states, self.config.max_memory)?;
        Ok(self.reduce(p))
    }

    /// The parts combined by `op`, stopping early on an empty conjunction. Each step takes the
    /// smallest part (fewest states, then fewest diagram nodes; ties in input order) and
    /// combines it with the smallest part that reads one of its fluents, or the smallest
    /// overall when none does. Parts over common fluents constrain each other, and combining
    /// them first keeps intermediate products small: on `breakout_ev_r2`, whose eventualities
    /// are independent of each other but tied to untils over the same fluents, smallest-first
    /// alone forms products of unrelated eventualities (2^k states) and takes 0.02–2.5 s
    /// erratically from n = 96 to 128.
    fn fold(&mut self, cs: &[Formula], op: BoolOp) -> Result<SharedDfa, TranslateError> {
        let mut pool = Pool::new(self.alphabet.len());
        let size = |d: &SharedDfa| (d.num_states(), d.diagram.len());
        for &c in cs {
            let d = self.dfa(c)?;
            let s = support(&d, self.alphabet.len());
            let n = size(&d);
            pool.push(d, n, s);
        }
        loop {
            let Some((dx, sx)) = pool.take_smallest() else {
                return Err(TranslateError::Product(
                    crate::product::ProductError::NoOperands,
                ));
            };
            let Some((dy, sy)) = pool.take_partner(&sx) else {
                return Ok(dx);
            };
            let p = self.combine(&dx, &dy, op)?;
            if op == BoolOp::And && !p.accepting.iter().any(|&acc| acc) {
                return Ok(p);
            }
            let s = union(&sx, &sy);
            let n = size(&p);
            pool.push(p, n, s);
        }
    }

    fn dfa(&mut self, f: Formula) -> Result<SharedDfa, TranslateError> {
        match self.arena.node(f).clone() {
            Node::And(cs) => self.fold(&cs, BoolOp::And),
            Node::Or(cs) => self.fold(&cs, BoolOp::Or),
            Node::Not(a) => {
                let mut d = self.dfa(a)?;
                d.accepting.iter_mut().for_each(|acc| *acc = !*acc);
                Ok(d)
            }
            Node::Implies(a, b) => self.binary(a, b, BoolOp::Implies),
            Node::Equiv(a, b) => self.binary(a, b, BoolOp::Equiv),
            Node::Xor(a, b) => self.binary(a, b, BoolOp::Xor),
            _ => {
                let leaf = TranslateConfig {
                    empty_trace: EmptyTrace::Include,
                    ..self.config.clone()
                };
                let (d, c) = translate_direct(
                    self.ws,
                    &mut self.arena,
                    f,
                    self.alphabet,
                    &leaf,
                    self.at_last,
                )?;
                self.construction.peak_bdd_nodes =
                    self.construction.peak_bdd_nodes.max(c.peak_bdd_nodes);
                self.construction.obligations += c.obligations;
                self.construction.moves += c.moves;
                Ok(self.reduce(d))
            }
        }
    }

    fn binary(&mut self, a: Formula, b: Formula, op: BoolOp) -> Result<SharedDfa, TranslateError> {
        let (x, y) = (self.dfa(a)?, self.dfa(b)?);
        self.combine(&x, &y, op)
    }
}

/// The fluents that `d`'s transitions read (the variables of its diagram), sorted, out of
/// `fluents`.
fn support(d: &SharedDfa, fluents: usize) -> Vec<u32> {
    let mut s = vec![0u64; fluents.div_ceil(64)];
    for n in d.diagram.nodes() {
        let v = usize::from(n.var);
        s[v / 64] |= 1 << (v % 64);
    }
    let mut out = Vec::new();
    for (w, &bits) in s.iter().enumerate() {
        let mut bits = bits;
        while bits != 0 {
            out.push((w * 64) as u32 + bits.trailing_zeros());
            bits &= bits - 1;
        }
    }
    out
}

/// `dfa` with the empty word accepted iff `accept`, kept minimal. When the verdict on ε must
/// change, the new initial state has the old one's transitions and acceptance `accept`: in a
/// minimal DFA whose diagram is hash-consed, a state with the same language is one with the
/// same root and that acceptance, which then becomes the initial state; otherwise a fresh
/// initial state is added, distinguishable from every other state. Either way the result is
/// minimal again (the old initial state may be left unreachable, which `into_dfa` drops).
fn with_empty_word(mut d: SharedDfa, accept: bool) -> SharedDfa {
    let initial = d.initial as usize;
    if d.accepting[initial] == accept {
        return d;
    }
    let root = d.roots[initial];
    let same = (0..d.num_states()).find(|&s| d.roots[s] == root && d.accepting[s] == accept);
    if let Some(same) = same {
        d.numbered = false;
        d.initial = same as u32;
        return d;
    }
    if d.numbered
        && let Some(j) = targets_before_itself(&d)
    {
        return prepend_initial(d, accept, j);
    }
    d.numbered = false;
    d.roots.push(root);
    d.accepting.push(accept);
    d.initial = d.num_states() as u32 - 1;
    if let Some(names) = &mut d.names {
        names.push(String::new());
    }
    d
}

/// A fresh initial state with state 0's transitions and acceptance `accept`, put first so that
/// a [`SharedDfa::numbered`] DFA stays numbered (`into_dfa` then has nothing to renumber);
/// state 0's own diagram must lead back to it, after `j` other targets
/// ([`targets_before_itself`]).
///
/// The fresh state's walk is the old initial state's walk, with state 0 now new where the walk
/// first meets it: the `j` targets before it keep their numbers `1..=j`, state 0 becomes
/// `j + 1`, and every later state moves up by one. Cost: one pass renaming the table's leaves
/// in place.
fn prepend_initial(d: SharedDfa, accept: bool, j: u32) -> SharedDfa {
    debug_assert!(d.numbered && d.initial == 0);
    let new_id = |s: u32| match s {
        0 => j + 1,
        s if s <= j => s,
        s => s + 1,
    };
    let n = d.num_states();
    let leaf = |r: Ref| r.target().map_or(r, |t| Ref::leaf(new_id(t)));
    let mut roots = vec![leaf(d.roots[0]); n + 1];
    let mut accepting = vec![accept; n + 1];
    for s in 0..n {
        roots[new_id(s as u32) as usize] = leaf(d.roots[s]);
        accepting[new_id(s as u32) as usize] = d.accepting[s];
    }
    let names = d.names.map(|names| {
        let mut out = vec![String::new(); n + 1];
        for (s, name) in names.into_iter().enumerate() {
            out[new_id(s as u32) as usize] = name;
        }
        out
    });
    SharedDfa {
        diagram: d.diagram.with_leaves_renamed(new_id),
        roots,
        accepting,
        initial: 0,
        names,
        numbered: true,
    }
}

/// How many distinct targets a low-first walk of state 0's diagram meets before state 0
/// itself, or `None` if it never does.
fn targets_before_itself(d: &SharedDfa) -> Option<u32> {
    let mut visited = vec![false; d.diagram.len()];
    let mut met = rustc_hash::FxHashSet::default();
    let mut stack = vec![d.roots[0]];
    while let Some(r) = stack.pop() {
        match r.target() {
            Some(0) => return Some(met.len() as u32),
            Some(t) => {
                met.insert(t);
            }
            None if visited[r.index()] => {}
            None => {
                visited[r.index()] = true;
                let n = d.diagram.node(r);
                stack.push(n.hi);
                stack.push(n.lo);
            }
        }
    }
    None
}

pub(crate) fn translate_compositional(
    ws: &mut Workspace,
    arena: &Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
) -> Result<(SharedDfa, Construction), TranslateError> {
    let at_last = arena.is_pure_past(f);
    let mut parts = Parts {
        arena: arena.clone(),
        ws,
        alphabet,
        config: config.clone(),
        at_last,
        construction: Construction {
            peak_bdd_nodes: 0,
            obligations: 0,
            minimal: false,
            moves: 0,
        },
    };
    // Minimal, with a hash-consed diagram: every part and every product is minimized (by a
    // quotient into a fresh hash-consed table), and complementing a complete minimal DFA keeps
    // it minimal; `with_empty_word` keeps it so.
    let combined = parts.dfa(f)?;
    let accept_empty = match config.empty_trace {
        EmptyTrace::Exclude => false,
        EmptyTrace::Include => !at_last && combined.accepting[combined.initial as usize],
    };
    parts.construction.minimal = true;
    Ok((with_empty_word(combined, accept_empty), parts.construction))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{Dialect, parse_formula};
    use crate::translate::{Strategy, translate};
    use std::sync::Arc;

    fn dfa(text: &str, strategy: Strategy, empty_trace: EmptyTrace) -> crate::automaton::Dfa {
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
        let config = TranslateConfig {
            strategy,
            empty_trace,
            ..TranslateConfig::default()
        };
        translate(&arena, f, &config).unwrap()
    }

    /// `G(last -> a)`, "the last letter has a", is translated with ε accepted; its initial state
    /// and the state after a `!a` have the same transitions. Rejecting ε must then make the
    /// latter the initial state (2 states), not add a third equivalent one.
    #[test]
    fn flipping_the_empty_word_reuses_an_equivalent_state() {
        let text = "G(last -> a)";
        for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
            let compositional = dfa(text, Strategy::Compositional, mode);
            let direct = dfa(text, Strategy::Direct, mode);
            assert_eq!(compositional.num_states(), 2, "{mode:?}");
            assert_eq!(direct.num_states(), 2, "{mode:?}");
            assert_eq!(
                crate::product::equivalent(&compositional, &direct).unwrap(),
                None
            );
            assert_eq!(
                compositional.accepts::<[bool; 1]>(&[]),
                mode == EmptyTrace::Include
            );
            assert!(compositional.accepts(&[[false], [true]]));
            assert!(!compositional.accepts(&[[true], [false]]));
        }
    }

    /// Parts over common fluents are combined first: in `F a1 & … & F a12 & G !a1 & … & G !a12`
    /// the first eventuality meets its invariant (a 2-state product, found empty: the
    /// translation stops there); taking the two smallest parts in input order would first
    /// combine two eventualities, a 4-state product, past this test's limit of 3 states.
    #[test]
    fn parts_that_share_fluents_are_combined_first() {
        let n = 12;
        let fs = (1..=n).map(|i| format!("F a{i}"));
        let gs = (1..=n).map(|i| format!("G !a{i}"));
        let text = fs.chain(gs).collect::<Vec<_>>().join(" & ");
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, &text, Dialect::Default).unwrap();
        let config = TranslateConfig {
            max_states: 3,
            ..TranslateConfig::default()
        };
        let d = translate(&arena, f, &config).unwrap();
        assert_eq!(d.num_states(), 1);
        assert!(!d.accepts(&[[false; 12]]));
    }

    /// A fresh initial state put first keeps a product numbered, and gives the very DFA that
    /// appending it and renumbering breadth-first gives (same numbering, same transitions).
    #[test]
    fn a_prepended_initial_state_numbers_like_breadth_first_renumbering() {
        use crate::product::shared::product_shared;
        let names = ["a", "b", "c", "d"];
        let ab = Arc::new(Alphabet::new(names).unwrap());
        let part = |text: &str| {
            let mut arena = Arena::new();
            let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
            let d = crate::translate::Translator::new(TranslateConfig {
                empty_trace: EmptyTrace::Include,
                ..TranslateConfig::default()
            })
            .alphabet(ab.clone())
            .translate(&arena, f)
            .unwrap()
            .dfa;
            SharedDfa::from_dfa(&d)
        };
        let mut prepended = 0;
        for (x, y) in [
            ("G(a -> F b)", "G(c -> F d)"),
            ("G(a -> X[!] b)", "F c"),
            ("G F a", "G(b | X[!] c)"),
            ("a U b", "G(c -> F d)"),
        ] {
            for op in [BoolOp::And, BoolOp::Or, BoolOp::Equiv] {
                let p = product_shared(&part(x), &part(y), op, 10_000, Default::default()).unwrap();
                let accept = !p.accepting[0];
                let mut appended = p.clone();
                appended.numbered = false;
                let expected = with_empty_word(appended, accept).into_dfa(&ab);
                let got = with_empty_word(p, accept);
                prepended += usize::from(got.numbered);
                assert_eq!(got.into_dfa(&ab), expected, "{x} {op:?} {y}");
            }
        }
        assert!(
            prepended >= 4,
            "only {prepended} products kept their numbering"
        );
    }

    /// `G a` with ε rejected: no state has the initial state's transitions and rejects, so a
    /// fresh initial state is added (3 states: start, all-a so far, sink).
    #[test]
    fn flipping_the_empty_word_adds_a_state_when_none_is_equivalent() {
        let d = dfa("G a", Strategy::Compositional, EmptyTrace::Exclude);
        assert_eq!(d.num_states(), 3);
        assert!(!d.accepts::<[bool; 1]>(&[]));
        assert!(d.accepts(&[[true], [true]]));
    }
}
