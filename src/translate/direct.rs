//! Direct translation by formula progression, symbolic over all letters at once.
//!
//! A state is a Boolean function over *obligations* — "formula ψ holds at the next position" —
//! plus the *memory* of past subformulas (their values at the previous position) and a `first`
//! flag. It is a BDD over a variable set laid out as `[fluents | memory | obligations]`, so a
//! state is kept up to propositional equivalence of its obligations.
//!
//! One step from state `S`: every obligation variable of `S` is replaced by the progression
//! `δ(ψ)` of its formula (a BDD over the fluents and the next obligations), the memory is updated
//! to the values the past subformulas take now, and the resulting BDD `T` is cut at the fluent
//! level: each distinct sub-diagram below the fluents is a successor state, and the fluent paths
//! leading to it are the edge's guard. The alphabet's letters are never enumerated.
//!
//! Obligations come in three kinds that differ only at the end of the trace: strong (`X[!]ψ`,
//! false at the end), weak (`WX ψ`, true at the end) and plain (LDLf `<ϕ>ψ`: ψ at the next
//! position, which may be the end). The end-of-trace value of a formula is [`Progress::at_end`];
//! a state accepts iff its function is true with every obligation at its end value.
//!
//! Stars of LDLf with tests (`<(ψ?)*>φ`) are cut the usual way: re-entering `<ρ*>φ` without
//! reading a letter contributes nothing to a diamond, which keeps progression finite and exact.
//!
//! Past operators are evaluated where they stand; a past operator may not contain a future one
//! (`Y F a` is rejected with [`TranslateError::FutureUnderPast`]).

use biodivine_lib_bdd::{Bdd, BddNode, BddPointer, BddVariable};
use rustc_hash::FxHashMap;

use super::{TranslateConfig, TranslateError};
use crate::alphabet::Alphabet;
use crate::automaton::bdd_util::{Vars, canonical, canonical_at, canonical_nodes};
use crate::automaton::diagram::{Ref, SharedDfa};
use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Atom, Formula, Node, Regex, RegexNode};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Kind {
    Strong,
    Weak,
    Plain,
}

/// Raised when the obligation block of the variable set is full; the caller retries with more.
struct Overflow;

enum Fail {
    Overflow,
    Error(TranslateError),
}

impl From<Overflow> for Fail {
    fn from(_: Overflow) -> Self {
        Fail::Overflow
    }
}

/// The progression machinery for one formula.
struct Progress<'a> {
    /// The caller's arena: progression interns the formulas it derives.
    arena: &'a mut Arena,
    fluent_var: FxHashMap<Atom, usize>,
    vars: Vars,
    k: usize,
    /// Past subformulas whose previous value is remembered; memory variable `k + 1 + i`.
    memory: Vec<Formula>,
    memory_index: FxHashMap<Formula, usize>,
    /// Whether a `first` flag (variable `k`) and memory are used at all.
    has_past: bool,
    obligations: Vec<(Formula, Kind)>,
    obligation_index: FxHashMap<(Formula, Kind), usize>,
    /// For each obligation, the others known to imply it (see [`Progress::close_up`]).
    implied_by: Vec<Vec<usize>>,
    /// Set when `implied_by` grew: progressions computed before hold literals closed under
    /// fewer implications, so the transition is computed again (see `transition`).
    implications_changed: bool,
    /// Counts the growths of `implied_by`, so that closures cached under fewer implications
    /// are dropped.
    implication_version: u64,
    capacity: usize,
    cache: FxHashMap<Formula, Bdd>,
    visiting: Vec<(Regex, Formula)>,
    end_visiting: Vec<(Regex, Formula)>,
    /// Values of `first` and the memory for the state being expanded.
    first: bool,
    mem: Vec<bool>,
}

