//! Hand-checked truth tables of the reference semantics, one operator at a time.
//!
//! Every expected value is worked out by hand from the table of `docs/semantics.md`; the comment on
//! each assertion says which clause decides it. Tables are written as strings of `1`/`0`, one
//! character per position `0..=n` (the last character is the end, `i = n`).
//!
//! The main trace is π = {a} {a} {b} {} (n = 4): `a` holds at 0 and 1, `b` at 2, nothing at 3,
//! and position 4 is the end.

use bolt::semantics::{EmptyTrace, Evaluator, holds, holds_at};
use bolt::syntax::{Arena, Atom, Formula, Node, Regex, RegexNode};

struct Fx {
    ar: Arena,
    a: Formula,
    b: Formula,
    atom_a: Atom,
    atom_b: Atom,
}

impl Fx {
    fn new() -> Self {
        let mut ar = Arena::new();
        let a = ar.atom_formula("a");
        let b = ar.atom_formula("b");
        let atom_a = ar.atom("a");
        let atom_b = ar.atom("b");
        Fx {
            ar,
            a,
            b,
            atom_a,
            atom_b,
        }
    }

    /// `["a", "ab", ""]` is the trace {a} {a, b} {}.
    fn trace(&self, letters: &[&str]) -> Vec<Vec<Atom>> {
        letters
            .iter()
            .map(|l| {
                let mut v = Vec::new();
                if l.contains('a') {
                    v.push(self.atom_a);
                }
                if l.contains('b') {
                    v.push(self.atom_b);
                }
                v
            })
            .collect()
    }

    /// π = {a} {a} {b} {}.
    fn pi(&self) -> Vec<Vec<Atom>> {
        self.trace(&["a", "a", "b", ""])
    }

    fn table(&self, f: Formula, trace: &[Vec<Atom>]) -> String {
        let mut ev = Evaluator::new(&self.ar, trace);
        ev.table(f)
            .iter()
            .map(|&x| if x { '1' } else { '0' })
            .collect()
    }

    fn on_pi(&self, f: Formula) -> String {
        self.table(f, &self.pi())
    }

    fn n(&mut self, node: Node) -> Formula {
        self.ar.intern(node)
    }

    fn letter(&mut self, f: Formula) -> Regex {
        self.ar.intern_regex(RegexNode::Letter(f))
    }

    fn test(&mut self, f: Formula) -> Regex {
        self.ar.intern_regex(RegexNode::Test(f))
    }

    fn seq(&mut self, x: Regex, y: Regex) -> Regex {
        self.ar.intern_regex(RegexNode::Seq(x, y))
    }

    fn star(&mut self, x: Regex) -> Regex {
        self.ar.intern_regex(RegexNode::Star(x))
    }

    /// The verdicts on ε in (exclude, include) mode.
    fn on_empty(&self, f: Formula) -> (bool, bool) {
        (
            holds(&self.ar, f, &[], EmptyTrace::Exclude),
            holds(&self.ar, f, &[], EmptyTrace::Include),
        )
    }
}

#[test]
fn atoms_and_constants() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let (t, f, tt, ff) = (x.ar.true_(), x.ar.false_(), x.ar.tt(), x.ar.ff());
    // a ∈ ℓ0, ℓ1 only; an atom needs a letter, so it fails at the end (4).
    assert_eq!(x.on_pi(a), "11000");
    // b ∈ ℓ2 only.
    assert_eq!(x.on_pi(b), "00100");
    // Propositional true: i < n.
    assert_eq!(x.on_pi(t), "11110");
    // Propositional false: never.
    assert_eq!(x.on_pi(f), "00000");
    // Logical tt: always, the end included.
    assert_eq!(x.on_pi(tt), "11111");
    // Logical ff: never.
    assert_eq!(x.on_pi(ff), "00000");
    // ε: tt holds at 0 = n, so include accepts it; exclude never does.
    assert_eq!(x.on_empty(tt), (false, true));
    // ε: true needs i < n = 0.
    assert_eq!(x.on_empty(t), (false, false));
    // ε: an atom needs a letter.
    assert_eq!(x.on_empty(a), (false, false));
    // Last position of a one-letter trace {a}: a holds, true holds.
    let one = x.trace(&["a"]);
    assert!(holds_at(&x.ar, a, &one, 0));
    assert!(holds_at(&x.ar, t, &one, 0));
}

