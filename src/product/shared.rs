//! Products of shared-diagram DFAs: the translator's compositional step and the public
//! [`super::product`].
//!
//! The product of two [`SharedDfa`]s is built pair by pair from the initial pair, breadth-first;
//! the diagram of a pair is the simultaneous walk of the two operands' diagrams (one memo for the
//! whole product, keyed by the pair of references, so a sub-diagram pair shared by several
//! states is combined once). Leaves pair up into product states. Decided pairs — where one side
//! is a sink that fixes the verdict, or both are sinks — are replaced by one sink per verdict,
//! as in [`super::product`]. Letters are never enumerated.
//!
//! *Distinct by construction*: the operands' diagrams are reduced and hash-consed, so a
//! reference names one function from letters to operand states, and different references name
//! different functions. The product's node for a pair of references maps each letter to the
//! product state of the two operands' targets; when different pairs of operand states are
//! always different product states (no sink collapses two pairs: see
//! [`pairs_stay_apart`]), different pairs of references give different functions, hence
//! different nodes, and none is reduced away (the split variable separates one side). Such a
//! product appends its nodes without a unique table — which would cost half of conj_f's time
//! (every product there is of this kind). Otherwise each node goes through [`Diagram::mk`].

use super::pair_map::PairMap;
use super::{BoolOp, ProductError};
use crate::automaton::Dfa;
use crate::automaton::diagram::{Diagram, Node, Ref, SharedDfa};
use crate::budget::MemoryBudget;

/// An operand of a product, borrowed from a [`SharedDfa`] or a [`Dfa`].
#[derive(Clone, Copy)]
pub(crate) struct Operand<'a> {
    diagram: &'a Diagram,
    roots: &'a [Ref],
    accepting: &'a [bool],
    initial: u32,
}

impl<'a> Operand<'a> {
    pub(crate) fn shared(d: &'a SharedDfa) -> Operand<'a> {
        Operand {
            diagram: &d.diagram,
            roots: &d.roots,
            accepting: &d.accepting,
            initial: d.initial,
        }
    }

    pub(crate) fn dfa(d: &'a Dfa) -> Operand<'a> {
        Operand {
            diagram: &d.backing().diagram,
            roots: &d.backing().roots,
            accepting: d.acceptance(),
            initial: d.initial().0,
        }
    }

    fn num_states(&self) -> usize {
        self.roots.len()
    }
}

/// A product state: a pair of operand states, or a decided sink.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Key {
    Pair(u32, u32),
    Sink(bool),
}

/// For each state, its acceptance if it is a sink (every letter loops back).
fn sinks(d: &Operand<'_>) -> Vec<Option<bool>> {
    (0..d.num_states())
        .map(|s| (d.roots[s] == Ref::leaf(s as u32)).then_some(d.accepting[s]))
        .collect()
}

/// A reference of `d` as a dense coordinate: inner nodes first, then leaves.
fn coordinate(d: &Operand<'_>, r: Ref) -> u32 {
    match r.target() {
        Some(t) => d.diagram.len() as u32 + t,
        None => r.index() as u32,
    }
}

/// The number of coordinates of `d`'s references.
fn coordinates(d: &Operand<'_>) -> usize {
    d.diagram.len() + d.num_states()
}

/// The verdict of `op` when one side (the left one if `left`) is a sink of verdict `v`,
/// if that fixes it whatever the other side does.
fn fixed_by(op: BoolOp, v: bool, left: bool) -> Option<bool> {
    let f = |w: bool| if left { op.apply(v, w) } else { op.apply(w, v) };
    (f(false) == f(true)).then(|| f(false))
}

/// Whether every product state is one pair of operand states under `op`: no sink of either
/// side fixes the verdict (which sends all its pairs to one sink) and there is at most one pair
/// of sinks (pairs of sinks are decided).
fn pairs_stay_apart(sink_a: &[Option<bool>], sink_b: &[Option<bool>], op: BoolOp) -> bool {
    let fixing_a = sink_a
        .iter()
        .flatten()
        .any(|&v| fixed_by(op, v, true).is_some());
    let fixing_b = sink_b
        .iter()
        .flatten()
        .any(|&v| fixed_by(op, v, false).is_some());
    let count = |s: &[Option<bool>]| s.iter().flatten().count();
    !fixing_a && !fixing_b && count(sink_a) * count(sink_b) <= 1
}

struct Builder<'a> {
    a: Operand<'a>,
    b: Operand<'a>,
    sink_a: Vec<Option<bool>>,
    sink_b: Vec<Option<bool>>,
    op: BoolOp,
    keys: Vec<Key>,
    /// State ids of the pairs, by operand states.
    index: PairMap,
    /// State ids of the decided sinks, rejecting and accepting.
    sink_ids: [Option<u32>; 2],
    /// The product diagram of each pair of references, by [`coordinate`]s.
    memo: PairMap,
    diagram: Diagram,
    /// Nodes are appended without hash-consing (see the module documentation).
    distinct: bool,
    max_states: usize,
    budget: MemoryBudget,
}

