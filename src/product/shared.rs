//! Products of shared-diagram DFAs, the translator's compositional step.
//!
//! The product of two [`SharedDfa`]s is built pair by pair from the initial pair, breadth-first;
//! the diagram of a pair is the simultaneous walk of the two operands' diagrams (one memo for the
//! whole product, keyed by the pair of references, so a sub-diagram pair shared by several
//! states is combined once). Leaves pair up into product states. Decided pairs — where one side
//! is a sink that fixes the verdict, or both are sinks — are replaced by one sink per verdict,
//! as in [`super::product_with_config`]. Letters are never enumerated.

use rustc_hash::FxHashMap;

use super::{BoolOp, ProductError};
use crate::automaton::diagram::{Diagram, Ref, SharedDfa};

/// A product state: a pair of operand states, or a decided sink.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Pair(u32, u32),
    Sink(bool),
}

/// For each state, its acceptance if it is a sink (every letter loops back).
fn sinks(d: &SharedDfa) -> Vec<Option<bool>> {
    (0..d.num_states())
        .map(|s| (d.roots[s] == Ref::leaf(s as u32)).then_some(d.accepting[s]))
        .collect()
}

struct Builder<'a> {
    a: &'a SharedDfa,
    b: &'a SharedDfa,
    sink_a: Vec<Option<bool>>,
    sink_b: Vec<Option<bool>>,
    op: BoolOp,
    keys: Vec<Key>,
    index: FxHashMap<Key, u32>,
    memo: FxHashMap<(Ref, Ref), Ref>,
    diagram: Diagram,
    max_states: usize,
}

impl Builder<'_> {
    fn key(&self, x: u32, y: u32) -> Key {
        let (sa, sb) = (self.sink_a[x as usize], self.sink_b[y as usize]);
        let op = self.op;
        let fixed_by = |v: bool, left: bool| {
            let f = |w: bool| if left { op.apply(v, w) } else { op.apply(w, v) };
            (f(false) == f(true)).then(|| f(false))
        };
        match (sa, sb) {
            (Some(va), Some(vb)) => Key::Sink(op.apply(va, vb)),
            (Some(va), None) => fixed_by(va, true).map_or(Key::Pair(x, y), Key::Sink),
            (None, Some(vb)) => fixed_by(vb, false).map_or(Key::Pair(x, y), Key::Sink),
            (None, None) => Key::Pair(x, y),
        }
    }

    fn state(&mut self, key: Key) -> Result<u32, ProductError> {
        if let Some(&id) = self.index.get(&key) {
            return Ok(id);
        }
        if self.keys.len() >= self.max_states {
            return Err(ProductError::TooManyStates {
                limit: self.max_states,
            });
        }
        let id = self.keys.len() as u32;
        self.keys.push(key);
        self.index.insert(key, id);
        Ok(id)
    }

    fn apply(&mut self, ra: Ref, rb: Ref) -> Result<Ref, ProductError> {
        if let (Some(x), Some(y)) = (ra.target(), rb.target()) {
            let key = self.key(x, y);
            return Ok(Ref::leaf(self.state(key)?));
        }
        if let Some(&r) = self.memo.get(&(ra, rb)) {
            return Ok(r);
        }
        let node = |d: &SharedDfa, r: Ref| r.target().is_none().then(|| d.diagram.node(r));
        let (na, nb) = (node(self.a, ra), node(self.b, rb));
        let var = na
            .map_or(u16::MAX, |n| n.var)
            .min(nb.map_or(u16::MAX, |n| n.var));
        let split = |n: Option<crate::automaton::diagram::Node>, r: Ref| match n {
            Some(n) if n.var == var => (n.lo, n.hi),
            _ => (r, r),
        };
        let ((a0, a1), (b0, b1)) = (split(na, ra), split(nb, rb));
        let lo = self.apply(a0, b0)?;
        let hi = self.apply(a1, b1)?;
        let r = self.diagram.mk(var, lo, hi);
        self.memo.insert((ra, rb), r);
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
) -> Result<SharedDfa, ProductError> {
    let mut builder = Builder {
        a,
        b,
        sink_a: sinks(a),
        sink_b: sinks(b),
        op,
        keys: Vec::new(),
        index: FxHashMap::default(),
        memo: FxHashMap::default(),
        diagram: Diagram::default(),
        max_states,
    };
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
    }
    Ok(SharedDfa {
        diagram: builder.diagram,
        roots,
        accepting,
        initial: 0,
        names: None,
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
        let mut d = Dfa::new(ab.clone(), 2, StateId(0));
        d.add_edge(StateId(0), x.not(), StateId(0));
        d.add_edge(StateId(0), x, StateId(1));
        d.add_edge(StateId(1), ab.tt(), StateId(1));
        d.set_accepting(StateId(1), true);
        d
    }

    #[test]
    fn shared_product_agrees_with_the_guard_product_on_every_short_word() {
        let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
        let (x, y) = (seen(&ab, 0), seen(&ab, 1));
        for op in [
            BoolOp::And,
            BoolOp::Or,
            BoolOp::Xor,
            BoolOp::Implies,
            BoolOp::Equiv,
        ] {
            let shared =
                product_shared(&SharedDfa::from_dfa(&x), &SharedDfa::from_dfa(&y), op, 100)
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
        )
        .unwrap();
        assert_eq!(p.num_states(), 2);
        assert!(
            product_shared(
                &SharedDfa::from_dfa(&x),
                &SharedDfa::from_dfa(&y),
                BoolOp::And,
                2
            )
            .is_err()
        );
    }
}
