//! Cheap, meaning-preserving simplification.
//!
//! [`simplify`] rewrites bottom-up with local rules, each valid at *every* position `i ∈ [0, n]`
//! of every trace by the table of `docs/semantics.md` (the end `i = n` included), so a subformula can
//! be replaced wherever it stands. The rules respect the two kinds of constants: `tt`/`ff` are
//! logical (`tt` holds at the end), `true` needs a letter (`true` fails at the end), and `false`
//! and `ff` both never hold. So `tt & φ = φ` but `true & φ = φ` only when `φ` itself needs a
//! letter (an atom, `X[!]`, `U`, `F`, …); `φ & !φ` never holds, but `φ | !φ` is `tt`, not
//! `true` (`!a` holds at the end).
//!
//! The rules: constant folding of `!`, `&`, `|`, `->`, `<->`, `^`; idempotence (the arena
//! merges duplicate children); `!!φ = φ`; complementary pairs; `F F φ = F φ`, `G G φ = G φ`,
//! `O O φ = O φ`, `H H φ = H φ`; temporal operators with constant arguments:
//! - `F ff = ff`, `F tt = F true = true`, `G tt = G true = tt`, `G ff = end`;
//! - `X[!] ff = ff`, `WX tt = tt`;
//! - `φ U ff = ff`, `φ U tt = φ U true = true`, `ff U ψ = true & ψ`, `φ U φ = true & φ`,
//!   `tt U ψ = true U ψ = F ψ`;
//! - `φ R tt = φ R true = tt`, `ff R ψ = G ψ`, `φ R ff = end`;
//! - `φ W tt = φ W true = tt W ψ = true W ψ = tt`, `φ W ff = G φ`;
//! - `φ M ff = ff M ψ = ff`, `tt M ψ = true M ψ = true & ψ`;
//! - `<ρ>ff = ff`, `[ρ]tt = tt`, and in regular expressions `tt?;ρ = ρ;tt? = ρ`, `(ρ*)* = ρ*`;
//! - `Y ff = ff`, `WY tt = tt`, `φ S ff = ff`, `φ S tt = tt`, `ff S ψ = ψ`,
//!   `O ff = H ff = ff`, `O tt = H tt = tt`.
//!
//! Letters of regular expressions are read only where a letter exists (`i < n`), so they are
//! simplified with `true`/`false` as their constants and stay propositional.
//!
//! The whole-trace verdict also depends on whether the formula is *pure past*. Rewrites can drop
//! the last past operator (`tt | Y a` becomes `tt`) or the last future one (`Y a & G tt`
//! becomes `Y a`); the result then gets a neutral conjunct, `WY tt` or `WX tt` respectively
//! (both hold everywhere), so the classification, and with it the verdict in both empty-trace
//! modes, is kept. The one exception is a result that never holds (`ff`, `false`), which rejects
//! every trace however it is read.
//!
//! Cost: linear in the number of distinct subformulas (one memoized pass, iterative over the
//! formula), plus the sizes of the n-ary nodes for the pair checks.

use super::{Arena, Formula, Node, Regex, RegexNode};
use rustc_hash::{FxHashMap, FxHashSet};