/// The bytes a product state is counted for: its key, root and acceptance, and the slack of
/// their vectors' doubling.
const STATE_BYTES: u64 = 40;

/// The bytes a product diagram node is counted for: the node (12 bytes), its unique-table slot
/// and the slack of the vector's doubling.
const DIAGRAM_NODE_BYTES: u64 = 40;

impl Builder<'_> {
    /// `Ok` while the states, the diagram and the pair tables fit the memory budget; checked
    /// once per state expanded.
    fn within_budget(&self) -> Result<(), ProductError> {
        let states = (self.keys.len() as u64).saturating_mul(STATE_BYTES);
        let diagram = (self.diagram.len() as u64).saturating_mul(DIAGRAM_NODE_BYTES);
        let tables = self.index.bytes().saturating_add(self.memo.bytes());
        let needed = states.saturating_add(diagram).saturating_add(tables);
        Ok(self
            .budget
            .admit("the product (states, diagram, pair tables)", needed)?)
    }

    fn key(&self, x: u32, y: u32) -> Key {
        let (sa, sb) = (self.sink_a[x as usize], self.sink_b[y as usize]);
        let op = self.op;
        match (sa, sb) {
            (Some(va), Some(vb)) => Key::Sink(op.apply(va, vb)),
            (Some(va), None) => fixed_by(op, va, true).map_or(Key::Pair(x, y), Key::Sink),
            (None, Some(vb)) => fixed_by(op, vb, false).map_or(Key::Pair(x, y), Key::Sink),
            (None, None) => Key::Pair(x, y),
        }
    }

    fn state(&mut self, key: Key) -> Result<u32, ProductError> {
        let known = match key {
            Key::Pair(x, y) => self.index.get(x, y),
            Key::Sink(v) => self.sink_ids[usize::from(v)],
        };
        if let Some(id) = known {
            return Ok(id);
        }
        if self.keys.len() >= self.max_states {
            return Err(ProductError::TooManyStates {
                limit: self.max_states,
            });
        }
        let id = self.keys.len() as u32;
        if self.keys.len() == self.keys.capacity() {
            // Doubled, reserved fallibly: the allocator's refusal is the budget's error.
            let more = self.keys.len().max(64);
            self.budget
                .reserve(&mut self.keys, more, 0, "the product's state table")?;
        }
        self.keys.push(key);
        match key {
            Key::Pair(x, y) => self.index.insert(x, y, id),
            Key::Sink(v) => self.sink_ids[usize::from(v)] = Some(id),
        }
        Ok(id)
    }

    fn apply(&mut self, ra: Ref, rb: Ref) -> Result<Ref, ProductError> {
        if let (Some(x), Some(y)) = (ra.target(), rb.target()) {
            let key = self.key(x, y);
            return Ok(Ref::leaf(self.state(key)?));
        }
        let (ca, cb) = (coordinate(&self.a, ra), coordinate(&self.b, rb));
        if let Some(bits) = self.memo.get(ca, cb) {
            return Ok(Ref::from_bits(bits));
        }
        let node = |d: &Operand<'_>, r: Ref| r.target().is_none().then(|| d.diagram.node(r));
        let (na, nb) = (node(&self.a, ra), node(&self.b, rb));
        let var = na
            .map_or(u16::MAX, |n| n.var)
            .min(nb.map_or(u16::MAX, |n| n.var));
        let split = |n: Option<Node>, r: Ref| match n {
            Some(n) if n.var == var => (n.lo, n.hi),
            _ => (r, r),
        };
        let ((a0, a1), (b0, b1)) = (split(na, ra), split(nb, rb));
        let lo = self.apply(a0, b0)?;
        let hi = self.apply(a1, b1)?;
        let r = if self.distinct {
            self.diagram.push_distinct(var, lo, hi)
        } else {
            self.diagram.mk(var, lo, hi)
        };
        self.memo.insert(ca, cb, r.to_bits());
        Ok(r)
    }
}

/// The product of two DFAs over one alphabet under `op`, reachable pairs only, with at most
/// `max_states` states.
pub(crate) fn product_shared(
    a: &SharedDfa,
    b: &SharedDfa,
    op: BoolOp,
    max_states: usize,
    budget: MemoryBudget,
) -> Result<SharedDfa, ProductError> {
    let (a, b) = (Operand::shared(a), Operand::shared(b));
    let (sink_a, sink_b) = (sinks(&a), sinks(&b));
    product_of(a, b, op, (max_states, budget), sink_a, sink_b)
}