#[test]
fn last_end_start() {
    let mut x = Fx::new();
    let (last, end, start) = (x.n(Node::Last), x.n(Node::End), x.n(Node::Start));
    // last: i = n − 1 = 3.
    assert_eq!(x.on_pi(last), "00010");
    // end: i = n = 4.
    assert_eq!(x.on_pi(end), "00001");
    // start: i = 0.
    assert_eq!(x.on_pi(start), "10000");
    // ε: last needs 0 = n − 1 = −1, impossible.
    assert_eq!(x.on_empty(last), (false, false));
    // ε: 0 = n is the end, so include accepts `end`.
    assert_eq!(x.on_empty(end), (false, true));
    // `start` is pure past: ε rejected in both modes.
    assert_eq!(x.on_empty(start), (false, false));
    // As a whole-trace formula, pure-past `start` is read at n − 1: true iff n = 1.
    let one = x.trace(&["a"]);
    let two = x.trace(&["a", "a"]);
    assert!(holds(&x.ar, start, &one, EmptyTrace::Exclude));
    assert!(!holds(&x.ar, start, &two, EmptyTrace::Exclude));
    // `last` is future, read at 0: true iff n = 1 as well.
    assert!(holds(&x.ar, last, &one, EmptyTrace::Exclude));
    assert!(!holds(&x.ar, last, &two, EmptyTrace::Exclude));
}

#[test]
fn boolean_connectives() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let t = x.ar.true_();
    let na = x.ar.not(a);
    let nt = x.ar.not(t);
    // Table negation: `!a` holds where a fails, the end included.
    assert_eq!(x.on_pi(na), "00111");
    // `!true` holds exactly at the end: it is not `false`.
    assert_eq!(x.on_pi(nt), "00001");
    // ε: `!a` holds at the end, so include accepts ε.
    assert_eq!(x.on_empty(na), (false, true));
    let and = x.ar.and2(a, b);
    let or = x.ar.or2(a, b);
    let imp = x.ar.implies(a, b);
    let eqv = x.ar.equiv(a, b);
    let xor = x.ar.xor(a, b);
    // a and b never together on π.
    assert_eq!(x.on_pi(and), "00000");
    // a at 0, 1; b at 2.
    assert_eq!(x.on_pi(or), "11100");
    // a -> b fails where a holds without b (0, 1); true where a fails (2, 3, end).
    assert_eq!(x.on_pi(imp), "00111");
    // a <-> b: equal values at 3 and the end (both false).
    assert_eq!(x.on_pi(eqv), "00011");
    // a ^ b: exactly one at 0, 1, 2.
    assert_eq!(x.on_pi(xor), "11100");
    // A three-way conjunction {a, b} {a} on "ab": a & b & true only at 0.
    let tr = x.trace(&["ab", "a"]);
    let and3 = x.ar.and([a, b, t]);
    assert_eq!(x.table(and3, &tr), "100");
}

#[test]
fn strong_and_weak_next() {
    let mut x = Fx::new();
    let a = x.a;
    let (tt, ff) = (x.ar.tt(), x.ar.ff());
    let xa = x.ar.next(a);
    let wxa = x.ar.weak_next(a);
    let xtt = x.ar.next(tt);
    let wxff = x.ar.weak_next(ff);
    // X[!] a: i + 1 < n and a at i + 1: a(1) at 0; a(2) fails at 1; nothing from 3 on.
    assert_eq!(x.on_pi(xa), "10000");
    // WX a: i + 1 ≥ n or a at i + 1: a(1) at 0; 3 is the last position, 4 the end.
    assert_eq!(x.on_pi(wxa), "10011");
    // X[!] tt: exactly where a next letter exists (i + 1 < n).
    assert_eq!(x.on_pi(xtt), "11100");
    // WX ff: exactly where no next letter exists: last position and end.
    assert_eq!(x.on_pi(wxff), "00011");
    // At the last position of {a}: X[!] tt fails, WX ff holds.
    let one = x.trace(&["a"]);
    assert!(!holds_at(&x.ar, xtt, &one, 0));
    assert!(holds_at(&x.ar, wxff, &one, 0));
    // ε: X[!] tt fails at 0 = n; WX ff holds there, so include accepts.
    assert_eq!(x.on_empty(xtt), (false, false));
    assert_eq!(x.on_empty(wxff), (false, true));
}