impl Progress<'_> {
    fn memory_base(&self) -> usize {
        self.k + 1
    }
    fn obligation_base(&self) -> usize {
        self.k + 1 + self.memory.len()
    }

    fn lit(&self, var: usize, value: bool) -> Bdd {
        self.vars.mk_literal(var, value)
    }

    fn constant(&self, b: bool) -> Bdd {
        if b {
            self.vars.mk_true()
        } else {
            self.vars.mk_false()
        }
    }

    fn obligation(&mut self, f: Formula, kind: Kind) -> Result<Bdd, Overflow> {
        let i = match self.obligation_index.get(&(f, kind)) {
            Some(&i) => i,
            None => {
                let i = self.obligations.len();
                if i >= self.capacity {
                    return Err(Overflow);
                }
                self.obligations.push((f, kind));
                self.obligation_index.insert((f, kind), i);
                self.implied_by.push(Vec::new());
                let mut changed = false;
                for j in 0..i {
                    if self.obligation_implies(j, i) {
                        self.implied_by[i].push(j);
                        changed = true;
                    }
                    if self.obligation_implies(i, j) {
                        self.implied_by[j].push(i);
                        changed = true;
                    }
                }
                if changed {
                    self.close_implications();
                    self.implications_changed = true;
                    self.implication_version += 1;
                }
                i
            }
        };
        // Emitted already closed under the known implications (see `close_up`), so that the
        // transition BDD stays small instead of being built large and closed afterwards.
        let ob = self.obligation_base();
        let mut v = self.lit(ob + i, true);
        for &a in &self.implied_by[i] {
            v = v.or(&self.lit(ob + a, true));
        }
        Ok(v)
    }

    /// Does obligation `a` imply obligation `b` (checked syntactically, soundly)?
    fn obligation_implies(&mut self, a: usize, b: usize) -> bool {
        let ((fa, ka), (fb, kb)) = (self.obligations[a], self.obligations[b]);
        let letters = || implies_at_letters(self.arena, fa, fb, IMPLICATION_DEPTH);
        match (ka, kb) {
            (Kind::Strong, _) | (Kind::Weak, Kind::Weak) | (Kind::Plain, Kind::Weak) => letters(),
            (Kind::Plain, Kind::Plain) => {
                letters()
                    && !self.arena.has_past(fa)
                    && !self.arena.has_past(fb)
                    && (!self.at_end(fa) || self.at_end(fb))
            }
            _ => false,
        }
    }

    /// Make `implied_by` transitive, so that closing up (below) is idempotent and canonical.
    fn close_implications(&mut self) {
        loop {
            let mut changed = false;
            for b in 0..self.implied_by.len() {
                let mut add = Vec::new();
                for &a in &self.implied_by[b] {
                    for &c in &self.implied_by[a] {
                        if c != b && !self.implied_by[b].contains(&c) && !add.contains(&c) {
                            add.push(c);
                        }
                    }
                }
                if !add.is_empty() {
                    self.implied_by[b].extend(add);
                    changed = true;
                }
            }
            if !changed {
                return;
            }
        }
    }

    /// Close a state upwards under the known implications between obligations: every variable
    /// `b` becomes `b ∨ (the obligations implying b)`. The result agrees with `s` on every
    /// assignment consistent with the implications — the only ones that can occur — and is the
    /// same for any two states that agree there, so states equal up to these implications are
    /// interned once (nested untils would otherwise give 2^n propositionally distinct states).
    fn close_up(&self, s: &Bdd) -> Bdd {
        let ob = self.obligation_base();
        let support = s.support_set();
        let touched = support
            .iter()
            .any(|v| v.to_index() >= ob && !self.implied_by[v.to_index() - ob].is_empty());
        if !touched {
            return s.clone();
        }
        let composed = compose(s, &self.vars.mk_true(), &self.vars.mk_false(), |var| {
            let mut cond = self.lit(var, true);
            if var >= ob {
                for &a in &self.implied_by[var - ob] {
                    cond = cond.or(&self.lit(ob + a, true));
                }
            }
            Ok::<Bdd, Overflow>(cond)
        });
        composed.map_or_else(|_| s.clone(), |r| canonical(&r))
    }

    fn remembered(&self, f: Formula) -> bool {
        self.memory_index.get(&f).is_some_and(|&i| self.mem[i])
    }

    /// `δ(f)`: the value of `f` at the current position (which has a letter), as a BDD over the
    /// fluents and the obligations for the next position.
    fn delta(&mut self, f: Formula) -> Result<Bdd, Overflow> {
        let cacheable = self.visiting.is_empty();
        if cacheable && let Some(b) = self.cache.get(&f) {
            return Ok(b.clone());
        }
        let node = self.arena.node(f).clone();
        let b = match node {
            Node::Atom(a) => self.lit(self.fluent_var[&a], true),
            Node::True | Node::Tt => self.vars.mk_true(),
            Node::False | Node::Ff | Node::End => self.vars.mk_false(),
            Node::Last => {
                let ff = self.arena.ff();
                self.obligation(ff, Kind::Weak)?
            }
            Node::Start => self.constant(self.first),
            Node::Not(a) => self.delta(a)?.not(),
            Node::And(cs) => {
                let mut acc = self.vars.mk_true();
                for &c in cs.iter() {
                    acc = acc.and(&self.delta(c)?);
                    if acc.is_false() {
                        break;
                    }
                }
                acc
            }
            Node::Or(cs) => {
                let mut acc = self.vars.mk_false();
                for &c in cs.iter() {
                    acc = acc.or(&self.delta(c)?);
                    if acc.is_true() {
                        break;
                    }
                }
                acc
            }
            Node::Implies(a, b) => self.delta(a)?.imp(&self.delta(b)?),
            Node::Equiv(a, b) => self.delta(a)?.iff(&self.delta(b)?),
            Node::Xor(a, b) => self.delta(a)?.xor(&self.delta(b)?),
            Node::Next(a) => self.obligation(a, Kind::Strong)?,
            Node::WeakNext(a) => self.obligation(a, Kind::Weak)?,
            Node::Until(a, b) => {
                let again = self.obligation(f, Kind::Strong)?;
                self.delta(b)?.or(&self.delta(a)?.and(&again))
            }
            Node::WeakUntil(a, b) => {
                let again = self.obligation(f, Kind::Weak)?;
                self.delta(b)?.or(&self.delta(a)?.and(&again))
            }
            Node::Release(a, b) => {
                let again = self.obligation(f, Kind::Weak)?;
                self.delta(b)?.and(&self.delta(a)?.or(&again))
            }
            Node::StrongRelease(a, b) => {
                let again = self.obligation(f, Kind::Strong)?;
                self.delta(b)?.and(&self.delta(a)?.or(&again))
            }
            Node::Eventually(a) => {
                let again = self.obligation(f, Kind::Strong)?;
                self.delta(a)?.or(&again)
            }
            Node::Always(a) => {
                let again = self.obligation(f, Kind::Weak)?;
                self.delta(a)?.and(&again)
            }
            Node::Diamond(r, a) => self.diamond(r, a)?,
            Node::Box(r, a) => {
                let na = self.arena.not(a);
                self.diamond(r, na)?.not()
            }
            Node::Yesterday(a) => self.constant(!self.first && self.remembered(a)),
            Node::WeakYesterday(a) => self.constant(self.first || self.remembered(a)),
            Node::Since(a, b) => {
                let before = self.constant(!self.first && self.remembered(f));
                self.delta(b)?.or(&self.delta(a)?.and(&before))
            }
            Node::Once(a) => {
                let before = self.constant(!self.first && self.remembered(f));
                self.delta(a)?.or(&before)
            }
            Node::Historically(a) => {
                let before = self.constant(self.first || self.remembered(f));
                self.delta(a)?.and(&before)
            }
        };
        if cacheable && self.visiting.is_empty() {
            self.cache.insert(f, b.clone());
        }
        Ok(b)
    }

    /// Create, ahead of progression, every obligation that progressing `f` can ever create (its
    /// Fischer–Ladner closure), so that the implications between obligations are all known
    /// before the first transition is built: built with missing implications, a transition BDD
    /// can be exponentially larger than the closed one.
    fn discover(&mut self, f: Formula) -> Result<(), Overflow> {
        let mut seen = rustc_hash::FxHashSet::default();
        let mut seen_diamonds = rustc_hash::FxHashSet::default();
        let mut stack = vec![f];
        while let Some(g) = stack.pop() {
            if !seen.insert(g) {
                continue;
            }
            let node = self.arena.node(g).clone();
            match node {
                Node::Last => {
                    let ff = self.arena.ff();
                    self.obligation(ff, Kind::Weak)?;
                }
                Node::Next(a) => {
                    self.obligation(a, Kind::Strong)?;
                }
                Node::WeakNext(a) => {
                    self.obligation(a, Kind::Weak)?;
                }
                Node::Until(..) | Node::StrongRelease(..) | Node::Eventually(_) => {
                    self.obligation(g, Kind::Strong)?;
                }
                Node::Release(..) | Node::WeakUntil(..) | Node::Always(_) => {
                    self.obligation(g, Kind::Weak)?;
                }
                Node::Diamond(r, a) => {
                    self.discover_diamond(r, a, &mut seen_diamonds, &mut stack)?
                }
                Node::Box(r, a) => {
                    let na = self.arena.not(a);
                    self.discover_diamond(r, na, &mut seen_diamonds, &mut stack)?;
                }
                _ => {}
            }
            stack.extend(self.arena.children(g));
        }
        Ok(())
    }

    fn discover_diamond(
        &mut self,
        r: Regex,
        phi: Formula,
        seen: &mut rustc_hash::FxHashSet<(Regex, Formula)>,
        stack: &mut Vec<Formula>,
    ) -> Result<(), Overflow> {
        if !seen.insert((r, phi)) {
            return Ok(());
        }
        stack.push(phi);
        match self.arena.regex_node(r).clone() {
            RegexNode::Letter(p) => {
                stack.push(p);
                self.obligation(phi, Kind::Plain)?;
            }
            RegexNode::Test(psi) => stack.push(psi),
            RegexNode::Choice(x, y) => {
                self.discover_diamond(x, phi, seen, stack)?;
                self.discover_diamond(y, phi, seen, stack)?;
            }
            RegexNode::Seq(x, y) => {
                let rest = self.arena.diamond(y, phi);
                stack.push(rest);
                self.discover_diamond(x, rest, seen, stack)?;
            }
            RegexNode::Star(x) => {
                let again = self.arena.diamond(r, phi);
                self.discover_diamond(x, again, seen, stack)?;
            }
        }
        Ok(())
    }

    /// `δ(<r>φ)`.
    fn diamond(&mut self, r: Regex, phi: Formula) -> Result<Bdd, Overflow> {
        match self.arena.regex_node(r).clone() {
            RegexNode::Letter(p) => {
                let here = self.delta(p)?;
                if here.is_false() {
                    return Ok(here);
                }
                Ok(here.and(&self.obligation(phi, Kind::Plain)?))
            }
            RegexNode::Test(psi) => Ok(self.delta(psi)?.and(&self.delta(phi)?)),
            RegexNode::Choice(x, y) => Ok(self.diamond(x, phi)?.or(&self.diamond(y, phi)?)),
            RegexNode::Seq(x, y) => {
                let rest = self.arena.diamond(y, phi);
                self.diamond(x, rest)
            }
            RegexNode::Star(x) => {
                if self.visiting.contains(&(r, phi)) {
                    return Ok(self.vars.mk_false());
                }
                self.visiting.push((r, phi));
                let again = self.arena.diamond(r, phi);
                let result = self
                    .delta(phi)
                    .and_then(|now| Ok(now.or(&self.diamond(x, again)?)));
                self.visiting.pop();
                result
            }
        }
    }

    /// The value of `f` at the end of the trace (position n, no letter left), given the memory
    /// of the last position.
    fn at_end(&mut self, f: Formula) -> bool {
        let node = self.arena.node(f).clone();
        match node {
            Node::Atom(_) | Node::True | Node::False | Node::Ff | Node::Last => false,
            Node::Tt | Node::End => true,
            Node::Start => self.first,
            Node::Not(a) => !self.at_end(a),
            Node::And(cs) => cs.iter().all(|&c| self.at_end(c)),
            Node::Or(cs) => cs.iter().any(|&c| self.at_end(c)),
            Node::Implies(a, b) => !self.at_end(a) || self.at_end(b),
            Node::Equiv(a, b) => self.at_end(a) == self.at_end(b),
            Node::Xor(a, b) => self.at_end(a) != self.at_end(b),
            Node::Next(_) | Node::Until(..) | Node::StrongRelease(..) | Node::Eventually(_) => {
                false
            }
            Node::WeakNext(_) | Node::Release(..) | Node::WeakUntil(..) | Node::Always(_) => true,
            Node::Diamond(r, a) => self.diamond_at_end(r, a),
            Node::Box(r, a) => {
                let na = self.arena.not(a);
                !self.diamond_at_end(r, na)
            }
            Node::Yesterday(a) => !self.first && self.remembered(a),
            Node::WeakYesterday(a) => self.first || self.remembered(a),
            Node::Since(a, b) => {
                self.at_end(b) || (self.at_end(a) && !self.first && self.remembered(f))
            }
            Node::Once(a) => self.at_end(a) || (!self.first && self.remembered(f)),
            Node::Historically(a) => self.at_end(a) && (self.first || self.remembered(f)),
        }
    }

    fn diamond_at_end(&mut self, r: Regex, phi: Formula) -> bool {
        match self.arena.regex_node(r).clone() {
            RegexNode::Letter(_) => false,
            RegexNode::Test(psi) => self.at_end(psi) && self.at_end(phi),
            RegexNode::Choice(x, y) => self.diamond_at_end(x, phi) || self.diamond_at_end(y, phi),
            RegexNode::Seq(x, y) => {
                let rest = self.arena.diamond(y, phi);
                self.diamond_at_end(x, rest)
            }
            RegexNode::Star(x) => {
                if self.end_visiting.contains(&(r, phi)) {
                    return false;
                }
                self.end_visiting.push((r, phi));
                let again = self.arena.diamond(r, phi);
                let v = self.at_end(phi) || self.diamond_at_end(x, again);
                self.end_visiting.pop();
                v
            }
        }
    }

    /// Read `first` and the memory off a state BDD (they are fixed along its top chain) and
    /// return the rest: the function over obligations.
    fn load_state(&mut self, s: &Bdd) -> Bdd {
        self.first = true;
        self.mem.iter_mut().for_each(|m| *m = false);
        if !self.has_past {
            return s.clone();
        }
        let ob = self.obligation_base();
        let mut p = s.root_pointer();
        while !p.is_terminal() && s.var_of(p).to_index() < ob {
            let var = s.var_of(p).to_index();
            let value = s.low_link_of(p).is_zero();
            if var == self.k {
                self.first = value;
            } else {
                let base = self.memory_base();
                self.mem[var - base] = value;
            }
            p = if value {
                s.high_link_of(p)
            } else {
                s.low_link_of(p)
            };
        }
        canonical_at(s, p)
    }

    fn accepting(&mut self, obligations: &Bdd) -> bool {
        let mut valuation = vec![false; self.vars.num_vars() as usize];
        let ob = self.obligation_base();
        let support: Vec<usize> = obligations
            .support_set()
            .iter()
            .map(|v| v.to_index())
            .collect();
        for var in support {
            let (f, kind) = self.obligations[var - ob];
            valuation[var] = match kind {
                Kind::Strong => false,
                Kind::Weak => true,
                Kind::Plain => self.at_end(f),
            };
        }
        crate::alphabet::eval_bdd(obligations, &valuation)
    }

    /// Acceptance of a state without past given by its node in `below`: its function with every
    /// obligation at its end-of-trace value, one path of the table.
    fn accepting_node(&mut self, below: &Below, mut id: u32) -> bool {
        let ob = self.obligation_base();
        while id > 1 {
            let (var, lo, hi) = below.nodes[id as usize];
            let (f, kind) = self.obligations[var as usize - ob];
            let value = match kind {
                Kind::Strong => false,
                Kind::Weak => true,
                Kind::Plain => self.at_end(f),
            };
            id = if value { hi } else { lo };
        }
        id == 1
    }

    /// The transition BDD of a state without past given by its node in `below`: `compose` done
    /// over the shared table with one memo for the whole run, since without past a node's
    /// composition is the same in every state. States share sub-functions (suffixes of their
    /// obligation sets), so a new state usually costs the if-then-else of its new nodes only.
    fn transition_node(
        &mut self,
        below: &Below,
        id: u32,
        memo: &mut FxHashMap<u32, Bdd>,
    ) -> Result<Bdd, Overflow> {
        loop {
            if self.implications_changed {
                self.cache.clear();
                memo.clear();
            }
            self.implications_changed = false;
            if memo.is_empty() {
                memo.insert(0, self.vars.mk_false());
                memo.insert(1, self.vars.mk_true());
            }
            let ob = self.obligation_base();
            for n in below.post_order(id, |n| memo.contains_key(&n)) {
                let (var, lo, hi) = below.nodes[n as usize];
                let (f, _) = self.obligations[var as usize - ob];
                let cond = self.delta(f)?;
                let r = Bdd::if_then_else(&cond, &memo[&hi], &memo[&lo]);
                memo.insert(n, r);
            }
            if !self.implications_changed {
                return Ok(memo[&id].clone());
            }
        }
    }

    /// The transition BDD `T` of a loaded state: obligations composed with their progressions,
    /// conjoined with the memory update.
    fn transition(&mut self, obligations: &Bdd) -> Result<Bdd, Overflow> {
        loop {
            if self.has_past || self.implications_changed {
                // Progressions read the memory, which differs from state to state.
                self.cache.clear();
            }
            self.implications_changed = false;
            let t = self.transition_once(obligations)?;
            if !self.implications_changed {
                return Ok(t);
            }
        }
    }

    fn transition_once(&mut self, obligations: &Bdd) -> Result<Bdd, Overflow> {
        let ob = self.obligation_base();
        let (tt, ff) = (self.vars.mk_true(), self.vars.mk_false());
        let mut t = compose(obligations, &tt, &ff, |var| {
            let (f, _) = self.obligations[var - ob];
            self.delta(f)
        })?;
        if self.has_past && !t.is_false() {
            t = t.and(&self.lit(self.k, false));
            for i in 0..self.memory.len() {
                let now = self.delta(self.memory[i])?;
                t = t.and(&self.lit(self.memory_base() + i, true).iff(&now));
            }
        }
        Ok(t)
    }
}

