//! Boolean combinations of DFAs: synchronous products, equivalence checking, and the
//! smallest-first conjunction used by the compositional translator.
//!
//! A product state is a pair (state of `a`, state of `b`); only pairs reachable from the initial
//! pair are built, breadth-first, so the numbering is stable (state 0 is the initial pair, then
//! pairs in the order they are first reached, edges of `a` outer, edges of `b` inner). For every
//! pair of edges whose guards intersect there is one edge, labelled by the intersection; each
//! pair of edges leads to a distinct target pair, so the result is complete and deterministic
//! without further work.
//!
//! *Sink collapsing* (on by default, [`ProductConfig::collapse_sinks`]): a pair whose verdict can
//! no longer change is replaced by one shared sink of that verdict. A side is "decided" when it
//! is a rejecting sink (no accepting state reachable) or an accepting sink (no rejecting state
//! reachable); the pair is decided when the operator's result no longer depends on the live side
//! (for `And`, one rejecting side suffices; for `Or`, one accepting side). Every word reaching
//! such a pair, and every extension of it, gets the same verdict, so the language is unchanged
//! and the exploration stops early there.
//!
//! Costs: O(P · e_a · e_b) BDD conjunctions for P reachable pairs with at most e_a and e_b edges
//! per state, plus O(states + edges) per operand for the sink analysis. No letter is ever
//! enumerated. [`equivalent`] explores the xor product lazily and stops at the first pair on
//! which the operands disagree.

mod pair_map;
pub(crate) mod shared;

use std::collections::VecDeque;
use std::sync::Arc;

use biodivine_lib_bdd::Bdd;
use rustc_hash::FxHashMap;

use crate::alphabet::Alphabet;
use crate::automaton::{Dfa, StateId};

/// A binary Boolean operator on languages: the product accepts a word iff `op(a accepts it,
/// b accepts it)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BoolOp {
    /// Intersection.
    And,
    /// Union.
    Or,
    /// Symmetric difference.
    Xor,
    /// `a → b`: words not in `a` or in `b`.
    Implies,
    /// `a ↔ b`: words in both or in neither.
    Equiv,
}

impl BoolOp {
    /// Every operator, in declaration order.
    ///
    /// ```
    /// use bolt::product::BoolOp;
    /// let symmetric = BoolOp::ALL.iter().filter(|op| op.apply(true, false) == op.apply(false, true));
    /// assert_eq!(symmetric.count(), 4);
    /// ```
    pub const ALL: [BoolOp; 5] = [
        BoolOp::And,
        BoolOp::Or,
        BoolOp::Xor,
        BoolOp::Implies,
        BoolOp::Equiv,
    ];

    /// The operator on two verdicts.
    ///
    /// ```
    /// use bolt::product::BoolOp;
    /// assert!(BoolOp::Implies.apply(false, false));
    /// assert!(!BoolOp::Xor.apply(true, true));
    /// ```
    pub fn apply(self, a: bool, b: bool) -> bool {
        match self {
            BoolOp::And => a && b,
            BoolOp::Or => a || b,
            BoolOp::Xor => a != b,
            BoolOp::Implies => !a || b,
            BoolOp::Equiv => a == b,
        }
    }
}

/// Why a product could not be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ProductError {
    /// The operands do not share an alphabet (same fluents in the same order).
    #[error("the automata have different alphabets: [{}] and [{}]", left.join(", "), right.join(", "))]
    AlphabetMismatch {
        /// The fluents of the left operand.
        left: Vec<String>,
        /// The fluents of the right operand.
        right: Vec<String>,
    },
    /// The product would have more states than the configured limit.
    #[error("the product has more than {limit} states")]
    TooManyStates {
        /// The limit that was exceeded.
        limit: usize,
    },
    /// [`intersect_all`] was given no automaton.
    #[error("a conjunction of DFAs needs at least one DFA")]
    NoOperands,
}