#[test]
fn until_release_weak_until_strong_release() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let aub = x.ar.until(a, b);
    let bua = x.ar.until(b, a);
    let arb = x.ar.release(a, b);
    let bra = x.ar.release(b, a);
    let awb = x.n(Node::WeakUntil(a, b));
    let amb = x.n(Node::StrongRelease(a, b));
    let bma = x.n(Node::StrongRelease(b, a));
    // a U b: witness j = 2 (b) with a at 0, 1 covers 0–2; no b at 3 or later; the end has no j.
    assert_eq!(x.on_pi(aub), "11100");
    // b U a: a itself at 0, 1; from 2, a never holds again.
    assert_eq!(x.on_pi(bua), "11000");
    // a R b = ¬(¬a U ¬b): ¬b holds at 0, 1, 3 and ¬a at 2, 3, so ¬a U ¬b holds at 0–3;
    // at the end U fails, so R holds (vacuous).
    assert_eq!(x.on_pi(arb), "00001");
    // b R a = ¬(¬b U ¬a): ¬a at 2, 3 and ¬b at 0, 1 reach it; only the end is left.
    assert_eq!(x.on_pi(bra), "00001");
    // a W b = (a U b) | G a; G a holds only at the end (a fails at 2, 3).
    assert_eq!(x.on_pi(awb), "11101");
    // a M b = b U (a & b); a & b never holds.
    assert_eq!(x.on_pi(amb), "00000");
    // b M a = a U (b & a): never, for the same reason.
    assert_eq!(x.on_pi(bma), "00000");
    // A trace where R and M hold inside: {b} {ab} {}.
    let tr = x.trace(&["b", "ab", ""]);
    // a R b: b at 0 and 1, released by a at 1 → holds at 0, 1; at 2 b fails (no release
    // before it); the end is vacuous.
    assert_eq!(x.table(arb, &tr), "1101");
    // a M b = b U (a & b): a & b at 1, b at 0 → 0, 1; none later.
    assert_eq!(x.table(amb, &tr), "1100");
    // At the last position (2): a U b needs b there (fails); a W b also needs b or G a, and
    // G a at 2 needs a(2), which fails.
    assert!(!holds_at(&x.ar, aub, &tr, 2));
    assert!(!holds_at(&x.ar, awb, &tr, 2));
    // ε: U and M have no witness at the end; R and W are vacuous there.
    assert_eq!(x.on_empty(aub), (false, false));
    assert_eq!(x.on_empty(amb), (false, false));
    assert_eq!(x.on_empty(arb), (false, true));
    assert_eq!(x.on_empty(awb), (false, true));
}

#[test]
fn eventually_and_always() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let fa = x.ar.eventually(a);
    let fb = x.ar.eventually(b);
    let ga = x.ar.always(a);
    let nb = x.ar.not(b);
    let gnb = x.ar.always(nb);
    // F a: a at 0, 1; the end has no j < n.
    assert_eq!(x.on_pi(fa), "11000");
    // F b: b at 2.
    assert_eq!(x.on_pi(fb), "11100");
    // G a: fails wherever a fails at or after i; vacuous at the end.
    assert_eq!(x.on_pi(ga), "00001");
    // G !b: ¬b at 3 and vacuous at the end; b at 2 breaks it before.
    assert_eq!(x.on_pi(gnb), "00011");
    // ε: G a accepts (vacuous at the end), F a does not.
    assert_eq!(x.on_empty(ga), (false, true));
    assert_eq!(x.on_empty(fa), (false, false));
    // The whole trace π: F b at 0 holds, G a at 0 does not.
    let pi = x.pi();
    assert!(holds(&x.ar, fb, &pi, EmptyTrace::Exclude));
    assert!(!holds(&x.ar, ga, &pi, EmptyTrace::Include));
    // At the last position of {a}: G a and F a both reduce to a.
    let one = x.trace(&["a"]);
    assert!(holds_at(&x.ar, ga, &one, 0));
    assert!(holds_at(&x.ar, fa, &one, 0));
}