/// Replace every variable `v` of `s` by `replacement(v)`, all at once (composition), in one pass
/// over `s`'s nodes, children first: O(|s|) if-then-else operations plus the replacements.
fn compose<E>(
    s: &Bdd,
    tt: &Bdd,
    ff: &Bdd,
    mut replacement: impl FnMut(usize) -> Result<Bdd, E>,
) -> Result<Bdd, E> {
    let n = s.size();
    let mut result: Vec<Bdd> = Vec::with_capacity(n);
    for i in 0..n {
        let p = BddPointer::from_index(i);
        let b = if p.is_zero() {
            ff.clone()
        } else if p.is_one() {
            tt.clone()
        } else {
            let cond = replacement(s.var_of(p).to_index())?;
            let hi = &result[s.high_link_of(p).to_index()];
            let lo = &result[s.low_link_of(p).to_index()];
            Bdd::if_then_else(&cond, hi, lo)
        };
        result.push(b);
    }
    Ok(result.pop().unwrap_or_else(|| ff.clone()))
}

const IMPLICATION_DEPTH: u32 = 8;

/// Does `a` imply `b` at every position that has a letter (i < n)? A sound, incomplete
/// syntactic check (monotonicity of the temporal operators and the unfolding laws), bounded in
/// depth so that it stays cheap.
fn implies_at_letters(arena: &Arena, a: Formula, b: Formula, depth: u32) -> bool {
    if a == b {
        return true;
    }
    if depth == 0 {
        return false;
    }
    let d = depth - 1;
    let rec = |x: Formula, y: Formula| implies_at_letters(arena, x, y, d);
    match arena.node(b) {
        Node::Tt | Node::True => return true,
        Node::Or(cs) if cs.iter().any(|&c| rec(a, c)) => return true,
        Node::Until(_, y) | Node::WeakUntil(_, y) | Node::Eventually(y) if rec(a, *y) => {
            return true;
        }
        _ => {}
    }
    match (arena.node(a), arena.node(b)) {
        (Node::Ff | Node::False, _) => true,
        (Node::And(cs), _) if cs.iter().any(|&c| rec(c, b)) => true,
        (Node::Always(x), _) if rec(*x, b) => true,
        (Node::Release(_, y) | Node::StrongRelease(_, y), _) if rec(*y, b) => true,
        (Node::Until(x1, y1), Node::Until(x2, y2) | Node::WeakUntil(x2, y2)) => {
            rec(*x1, *x2) && rec(*y1, *y2)
        }
        (Node::Until(_, y1), Node::Eventually(y2)) => rec(*y1, *y2),
        (Node::Eventually(x), Node::Eventually(y)) | (Node::Always(x), Node::Always(y)) => {
            rec(*x, *y)
        }
        (Node::Next(x), Node::Next(y) | Node::WeakNext(y))
        | (Node::WeakNext(x), Node::WeakNext(y)) => rec(*x, *y),
        _ => false,
    }
}

