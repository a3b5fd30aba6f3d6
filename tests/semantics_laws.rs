//! Laws of the reference semantics, checked on seeded random formulas and traces:
//!
//! - the evaluator agrees with a second, naive oracle written independently from the table of
//!   `docs/semantics.md` (quantifiers over positions, regular expressions as explicit sets of pairs
//!   with the star as a closure), at every position and for the whole-trace verdict;
//! - LTLf operators agree with their LDLf encodings, derived by hand below;
//! - `nnf` and `simplify` keep the truth value at every position and the verdict in both
//!   empty-trace modes;
//! - the random generator honours its configuration and covers every node kind.
//!
//! Everything is deterministic: a failure prints the seed and the formula.

use bolt::semantics::{EmptyTrace, Evaluator};
use bolt::syntax::nnf::{is_nnf, nnf};
use bolt::syntax::random::{RandomConfig, atom_pool, random_formula, random_trace};
use bolt::syntax::simplify::simplify;
use bolt::syntax::{Arena, Atom, Formula, Node, Regex, RegexNode};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::{BTreeSet, HashMap};

/// A debugging printer (the crate's printer is not relied on here).
fn show(ar: &Arena, f: Formula) -> String {
    let s = |g: Formula| show(ar, g);
    match ar.node(f) {
        Node::Atom(a) => ar.atom_name(*a).to_owned(),
        Node::True => "true".into(),
        Node::False => "false".into(),
        Node::Tt => "tt".into(),
        Node::Ff => "ff".into(),
        Node::Last => "last".into(),
        Node::End => "end".into(),
        Node::Start => "start".into(),
        Node::Not(a) => format!("!{}", s(*a)),
        Node::And(cs) => format!(
            "({})",
            cs.iter().map(|c| s(*c)).collect::<Vec<_>>().join(" & ")
        ),
        Node::Or(cs) => format!(
            "({})",
            cs.iter().map(|c| s(*c)).collect::<Vec<_>>().join(" | ")
        ),
        Node::Implies(a, b) => format!("({} -> {})", s(*a), s(*b)),
        Node::Equiv(a, b) => format!("({} <-> {})", s(*a), s(*b)),
        Node::Xor(a, b) => format!("({} ^ {})", s(*a), s(*b)),
        Node::Next(a) => format!("X[!]{}", s(*a)),
        Node::WeakNext(a) => format!("WX {}", s(*a)),
        Node::Until(a, b) => format!("({} U {})", s(*a), s(*b)),
        Node::Release(a, b) => format!("({} R {})", s(*a), s(*b)),
        Node::WeakUntil(a, b) => format!("({} W {})", s(*a), s(*b)),
        Node::StrongRelease(a, b) => format!("({} M {})", s(*a), s(*b)),
        Node::Eventually(a) => format!("F {}", s(*a)),
        Node::Always(a) => format!("G {}", s(*a)),
        Node::Diamond(r, a) => format!("<{}>{}", show_re(ar, *r), s(*a)),
        Node::Box(r, a) => format!("[{}]{}", show_re(ar, *r), s(*a)),
        Node::Yesterday(a) => format!("Y {}", s(*a)),
        Node::WeakYesterday(a) => format!("WY {}", s(*a)),
        Node::Since(a, b) => format!("({} S {})", s(*a), s(*b)),
        Node::Once(a) => format!("O {}", s(*a)),
        Node::Historically(a) => format!("H {}", s(*a)),
    }
}

fn show_re(ar: &Arena, r: Regex) -> String {
    match ar.regex_node(r) {
        RegexNode::Letter(f) => show(ar, *f),
        RegexNode::Test(f) => format!("{}?", show(ar, *f)),
        RegexNode::Seq(a, b) => format!("({}; {})", show_re(ar, *a), show_re(ar, *b)),
        RegexNode::Choice(a, b) => format!("({} + {})", show_re(ar, *a), show_re(ar, *b)),
        RegexNode::Star(a) => format!("({})*", show_re(ar, *a)),
    }
}

