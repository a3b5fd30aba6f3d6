//! Unfolding a fixpoint without walking what its literal absorbs.
//!
//! `a U b` unfolds to `δ(b) ∨ (δ(a) ∧ o)`, with `o` the closed literal of the until itself. When
//! every obligation that `δ(b)` mentions implies the until, `o` absorbs them: where `o` is false
//! so are they, and `δ(b) ∨ o` is `δ(b)⁰ ∨ o`, `δ(b)` with every obligation false. Dually for
//! releases and `G` when the fixpoint implies every obligation `δ(b)` mentions: `δ(b) ∧ o` is
//! `δ(b)¹ ∧ o`. The restrictions are memoized per node, and the unfolding is
//! `ite(δ(a), δ(b)⁰ ∨ o, δ(b))`.
//!
//! Invariants: the result is the very function of the plain unfolding (the tests compare); what
//! `δ(f)` mentions ([`Mentions`]) is derived from the formula and the implications found
//! directly, and forgotten with the progressions.
//!
//! Costs: in a chain of n nested untils or releases every link is absorbed, and each unfolding
//! costs a few nodes; joining `δ(b)` with `o` directly walks all of `δ(b)` and the n − i
//! obligations below it, only to find that they vanish: n²/2 steps for the chain (n = 1000:
//! 0.8 s against 0.05 s).

use oxidd::bdd::BDDFunction as Dd;
use oxidd::{BooleanFunction, Function};

use super::Res;
use super::implications::Kind;
use super::kernel::{node_id, restrict_in};
use super::progression::Progress;
use crate::syntax::{Formula, Node};

/// What the progression of a formula can mention of the obligations: whether any, and an
/// obligation that all of them imply (`weakest`) and one that implies all of them
/// (`strongest`), where one is known (through implications found directly, see
/// [`Progress::implies_known`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Mentions {
    pub(super) any: bool,
    pub(super) weakest: Option<usize>,
    pub(super) strongest: Option<usize>,
}

impl Mentions {
    pub(super) const NONE: Mentions = Mentions {
        any: false,
        weakest: None,
        strongest: None,
    };
    pub(super) const UNKNOWN: Mentions = Mentions {
        any: true,
        weakest: None,
        strongest: None,
    };
    pub(super) fn one(i: usize) -> Mentions {
        Mentions {
            any: true,
            weakest: Some(i),
            strongest: Some(i),
        }
    }
}

impl<'a> Progress<'a> {
    /// `δ(f)` for a fixpoint `f` (obligation `(f, kind)`, the "again" literal `o`):
    /// `δ(b) ∨ (δ(a) ∧ o)` for `a U b` and `a W b` (`or`; `F b` without `a`), `δ(b) ∧ (δ(a) ∨ o)`
    /// for `a R b` and `a M b` (`G b` without `a`).
    ///
    /// When every obligation `δ(b)` mentions implies `f` (`or`), `δ(b) ∨ o` is `δ(b)⁰ ∨ o`,
    /// `δ(b)` with every obligation false ([`Progress::restrict`]): where `o` is false so are the
    /// obligations implying it, the only ones `δ(b)` reads. Dually, when `f` implies every
    /// obligation `δ(b)` mentions, `δ(b) ∧ o` is `δ(b)¹ ∧ o`. Then `f` is unfolded as
    /// `ite(δ(a), δ(b)⁰ ∨ o, δ(b))` (or `ite(δ(a), δ(b), δ(b)¹ ∧ o)`): in a chain of nested
    /// untils or releases each obligation implies the next, and joining `δ(b)` with `o`
    /// directly walks all of `δ(b)`, the n − i obligations below, only to find that they
    /// vanish: n²/2 steps for the chain, most of its time (n = 1000: 0.8 s).
    pub(super) fn unfold(
        &mut self,
        f: Formula,
        kind: Kind,
        a: Option<Formula>,
        b: Formula,
        or: bool,
    ) -> Res<Dd> {
        let o = self.register(f, kind)?;
        let again = self.closed[o].clone();
        let db = self.delta(b)?;
        let da = match a {
            Some(a) => Some(self.delta(a)?),
            None => None,
        };
        let m = self.mentions(b);
        let absorbed = if or {
            m.weakest.map(|w| self.implies_known(w, o))
        } else {
            m.strongest.map(|s| self.implies_known(o, s))
        };
        let joined = match (absorbed, m.any) {
            (_, false) | (Some(true), _) => {
                let r = if m.any {
                    self.restrict(&db, !or)?
                } else {
                    db.clone()
                };
                if or { r.or(&again)? } else { r.and(&again)? }
            }
            _ => {
                return Ok(match (da, or) {
                    (Some(da), true) => db.or(&da.and(&again)?)?,
                    (Some(da), false) => db.and(&da.or(&again)?)?,
                    (None, true) => db.or(&again)?,
                    (None, false) => db.and(&again)?,
                });
            }
        };
        Ok(match (da, or) {
            (Some(da), true) => da.ite(&joined, &db)?,
            (Some(da), false) => da.ite(&db, &joined)?,
            (None, _) => joined,
        })
    }

    /// Whether obligation `a` is known to imply obligation `b`: the same, or implied directly.
    pub(super) fn implies_known(&self, a: usize, b: usize) -> bool {
        a == b || self.implications.implied_by[b].contains(&a)
    }