#[test]
fn past_operators() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let ya = x.ar.yesterday(a);
    let wya = x.n(Node::WeakYesterday(a));
    let asb = x.ar.since(a, b);
    let bsa = x.ar.since(b, a);
    let ob = x.n(Node::Once(b));
    let ha = x.n(Node::Historically(a));
    let nb = x.ar.not(b);
    let hnb = x.n(Node::Historically(nb));
    // Y a: i > 0 and a at i − 1: a(0) gives 1, a(1) gives 2; nothing at 0.
    assert_eq!(x.on_pi(ya), "01100");
    // WY a: true at 0, else a at i − 1.
    assert_eq!(x.on_pi(wya), "11100");
    // a S b: the only b is at 2 (j = 2 holds at 2); at 3, a(3) fails.
    assert_eq!(x.on_pi(asb), "00100");
    // b S a: a at 0, 1 holds itself; at 2, j = 1 with b(2); at 3, b(3) fails for every j.
    assert_eq!(x.on_pi(bsa), "11100");
    // O b: from the first b (2) on, the end included.
    assert_eq!(x.on_pi(ob), "00111");
    // H a: a at every j ≤ i: 0 and 1 only.
    assert_eq!(x.on_pi(ha), "11000");
    // H !b: until b appears at 2.
    assert_eq!(x.on_pi(hnb), "11000");
    // Whole-trace verdicts read pure past at n − 1 = 3: O b holds, Y a (a(2)) fails, H a fails.
    let pi = x.pi();
    assert!(holds(&x.ar, ob, &pi, EmptyTrace::Exclude));
    assert!(!holds(&x.ar, ya, &pi, EmptyTrace::Exclude));
    assert!(!holds(&x.ar, ha, &pi, EmptyTrace::Exclude));
    // Pure past rejects ε in both modes, even WY a, which holds at 0 = n.
    assert!(holds_at(&x.ar, wya, &[], 0));
    for f in [ya, wya, asb, ob, ha] {
        assert_eq!(x.on_empty(f), (false, false));
    }
    // Y a at 0 is false, WY a at 0 is true, on any trace.
    let one = x.trace(&["a"]);
    assert!(!holds_at(&x.ar, ya, &one, 0));
    assert!(holds_at(&x.ar, wya, &one, 0));
    // On {a} (n = 1) pure-past verdicts read position 0: H a holds, Y a does not.
    assert!(holds(&x.ar, ha, &one, EmptyTrace::Exclude));
    assert!(!holds(&x.ar, ya, &one, EmptyTrace::Exclude));
    // Y at the end (4) looks at the last letter (3).
    let one_b = x.trace(&["b"]);
    let yb = x.ar.yesterday(b);
    assert_eq!(x.table(yb, &one_b), "01");
}

#[test]
fn mixed_past_inside_future() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let yb = x.ar.yesterday(b);
    let ayb = x.ar.and2(a, yb);
    let f = x.ar.eventually(ayb);
    // F(a & Y b) is future (read at 0); Y b is evaluated where it stands.
    assert!(!x.ar.is_pure_past(f));
    // On {b} {a}: a at 1 with b at 0 → holds at 0 and 1.
    let tr = x.trace(&["b", "a"]);
    assert_eq!(x.table(f, &tr), "110");
    assert!(holds(&x.ar, f, &tr, EmptyTrace::Exclude));
    // On {a} {b}: a only at 0, where Y b fails.
    let tr2 = x.trace(&["a", "b"]);
    assert!(!holds(&x.ar, f, &tr2, EmptyTrace::Exclude));
    // ε: F needs a letter.
    assert_eq!(x.on_empty(f), (false, false));
}