/// The naive oracle: each clause of the table as a quantifier over positions, memoized only
/// to keep it fast enough.
struct Naive<'a> {
    ar: &'a Arena,
    tr: &'a [Vec<Atom>],
    memo: HashMap<(Formula, usize), bool>,
    rel_memo: HashMap<Regex, BTreeSet<(usize, usize)>>,
}

impl<'a> Naive<'a> {
    fn new(ar: &'a Arena, tr: &'a [Vec<Atom>]) -> Self {
        Naive {
            ar,
            tr,
            memo: HashMap::new(),
            rel_memo: HashMap::new(),
        }
    }

    fn sat(&mut self, f: Formula, i: usize) -> bool {
        if let Some(&v) = self.memo.get(&(f, i)) {
            return v;
        }
        let n = self.tr.len();
        let v = match self.ar.node(f).clone() {
            Node::Atom(a) => i < n && self.tr[i].contains(&a),
            Node::True => i < n,
            Node::False | Node::Ff => false,
            Node::Tt => true,
            Node::Last => n > 0 && i == n - 1,
            Node::End => i == n,
            Node::Start => i == 0,
            Node::Not(a) => !self.sat(a, i),
            Node::And(cs) => cs.iter().all(|c| self.sat(*c, i)),
            Node::Or(cs) => cs.iter().any(|c| self.sat(*c, i)),
            Node::Implies(a, b) => !self.sat(a, i) || self.sat(b, i),
            Node::Equiv(a, b) => self.sat(a, i) == self.sat(b, i),
            Node::Xor(a, b) => self.sat(a, i) != self.sat(b, i),
            Node::Next(a) => i + 1 < n && self.sat(a, i + 1),
            Node::WeakNext(a) => i + 1 >= n || self.sat(a, i + 1),
            Node::Until(a, b) => self.until(a, b, i),
            // ¬(¬φ U ¬ψ): no j < n with ¬ψ such that ¬φ held all the way before it.
            Node::Release(a, b) => {
                !(i..n).any(|j| !self.sat(b, j) && (i..j).all(|k| !self.sat(a, k)))
            }
            Node::WeakUntil(a, b) => self.until(a, b, i) || (i..n).all(|j| self.sat(a, j)),
            // ψ U (φ ∧ ψ).
            Node::StrongRelease(a, b) => {
                (i..n).any(|j| self.sat(a, j) && self.sat(b, j) && (i..j).all(|k| self.sat(b, k)))
            }
            // true U φ, and `true` holds at every k < n.
            Node::Eventually(a) => (i..n).any(|j| self.sat(a, j)),
            Node::Always(a) => (i..n).all(|j| self.sat(a, j)),
            Node::Diamond(r, a) => {
                let rel = self.rel(r);
                let ends: Vec<usize> = rel.iter().filter(|p| p.0 == i).map(|p| p.1).collect();
                ends.into_iter().any(|j| self.sat(a, j))
            }
            Node::Box(r, a) => {
                let rel = self.rel(r);
                let ends: Vec<usize> = rel.iter().filter(|p| p.0 == i).map(|p| p.1).collect();
                ends.into_iter().all(|j| self.sat(a, j))
            }
            Node::Yesterday(a) => i > 0 && self.sat(a, i - 1),
            Node::WeakYesterday(a) => i == 0 || self.sat(a, i - 1),
            Node::Since(a, b) => {
                (0..=i).any(|j| self.sat(b, j) && (j + 1..=i).all(|k| self.sat(a, k)))
            }
            Node::Once(a) => (0..=i).any(|j| self.sat(a, j)),
            Node::Historically(a) => (0..=i).all(|j| self.sat(a, j)),
        };
        self.memo.insert((f, i), v);
        v
    }

    fn until(&mut self, a: Formula, b: Formula, i: usize) -> bool {
        let n = self.tr.len();
        (i..n).any(|j| self.sat(b, j) && (i..j).all(|k| self.sat(a, k)))
    }