/// The product of `a` and `b` under `op` where `sink_a[s]` (`sink_b`) is the verdict that
/// state `s` can no longer change, if so: pairs whose verdict that fixes become one sink per
/// verdict. All `None` keeps every pair.
pub(crate) fn product_of(
    a: Operand<'_>,
    b: Operand<'_>,
    op: BoolOp,
    limits: (usize, MemoryBudget),
    sink_a: Vec<Option<bool>>,
    sink_b: Vec<Option<bool>>,
) -> Result<SharedDfa, ProductError> {
    let distinct = pairs_stay_apart(&sink_a, &sink_b, op);
    build(a, b, op, limits, sink_a, sink_b, distinct)
}

fn build(
    a: Operand<'_>,
    b: Operand<'_>,
    op: BoolOp,
    (max_states, budget): (usize, MemoryBudget),
    sink_a: Vec<Option<bool>>,
    sink_b: Vec<Option<bool>>,
    distinct: bool,
) -> Result<SharedDfa, ProductError> {
    // Each grid gets at most a quarter of the budget (4 bytes a cell); past that the pairs stay
    // in a hash map, which the budget counts as it grows.
    let grid_cells = usize::try_from(budget.bytes() / 16).unwrap_or(usize::MAX);
    let mut builder = Builder {
        a,
        b,
        sink_a,
        sink_b,
        op,
        keys: Vec::new(),
        index: PairMap::new(a.num_states(), b.num_states(), grid_cells),
        sink_ids: [None; 2],
        memo: PairMap::new(coordinates(&a), coordinates(&b), grid_cells),
        diagram: Diagram::default(),
        distinct,
        max_states,
        budget,
    };
    if !distinct {
        // The product usually has at least as many nodes as its larger operand (the counter's
        // last product: twice as many), so its unique table starts that large rather than
        // growing there by doubling, each growth moving every slot.
        builder
            .diagram
            .reserve(a.diagram.len().max(b.diagram.len()));
    }
    let first = builder.key(a.initial, b.initial);
    builder.state(first)?;
    let (mut roots, mut accepting) = (Vec::new(), Vec::new());
    let mut next = 0;
    while next < builder.keys.len() {
        let id = next as u32;
        let (root, acc) = match builder.keys[next] {
            Key::Sink(v) => (Ref::leaf(id), v),
            Key::Pair(x, y) => {
                let root = builder.apply(a.roots[x as usize], b.roots[y as usize])?;
                let acc = op.apply(a.accepting[x as usize], b.accepting[y as usize]);
                (root, acc)
            }
        };
        roots.push(root);
        accepting.push(acc);
        next += 1;
        builder.within_budget()?;
    }
    Ok(SharedDfa {
        diagram: builder.diagram,
        roots,
        accepting,
        initial: 0,
        names: None,
        // Pairs are numbered as they are first met, breadth-first over states and low-first
        // within each state's walk, which is `into_dfa`'s numbering: the walk skips a pair of
        // references met before, as `into_dfa` skips a node met before, and a pair that
        // hash-consing merges with an earlier node or reduces away (`lo == hi`) leads only to
        // states numbered already. Every node is made by the walk of some state.
        numbered: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alphabet::{Alphabet, FluentId};
    use crate::automaton::{Dfa, StateId};
    use std::sync::Arc;

    /// "fluent i has been seen" over two fluents.
    fn seen(ab: &Arc<Alphabet>, i: u16) -> Dfa {
        let x = ab.literal(FluentId(i), true);
        let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
        d.add_edge(StateId(0), x.not(), StateId(0));
        d.add_edge(StateId(0), x, StateId(1));
        d.add_edge(StateId(1), ab.tt(), StateId(1));
        d.set_accepting(StateId(1), true);
        d.build().unwrap()
    }

    #[test]
    fn shared_product_agrees_with_the_guard_product_on_every_short_word() {
        let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
        let (x, y) = (seen(&ab, 0), seen(&ab, 1));
        for op in BoolOp::ALL {
            let shared = product_shared(
                &SharedDfa::from_dfa(&x),
                &SharedDfa::from_dfa(&y),
                op,
                100,
                MemoryBudget::UNLIMITED,
            )
            .unwrap()
            .into_dfa(&ab);
            shared.validate().unwrap();
            let letters = [[false, false], [true, false], [false, true], [true, true]];
            for w1 in letters {
                for w2 in letters {
                    for len in 0..=2 {
                        let w = &[w1, w2][..len];
                        let expected = op.apply(x.accepts(w), y.accepts(w));
                        assert_eq!(shared.accepts(w), expected, "{op:?} on {w:?}");
                    }
                }
            }
        }
    }

    fn translated(ab: &Arc<Alphabet>, text: &str) -> SharedDfa {
        use crate::syntax::{Arena, Dialect, parse_formula};
        use crate::translate::{TranslateConfig, Translator};
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
        let d = Translator::new(TranslateConfig::default())
            .alphabet(ab.clone())
            .translate(&arena, f)
            .map(|t| t.dfa)
            .unwrap();
        SharedDfa::from_dfa(&d)
    }

    /// How many nodes of `d` repeat an earlier node.
    fn repeated_nodes(d: &Diagram) -> usize {
        let mut seen = std::collections::HashSet::new();
        d.nodes()
            .iter()
            .filter(|n| !seen.insert((n.var, n.lo, n.hi)))
            .count()
    }

    /// Where pairs stay apart, appending nodes without a unique table gives the very diagram
    /// that hash-consing gives; where they do not, it would repeat nodes on some products (so
    /// the rule is needed, not just safe).
    #[test]
    fn products_built_without_hash_consing_equal_hash_consed_ones() {
        let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
        let texts = [
            "F a",
            "F b & F c",
            "G(a -> F b)",
            "a U b",
            "X c",
            "G !a",
            "!F(a & b)",
            "b | F a",
            "G F c",
            "F(a & X b)",
        ];
        let parts: Vec<SharedDfa> = texts.iter().map(|t| translated(&ab, t)).collect();
        let (mut apart, mut repeating) = (0, 0);
        for a in &parts {
            for b in &parts {
                for op in BoolOp::ALL {
                    let (a, b) = (Operand::shared(a), Operand::shared(b));
                    let (sa, sb) = (sinks(&a), sinks(&b));
                    let stay = pairs_stay_apart(&sa, &sb, op);
                    let hashed = build(
                        a,
                        b,
                        op,
                        (1000, MemoryBudget::UNLIMITED),
                        sa.clone(),
                        sb.clone(),
                        false,
                    )
                    .unwrap();
                    assert_eq!(repeated_nodes(&hashed.diagram), 0);
                    let pushed =
                        build(a, b, op, (1000, MemoryBudget::UNLIMITED), sa, sb, true).unwrap();
                    if stay {
                        apart += 1;
                        assert_eq!(pushed.diagram.nodes(), hashed.diagram.nodes());
                        assert_eq!(pushed.roots, hashed.roots);
                        assert_eq!(pushed.accepting, hashed.accepting);
                    } else if repeated_nodes(&pushed.diagram) > 0 {
                        repeating += 1;
                    }
                }
            }
        }
        assert!(apart >= 50, "only {apart} products kept pairs apart");
        assert!(repeating > 0, "no product needed hash-consing");
    }

    /// Products say they are numbered as `into_dfa` numbers (which then keeps them as they
    /// are): the breadth-first numbering of every product, hash-consed or not, is the identity
    /// and uses every node.
    #[test]
    fn products_are_numbered_breadth_first() {
        let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
        let texts = [
            "F a",
            "G(a -> F b)",
            "a U b",
            "X c",
            "!F(a & b)",
            "G F c",
            "b | F a",
        ];
        let parts: Vec<SharedDfa> = texts.iter().map(|t| translated(&ab, t)).collect();
        for a in &parts {
            for b in &parts {
                for op in BoolOp::ALL {
                    let p = product_shared(a, b, op, 1000, MemoryBudget::UNLIMITED).unwrap();
                    assert!(p.numbered);
                    let (order, _, used) =
                        crate::automaton::diagram::bfs_numbering(&p.diagram, &p.roots, p.initial);
                    assert_eq!(order, (0..p.num_states() as u32).collect::<Vec<_>>());
                    assert!(used.iter().all(|&u| u));
                }
            }
        }
    }

    #[test]
    fn decided_pairs_become_one_sink() {
        let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
        let (x, y) = (seen(&ab, 0), seen(&ab, 1));
        // a-seen ∨ b-seen: once either is seen the verdict is fixed, so the pairs (1, 0) and
        // (1, 1) and (0, 1) are one accepting sink: 2 states in all.
        let p = product_shared(
            &SharedDfa::from_dfa(&x),
            &SharedDfa::from_dfa(&y),
            BoolOp::Or,
            100,
            MemoryBudget::UNLIMITED,
        )
        .unwrap();
        assert_eq!(p.num_states(), 2);
        assert!(
            product_shared(
                &SharedDfa::from_dfa(&x),
                &SharedDfa::from_dfa(&y),
                BoolOp::And,
                2,
                MemoryBudget::UNLIMITED,
            )
            .is_err()
        );
    }
}