#[test]
fn ldlf_modalities() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let t = x.ar.true_();
    let tt = x.ar.tt();
    let ff = x.ar.ff();
    let last = x.n(Node::Last);
    let la = x.letter(a);
    let lb = x.letter(b);
    let lt = x.letter(t);
    let bstar = x.star(lb);
    let a_bstar = x.seq(la, bstar);
    let f1 = x.ar.diamond(a_bstar, tt);
    // <a; b*>tt: one letter with a, then zero or more b; b* may stop at once, so it holds
    // exactly where a is in ℓi (0, 1).
    assert_eq!(x.on_pi(f1), "11000");
    let a_b = x.seq(la, lb);
    let f2 = x.ar.diamond(a_b, tt);
    // <a; b>tt: a at i and b at i + 1: only i = 1.
    assert_eq!(x.on_pi(f2), "01000");
    let astar = x.star(la);
    let astar_b = x.seq(astar, lb);
    let f3 = x.ar.diamond(astar_b, tt);
    // <a*; b>tt: a's then a b: from 0 (a a b), 1 (a b), 2 (b); 3 has no b.
    assert_eq!(x.on_pi(f3), "11100");
    let tstar = x.star(lt);
    let bdia = x.ar.diamond(lb, tt);
    let a_imp = x.ar.implies(a, bdia);
    let f4 = x.ar.box_(tstar, a_imp);
    // [true*](a -> <b>tt): every reachable j ∈ [i, n] with a needs b at j; a without b at 0, 1.
    assert_eq!(x.on_pi(f4), "00111");
    let atest = x.test(a);
    let atest_star = x.star(atest);
    let f5 = x.ar.diamond(atest_star, tt);
    // <(a?)*>tt: the star may stay put, tt holds there: everywhere.
    assert_eq!(x.on_pi(f5), "11111");
    let f5b = x.ar.diamond(atest_star, b);
    // <(a?)*>b: tests never move, so it is b itself.
    assert_eq!(x.on_pi(f5b), "00100");
    let f6 = x.ar.diamond(tstar, last);
    // <true*>last: the last position is reachable from every i ≤ n − 1, not from the end.
    assert_eq!(x.on_pi(f6), "11110");
    // ε: no last position.
    assert_eq!(x.on_empty(f6), (false, false));
    let f7 = x.ar.box_(astar, ff);
    // [a*]ff: a* reaches i itself, where ff fails: never.
    assert_eq!(x.on_pi(f7), "00000");
    let f7b = x.ar.box_(la, ff);
    // [a]ff = ¬<a>tt: a fails at i (2, 3, the end).
    assert_eq!(x.on_pi(f7b), "00111");
    // ε: [a]ff holds at the end (no letter to read), <a>tt does not.
    assert_eq!(x.on_empty(f7b), (false, true));
    let a_diamond = x.ar.diamond(la, tt);
    assert_eq!(x.on_empty(a_diamond), (false, false));
    // Tests inside stars: (a?; true)* walks forward over a's, so <(a?; true)*>b is a U b.
    let step = x.seq(atest, lt);
    let walk = x.star(step);
    let f8 = x.ar.diamond(walk, b);
    assert_eq!(x.on_pi(f8), "11100");
    // (true?; a)*: tests that always pass do not change a*.
    let ttest = x.test(t);
    let ta = x.seq(ttest, la);
    let ta_star = x.star(ta);
    let f9 = x.ar.diamond(ta_star, b);
    // <(true?; a)*>b = <a*>b: from 0 and 1 over a's to b at 2; b itself at 2.
    assert_eq!(x.on_pi(f9), "11100");
    // <true>tt holds where a letter exists (i < n); X[!] tt needs a next letter (i + 1 < n):
    // they differ at the last position, where <true> reaches the end.
    let f10 = x.ar.diamond(lt, tt);
    let xtt = x.ar.next(tt);
    assert_eq!(x.on_pi(f10), "11110");
    assert_eq!(x.on_pi(xtt), "11100");
    // <true>a is X[!] a, since a fails at the end.
    let f11 = x.ar.diamond(lt, a);
    let xa = x.ar.next(a);
    assert_eq!(x.on_pi(f11), x.on_pi(xa));
    // ε: <tt?>tt holds at the end (tests do not need letters).
    let tttest = x.test(tt);
    let f12 = x.ar.diamond(tttest, tt);
    assert_eq!(x.on_empty(f12), (false, true));
}

#[test]
fn ldlf_choice_and_nested_stars() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let tt = x.ar.tt();
    let la = x.letter(a);
    let lb = x.letter(b);
    let ch = x.ar.intern_regex(RegexNode::Choice(la, lb));
    let chs = x.star(ch);
    let end = x.n(Node::End);
    // <(a + b)*>end: letters with a or b all the way to the end; ℓ3 = {} blocks it.
    let f = x.ar.diamond(chs, end);
    assert_eq!(x.on_pi(f), "00001");
    // On {a} {b} {ab}: every letter has a or b, so it holds everywhere.
    let tr = x.trace(&["a", "b", "ab"]);
    assert_eq!(x.table(f, &tr), "1111");
    // (a*)*: same as a*; <(a*)*; b>tt = <a*; b>tt.
    let astar = x.star(la);
    let astarstar = x.star(astar);
    let r = x.seq(astarstar, lb);
    let g = x.ar.diamond(r, tt);
    assert_eq!(x.on_pi(g), "11100");
}