    /// R(ρ) as an explicit set of pairs of positions.
    fn rel(&mut self, r: Regex) -> BTreeSet<(usize, usize)> {
        if let Some(v) = self.rel_memo.get(&r) {
            return v.clone();
        }
        let n = self.tr.len();
        let v: BTreeSet<(usize, usize)> = match self.ar.regex_node(r).clone() {
            RegexNode::Letter(phi) => (0..n)
                .filter(|&i| self.sat(phi, i))
                .map(|i| (i, i + 1))
                .collect(),
            RegexNode::Test(psi) => (0..=n)
                .filter(|&i| self.sat(psi, i))
                .map(|i| (i, i))
                .collect(),
            RegexNode::Choice(a, b) => self.rel(a).union(&self.rel(b)).copied().collect(),
            RegexNode::Seq(a, b) => compose(&self.rel(a), &self.rel(b)),
            RegexNode::Star(a) => {
                let step = self.rel(a);
                let mut closure: BTreeSet<(usize, usize)> = (0..=n).map(|i| (i, i)).collect();
                loop {
                    let more: BTreeSet<_> =
                        closure.union(&compose(&closure, &step)).copied().collect();
                    if more == closure {
                        break closure;
                    }
                    closure = more;
                }
            }
        };
        self.rel_memo.insert(r, v.clone());
        v
    }

    /// The verdict of `docs/semantics.md`, with the pure-past classification computed here.
    fn holds(&mut self, f: Formula, mode: EmptyTrace) -> bool {
        let n = self.tr.len();
        if naive_pure_past(self.ar, f) {
            n > 0 && self.sat(f, n - 1)
        } else {
            (n > 0 || mode == EmptyTrace::Include) && self.sat(f, 0)
        }
    }
}

fn compose(x: &BTreeSet<(usize, usize)>, y: &BTreeSet<(usize, usize)>) -> BTreeSet<(usize, usize)> {
    let mut out = BTreeSet::new();
    for &(i, j) in x {
        for &(k, l) in y {
            if j == k {
                out.insert((i, l));
            }
        }
    }
    out
}

/// (has a past operator, has a future operator), scanning the tree and its regexes.
fn scan(ar: &Arena, f: Formula) -> (bool, bool) {
    let here = match ar.node(f) {
        Node::Yesterday(_)
        | Node::WeakYesterday(_)
        | Node::Since(..)
        | Node::Once(_)
        | Node::Historically(_)
        | Node::Start => (true, false),
        Node::Next(_)
        | Node::WeakNext(_)
        | Node::Until(..)
        | Node::Release(..)
        | Node::WeakUntil(..)
        | Node::StrongRelease(..)
        | Node::Eventually(_)
        | Node::Always(_)
        | Node::Diamond(..)
        | Node::Box(..)
        | Node::Last
        | Node::End => (false, true),
        _ => (false, false),
    };
    let mut kids = ar.children(f);
    if let Node::Diamond(r, _) | Node::Box(r, _) = ar.node(f) {
        kids.extend(ar.regex_formulas(*r));
    }
    kids.into_iter().fold(here, |(p, q), k| {
        let (kp, kq) = scan(ar, k);
        (p || kp, q || kq)
    })
}

fn naive_pure_past(ar: &Arena, f: Formula) -> bool {
    let (past, future) = scan(ar, f);
    past && !future
}

fn all_families(depth: usize) -> RandomConfig {
    RandomConfig {
        atoms: 2,
        max_depth: depth,
        future: true,
        past: true,
        ldlf: true,
    }
}

/// `f` and `g` hold at the same positions of `tr` and have the same verdicts.
fn assert_same(ar: &Arena, f: Formula, g: Formula, tr: &[Vec<Atom>], what: &str, seed: u64) {
    let mut ev = Evaluator::new(ar, tr);
    let (tf, tg) = (ev.table(f).to_vec(), ev.table(g).to_vec());
    assert_eq!(
        tf,
        tg,
        "{what} (seed {seed}): {} vs {} on {tr:?}",
        show(ar, f),
        show(ar, g)
    );
    for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
        assert_eq!(
            ev.holds(f, mode),
            ev.holds(g, mode),
            "{what} verdict {mode:?} (seed {seed}): {} vs {} on {tr:?}",
            show(ar, f),
            show(ar, g)
        );
    }
}