/// A simplified formula that holds at the same positions as `f` on every trace and has the same
/// whole-trace verdict in both empty-trace modes.
///
/// ```
/// use bolt::syntax::{Arena, simplify::simplify};
/// let mut arena = Arena::new();
/// let a = arena.atom_formula("a");
/// let fa = arena.eventually(a);
/// let ffa = arena.eventually(fa);
/// let tt = arena.tt();
/// let f = arena.and2(tt, ffa);
/// assert_eq!(simplify(&mut arena, f), fa); // tt & F F a = F a
/// let t = arena.true_();
/// let g = arena.and2(t, a);
/// assert_eq!(simplify(&mut arena, g), a); // true & a = a: `a` already needs a letter
/// let not_a = arena.not(a);
/// let h = arena.or2(a, not_a);
/// assert_eq!(simplify(&mut arena, h), tt); // a | !a holds at the end too
/// ```
pub fn simplify(arena: &mut Arena, f: Formula) -> Formula {
    let g = Simplifier {
        arena,
        memo: FxHashMap::default(),
        letter_memo: FxHashMap::default(),
    }
    .formula(f);
    let (was_past, is_past) = (arena.is_pure_past(f), arena.is_pure_past(g));
    if was_past == is_past || matches!(arena.node(g), Node::Ff | Node::False) {
        // A formula that never holds rejects every trace however it is classified.
        return g;
    }
    let neutral = if was_past {
        let tt = arena.tt();
        arena.intern(Node::WeakYesterday(tt))
    } else {
        let tt = arena.tt();
        arena.weak_next(tt)
    };
    if matches!(arena.node(g), Node::Tt) {
        neutral
    } else {
        arena.and2(g, neutral)
    }
}

/// Where a formula is read: anywhere (`Formula`), or only where a letter exists (`Letter`,
/// the letters of regular expressions, where `true` behaves as `tt`).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Formula,
    Letter,
}

struct Simplifier<'a> {
    arena: &'a mut Arena,
    memo: FxHashMap<Formula, Formula>,
    letter_memo: FxHashMap<Formula, Formula>,
}