/// Collect the past subformulas whose previous value must be remembered, and check that no
/// past operator contains a future one.
fn memory_of(arena: &Arena, f: Formula) -> Result<Vec<Formula>, TranslateError> {
    let mut out = Vec::new();
    let mut seen = rustc_hash::FxHashSet::default();
    for g in arena.subformulas(f) {
        let remembered = match arena.node(g) {
            Node::Yesterday(a) | Node::WeakYesterday(a) => Some(*a),
            Node::Since(..) | Node::Once(_) | Node::Historically(_) => Some(g),
            _ => None,
        };
        if let Some(m) = remembered {
            if arena.has_future(g) {
                return Err(TranslateError::FutureUnderPast);
            }
            if seen.insert(m) {
                out.push(m);
            }
        }
    }
    Ok(out)
}

/// The states found so far, by their node in [`Below`]; state 0 (the initial state) has none.
struct States {
    node: Vec<u32>,
    index: FxHashMap<u32, u32>,
    max: usize,
}

impl States {
    /// The leaf of the state whose obligations are `node`, added if new.
    fn leaf(&mut self, node: u32) -> Result<Ref, Fail> {
        if let Some(&id) = self.index.get(&node) {
            return Ok(Ref::leaf(id));
        }
        if self.node.len() >= self.max {
            return Err(Fail::Error(TranslateError::TooManyStates(self.max)));
        }
        let id = self.node.len() as u32;
        self.node.push(node);
        self.index.insert(node, id);
        Ok(Ref::leaf(id))
    }
}