    /// What `δ(f)` can mention of the obligations (see [`Mentions`]), memoized.
    pub(super) fn mentions(&mut self, f: Formula) -> Mentions {
        if let Some(&m) = self.mention_memo.get(&f) {
            return m;
        }
        let own = |p: &Self, g: Formula, kind: Kind| match p.obligation_index.get(&(g, kind)) {
            Some(&i) => Mentions::one(i),
            None => Mentions::UNKNOWN,
        };
        let node = self.arena.node(f).clone();
        let m = match node {
            Node::Atom(_)
            | Node::True
            | Node::False
            | Node::Tt
            | Node::Ff
            | Node::End
            | Node::Start
            | Node::Yesterday(_)
            | Node::WeakYesterday(_) => Mentions::NONE,
            Node::Last => {
                let ff = self.arena.ff();
                own(self, ff, Kind::Weak)
            }
            Node::Not(a) => self.mentions(a),
            Node::And(cs) | Node::Or(cs) => {
                let mut m = Mentions::NONE;
                for &c in cs.iter() {
                    let mc = self.mentions(c);
                    m = self.join(m, mc);
                }
                m
            }
            Node::Implies(a, b) | Node::Equiv(a, b) | Node::Xor(a, b) | Node::Since(a, b) => {
                let (ma, mb) = (self.mentions(a), self.mentions(b));
                self.join(ma, mb)
            }
            Node::Once(a) | Node::Historically(a) => self.mentions(a),
            Node::Next(a) => own(self, a, Kind::Strong),
            Node::WeakNext(a) => own(self, a, Kind::Weak),
            Node::Until(a, b)
            | Node::StrongRelease(a, b)
            | Node::WeakUntil(a, b)
            | Node::Release(a, b) => {
                let kind = match node {
                    Node::Until(..) | Node::StrongRelease(..) => Kind::Strong,
                    _ => Kind::Weak,
                };
                let o = own(self, f, kind);
                let (ma, mb) = (self.mentions(a), self.mentions(b));
                let m = self.join(ma, mb);
                self.join(o, m)
            }
            Node::Eventually(a) | Node::Always(a) => {
                let kind = if matches!(node, Node::Eventually(_)) {
                    Kind::Strong
                } else {
                    Kind::Weak
                };
                let o = own(self, f, kind);
                let m = self.mentions(a);
                self.join(o, m)
            }
            Node::Diamond(..) | Node::Box(..) => Mentions::UNKNOWN,
        };
        self.mention_memo.insert(f, m);
        m
    }

    /// The mentions of two formulas together.
    pub(super) fn join(&self, x: Mentions, y: Mentions) -> Mentions {
        if !x.any {
            return y;
        }
        if !y.any {
            return x;
        }
        // The one of `a` and `b` that the other implies (`weaker`), or that implies the other.
        let pick = |a: Option<usize>, b: Option<usize>, weaker: bool| {
            let (a, b) = (a?, b?);
            let (a_to_b, b_to_a) = (self.implies_known(a, b), self.implies_known(b, a));
            match (a_to_b, b_to_a, weaker) {
                (true, _, true) | (_, true, false) => Some(b),
                (_, true, true) | (true, _, false) => Some(a),
                _ => None,
            }
        };
        Mentions {
            any: true,
            weakest: pick(x.weakest, y.weakest, true),
            strongest: pick(x.strongest, y.strongest, false),
        }
    }

    /// `f` with every obligation variable set to `value`, memoized per node (valid while the
    /// progressions that hold the nodes are: cleared with them).
    pub(super) fn restrict(&mut self, f: &Dd, value: bool) -> Res<Dd> {
        let ob = self.obligation_base() as u32;
        let memo = &mut self.restricted[usize::from(value)];
        f.with_manager_shared(|m, e| {
            restrict_in(m, e, ob, value, memo)?;
            Ok(memo[node_id(e)].clone())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::translate::direct::test_util::with_progress;

    /// The unfolding of a fixpoint through an absorbed literal gives the very function of the
    /// plain unfolding, and chains of untils and releases take that path at every link.
    #[test]
    fn absorbed_unfoldings_equal_the_plain_ones() {
        let chains = [
            "p1 U (p2 U (p3 U (p4 U p5)))",
            "p1 R (p2 R (p3 R (p4 R q)))",
            "p1 W (p2 W (p3 M (p4 U p5)))",
            "F(a & F(b & X[!] F c)) | G(a -> G(b | G c))",
            "(a U (b U c)) & (b R (a R c)) & F(a U b)",
        ];
        for text in chains {
            with_progress(text, |p, _| {
                for i in 0..p.obligations.len() {
                    let (f, _) = p.obligations[i];
                    let node = p.arena.node(f).clone();
                    let (a, b, or) = match node {
                        Node::Until(a, b) | Node::WeakUntil(a, b) => (Some(a), b, true),
                        Node::Release(a, b) | Node::StrongRelease(a, b) => (Some(a), b, false),
                        Node::Eventually(b) => (None, b, true),
                        Node::Always(b) => (None, b, false),
                        _ => continue,
                    };
                    let got = p.delta(f).unwrap();
                    let again = p.closed[i].clone();
                    let db = p.delta(b).unwrap();
                    let plain = match (a.map(|a| p.delta(a).unwrap()), or) {
                        (Some(da), true) => db.or(&da.and(&again).unwrap()).unwrap(),
                        (Some(da), false) => db.and(&da.or(&again).unwrap()).unwrap(),
                        (None, true) => db.or(&again).unwrap(),
                        (None, false) => db.and(&again).unwrap(),
                    };
                    assert!(got == plain, "{text}: obligation {i}");
                }
            });
        }
    }
}