impl Simplifier<'_> {
    fn formula(&mut self, f: Formula) -> Formula {
        self.run(f, Mode::Formula)
    }

    fn run(&mut self, f: Formula, mode: Mode) -> Formula {
        for g in self.arena.subformulas(f) {
            if !self.memo_of(mode).contains_key(&g) {
                let r = self.step(g, mode);
                self.memo_of_mut(mode).insert(g, r);
            }
        }
        self.memo_of(mode)[&f]
    }

    fn memo_of(&self, mode: Mode) -> &FxHashMap<Formula, Formula> {
        match mode {
            Mode::Formula => &self.memo,
            Mode::Letter => &self.letter_memo,
        }
    }

    fn memo_of_mut(&mut self, mode: Mode) -> &mut FxHashMap<Formula, Formula> {
        match mode {
            Mode::Formula => &mut self.memo,
            Mode::Letter => &mut self.letter_memo,
        }
    }

    /// The simplified `g`, its children already simplified in `mode`.
    fn step(&mut self, g: Formula, mode: Mode) -> Formula {
        let node = self.arena.node(g).clone();
        let s = |me: &Self, x: Formula| me.memo_of(mode)[&x];
        match node {
            Node::Atom(_)
            | Node::True
            | Node::False
            | Node::Tt
            | Node::Ff
            | Node::Last
            | Node::End
            | Node::Start => g,
            Node::Not(a) => {
                let a = s(self, a);
                self.not(a, mode)
            }
            Node::And(cs) => {
                let cs: Vec<Formula> = cs.iter().map(|c| s(self, *c)).collect();
                self.and(cs, mode)
            }
            Node::Or(cs) => {
                let cs: Vec<Formula> = cs.iter().map(|c| s(self, *c)).collect();
                self.or(cs, mode)
            }
            Node::Implies(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if a == b || self.never(a) || self.always(b, mode) {
                    self.always_const(mode)
                } else if self.always(a, mode) {
                    b
                } else if self.never(b) {
                    self.not(a, mode)
                } else {
                    self.arena.implies(a, b)
                }
            }
            Node::Equiv(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if a == b {
                    self.always_const(mode)
                } else if self.always(a, mode) {
                    b
                } else if self.always(b, mode) {
                    a
                } else if self.never(a) {
                    self.not(b, mode)
                } else if self.never(b) {
                    self.not(a, mode)
                } else {
                    self.arena.equiv(a, b)
                }
            }
            Node::Xor(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if a == b {
                    self.never_const(&[a, b], mode)
                } else if self.never(a) {
                    b
                } else if self.never(b) {
                    a
                } else if self.always(a, mode) {
                    self.not(b, mode)
                } else if self.always(b, mode) {
                    self.not(a, mode)
                } else {
                    self.arena.xor(a, b)
                }
            }
            // Temporal operators do not occur in letters (they are propositional), so from here
            // on `always` means `tt` only.
            Node::Next(a) => {
                let a = s(self, a);
                if self.never(a) {
                    self.arena.ff()
                } else {
                    self.arena.next(a)
                }
            }
            Node::WeakNext(a) => {
                let a = s(self, a);
                if self.is_tt(a) {
                    a
                } else {
                    self.arena.weak_next(a)
                }
            }
            Node::Until(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                self.until(a, b)
            }
            Node::Release(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if self.tt_or_true(b) {
                    // `¬φ U ¬ψ` needs ¬ψ at some j < n, where `true` holds.
                    self.arena.tt()
                } else if self.never(a) {
                    self.always_op(b)
                } else if self.never(b) {
                    // ¬(¬φ U tt) = ¬true: only the end is left.
                    self.arena.intern(Node::End)
                } else {
                    self.arena.release(a, b)
                }
            }
            Node::WeakUntil(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if self.tt_or_true(b) || self.tt_or_true(a) {
                    // `φ U tt` covers every i < n and `G φ` the end; `G true = tt`.
                    self.arena.tt()
                } else if self.never(b) {
                    self.always_op(a)
                } else {
                    self.arena.intern(Node::WeakUntil(a, b))
                }
            }
            Node::StrongRelease(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if self.never(a) || self.never(b) {
                    self.arena.ff()
                } else if self.tt_or_true(a) {
                    // ψ U (tt & ψ) = ψ U ψ = true & ψ, and `true & ψ` is ψ where U looks (j < n).
                    let t = self.arena.true_();
                    self.and(vec![t, b], Mode::Formula)
                } else {
                    self.arena.intern(Node::StrongRelease(a, b))
                }
            }
            Node::Eventually(a) => {
                let a = s(self, a);
                self.eventually(a)
            }
            Node::Always(a) => {
                let a = s(self, a);
                self.always_op(a)
            }
            Node::Diamond(r, a) => {
                let a = s(self, a);
                if self.never(a) {
                    self.arena.ff()
                } else {
                    let r = self.regex(r);
                    self.arena.diamond(r, a)
                }
            }
            Node::Box(r, a) => {
                let a = s(self, a);
                if self.is_tt(a) {
                    a
                } else {
                    let r = self.regex(r);
                    self.arena.box_(r, a)
                }
            }
            Node::Yesterday(a) => {
                let a = s(self, a);
                if self.never(a) {
                    self.arena.ff()
                } else {
                    self.arena.yesterday(a)
                }
            }
            Node::WeakYesterday(a) => {
                let a = s(self, a);
                if self.is_tt(a) {
                    a
                } else {
                    self.arena.intern(Node::WeakYesterday(a))
                }
            }
            Node::Since(a, b) => {
                let (a, b) = (s(self, a), s(self, b));
                if self.never(b) {
                    self.arena.ff()
                } else if self.is_tt(b) || self.never(a) {
                    // j = i is the only witness when φ never holds; with ψ = tt it works.
                    b
                } else {
                    self.arena.since(a, b)
                }
            }
            Node::Once(a) => {
                let a = s(self, a);
                if self.never(a) || self.is_tt(a) || matches!(self.arena.node(a), Node::Once(_)) {
                    a
                } else {
                    self.arena.intern(Node::Once(a))
                }
            }
            Node::Historically(a) => {
                let a = s(self, a);
                if self.never(a) {
                    // j = i is among the positions H looks at.
                    self.arena.ff()
                } else if self.is_tt(a) || matches!(self.arena.node(a), Node::Historically(_)) {
                    a
                } else {
                    self.arena.intern(Node::Historically(a))
                }
            }
        }
    }

    fn is_tt(&self, f: Formula) -> bool {
        matches!(self.arena.node(f), Node::Tt)
    }

    fn tt_or_true(&self, f: Formula) -> bool {
        matches!(self.arena.node(f), Node::Tt | Node::True)
    }

    /// `f` holds nowhere (`ff` and `false` alike).
    fn never(&self, f: Formula) -> bool {
        matches!(self.arena.node(f), Node::Ff | Node::False)
    }

    /// `f` holds wherever the mode reads it.
    fn always(&self, f: Formula, mode: Mode) -> bool {
        match mode {
            Mode::Formula => self.is_tt(f),
            Mode::Letter => self.tt_or_true(f),
        }
    }

    fn always_const(&mut self, mode: Mode) -> Formula {
        match mode {
            Mode::Formula => self.arena.tt(),
            Mode::Letter => self.arena.true_(),
        }
    }

    /// A constant that never holds: `false` when the operands were propositional (so a
    /// propositional formula stays propositional), `ff` otherwise.
    fn never_const(&mut self, operands: &[Formula], mode: Mode) -> Formula {
        if mode == Mode::Letter || operands.iter().all(|f| self.arena.is_propositional(*f)) {
            self.arena.false_()
        } else {
            self.arena.ff()
        }
    }

    fn not(&mut self, a: Formula, mode: Mode) -> Formula {
        match (self.arena.node(a).clone(), mode) {
            (Node::Not(b), _) => b,
            (Node::Tt, _) => self.arena.ff(),
            (Node::Ff | Node::False, _) => self.always_const(mode),
            (Node::True, Mode::Letter) => self.arena.false_(),
            _ => self.arena.not(a),
        }
    }

    fn flatten(&self, cs: Vec<Formula>, conj: bool) -> Vec<Formula> {
        let mut out = Vec::with_capacity(cs.len());
        for c in cs {
            match (self.arena.node(c), conj) {
                (Node::And(ds), true) | (Node::Or(ds), false) => out.extend(ds.iter().copied()),
                _ => out.push(c),
            }
        }
        out
    }

    /// True when two of `cs` are `φ` and `!φ`.
    fn has_complementary_pair(&self, cs: &[Formula]) -> bool {
        let set: FxHashSet<Formula> = cs.iter().copied().collect();
        cs.iter()
            .any(|c| matches!(self.arena.node(*c), Node::Not(d) if set.contains(d)))
    }

    fn and(&mut self, cs: Vec<Formula>, mode: Mode) -> Formula {
        let cs = self.flatten(cs, true);
        if cs.iter().any(|c| self.never(*c)) || self.has_complementary_pair(&cs) {
            return self.never_const(&cs, mode);
        }
        let mut rest: Vec<Formula> = cs.into_iter().filter(|c| !self.always(*c, mode)).collect();
        let is_true = |me: &Self, c: Formula| matches!(me.arena.node(c), Node::True);
        if mode == Mode::Formula
            && rest
                .iter()
                .any(|c| !is_true(self, *c) && self.needs_letter(*c))
        {
            // `true` only says i < n, which a conjunct needing a letter already says.
            rest.retain(|c| !matches!(self.arena.node(*c), Node::True));
        }
        if rest.is_empty() {
            return self.always_const(mode);
        }
        self.arena.and(rest)
    }

    fn or(&mut self, cs: Vec<Formula>, mode: Mode) -> Formula {
        let cs = self.flatten(cs, false);
        if cs.iter().any(|c| self.always(*c, mode)) || self.has_complementary_pair(&cs) {
            return self.always_const(mode);
        }
        let mut rest: Vec<Formula> = cs.iter().copied().filter(|c| !self.never(*c)).collect();
        if mode == Mode::Formula
            && rest
                .iter()
                .any(|c| matches!(self.arena.node(*c), Node::True))
        {
            // A disjunct needing a letter implies `true`.
            rest.retain(|c| matches!(self.arena.node(*c), Node::True) || !self.needs_letter(*c));
        }
        if rest.is_empty() {
            return self.never_const(&cs, mode);
        }
        self.arena.or(rest)
    }

    fn until(&mut self, a: Formula, b: Formula) -> Formula {
        if self.never(b) {
            self.arena.ff()
        } else if self.tt_or_true(b) {
            // The witness j = i exists exactly when i < n.
            self.arena.true_()
        } else if self.never(a) || a == b {
            // Only j = i can be the witness: ψ at i, and i < n.
            let t = self.arena.true_();
            self.and(vec![t, b], Mode::Formula)
        } else if self.tt_or_true(a) {
            // Every k < n has a letter, so `true U ψ` is `F ψ` by definition.
            self.eventually(b)
        } else {
            self.arena.until(a, b)
        }
    }

    fn eventually(&mut self, a: Formula) -> Formula {
        if self.never(a) {
            self.arena.ff()
        } else if self.tt_or_true(a) {
            self.arena.true_()
        } else if matches!(self.arena.node(a), Node::Eventually(_)) {
            a
        } else {
            self.arena.eventually(a)
        }
    }

    fn always_op(&mut self, a: Formula) -> Formula {
        if self.tt_or_true(a) {
            self.arena.tt()
        } else if self.never(a) {
            // No j ∈ [i, n) may exist: i = n.
            self.arena.intern(Node::End)
        } else if matches!(self.arena.node(a), Node::Always(_)) {
            a
        } else {
            self.arena.always(a)
        }
    }

    /// A sufficient condition for `π, i ⊨ f ⇒ i < n` (a shallow look, false when unsure).
    fn needs_letter(&self, f: Formula) -> bool {
        self.needs_letter_within(f, 8)
    }

    fn needs_letter_within(&self, f: Formula, fuel: u32) -> bool {
        if fuel == 0 {
            return false;
        }
        match self.arena.node(f) {
            Node::Atom(_)
            | Node::True
            | Node::Last
            | Node::Next(_)
            | Node::Until(..)
            | Node::StrongRelease(..)
            | Node::Eventually(_) => true,
            Node::Not(a) => matches!(self.arena.node(*a), Node::End),
            Node::And(cs) => cs.iter().any(|c| self.needs_letter_within(*c, fuel - 1)),
            Node::Or(cs) => cs.iter().all(|c| self.needs_letter_within(*c, fuel - 1)),
            _ => false,
        }
    }

    /// Letters are simplified where a letter exists, tests anywhere; the expression is rebuilt
    /// bottom up over [`Arena::subregexes`] (no recursion).
    fn regex(&mut self, r: Regex) -> Regex {
        let mut done: FxHashMap<Regex, Regex> = FxHashMap::default();
        for g in self.arena.subregexes(r) {
            let simplified = self.regex_step(g, &done);
            done.insert(g, simplified);
        }
        done[&r]
    }

    /// The simplified `r`, its sub-expressions already simplified in `done`.
    fn regex_step(&mut self, r: Regex, done: &FxHashMap<Regex, Regex>) -> Regex {
        let node = match self.arena.regex_node(r).clone() {
            RegexNode::Letter(f) => {
                let mode = if self.arena.is_propositional(f) {
                    Mode::Letter
                } else {
                    Mode::Formula
                };
                RegexNode::Letter(self.run(f, mode))
            }
            RegexNode::Test(f) => RegexNode::Test(self.memo[&f]),
            RegexNode::Seq(a, b) => {
                let (a, b) = (done[&a], done[&b]);
                if self.is_tt_test(a) {
                    return b;
                }
                if self.is_tt_test(b) {
                    return a;
                }
                RegexNode::Seq(a, b)
            }
            RegexNode::Choice(a, b) => RegexNode::Choice(done[&a], done[&b]),
            RegexNode::Star(a) => {
                let a = done[&a];
                if matches!(self.arena.regex_node(a), RegexNode::Star(_)) {
                    return a;
                }
                RegexNode::Star(a)
            }
        };
        self.arena.intern_regex(node)
    }

    fn is_tt_test(&self, r: Regex) -> bool {
        matches!(self.arena.regex_node(r), RegexNode::Test(f) if self.is_tt(*f))
    }
}