#[test]
fn evaluator_agrees_with_naive_oracle() {
    for seed in 0..3_000u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f = random_formula(&mut ar, &mut rng, &all_families(4));
        let atoms = atom_pool(&mut ar, 2);
        for _ in 0..3 {
            let len = rng.random_range(0..=6);
            let tr = random_trace(&mut rng, &atoms, len);
            let mut ev = Evaluator::new(&ar, &tr);
            let mut naive = Naive::new(&ar, &tr);
            for i in 0..=len {
                assert_eq!(
                    ev.holds_at(f, i),
                    naive.sat(f, i),
                    "seed {seed}, position {i}: {} on {tr:?}",
                    show(&ar, f)
                );
            }
            for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
                assert_eq!(ev.holds(f, mode), naive.holds(f, mode), "seed {seed}");
            }
        }
    }
}

#[test]
fn pure_past_and_propositional_oracle_agreement() {
    // Pure-past draws exercise the `n − 1` reading; the empty trace is always tried.
    let config = RandomConfig {
        atoms: 2,
        max_depth: 4,
        future: false,
        past: true,
        ldlf: false,
    };
    for seed in 0..1_000u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f = random_formula(&mut ar, &mut rng, &config);
        assert!(ar.is_pure_past(f), "seed {seed}: {}", show(&ar, f));
        let atoms = atom_pool(&mut ar, 2);
        for len in [0, 1, rng.random_range(2..=7)] {
            let tr = random_trace(&mut rng, &atoms, len);
            let mut ev = Evaluator::new(&ar, &tr);
            let mut naive = Naive::new(&ar, &tr);
            for mode in [EmptyTrace::Exclude, EmptyTrace::Include] {
                assert_eq!(ev.holds(f, mode), naive.holds(f, mode), "seed {seed}");
                if len == 0 {
                    assert!(!ev.holds(f, mode), "pure past accepted ε (seed {seed})");
                }
            }
        }
    }
}