/// Options of the product construction.
///
/// ```
/// use bolt::product::ProductConfig;
/// let config = ProductConfig::new().max_states(10_000).collapse_sinks(false);
/// assert_eq!(config.max_states, Some(10_000));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProductConfig {
    /// Fail with [`ProductError::TooManyStates`] rather than build more states than this.
    pub max_states: Option<usize>,
    /// Replace decided pairs by one sink per verdict (see the module documentation).
    pub collapse_sinks: bool,
}

impl Default for ProductConfig {
    fn default() -> Self {
        ProductConfig {
            max_states: None,
            collapse_sinks: true,
        }
    }
}

impl ProductConfig {
    /// No state limit, sinks collapsed.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set the state limit.
    pub fn max_states(mut self, limit: usize) -> Self {
        self.max_states = Some(limit);
        self
    }

    /// Turn sink collapsing on or off.
    pub fn collapse_sinks(mut self, yes: bool) -> Self {
        self.collapse_sinks = yes;
        self
    }
}

/// The product of two DFAs under a Boolean operator, with the default [`ProductConfig`].
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::product::{product, BoolOp};
/// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
/// // "the last letter has fluent f"
/// let last = |f: &str| {
///     let g = ab.literal(ab.fluent(f).unwrap(), true);
///     let mut d = Dfa::new(ab.clone(), 2, StateId(0));
///     for s in [StateId(0), StateId(1)] {
///         d.add_edge(s, g.clone(), StateId(1));
///         d.add_edge(s, g.not(), StateId(0));
///     }
///     d.set_accepting(StateId(1), true);
///     d
/// };
/// let both = product(&last("a"), &last("b"), BoolOp::And).unwrap();
/// both.validate().unwrap();
/// assert!(both.accepts(&[vec![true, true]]));
/// assert!(!both.accepts(&[vec![true, false]]));
/// ```
pub fn product(a: &Dfa, b: &Dfa, op: BoolOp) -> Result<Dfa, ProductError> {
    product_with_config(a, b, op, &ProductConfig::default())
}

/// [`product`] that fails with [`ProductError::TooManyStates`] beyond `max_states` states.
pub fn product_with_limit(
    a: &Dfa,
    b: &Dfa,
    op: BoolOp,
    max_states: usize,
) -> Result<Dfa, ProductError> {
    product_with_config(a, b, op, &ProductConfig::default().max_states(max_states))
}

/// The verdict every continuation of a state gets, when it cannot change any more.
fn sink_verdicts(d: &Dfa) -> Vec<Option<bool>> {
    let mut v = vec![None; d.num_states()];
    for s in d.rejecting_sinks() {
        v[s.index()] = Some(false);
    }
    for s in d.accepting_sinks() {
        v[s.index()] = Some(true);
    }
    v
}

/// The verdict of a pair when `op` makes it independent of every continuation.
fn decided(op: BoolOp, x: Option<bool>, y: Option<bool>) -> Option<bool> {
    match (x, y) {
        (Some(x), Some(y)) => Some(op.apply(x, y)),
        (Some(x), None) if op.apply(x, true) == op.apply(x, false) => Some(op.apply(x, true)),
        (None, Some(y)) if op.apply(true, y) == op.apply(false, y) => Some(op.apply(true, y)),
        _ => None,
    }
}

fn check_alphabets(a: &Dfa, b: &Dfa) -> Result<(), ProductError> {
    if a.alphabet().same_as(b.alphabet()) {
        Ok(())
    } else {
        Err(ProductError::AlphabetMismatch {
            left: a.alphabet().names().to_vec(),
            right: b.alphabet().names().to_vec(),
        })
    }
}

/// What a product state stands for.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Pair(StateId, StateId),
    Sink(bool),
}

/// Numbers product states in the order they are first reached, within a state limit.
struct Numbering {
    ids: FxHashMap<Key, StateId>,
    order: Vec<Key>,
    limit: Option<usize>,
}