#[test]
fn evaluator_reuses_tables_and_agrees_with_free_functions() {
    let x = Fx::new();
    let mut ar = x.ar.clone();
    let a = x.a;
    let fa = ar.eventually(a);
    let gfa = ar.always(fa);
    let pi = x.pi();
    let mut ev = Evaluator::new(&ar, &pi);
    assert_eq!(ev.len(), 4);
    // G F a on π: a stops after 1, so only the end (vacuous) satisfies it.
    assert_eq!(ev.table(gfa), &[false, false, false, false, true]);
    for i in 0..=4 {
        assert_eq!(ev.holds_at(fa, i), holds_at(&ar, fa, &pi, i));
    }
}

#[test]
fn deep_formulas_do_not_overflow() {
    let mut ar = Arena::new();
    let a = ar.atom_formula("a");
    let b = ar.atom_formula("b");
    let atom_a = ar.atom("a");
    let la = ar.intern_regex(RegexNode::Letter(a));
    let mut f = a;
    for k in 0..2_000 {
        f = match k % 6 {
            0 => ar.not(f),
            1 => ar.until(f, b),
            2 => ar.next(f),
            3 => ar.since(b, f),
            4 => ar.diamond(la, f),
            _ => ar.and2(f, b),
        };
    }
    let trace = vec![vec![atom_a]; 10];
    // Evaluates without recursion over the formula; the value itself is checked elsewhere.
    let mut ev = Evaluator::new(&ar, &trace);
    assert_eq!(ev.table(f).len(), 11);
    let g = bolt::syntax::nnf::nnf(&mut ar, f);
    let h = bolt::syntax::simplify::simplify(&mut ar, f);
    for i in 0..=10 {
        assert_eq!(holds_at(&ar, g, &trace, i), holds_at(&ar, f, &trace, i));
        assert_eq!(holds_at(&ar, h, &trace, i), holds_at(&ar, f, &trace, i));
    }
}

#[test]
fn empty_trace_for_the_remaining_operators() {
    let mut x = Fx::new();
    let (a, b) = (x.a, x.b);
    let (f, ff) = (x.ar.false_(), x.ar.ff());
    let na = x.ar.not(a);
    let nb = x.ar.not(b);
    // false and ff never hold, not even at the end.
    assert_eq!(x.on_empty(f), (false, false));
    assert_eq!(x.on_empty(ff), (false, false));
    // At the end a and b are false: a & b fails, !a & !b holds, a | b fails.
    let and = x.ar.and2(a, b);
    let nand = x.ar.and2(na, nb);
    let or = x.ar.or2(a, b);
    assert_eq!(x.on_empty(and), (false, false));
    assert_eq!(x.on_empty(nand), (false, true));
    assert_eq!(x.on_empty(or), (false, false));
    // a -> b and a <-> b hold (both sides false); a ^ b fails.
    let imp = x.ar.implies(a, b);
    let eqv = x.ar.equiv(a, b);
    let xor = x.ar.xor(a, b);
    assert_eq!(x.on_empty(imp), (false, true));
    assert_eq!(x.on_empty(eqv), (false, true));
    assert_eq!(x.on_empty(xor), (false, false));
    // Past formulas, even those true at position 0 = n (H !a, !a S tt), reject ε.
    let hna = x.n(Node::Historically(na));
    let tt = x.ar.tt();
    let s = x.ar.since(na, tt);
    assert!(holds_at(&x.ar, hna, &[], 0));
    assert_eq!(x.on_empty(hna), (false, false));
    assert_eq!(x.on_empty(s), (false, false));
    // A mixed formula is future: G(a -> Y b) holds vacuously at the end of ε.
    let yb = x.ar.yesterday(b);
    let a_yb = x.ar.implies(a, yb);
    let g = x.ar.always(a_yb);
    assert_eq!(x.on_empty(g), (false, true));
}