/// Hand-derived LDLf encodings (each justified from the table):
/// - `F φ ≡ <true*>(φ & !end)`: true* reaches every j ∈ [i, n]; `!end` excludes j = n, which
///   F (j < n) never looks at.
/// - `G φ ≡ [true*](φ | end)`: the dual of the above.
/// - `X[!] φ ≡ <true>(φ & !end)`: `true` moves from i < n to i + 1, which must be < n.
/// - `WX φ ≡ [true](φ | end)`: the dual.
/// - `φ U ψ ≡ <(φ?; true)*>(ψ & !end)`: the star walks from i to any j ≤ n with φ on [i, j).
/// - `φ R ψ ≡ [(!φ?; true)*](ψ | end)`: ¬(¬φ U ¬ψ) by the previous line.
/// - `φ W ψ ≡ ψ R (φ | ψ)` and `φ M ψ ≡ (φ R ψ) & F φ`: the usual LTL identities; at the end
///   both sides of the first are vacuous and both sides of the second fail.
/// - `<ρ;σ>φ ≡ <ρ><σ>φ`, `<ρ+σ>φ ≡ <ρ>φ | <σ>φ`, `<ρ*>φ ≡ φ | <ρ><ρ*>φ`, `<ψ?>φ ≡ ψ & φ`.
/// - `O φ ≡ tt S φ`, `H φ ≡ !O !φ`, `Y φ ≡ !WY !φ`, `φ S ψ ≡ ψ | (φ & Y(φ S ψ))`.
#[test]
fn ltlf_operators_match_ldlf_encodings() {
    for seed in 0..2_000u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let p = random_formula(&mut ar, &mut rng, &all_families(3));
        let q = random_formula(&mut ar, &mut rng, &all_families(3));
        let sub_r = random_formula(&mut ar, &mut rng, &all_families(2));
        let (t, tt, end) = (ar.true_(), ar.tt(), ar.intern(Node::End));
        let not_end = ar.not(end);
        let lt = ar.intern_regex(RegexNode::Letter(t));
        let tstar = ar.intern_regex(RegexNode::Star(lt));
        let np = ar.not(p);
        let p_ne = ar.and2(p, not_end);
        let q_ne = ar.and2(q, not_end);
        let p_or_end = ar.or2(p, end);
        let q_or_end = ar.or2(q, end);
        let mut pairs: Vec<(Formula, Formula, &str)> = Vec::new();

        let fp = ar.eventually(p);
        let enc = ar.diamond(tstar, p_ne);
        pairs.push((fp, enc, "F"));
        let gp = ar.always(p);
        let enc = ar.box_(tstar, p_or_end);
        pairs.push((gp, enc, "G"));
        let xp = ar.next(p);
        let enc = ar.diamond(lt, p_ne);
        pairs.push((xp, enc, "X[!]"));
        let wxp = ar.weak_next(p);
        let enc = ar.box_(lt, p_or_end);
        pairs.push((wxp, enc, "WX"));
        let ptest = ar.intern_regex(RegexNode::Test(p));
        let pstep = ar.intern_regex(RegexNode::Seq(ptest, lt));
        let pwalk = ar.intern_regex(RegexNode::Star(pstep));
        let u = ar.until(p, q);
        let enc = ar.diamond(pwalk, q_ne);
        pairs.push((u, enc, "U"));
        let nptest = ar.intern_regex(RegexNode::Test(np));
        let npstep = ar.intern_regex(RegexNode::Seq(nptest, lt));
        let npwalk = ar.intern_regex(RegexNode::Star(npstep));
        let r = ar.release(p, q);
        let enc = ar.box_(npwalk, q_or_end);
        pairs.push((r, enc, "R"));
        let w = ar.intern(Node::WeakUntil(p, q));
        let p_or_q = ar.or2(p, q);
        let enc = ar.release(q, p_or_q);
        pairs.push((w, enc, "W"));
        let m = ar.intern(Node::StrongRelease(p, q));
        let enc = ar.and2(r, fp);
        pairs.push((m, enc, "M"));
        let truep = ar.until(t, p);
        pairs.push((fp, truep, "F = true U"));
        let nfnp = {
            let fnp = ar.eventually(np);
            ar.not(fnp)
        };
        pairs.push((gp, nfnp, "G = !F!"));

        // Regular-expression laws, with a random regex `rho` from a random modality.
        let rho = match ar.node(sub_r) {
            Node::Diamond(x, _) | Node::Box(x, _) => *x,
            _ => {
                let l = ar.intern_regex(RegexNode::Letter(t));
                ar.intern_regex(RegexNode::Seq(ptest, l))
            }
        };
        let qtest = ar.intern_regex(RegexNode::Test(q));
        let seq = ar.intern_regex(RegexNode::Seq(rho, qtest));
        let lhs = ar.diamond(seq, p);
        let inner = ar.diamond(qtest, p);
        let rhs = ar.diamond(rho, inner);
        pairs.push((lhs, rhs, "<ρ;σ>"));
        let ch = ar.intern_regex(RegexNode::Choice(rho, pstep));
        let lhs = ar.diamond(ch, q);
        let (d1, d2) = (ar.diamond(rho, q), ar.diamond(pstep, q));
        let rhs = ar.or2(d1, d2);
        pairs.push((lhs, rhs, "<ρ+σ>"));
        let star = ar.intern_regex(RegexNode::Star(rho));
        let lhs = ar.diamond(star, q);
        let again = ar.diamond(rho, lhs);
        let rhs = ar.or2(q, again);
        pairs.push((lhs, rhs, "<ρ*> unfolding"));
        let lhs = ar.diamond(qtest, p);
        let rhs = ar.and2(q, p);
        pairs.push((lhs, rhs, "<ψ?>"));

        let op = ar.intern(Node::Once(p));
        let enc = ar.since(tt, p);
        pairs.push((op, enc, "O"));
        let hp = ar.intern(Node::Historically(p));
        let onp = ar.intern(Node::Once(np));
        let enc = ar.not(onp);
        pairs.push((hp, enc, "H"));
        let yp = ar.yesterday(p);
        let wynp = ar.intern(Node::WeakYesterday(np));
        let enc = ar.not(wynp);
        pairs.push((yp, enc, "Y"));
        let s = ar.since(p, q);
        let ys = ar.yesterday(s);
        let p_ys = ar.and2(p, ys);
        let enc = ar.or2(q, p_ys);
        pairs.push((s, enc, "S unfolding"));

        let atoms = atom_pool(&mut ar, 2);
        for _ in 0..2 {
            let len = rng.random_range(0..=10);
            let tr = random_trace(&mut rng, &atoms, len);
            let mut ev = Evaluator::new(&ar, &tr);
            for &(x, y, what) in &pairs {
                assert_eq!(
                    ev.table(x).to_vec(),
                    ev.table(y).to_vec(),
                    "{what} (seed {seed}): {} vs {} on {tr:?}",
                    show(&ar, x),
                    show(&ar, y)
                );
            }
        }
    }
}