/// A hash-consed table of BDD nodes over the variables below the fluents (first flag, memory,
/// obligations): 0 is false, 1 is true. Equal ids are equal functions, because the nodes come
/// from reduced BDDs and are shared.
struct Below {
    num_vars: u16,
    nodes: Vec<(u16, u32, u32)>,
    unique: FxHashMap<(u16, u32, u32), u32>,
}

impl Below {
    fn new(num_vars: u16) -> Below {
        Below {
            num_vars,
            nodes: vec![(num_vars, 0, 0), (num_vars, 1, 1)],
            unique: FxHashMap::default(),
        }
    }

    fn mk(&mut self, var: u16, lo: u32, hi: u32) -> u32 {
        let next = self.nodes.len() as u32;
        let id = *self.unique.entry((var, lo, hi)).or_insert(next);
        if id == next {
            self.nodes.push((var, lo, hi));
        }
        id
    }

    /// The inner nodes below `id` (itself included) for which `done` is false, children before
    /// parents and low before high, each once: the order in which a memo over the table is
    /// filled. Terminals (0 and 1) are never listed.
    fn post_order(&self, id: u32, done: impl Fn(u32) -> bool) -> Vec<u32> {
        let mut out = Vec::new();
        let mut listed = rustc_hash::FxHashSet::default();
        let mut stack = vec![(id, false)];
        while let Some((n, expanded)) = stack.pop() {
            if n <= 1 || done(n) || (!expanded && listed.contains(&n)) {
                continue;
            }
            if expanded {
                if listed.insert(n) {
                    out.push(n);
                }
            } else {
                let (_, lo, hi) = self.nodes[n as usize];
                stack.push((n, true));
                stack.push((hi, false));
                stack.push((lo, false));
            }
        }
        out
    }

