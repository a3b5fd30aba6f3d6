//! Negation normal form: negations pushed down to the literals, by the dualities of the table of
//! `docs/semantics.md`.
//!
//! # What NNF means here
//! A formula is in NNF ([`is_nnf`]) when it has no `->`, `<->`, `^`, and every `!` stands directly
//! above one of
//! - an atom `a`, or one of the leaves `true`, `last`, `end`, `start` — together with their
//!   negations these are the *literals*;
//! - a since `φ S ψ` (whose arguments are themselves in NNF): the node set has no dual of `S`
//!   (a weak since), so `!(φ S ψ)` keeps its negation.
//!
//! Why those leaves keep their `!`: the negations of `true`, `last`, `end` and `start` are the
//! positions `i = n`, `i ≠ n − 1`, `i < n` and `i > 0`, which are expressible (`end`,
//! `end | X[!] tt`, `true`, `Y tt`), but `end ≡ !true` and `true ≡ !end` swap a future leaf for a
//! propositional one, which changes whether a formula is *pure past* and so how the whole trace
//! is judged (`!true | Y a` is pure past, `end | Y a` is not). Literals keep the classification
//! exact. In particular `!true` is NOT `false`: it holds at the end.
//!
//! The logical constants fold: `!tt = ff`, `!ff = tt`, and `!false = tt` (`false` never holds,
//! so its negation holds everywhere, the end included). `tt`, `ff`, `true` and `false` are kept
//! as they are in positive position.
//!
//! The dualities used (each follows from the table, see the tests in `tests/semantics_*.rs`):
//! `!X[!]φ = WX !φ`, `!WX φ = X[!] !φ`, `!(φ U ψ) = !φ R !ψ`, `!(φ R ψ) = !φ U !ψ`,
//! `!(φ W ψ) = !φ M !ψ`, `!(φ M ψ) = !φ W !ψ`, `!F φ = G !φ`, `!G φ = F !φ`,
//! `!<ρ>φ = [ρ]!φ`, `![ρ]φ = <ρ>!φ`, `!Y φ = WY !φ`, `!WY φ = Y !φ`, `!O φ = H !φ`,
//! `!H φ = O !φ`, and `φ -> ψ = !φ | ψ`, `φ <-> ψ = (φ & ψ) | (!φ & !ψ)`,
//! `φ ^ ψ = (φ & !ψ) | (!φ & ψ)`. Letters and tests of regular expressions are put in NNF too
//! (a propositional letter stays propositional).
//!
//! Invariants: the result holds at exactly the same positions of every trace as the input, and
//! has the same past and future operators up to these dualities, so [`Arena::is_pure_past`]
//! gives the same answer and the whole-trace verdict is the same in both empty-trace modes.
//!
//! Cost: linear in the number of distinct (subformula, polarity) pairs, except that `<->` and
//! `^` need both polarities of their arguments. The traversal is iterative: deep formulas do not
//! overflow the stack.

use super::{Arena, Formula, Node, Regex, RegexNode};
use rustc_hash::FxHashMap;

/// The negation normal form of `f` (see the module documentation for the exact form).
///
/// ```
/// use bolt::syntax::{Arena, Node, nnf::nnf};
/// let mut arena = Arena::new();
/// let a = arena.atom_formula("a");
/// let b = arena.atom_formula("b");
/// let u = arena.until(a, b);
/// let f = arena.not(u);
/// let g = nnf(&mut arena, f);
/// let (na, nb) = (arena.not(a), arena.not(b));
/// assert_eq!(g, arena.release(na, nb)); // !(a U b) = !a R !b
/// ```
pub fn nnf(arena: &mut Arena, f: Formula) -> Formula {
    Nnf {
        arena,
        memo: FxHashMap::default(),
    }
    .run(f, true)
}

/// True when `f` is in negation normal form (see the module documentation).
///
/// ```
/// use bolt::syntax::{Arena, nnf::is_nnf};
/// let mut arena = Arena::new();
/// let t = arena.true_();
/// let not_true = arena.not(t);
/// let not_not_true = arena.not(not_true);
/// assert!(is_nnf(&arena, not_true));
/// assert!(!is_nnf(&arena, not_not_true));
/// ```
pub fn is_nnf(arena: &Arena, f: Formula) -> bool {
    arena
        .subformulas(f)
        .into_iter()
        .all(|g| match arena.node(g) {
            Node::Implies(..) | Node::Equiv(..) | Node::Xor(..) => false,
            Node::Not(a) => matches!(
                arena.node(*a),
                Node::Atom(_) | Node::True | Node::Last | Node::End | Node::Start | Node::Since(..)
            ),
            _ => true,
        })
}