#[test]
fn nnf_preserves_meaning_and_is_nnf() {
    for seed in 0..4_000u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f0 = random_formula(&mut ar, &mut rng, &all_families(5));
        // Negate half of them so that every dual is exercised at the root too.
        let f = if seed % 2 == 0 { ar.not(f0) } else { f0 };
        let g = nnf(&mut ar, f);
        assert!(
            is_nnf(&ar, g),
            "seed {seed}: {} -> {}",
            show(&ar, f),
            show(&ar, g)
        );
        assert_eq!(nnf(&mut ar, g), g, "nnf is idempotent (seed {seed})");
        assert_eq!(ar.is_pure_past(f), ar.is_pure_past(g), "seed {seed}");
        let atoms = atom_pool(&mut ar, 2);
        for _ in 0..3 {
            let len = rng.random_range(0..=12);
            let tr = random_trace(&mut rng, &atoms, len);
            assert_same(&ar, f, g, &tr, "nnf", seed);
        }
    }
}

#[test]
fn nnf_keeps_literals_and_dualises() {
    let mut ar = Arena::new();
    let a = ar.atom_formula("a");
    let b = ar.atom_formula("b");
    let t = ar.true_();
    let na = ar.not(a);
    let nb = ar.not(b);
    let nt = ar.not(t);
    // `!a` and `!true` are literals: `!true` holds at the end, so it is not `false`.
    assert_eq!(nnf(&mut ar, na), na);
    assert_eq!(nnf(&mut ar, nt), nt);
    // !!a = a.
    let nna = ar.not(na);
    assert_eq!(nnf(&mut ar, nna), a);
    // !X[!] a = WX !a.
    let xa = ar.next(a);
    let nxa = ar.not(xa);
    let wxna = ar.weak_next(na);
    assert_eq!(nnf(&mut ar, nxa), wxna);
    // !F a = G !a.
    let fa = ar.eventually(a);
    let nfa = ar.not(fa);
    let gna = ar.always(na);
    assert_eq!(nnf(&mut ar, nfa), gna);
    // !<a>b = [a]!b.
    let la = ar.intern_regex(RegexNode::Letter(a));
    let d = ar.diamond(la, b);
    let nd = ar.not(d);
    let bx = ar.box_(la, nb);
    assert_eq!(nnf(&mut ar, nd), bx);
    // !Y a = WY !a.
    let ya = ar.yesterday(a);
    let nya = ar.not(ya);
    let wyna = ar.intern(Node::WeakYesterday(na));
    assert_eq!(nnf(&mut ar, nya), wyna);
    // !(a S b) keeps its negation; !(!a S b) pushes inside the arguments only.
    let s = ar.since(na, b);
    let ns = ar.not(s);
    assert_eq!(nnf(&mut ar, ns), ns);
    // !tt = ff, !false = tt.
    let tt = ar.tt();
    let ntt = ar.not(tt);
    assert_eq!(nnf(&mut ar, ntt), ar.ff());
    let f = ar.false_();
    let nf = ar.not(f);
    assert_eq!(nnf(&mut ar, nf), tt);
    // a -> b = !a | b.
    let imp = ar.implies(a, b);
    let or = ar.or2(na, b);
    assert_eq!(nnf(&mut ar, imp), or);
}

