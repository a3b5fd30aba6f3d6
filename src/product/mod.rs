//! Boolean combinations of DFAs: synchronous products ([`product`], configured by a
//! [`ProductConfig`]: the operator, the limits, sink collapsing) and equivalence checking
//! ([`equivalent`]). Both walk the diagrams of `shared`, the product the translator uses.
//!
//! A product state is a pair (state of `a`, state of `b`); only pairs reachable from the initial
//! pair are built, breadth-first, so the numbering is stable (state 0 is the initial pair, then
//! pairs in the order they are first reached; within one pair, in the order a simultaneous walk
//! of the two states' diagrams, false branches first, meets them). The diagram of a pair is that
//! walk (see `shared`), so the result is complete and deterministic by construction.
//!
//! *Sink collapsing* (on by default, [`ProductConfig::collapse_sinks`]): a pair whose verdict can
//! no longer change is replaced by one shared sink of that verdict. A side is "decided" when it
//! is a rejecting sink (no accepting state reachable) or an accepting sink (no rejecting state
//! reachable); the pair is decided when the operator's result no longer depends on the live side
//! (for `And`, one rejecting side suffices; for `Or`, one accepting side). Every word reaching
//! such a pair, and every extension of it, gets the same verdict, so the language is unchanged
//! and the exploration stops early there.
//!
//! Costs: O(pairs of operand nodes met) for the product's diagram (memoized across the whole
//! product), plus O(nodes + states) per operand for the sink analysis. No BDD operation runs
//! and no letter is enumerated. [`equivalent`] explores the pairs lazily and stops at the first
//! pair on which the operands disagree.

mod pair_map;
pub(crate) mod shared;

use std::borrow::Cow;
use std::collections::VecDeque;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::alphabet::Alphabet;
use crate::automaton::diagram::Ref;
use crate::automaton::{Dfa, StateId};
use crate::budget::MemoryBudget;
use shared::Operand;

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
    #[error("the product has more than {limit} states: raise --max-states or simplify the formula")]
    TooManyStates {
        /// The limit that was exceeded.
        limit: usize,
    },
    /// The product's tables would pass the memory budget.
    #[error(transparent)]
    OutOfMemory(#[from] crate::budget::OutOfMemory),
    /// [`product`] was given no automaton.
    #[error("a product of DFAs needs at least one DFA")]
    NoOperands,
    /// [`BoolOp::Implies`] was given other than two automata (it is not associative).
    #[error("`implies` combines exactly two automata, not {0}")]
    NotBinary(usize),
}

/// Options of the product construction.
///
/// ```
/// use bolt::product::{BoolOp, ProductConfig};
/// let config = ProductConfig::new().op(BoolOp::Or).max_states(10_000).collapse_sinks(false);
/// assert_eq!(config.max_states, Some(10_000));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProductConfig {
    /// The operator combining the operands' verdicts (default: [`BoolOp::And`]).
    pub op: BoolOp,
    /// Fail with [`ProductError::TooManyStates`] rather than build more states than this.
    pub max_states: Option<usize>,
    /// Replace decided pairs by one sink per verdict (see the module documentation).
    pub collapse_sinks: bool,
    /// Fail with [`ProductError::OutOfMemory`] rather than let the product's states, diagram
    /// and pair tables pass this budget (default: [`MemoryBudget::of_machine`]).
    pub max_memory: MemoryBudget,
}

impl Default for ProductConfig {
    fn default() -> Self {
        ProductConfig {
            op: BoolOp::And,
            max_states: None,
            collapse_sinks: true,
            max_memory: MemoryBudget::default(),
        }
    }
}

impl ProductConfig {
    /// Conjunction, no state limit, sinks collapsed, half the machine's memory.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set the operator.
    pub fn op(mut self, op: BoolOp) -> Self {
        self.op = op;
        self
    }

    /// Set the state limit.
    pub fn max_states(mut self, limit: usize) -> Self {
        self.max_states = Some(limit);
        self
    }

    /// Set the memory budget.
    pub fn max_memory(mut self, budget: MemoryBudget) -> Self {
        self.max_memory = budget;
        self
    }

    /// Turn sink collapsing on or off.
    pub fn collapse_sinks(mut self, yes: bool) -> Self {
        self.collapse_sinks = yes;
        self
    }
}