    /// Does the support of node `id` contain a variable for which `pick` holds? Memoized in
    /// `memo` (valid while `pick` does not change).
    fn touches(
        &self,
        id: u32,
        pick: &impl Fn(u16) -> bool,
        memo: &mut FxHashMap<u32, bool>,
    ) -> bool {
        for n in self.post_order(id, |n| memo.contains_key(&n)) {
            let (var, lo, hi) = self.nodes[n as usize];
            let get = |c: u32| c > 1 && memo[&c];
            let v = pick(var) || get(lo) || get(hi);
            memo.insert(n, v);
        }
        id > 1 && memo[&id]
    }

    /// The node of a BDD over the same variables.
    fn intern(&mut self, bdd: &Bdd) -> u32 {
        let mut id: Vec<u32> = Vec::with_capacity(bdd.size());
        for i in 0..bdd.size() {
            let p = BddPointer::from_index(i);
            id.push(if p.is_terminal() {
                u32::from(p.is_one())
            } else {
                let (lo, hi) = (
                    bdd.low_link_of(p).to_index(),
                    bdd.high_link_of(p).to_index(),
                );
                self.mk(bdd.var_of(p).to_index() as u16, id[lo], id[hi])
            });
        }
        id.last().copied().unwrap_or(0)
    }

    /// The function of node `id` as a BDD in canonical layout.
    fn bdd(&self, id: u32) -> Bdd {
        let mut out = vec![BddNode::mk_zero(self.num_vars)];
        if id == 0 {
            return canonical_nodes(&out, BddPointer::zero());
        }
        out.push(BddNode::mk_one(self.num_vars));
        let mut new_index: FxHashMap<u32, u32> = FxHashMap::default();
        new_index.insert(0, 0);
        new_index.insert(1, 1);
        for n in self.post_order(id, |_| false) {
            let (var, lo, hi) = self.nodes[n as usize];
            let node = BddNode::mk_node(
                BddVariable::from_index(var as usize),
                BddPointer::from_index(new_index[&lo] as usize),
                BddPointer::from_index(new_index[&hi] as usize),
            );
            new_index.insert(n, out.len() as u32);
            out.push(node);
        }
        // Emitted children first, low before high, from reduced shared nodes: this is already
        // the canonical layout.
        let bdd = Bdd::from_nodes(&out).expect("nodes copied from reduced BDDs form a valid BDD");
        debug_assert_eq!(
            bdd,
            canonical_nodes(&out, BddPointer::from_index(out.len() - 1))
        );
        bdd
    }
}