#[test]
fn simplify_preserves_meaning() {
    for seed in 0..4_000u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f = random_formula(&mut ar, &mut rng, &all_families(5));
        let g = simplify(&mut ar, f);
        // The classification is kept, except by a constant that never holds (every trace is
        // rejected whichever way it is read).
        let never = matches!(ar.node(g), Node::Ff | Node::False);
        assert!(
            never || ar.is_pure_past(f) == ar.is_pure_past(g),
            "seed {seed}: {} -> {}",
            show(&ar, f),
            show(&ar, g)
        );
        // Letters of regular expressions stay propositional.
        for h in ar.subformulas(g) {
            if let Node::Diamond(r, _) | Node::Box(r, _) = ar.node(h) {
                let mut stack = vec![*r];
                while let Some(x) = stack.pop() {
                    match ar.regex_node(x) {
                        RegexNode::Letter(l) => {
                            assert!(ar.is_propositional(*l), "seed {seed}: {}", show(&ar, g))
                        }
                        RegexNode::Test(_) => {}
                        RegexNode::Seq(p, q) | RegexNode::Choice(p, q) => stack.extend([*p, *q]),
                        RegexNode::Star(p) => stack.push(*p),
                    }
                }
            }
        }
        let atoms = atom_pool(&mut ar, 2);
        for _ in 0..3 {
            let len = rng.random_range(0..=12);
            let tr = random_trace(&mut rng, &atoms, len);
            assert_same(&ar, f, g, &tr, "simplify", seed);
        }
        // Simplifying an NNF keeps the meaning too (different shapes meet different rules).
        let n = nnf(&mut ar, f);
        let sn = simplify(&mut ar, n);
        let len = rng.random_range(0..=12);
        let tr = random_trace(&mut rng, &atoms, len);
        assert_same(&ar, f, sn, &tr, "simplify∘nnf", seed);
    }
}

#[test]
fn simplify_rules_hand_checked() {
    let mut ar = Arena::new();
    let a = ar.atom_formula("a");
    let b = ar.atom_formula("b");
    let (t, f, tt, ff) = (ar.true_(), ar.false_(), ar.tt(), ar.ff());
    let end = ar.intern(Node::End);
    let na = ar.not(a);
    // tt & a = a; ff | a = a.
    let x = ar.and2(tt, a);
    assert_eq!(simplify(&mut ar, x), a);
    let x = ar.or2(ff, a);
    assert_eq!(simplify(&mut ar, x), a);
    // true & a = a (a needs a letter anyway), but true & tt = true: tt holds at the end.
    let x = ar.and2(t, a);
    assert_eq!(simplify(&mut ar, x), a);
    let x = ar.and2(t, tt);
    assert_eq!(simplify(&mut ar, x), t);
    // true & !a is not !a: !a holds at the end, the conjunction does not.
    let x = ar.and2(t, na);
    assert_eq!(simplify(&mut ar, x), x);
    // a & !a never holds (false: it stays propositional); a | !a holds everywhere, the end
    // included, so it is tt, not true.
    let x = ar.and2(a, na);
    assert_eq!(simplify(&mut ar, x), f);
    let x = ar.or2(a, na);
    assert_eq!(simplify(&mut ar, x), tt);
    // !!a = a; !true stays (it is the end, not false).
    let x = ar.not(na);
    assert_eq!(simplify(&mut ar, x), a);
    let nt = ar.not(t);
    assert_eq!(simplify(&mut ar, nt), nt);
    // F F a = F a; G G a = G a.
    let fa = ar.eventually(a);
    let ffa = ar.eventually(fa);
    assert_eq!(simplify(&mut ar, ffa), fa);
    let ga = ar.always(a);
    let gga = ar.always(ga);
    assert_eq!(simplify(&mut ar, gga), ga);
    // F tt = true (needs a j < n); G ff = end (no j < n may exist).
    let x = ar.eventually(tt);
    assert_eq!(simplify(&mut ar, x), t);
    let x = ar.always(ff);
    assert_eq!(simplify(&mut ar, x), end);
    // X[!] ff = ff; WX tt = tt.
    let x = ar.next(ff);
    assert_eq!(simplify(&mut ar, x), ff);
    let x = ar.weak_next(tt);
    assert_eq!(simplify(&mut ar, x), tt);
    // tt U b = F b; ff U b = true & b = b (b needs a letter); a U ff = ff.
    let x = ar.until(tt, b);
    let fb = ar.eventually(b);
    assert_eq!(simplify(&mut ar, x), fb);
    let x = ar.until(ff, b);
    assert_eq!(simplify(&mut ar, x), b);
    let x = ar.until(a, ff);
    assert_eq!(simplify(&mut ar, x), ff);
    // ff U tt = true & tt = true: at the end U has no witness.
    let x = ar.until(ff, tt);
    assert_eq!(simplify(&mut ar, x), t);
    // tt | Y a is tt everywhere, but it is pure past: the result keeps a neutral past
    // conjunct so that ε stays rejected in include mode.
    let ya = ar.yesterday(a);
    let x = ar.or2(tt, ya);
    let wytt = ar.intern(Node::WeakYesterday(tt));
    assert_eq!(simplify(&mut ar, x), wytt);
    // Y a & G tt is read as a future formula (G is future); dropping G tt would make it pure
    // past, so a neutral WX tt stays.
    let gtt = ar.always(tt);
    let x = ar.and2(ya, gtt);
    let wxtt = ar.weak_next(tt);
    let expect = ar.and2(ya, wxtt);
    assert_eq!(simplify(&mut ar, x), expect);
    // In a letter `true` is the unit: <true & a>b = <a>b, and <a | !a>b = <true>b.
    let ta = ar.and2(t, a);
    let lta = ar.intern_regex(RegexNode::Letter(ta));
    let x = ar.diamond(lta, b);
    let la = ar.intern_regex(RegexNode::Letter(a));
    let expect = ar.diamond(la, b);
    assert_eq!(simplify(&mut ar, x), expect);
    let a_or_na = ar.or2(a, na);
    let l = ar.intern_regex(RegexNode::Letter(a_or_na));
    let x = ar.diamond(l, b);
    let lt = ar.intern_regex(RegexNode::Letter(t));
    let expect = ar.diamond(lt, b);
    assert_eq!(simplify(&mut ar, x), expect);
}