struct Nnf<'a> {
    arena: &'a mut Arena,
    /// `(g, true)` ↦ NNF of `g`; `(g, false)` ↦ NNF of `!g`.
    memo: FxHashMap<(Formula, bool), Formula>,
}

impl Nnf<'_> {
    /// Demand-driven iterative post-order over (formula, polarity) pairs.
    fn run(&mut self, f: Formula, positive: bool) -> Formula {
        let mut stack = vec![(f, positive, false)];
        while let Some((g, pol, expanded)) = stack.pop() {
            if self.memo.contains_key(&(g, pol)) {
                continue;
            }
            if expanded {
                let r = self.build(g, pol);
                self.memo.insert((g, pol), r);
                continue;
            }
            stack.push((g, pol, true));
            for need in self.needs(g, pol) {
                if !self.memo.contains_key(&need) {
                    stack.push((need.0, need.1, false));
                }
            }
        }
        self.memo[&(f, positive)]
    }

    /// The (child, polarity) pairs `build(g, pol)` reads.
    fn needs(&self, g: Formula, pol: bool) -> Vec<(Formula, bool)> {
        let arena = &*self.arena;
        match arena.node(g) {
            Node::Atom(_)
            | Node::True
            | Node::False
            | Node::Tt
            | Node::Ff
            | Node::Last
            | Node::End
            | Node::Start => vec![],
            Node::Not(a) => vec![(*a, !pol)],
            Node::And(cs) | Node::Or(cs) => cs.iter().map(|c| (*c, pol)).collect(),
            Node::Implies(a, b) => vec![(*a, !pol), (*b, pol)],
            Node::Equiv(a, b) | Node::Xor(a, b) => {
                vec![(*a, true), (*a, false), (*b, true), (*b, false)]
            }
            Node::Next(a)
            | Node::WeakNext(a)
            | Node::Eventually(a)
            | Node::Always(a)
            | Node::Yesterday(a)
            | Node::WeakYesterday(a)
            | Node::Once(a)
            | Node::Historically(a) => vec![(*a, pol)],
            Node::Until(a, b)
            | Node::Release(a, b)
            | Node::WeakUntil(a, b)
            | Node::StrongRelease(a, b) => vec![(*a, pol), (*b, pol)],
            // A negated since keeps its `!`, so its arguments are needed positively.
            Node::Since(a, b) => vec![(*a, true), (*b, true)],
            Node::Diamond(r, a) | Node::Box(r, a) => {
                let mut v: Vec<_> = arena
                    .regex_formulas(*r)
                    .into_iter()
                    .map(|x| (x, true))
                    .collect();
                v.push((*a, pol));
                v
            }
        }
    }

    fn get(&self, g: Formula, pol: bool) -> Formula {
        self.memo[&(g, pol)]
    }

    fn build(&mut self, g: Formula, pol: bool) -> Formula {
        let node = self.arena.node(g).clone();
        match node {
            Node::Atom(_) | Node::True | Node::Last | Node::End | Node::Start => {
                if pol {
                    g
                } else {
                    self.arena.not(g)
                }
            }
            Node::False => {
                if pol {
                    g
                } else {
                    self.arena.tt()
                }
            }
            Node::Tt => {
                if pol {
                    g
                } else {
                    self.arena.ff()
                }
            }
            Node::Ff => {
                if pol {
                    g
                } else {
                    self.arena.tt()
                }
            }
            Node::Not(a) => self.get(a, !pol),
            Node::And(ref cs) | Node::Or(ref cs) => {
                let kids: Vec<Formula> = cs.iter().map(|c| self.get(*c, pol)).collect();
                let conj = matches!(node, Node::And(_)) == pol;
                if conj {
                    self.arena.and(kids)
                } else {
                    self.arena.or(kids)
                }
            }
            Node::Implies(a, b) => {
                if pol {
                    let (na, pb) = (self.get(a, false), self.get(b, true));
                    self.arena.or2(na, pb)
                } else {
                    let (pa, nb) = (self.get(a, true), self.get(b, false));
                    self.arena.and2(pa, nb)
                }
            }
            Node::Equiv(a, b) | Node::Xor(a, b) => {
                let same = matches!(node, Node::Equiv(..)) == pol;
                let (pa, na) = (self.get(a, true), self.get(a, false));
                let (pb, nb) = (self.get(b, true), self.get(b, false));
                let (l, r) = if same {
                    (self.arena.and2(pa, pb), self.arena.and2(na, nb))
                } else {
                    (self.arena.and2(pa, nb), self.arena.and2(na, pb))
                };
                self.arena.or2(l, r)
            }
            Node::Next(a) => self.unary(a, pol, Node::Next, Node::WeakNext),
            Node::WeakNext(a) => self.unary(a, pol, Node::WeakNext, Node::Next),
            Node::Eventually(a) => self.unary(a, pol, Node::Eventually, Node::Always),
            Node::Always(a) => self.unary(a, pol, Node::Always, Node::Eventually),
            Node::Yesterday(a) => self.unary(a, pol, Node::Yesterday, Node::WeakYesterday),
            Node::WeakYesterday(a) => self.unary(a, pol, Node::WeakYesterday, Node::Yesterday),
            Node::Once(a) => self.unary(a, pol, Node::Once, Node::Historically),
            Node::Historically(a) => self.unary(a, pol, Node::Historically, Node::Once),
            Node::Until(a, b) => self.binary(a, b, pol, Node::Until, Node::Release),
            Node::Release(a, b) => self.binary(a, b, pol, Node::Release, Node::Until),
            Node::WeakUntil(a, b) => self.binary(a, b, pol, Node::WeakUntil, Node::StrongRelease),
            Node::StrongRelease(a, b) => {
                self.binary(a, b, pol, Node::StrongRelease, Node::WeakUntil)
            }
            Node::Since(a, b) => {
                let (pa, pb) = (self.get(a, true), self.get(b, true));
                let s = self.arena.since(pa, pb);
                if pol { s } else { self.arena.not(s) }
            }
            Node::Diamond(r, a) | Node::Box(r, a) => {
                let r = self.regex(r);
                let a = self.get(a, pol);
                let diamond = matches!(node, Node::Diamond(..)) == pol;
                if diamond {
                    self.arena.diamond(r, a)
                } else {
                    self.arena.box_(r, a)
                }
            }
        }
    }

    fn unary(
        &mut self,
        a: Formula,
        pol: bool,
        same: fn(Formula) -> Node,
        dual: fn(Formula) -> Node,
    ) -> Formula {
        let a = self.get(a, pol);
        self.arena.intern(if pol { same(a) } else { dual(a) })
    }

    fn binary(
        &mut self,
        a: Formula,
        b: Formula,
        pol: bool,
        same: fn(Formula, Formula) -> Node,
        dual: fn(Formula, Formula) -> Node,
    ) -> Formula {
        let (a, b) = (self.get(a, pol), self.get(b, pol));
        self.arena.intern(if pol { same(a, b) } else { dual(a, b) })
    }

    /// The regular expression with its letters and tests in NNF (already memoized positively),
    /// rebuilt bottom up over [`Arena::subregexes`] (no recursion).
    fn regex(&mut self, r: Regex) -> Regex {
        let mut done: FxHashMap<Regex, Regex> = FxHashMap::default();
        for g in self.arena.subregexes(r) {
            let node = match self.arena.regex_node(g).clone() {
                RegexNode::Letter(f) => RegexNode::Letter(self.get(f, true)),
                RegexNode::Test(f) => RegexNode::Test(self.get(f, true)),
                RegexNode::Seq(a, b) => RegexNode::Seq(done[&a], done[&b]),
                RegexNode::Choice(a, b) => RegexNode::Choice(done[&a], done[&b]),
                RegexNode::Star(a) => RegexNode::Star(done[&a]),
            };
            let n = self.arena.intern_regex(node);
            done.insert(g, n);
        }
        done[&r]
    }
}