/// Figures of one construction, for scaling studies.
pub(crate) struct Construction {
    pub peak_bdd_nodes: usize,
    pub obligations: usize,
}

pub(crate) fn translate_direct(
    arena: &mut Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
    at_last: bool,
) -> Result<(SharedDfa, Construction), TranslateError> {
    // A pure-past formula speaks of the last position: π ⊨ φ iff π, 0 ⊨ F(last ∧ φ). The
    // compositional strategy reads pure-past parts of a future formula at position 0 instead.
    let root = if at_last {
        let last = arena.intern(Node::Last);
        let body = arena.and2(last, f);
        arena.eventually(body)
    } else {
        f
    };
    let mut fluent_var = FxHashMap::default();
    for a in arena.atoms(root) {
        let name = arena.atom_name(a);
        let id = alphabet
            .fluent(name)
            .ok_or_else(|| TranslateError::UnknownFluent(name.to_owned()))?;
        fluent_var.insert(a, id.index());
    }
    let memory = memory_of(arena, root)?;
    let has_past = arena.has_past(root);
    let mut capacity = 2 * arena.subformulas(root).len() + 8;
    loop {
        match run(
            arena,
            root,
            alphabet,
            &fluent_var,
            &memory,
            has_past,
            capacity,
            config,
        ) {
            Err(Fail::Overflow) => capacity *= 2,
            Err(Fail::Error(e)) => return Err(e),
            Ok(done) => return Ok(done),
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn run(
    arena: &mut Arena,
    root: Formula,
    alphabet: &Arc<Alphabet>,
    fluent_var: &FxHashMap<Atom, usize>,
    memory: &[Formula],
    has_past: bool,
    capacity: usize,
    config: &TranslateConfig,
) -> Result<(SharedDfa, Construction), Fail> {
    let k = alphabet.len();
    let total = k + 1 + memory.len() + capacity;
    if total >= u16::MAX as usize {
        return Err(Fail::Error(TranslateError::TooManyVariables(total)));
    }
    let vars = Vars(total as u16);
    let mut p = Progress {
        arena,
        fluent_var: fluent_var.clone(),
        vars,
        k,
        memory: memory.to_vec(),
        memory_index: memory.iter().enumerate().map(|(i, &m)| (m, i)).collect(),
        has_past,
        obligations: Vec::new(),
        obligation_index: FxHashMap::default(),
        implied_by: Vec::new(),
        implications_changed: false,
        implication_version: 0,
        capacity,
        cache: FxHashMap::default(),
        visiting: Vec::new(),
        end_visiting: Vec::new(),
        first: true,
        mem: vec![false; memory.len()],
    };

    // State 0 is the initial state, kept apart from every other state because it alone decides
    // the empty trace (a later state with the same obligations may accept where it must not).
    let root_obligation = canonical(&p.obligation(root, Kind::Plain)?);
    p.discover(root)?;
    let initial_accepting = match config.empty_trace {
        EmptyTrace::Exclude => false,
        EmptyTrace::Include => p.accepting(&root_obligation),
    };
    let initial_state = if has_past {
        let mut s = root_obligation.and(&p.lit(k, true));
        for i in 0..memory.len() {
            s = s.and(&p.lit(k + 1 + i, false));
        }
        canonical(&s)
    } else {
        root_obligation
    };

    // Successor states are interned by their node in one hash-consed table of the BDD parts
    // below the fluents (`Below`): a state's identity is then one integer, found in one pass
    // over the transition BDD, and its BDD is rebuilt from the table only when it is expanded.
    let mut below = Below::new(total as u16);
    let mut states = States {
        node: vec![u32::MAX],
        index: FxHashMap::default(),
        max: config.max_states,
    };
    let mut out = SharedDfa::default();
    let mut peak = 0;
    let mut top: Vec<Ref> = Vec::new();
    let mut node_of: Vec<u32> = Vec::new();
    let mut closed: FxHashMap<u32, u32> = FxHashMap::default();
    let mut composed: FxHashMap<u32, Bdd> = FxHashMap::default();
    let mut touched: FxHashMap<u32, bool> = FxHashMap::default();
    let mut closed_version = p.implication_version;
    let mut next = 0;
    while next < states.node.len() {
        let t = if has_past {
            let s = if next == 0 {
                initial_state.clone()
            } else {
                below.bdd(states.node[next])
            };
            let obligations = p.load_state(&s);
            out.accepting
                .push(next == 0 && initial_accepting || next > 0 && p.accepting(&obligations));
            p.transition(&obligations)?
        } else {
            // Without past, a state is its function over obligations alone, read and composed
            // straight from the shared table.
            let id = if next == 0 {
                below.intern(&initial_state)
            } else {
                states.node[next]
            };
            out.accepting
                .push(next == 0 && initial_accepting || next > 0 && p.accepting_node(&below, id));
            p.transition_node(&below, id, &mut composed)?
        };
        peak = peak.max(t.size());
        if p.implication_version != closed_version {
            closed.clear();
            touched.clear();
            closed_version = p.implication_version;
        }
        // One pass over T, children first: nodes below the fluents are interned (each boundary
        // node is a successor state), nodes on fluents become this state's diagram.
        let size = t.size();
        top.clear();
        top.resize(size, Ref::leaf(0));
        node_of.clear();
        node_of.resize(size, 0);
        // A successor is closed up under the implications (see `close_up`) before it is interned,
        // so successors equal up to the implications are one state; closing is cached by node.
        let ob = p.obligation_base();
        let implied =
            |var: u16| (var as usize) >= ob && !p.implied_by[var as usize - ob].is_empty();
        let mut successor = |n: u32, below: &mut Below| -> Result<Ref, Fail> {
            let c = match closed.get(&n) {
                Some(&c) => c,
                // Closing changes nothing when no obligation of the successor is implied by
                // another.
                None if !below.touches(n, &implied, &mut touched) => n,
                None => {
                    let c = below.intern(&p.close_up(&below.bdd(n)));
                    closed.insert(n, c);
                    c
                }
            };
            states.leaf(c)
        };
        let is_top = |i: usize| {
            let p = BddPointer::from_index(i);
            !p.is_terminal() && t.var_of(p).to_index() < k
        };
        for i in 0..size {
            let ptr = BddPointer::from_index(i);
            if ptr.is_terminal() {
                node_of[i] = u32::from(ptr.is_one());
                continue;
            }
            let var = t.var_of(ptr).to_index();
            let (lo, hi) = (
                t.low_link_of(ptr).to_index(),
                t.high_link_of(ptr).to_index(),
            );
            debug_assert!(
                lo < i && hi < i,
                "biodivine node vectors are children-first"
            );
            if var >= k {
                node_of[i] = below.mk(var as u16, node_of[lo], node_of[hi]);
            } else {
                let l = if is_top(lo) {
                    top[lo]
                } else {
                    successor(node_of[lo], &mut below)?
                };
                let h = if is_top(hi) {
                    top[hi]
                } else {
                    successor(node_of[hi], &mut below)?
                };
                top[i] = out.diagram.mk(var as u16, l, h);
            }
        }
        let root = t.root_pointer().to_index();
        let root = if is_top(root) {
            top[root]
        } else {
            successor(node_of[root], &mut below)?
        };
        out.roots.push(root);
        next += 1;
    }
    Ok((
        out,
        Construction {
            peak_bdd_nodes: peak,
            obligations: p.obligations.len(),
        },
    ))
}