#[test]
fn random_config_is_honoured_and_covers_every_node() {
    let mut kinds = BTreeSet::new();
    let mut regex_kinds = BTreeSet::new();
    for seed in 0..2_000u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f = random_formula(&mut ar, &mut rng, &all_families(5));
        for g in ar.subformulas(f) {
            kinds.insert(format!("{:?}", std::mem::discriminant(ar.node(g))));
            if let Node::Diamond(r, _) | Node::Box(r, _) = ar.node(g) {
                let mut stack = vec![*r];
                while let Some(x) = stack.pop() {
                    let node = ar.regex_node(x);
                    regex_kinds.insert(format!("{:?}", std::mem::discriminant(node)));
                    match node {
                        RegexNode::Seq(p, q) | RegexNode::Choice(p, q) => stack.extend([*p, *q]),
                        RegexNode::Star(p) => stack.push(*p),
                        _ => {}
                    }
                }
            }
        }
    }
    // 29 formula node kinds and 5 regular-expression node kinds.
    assert_eq!(kinds.len(), 29, "{kinds:?}");
    assert_eq!(regex_kinds.len(), 5);

    let future_only = RandomConfig {
        atoms: 3,
        max_depth: 5,
        future: true,
        past: false,
        ldlf: false,
    };
    let ldlf_only = RandomConfig {
        future: false,
        ldlf: true,
        ..future_only.clone()
    };
    for seed in 0..500u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f = random_formula(&mut ar, &mut rng, &future_only);
        assert!(!ar.has_past(f));
        assert!(
            ar.atoms(f)
                .iter()
                .all(|x| ar.atom_name(*x).starts_with('p'))
        );
        let g = random_formula(&mut ar, &mut rng, &ldlf_only);
        assert!(!ar.has_past(g));
        assert!(ar.subformulas(g).iter().all(|h| !matches!(
            ar.node(*h),
            Node::Until(..) | Node::Next(_) | Node::Eventually(_) | Node::Always(_)
        )));
    }

    // Same seed, same formula (compared through the debugging printer across two arenas).
    let draw = |seed| {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut ar = Arena::new();
        let f = random_formula(&mut ar, &mut rng, &all_families(5));
        show(&ar, f)
    };
    assert_eq!(draw(42), draw(42));
}