impl Numbering {
    fn id(&mut self, key: Key) -> Result<StateId, ProductError> {
        if let Some(&id) = self.ids.get(&key) {
            return Ok(id);
        }
        if let Some(limit) = self.limit
            && self.order.len() >= limit
        {
            return Err(ProductError::TooManyStates { limit });
        }
        let id = StateId(self.order.len() as u32);
        self.ids.insert(key, id);
        self.order.push(key);
        Ok(id)
    }
}

/// The product under a Boolean operator with explicit options.
pub fn product_with_config(
    a: &Dfa,
    b: &Dfa,
    op: BoolOp,
    config: &ProductConfig,
) -> Result<Dfa, ProductError> {
    check_alphabets(a, b)?;
    let (va, vb) = if config.collapse_sinks {
        (sink_verdicts(a), sink_verdicts(b))
    } else {
        (vec![None; a.num_states()], vec![None; b.num_states()])
    };
    // Without collapsing no side is decided, so every pair stays a pair.
    let classify = |p: StateId, q: StateId| match decided(op, va[p.index()], vb[q.index()]) {
        Some(v) => Key::Sink(v),
        None => Key::Pair(p, q),
    };
    let alphabet: Arc<Alphabet> = a.alphabet().clone();
    let mut numbering = Numbering {
        ids: FxHashMap::default(),
        order: Vec::new(),
        limit: config.max_states,
    };
    numbering.id(classify(a.initial(), b.initial()))?;
    let mut edges: Vec<Vec<(Bdd, StateId)>> = Vec::new();
    let mut head = 0;
    while head < numbering.order.len() {
        let key = numbering.order[head];
        head += 1;
        let mut out = Vec::new();
        match key {
            Key::Sink(_) => out.push((alphabet.tt(), StateId(head as u32 - 1))),
            Key::Pair(p, q) => {
                for e1 in a.edges(p) {
                    for e2 in b.edges(q) {
                        let g = e1.guard.and(&e2.guard);
                        if !g.is_false() {
                            out.push((g, numbering.id(classify(e1.target, e2.target))?));
                        }
                    }
                }
            }
        }
        edges.push(out);
    }
    let mut dfa = Dfa::new(alphabet, numbering.order.len(), StateId(0));
    for (i, (key, out)) in numbering.order.iter().zip(edges).enumerate() {
        let s = StateId(i as u32);
        let accepting = match *key {
            Key::Sink(v) => v,
            Key::Pair(p, q) => op.apply(a.is_accepting(p), b.is_accepting(q)),
        };
        dfa.set_accepting(s, accepting);
        for (g, t) in out {
            dfa.add_edge(s, g, t);
        }
    }
    Ok(dfa)
}

/// Are the languages of `a` and `b` equal? `None` when they are; otherwise a shortest word that
/// exactly one of them accepts (one valuation per letter).
///
/// The xor product is explored breadth-first without being stored as a DFA, stopping at the
/// first pair on which the verdicts differ, so the witness is shortest; pairs where both sides
/// are sinks of the same verdict are not expanded. Cost: O(P · e_a · e_b) BDD conjunctions for
/// the P pairs reached before the answer.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::product::equivalent;
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut all = Dfa::new(ab.clone(), 1, StateId(0));
/// all.add_edge(StateId(0), ab.tt(), StateId(0));
/// all.set_accepting(StateId(0), true);
/// assert_eq!(equivalent(&all, &all).unwrap(), None);
/// // The complement differs already on the empty word.
/// assert_eq!(equivalent(&all, &all.complement()).unwrap(), Some(vec![]));
/// ```
pub fn equivalent(a: &Dfa, b: &Dfa) -> Result<Option<Vec<Vec<bool>>>, ProductError> {
    check_alphabets(a, b)?;
    let (va, vb) = (sink_verdicts(a), sink_verdicts(b));
    let alphabet = a.alphabet();
    // Each reached pair remembers its parent pair and the guard read from it.
    let mut parent: Vec<Option<(usize, Bdd)>> = vec![None];
    let mut pairs = vec![(a.initial(), b.initial())];
    let mut seen: FxHashMap<(StateId, StateId), usize> = FxHashMap::default();
    seen.insert(pairs[0], 0);
    let mut queue = VecDeque::from([0usize]);
    while let Some(i) = queue.pop_front() {
        let (p, q) = pairs[i];
        if a.is_accepting(p) != b.is_accepting(q) {
            return Ok(Some(witness(alphabet, &parent, i)));
        }
        if let (Some(x), Some(y)) = (va[p.index()], vb[q.index()])
            && x == y
        {
            continue;
        }
        for e1 in a.edges(p) {
            for e2 in b.edges(q) {
                let pair = (e1.target, e2.target);
                if seen.contains_key(&pair) {
                    continue;
                }
                let g = e1.guard.and(&e2.guard);
                if g.is_false() {
                    continue;
                }
                let j = pairs.len();
                seen.insert(pair, j);
                pairs.push(pair);
                parent.push(Some((i, g)));
                queue.push_back(j);
            }
        }
    }
    Ok(None)
}