/// The product of DFAs under the operator of `config`: the automaton accepting a word iff the
/// operator, applied to the operands' verdicts, accepts it.
///
/// Two operands give `a op b`. More are multiplied two at a time, the two with the fewest
/// states first (earliest on ties), which for the associative and commutative operators (all
/// but [`BoolOp::Implies`], which takes exactly two) is the same language as any other order;
/// within each product the operand given earlier is the left one, so its alphabet `Arc` is the
/// result's and the numbering follows it. A conjunction stops as soon as a product is empty
/// (its initial state is a rejecting sink), since then the whole conjunction is. One operand is
/// returned as it is.
///
/// # Errors
/// No operand, operands over different alphabets, `Implies` with other than two operands, or
/// a limit of `config` passed.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::product::{product, BoolOp, ProductConfig};
/// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
/// // "the last letter has fluent f"
/// let last = |f: &str| {
///     let g = ab.literal(ab.fluent(f).unwrap(), true);
///     let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
///     for s in [StateId(0), StateId(1)] {
///         d.add_edge(s, g.clone(), StateId(1));
///         d.add_edge(s, g.not(), StateId(0));
///     }
///     d.set_accepting(StateId(1), true);
///     d.build().unwrap()
/// };
/// let (a, b) = (last("a"), last("b"));
/// let both = product([&a, &b], &ProductConfig::new()).unwrap();
/// both.validate().unwrap();
/// assert!(both.accepts(&[vec![true, true]]));
/// assert!(!both.accepts(&[vec![true, false]]));
/// let either = product([&a, &b], &ProductConfig::new().op(BoolOp::Or)).unwrap();
/// assert!(either.accepts(&[vec![true, false]]));
/// // A conjunction with the complement is empty.
/// let none = product([&a, &b, &a.complement()], &ProductConfig::new()).unwrap();
/// assert!(none.is_empty());
/// ```
pub fn product<'a>(
    operands: impl IntoIterator<Item = &'a Dfa>,
    config: &ProductConfig,
) -> Result<Dfa, ProductError> {
    let operands: Vec<&Dfa> = operands.into_iter().collect();
    let Some(first) = operands.first() else {
        return Err(ProductError::NoOperands);
    };
    for d in &operands[1..] {
        check_alphabets(first, d)?;
    }
    if config.op == BoolOp::Implies && operands.len() != 2 {
        return Err(ProductError::NotBinary(operands.len()));
    }
    // Each DFA carries a sequence number: it breaks ties between equal sizes, so the order of
    // multiplication is a function of the input alone, and orders the two sides of a product.
    let mut pool: Vec<(usize, Cow<'_, Dfa>)> = operands
        .iter()
        .map(|&d| Cow::Borrowed(d))
        .enumerate()
        .collect();
    let mut next = pool.len();
    while let Some(x) = take_smallest(&mut pool) {
        let Some(y) = take_smallest(&mut pool) else {
            return Ok(x.1.into_owned());
        };
        let (left, right) = if x.0 < y.0 { (x.1, y.1) } else { (y.1, x.1) };
        let p = product2(&left, &right, config)?;
        if pool.is_empty() || (config.op == BoolOp::And && p.is_empty()) {
            return Ok(p);
        }
        pool.push((next, Cow::Owned(p)));
        next += 1;
    }
    Err(ProductError::NoOperands)
}

/// Remove and return the DFA with the fewest states (earliest on ties) and its sequence number.
fn take_smallest<'a>(pool: &mut Vec<(usize, Cow<'a, Dfa>)>) -> Option<(usize, Cow<'a, Dfa>)> {
    let i = pool
        .iter()
        .enumerate()
        .min_by_key(|(_, (seq, d))| (d.num_states(), *seq))
        .map(|(i, _)| i)?;
    Some(pool.swap_remove(i))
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

/// The product of two DFAs over one alphabet.
fn product2(a: &Dfa, b: &Dfa, config: &ProductConfig) -> Result<Dfa, ProductError> {
    let (va, vb) = if config.collapse_sinks {
        (a.decided_verdicts(), b.decided_verdicts())
    } else {
        (vec![None; a.num_states()], vec![None; b.num_states()])
    };
    let max_states = config.max_states.unwrap_or(usize::MAX);
    let p = shared::product_of(
        Operand::dfa(a),
        Operand::dfa(b),
        config.op,
        (max_states, config.max_memory),
        va,
        vb,
    )?;
    Ok(p.into_dfa(a.alphabet()))
}

/// Are the languages of `a` and `b` equal? `None` when they are; otherwise a shortest word that
/// exactly one of them accepts (one valuation per letter).
///
/// The pairs of states are explored breadth-first without building the product, stopping at the
/// first pair on which the verdicts differ, so the witness is shortest; pairs where both sides
/// can no longer change their (equal) verdict are not expanded. The successors of a pair are
/// the leaf pairs of a simultaneous walk of the two states' diagrams; a pair of nodes walked
/// once (from any pair of states) is not walked again, since every leaf pair below it has been
/// reached already. Cost: O(pairs of nodes and leaves met) time and memory; no letter is
/// enumerated.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::product::equivalent;
/// let ab = Arc::new(Alphabet::new(["a"]).unwrap());
/// let mut b = Dfa::builder(ab.clone(), 1, StateId(0));
/// b.add_edge(StateId(0), ab.tt(), StateId(0));
/// b.set_accepting(StateId(0), true);
/// let all = b.build().unwrap();
/// assert_eq!(equivalent(&all, &all).unwrap(), None);
/// // The complement differs already on the empty word.
/// assert_eq!(equivalent(&all, &all.complement()).unwrap(), Some(vec![]));
/// ```
pub fn equivalent(a: &Dfa, b: &Dfa) -> Result<Option<Vec<Vec<bool>>>, ProductError> {
    check_alphabets(a, b)?;
    let (va, vb) = (a.decided_verdicts(), b.decided_verdicts());
    let (xa, xb) = (a.backing(), b.backing());
    // Each reached pair remembers its parent pair and the literals of the path read from it.
    let mut pairs = vec![(a.initial().0, b.initial().0)];
    let mut parent: Vec<(u32, u32, u32)> = vec![(u32::MAX, 0, 0)];
    let mut literals: Vec<(u16, bool)> = Vec::new();
    let mut seen: FxHashMap<(u32, u32), u32> = FxHashMap::default();
    seen.insert(pairs[0], 0);
    let mut walked: FxHashSet<(Ref, Ref)> = FxHashSet::default();
    let mut queue = VecDeque::from([0usize]);
    let mut path: Vec<(u16, bool)> = Vec::new();
    // A pair of nodes to visit, the path length above it, and the literal taken to reach it.
    type Visit = (Ref, Ref, usize, Option<(u16, bool)>);
    let mut stack: Vec<Visit> = Vec::new();
    while let Some(i) = queue.pop_front() {
        let (p, q) = pairs[i];
        if a.is_accepting(StateId(p)) != b.is_accepting(StateId(q)) {
            return Ok(Some(witness(a.alphabet(), &parent, &literals, i)));
        }
        if let (Some(x), Some(y)) = (va[p as usize], vb[q as usize])
            && x == y
        {
            continue;
        }
        stack.push((xa.roots[p as usize], xb.roots[q as usize], 0, None));
        while let Some((ra, rb, depth, literal)) = stack.pop() {
            path.truncate(depth);
            path.extend(literal);
            if let (Some(t), Some(u)) = (ra.target(), rb.target()) {
                if let std::collections::hash_map::Entry::Vacant(e) = seen.entry((t, u)) {
                    let j = pairs.len();
                    e.insert(j as u32);
                    pairs.push((t, u));
                    let start = literals.len() as u32;
                    literals.extend_from_slice(&path);
                    parent.push((i as u32, start, literals.len() as u32));
                    queue.push_back(j);
                }
                continue;
            }
            if !walked.insert((ra, rb)) {
                continue;
            }
            let node = |d: &crate::automaton::backing::Backing, r: Ref| {
                r.target().is_none().then(|| d.diagram.node(r))
            };
            let (na, nb) = (node(xa, ra), node(xb, rb));
            let var = na
                .map_or(u16::MAX, |n| n.var)
                .min(nb.map_or(u16::MAX, |n| n.var));
            let split = |n: Option<crate::automaton::diagram::Node>, r: Ref| match n {
                Some(n) if n.var == var => (n.lo, n.hi),
                _ => (r, r),
            };
            let ((a0, a1), (b0, b1)) = (split(na, ra), split(nb, rb));
            stack.push((a1, b1, path.len(), Some((var, true))));
            stack.push((a0, b0, path.len(), Some((var, false))));
        }
    }
    Ok(None)
}

/// The word leading to pair `i`, one letter per path on the parent chain (fluents a path does
/// not test are false).
fn witness(
    alphabet: &Alphabet,
    parent: &[(u32, u32, u32)],
    literals: &[(u16, bool)],
    mut i: usize,
) -> Vec<Vec<bool>> {
    let mut word = Vec::new();
    while parent[i].0 != u32::MAX {
        let (p, start, end) = parent[i];
        let mut letter = vec![false; alphabet.len()];
        for &(v, value) in &literals[start as usize..end as usize] {
            letter[v as usize] = value;
        }
        word.push(letter);
        i = p as usize;
    }
    word.reverse();
    word
}