/// The word leading to pair `i`, one letter per guard on the parent chain.
fn witness(alphabet: &Alphabet, parent: &[Option<(usize, Bdd)>], mut i: usize) -> Vec<Vec<bool>> {
    let mut word = Vec::new();
    while let Some((p, g)) = &parent[i] {
        // Guards on the chain are never false, so a letter always exists.
        word.extend(alphabet.some_letter(g));
        i = *p;
    }
    word.reverse();
    word
}

/// The conjunction of several DFAs, multiplying the two smallest (by states) first, with the
/// default [`ProductConfig`].
///
/// Returns early with the product so far when it is empty (its initial state is a rejecting
/// sink), since then the whole conjunction is empty.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::product::intersect_all;
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut all = Dfa::new(ab.clone(), 1, StateId(0));
/// all.add_edge(StateId(0), ab.tt(), StateId(0));
/// all.set_accepting(StateId(0), true);
/// let both = intersect_all(&[all.clone(), all.complement()]).unwrap();
/// assert!(both.is_empty());
/// ```
pub fn intersect_all(dfas: &[Dfa]) -> Result<Dfa, ProductError> {
    intersect_all_with(dfas, &ProductConfig::default(), |d| d)
}

/// [`intersect_all`] with explicit options and a `reduce` step applied to every intermediate
/// and the final product (pass a minimizer to keep intermediate products small, or `|d| d`).
pub fn intersect_all_with(
    dfas: &[Dfa],
    config: &ProductConfig,
    mut reduce: impl FnMut(Dfa) -> Dfa,
) -> Result<Dfa, ProductError> {
    let Some(first) = dfas.first() else {
        return Err(ProductError::NoOperands);
    };
    for d in &dfas[1..] {
        check_alphabets(first, d)?;
    }
    // Each DFA carries a sequence number that breaks ties between equal sizes, so the order of
    // multiplication is a function of the input alone.
    let mut pool: Vec<(usize, Dfa)> = dfas.iter().cloned().enumerate().collect();
    let mut next = pool.len();
    loop {
        let x = take_smallest(&mut pool);
        let y = take_smallest(&mut pool);
        match (x, y) {
            (Some(x), Some(y)) => {
                let p = reduce(product_with_config(&x, &y, BoolOp::And, config)?);
                if pool.is_empty() || p.is_empty() {
                    return Ok(p);
                }
                pool.push((next, p));
                next += 1;
            }
            (Some(x), None) => return Ok(reduce(x)),
            (None, _) => return Err(ProductError::NoOperands),
        }
    }
}

/// Remove and return the DFA with the fewest states (earliest on ties).
fn take_smallest(pool: &mut Vec<(usize, Dfa)>) -> Option<Dfa> {
    let i = pool
        .iter()
        .enumerate()
        .min_by_key(|(_, (seq, d))| (d.num_states(), *seq))
        .map(|(i, _)| i)?;
    Some(pool.swap_remove(i).1)
}
