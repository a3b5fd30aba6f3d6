//! Progression: `δ(f)`, the value of `f` at a position that has a letter, as a BDD over the
//! fluents and the obligations for the next position; the value of `f` at the end of the trace;
//! and the acceptance of a state.
//!
//! Obligations come in three kinds that differ only at the end of the trace: strong (`X[!]ψ`,
//! false at the end), weak (`WX ψ`, true at the end) and plain (LDLf `<ϕ>ψ`: ψ at the next
//! position, which may be the end). A state accepts iff its function is true with every
//! obligation at its end value.
//!
//! Stars of LDLf with tests (`<(ψ?)*>φ`) are cut the usual way: re-entering `<ρ*>φ` without
//! reading a letter contributes nothing to a diamond, which keeps progression finite and exact.
//!
//! Invariants: every obligation enters a BDD as its closed literal (see
//! [`implications`](super::implications)); `δ` is memoized per formula (outside stars being
//! re-entered) until the progressions are forgotten (new implications, or with past every
//! state), and `replacement` holds the progression of each obligation a composition asked for.
//!
//! Costs: one BDD operation per operator of a formula, once per run without past; a state's
//! acceptance is one path through its BDD, memoized per node.

use oxidd::bdd::BDDFunction as Dd;
use oxidd::util::Ref as DdRef;
use oxidd::{BooleanFunction, Function, HasLevel, Manager, Node as DdNode};
use rustc_hash::FxHashMap;

use super::absorb::Mentions;
use super::implications::{Implications, Kind};
use super::kernel::{DdEdge, Mgr, node_id, top_level};
use super::node_map::{NodeIndex, NodeMap};
use super::workspace::Workspace;
use super::{Memos, Res};
use crate::syntax::{Arena, Atom, Formula, Node, Regex, RegexNode};

/// The progression machinery for one formula.
pub(super) struct Progress<'a> {
    /// The caller's arena: progression interns the formulas it derives.
    pub(super) arena: &'a mut Arena,
    pub(super) ws: &'a mut Workspace,
    pub(super) tt: Dd,
    pub(super) ff: Dd,
    pub(super) fluent_var: &'a FxHashMap<Atom, usize>,
    /// This run's first variable, the `first` flag; memory and obligations follow it.
    pub(super) first_var: usize,
    /// Past subformulas whose previous value is remembered; memory variable
    /// `first_var + 1 + i`.
    pub(super) memory: &'a [Formula],
    pub(super) memory_index: FxHashMap<Formula, usize>,
    /// Whether a `first` flag (variable `k`) and memory are used at all.
    pub(super) has_past: bool,
    pub(super) obligations: Vec<(Formula, Kind)>,
    pub(super) obligation_index: FxHashMap<(Formula, Kind), usize>,
    /// Which obligations imply which (see [`Progress::close`]).
    pub(super) implications: Implications,
    /// Whether the obligations found before the first transition have their variables (see
    /// [`Progress::seal`]); later ones get theirs as they are found.
    pub(super) sealed: bool,
    /// The closed literal of each obligation, once sealed, and the obligation of each closed
    /// literal's node (one of them, where several share it), whose composition is its
    /// progression (see [`compose`](super::kernel::compose)).
    pub(super) closed: Vec<Dd>,
    pub(super) closed_of: NodeIndex,
    /// Whether a formula has past operators (asked of plain obligations' formulas).
    pub(super) past: FxHashMap<Formula, bool>,
    /// What each formula's progression mentions of the obligations ([`Progress::mentions`]),
    /// and functions with every obligation set to false and to true ([`Progress::restrict`]);
    /// both cleared with the progressions.
    pub(super) mention_memo: FxHashMap<Formula, Mentions>,
    pub(super) restricted: [NodeMap<Dd>; 2],
    /// Set when implications were found after sealing: progressions computed before hold
    /// literals closed under fewer implications, so the transition is computed again (see
    /// `transition`).
    pub(super) implications_changed: bool,
    pub(super) cache: FxHashMap<Formula, Dd>,
    /// The progression of each obligation, for compositions (a copy of `cache`'s entries
    /// indexed by obligation, readable under the manager's lock).
    pub(super) replacement: Vec<Option<Dd>>,
    /// The node id of `tt`, and a buffer for the path that `accepting` walks.
    pub(super) tt_id: u32,
    pub(super) path: Vec<u32>,
    pub(super) visiting: Vec<(Regex, Formula)>,
    pub(super) end_visiting: Vec<(Regex, Formula)>,
    /// Values of `first` and the memory for the state being expanded.
    pub(super) first: bool,
    pub(super) mem: Vec<bool>,
}

impl<'a> Progress<'a> {
    /// Progression for one run in `ws`, whose manager is made if there is none, with the run's
    /// `first` flag and memory variables added; and the manager's node count before the run.
    pub(super) fn new(
        arena: &'a mut Arena,
        ws: &'a mut Workspace,
        fluent_var: &'a FxHashMap<Atom, usize>,
        memory: &'a [Formula],
        has_past: bool,
    ) -> Res<(Progress<'a>, usize)> {
        let (tt, ff, tt_id, nodes_before) = ws.constants()?;
        let first_var = ws.var.len();
        ws.add_vars(1 + memory.len())?;
        let closed_of = std::mem::take(&mut ws.spare.closed_of);
        let restricted = std::mem::take(&mut ws.spare.restricted);
        let p = Progress {
            arena,
            ws,
            tt,
            ff,
            fluent_var,
            first_var,
            memory,
            memory_index: memory.iter().enumerate().map(|(i, &m)| (m, i)).collect(),
            has_past,
            obligations: Vec::new(),
            obligation_index: FxHashMap::default(),
            implications: Implications::default(),
            sealed: false,
            closed: Vec::new(),
            closed_of,
            past: FxHashMap::default(),
            mention_memo: FxHashMap::default(),
            restricted,
            implications_changed: false,
            cache: FxHashMap::default(),
            replacement: Vec::new(),
            tt_id,
            path: Vec::new(),
            visiting: Vec::new(),
            end_visiting: Vec::new(),
            first: true,
            mem: vec![false; memory.len()],
        };
        Ok((p, nodes_before))
    }

    pub(super) fn memory_base(&self) -> usize {
        self.first_var + 1
    }

    pub(super) fn obligation_base(&self) -> usize {
        self.first_var + 1 + self.memory.len()
    }

    pub(super) fn constant(&self, b: bool) -> Dd {
        if b { self.tt.clone() } else { self.ff.clone() }
    }

    /// `δ(f)`: the value of `f` at the current position (which has a letter), as a BDD over the
    /// fluents and the obligations for the next position.
    pub(super) fn delta(&mut self, f: Formula) -> Res<Dd> {
        let cacheable = self.visiting.is_empty();
        if cacheable && let Some(b) = self.cache.get(&f) {
            return Ok(b.clone());
        }
        let node = self.arena.node(f).clone();
        let b = match node {
            Node::Atom(a) => self.ws.var[self.fluent_var[&a]].clone(),
            Node::True | Node::Tt => self.tt.clone(),
            Node::False | Node::Ff | Node::End => self.ff.clone(),
            Node::Last => {
                let ff = self.arena.ff();
                self.obligation(ff, Kind::Weak)?
            }
            Node::Start => self.constant(self.first),
            Node::Not(a) => self.delta(a)?.not()?,
            Node::And(cs) => self.fold(&cs, false)?,
            Node::Or(cs) => self.fold(&cs, true)?,
            Node::Implies(a, b) => self.delta(a)?.imp(&self.delta(b)?)?,
            Node::Equiv(a, b) => self.delta(a)?.equiv(&self.delta(b)?)?,
            Node::Xor(a, b) => self.delta(a)?.xor(&self.delta(b)?)?,
            Node::Next(a) => self.obligation(a, Kind::Strong)?,
            Node::WeakNext(a) => self.obligation(a, Kind::Weak)?,
            Node::Until(a, b) => self.unfold(f, Kind::Strong, Some(a), b, true)?,
            Node::WeakUntil(a, b) => self.unfold(f, Kind::Weak, Some(a), b, true)?,
            Node::Release(a, b) => self.unfold(f, Kind::Weak, Some(a), b, false)?,
            Node::StrongRelease(a, b) => self.unfold(f, Kind::Strong, Some(a), b, false)?,
            Node::Eventually(a) => self.unfold(f, Kind::Strong, None, a, true)?,
            Node::Always(a) => self.unfold(f, Kind::Weak, None, a, false)?,
            Node::Diamond(r, a) => self.diamond(r, a)?,
            Node::Box(r, a) => {
                let na = self.arena.not(a);
                self.diamond(r, na)?.not()?
            }
            Node::Yesterday(a) => self.constant(!self.first && self.remembered(a)),
            Node::WeakYesterday(a) => self.constant(self.first || self.remembered(a)),
            Node::Since(a, b) => {
                let before = self.constant(!self.first && self.remembered(f));
                self.delta(b)?.or(&self.delta(a)?.and(&before)?)?
            }
            Node::Once(a) => {
                let before = self.constant(!self.first && self.remembered(f));
                self.delta(a)?.or(&before)?
            }
            Node::Historically(a) => {
                let before = self.constant(self.first || self.remembered(f));
                self.delta(a)?.and(&before)?
            }
        };
        if cacheable && self.visiting.is_empty() {
            self.cache.insert(f, b.clone());
        }
        Ok(b)
    }

    /// `δ` of a conjunction (`or` false) or disjunction (`or` true) of `cs`. The operands are
    /// combined deepest top variable first, so that each one joins a result lying below it:
    /// for the conjunction of k fluents in their order that is one node per operand, where
    /// the input order would rebuild the whole result each time (k²/2 nodes; measured on the
    /// Breakout families, whose bricks are conjunctions of hundreds of fluents).
    pub(super) fn fold(&mut self, cs: &[Formula], or: bool) -> Res<Dd> {
        let absorbing = self.constant(or);
        let mut parts = Vec::with_capacity(cs.len());
        for &c in cs {
            let d = self.delta(c)?;
            if d == absorbing {
                return Ok(absorbing);
            }
            parts.push(d);
        }
        parts.sort_by_key(|d| std::cmp::Reverse(top_level(d)));
        let mut acc = self.constant(!or);
        for d in &parts {
            acc = if or { acc.or(d)? } else { acc.and(d)? };
            if acc == absorbing {
                break;
            }
        }
        Ok(acc)
    }

    /// Register, ahead of progression, every obligation that progressing `f` can ever create
    /// (its Fischer–Ladner closure), so that the implications between obligations are all
    /// known when their variables are laid out ([`Progress::seal`]) and before the first
    /// transition is built: built with missing implications, a transition BDD can be
    /// exponentially larger than the closed one.
    pub(super) fn discover(&mut self, f: Formula) -> Res<()> {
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
                    self.register(ff, Kind::Weak)?;
                }
                Node::Next(a) => {
                    self.register(a, Kind::Strong)?;
                }
                Node::WeakNext(a) => {
                    self.register(a, Kind::Weak)?;
                }
                Node::Until(..) | Node::StrongRelease(..) | Node::Eventually(_) => {
                    self.register(g, Kind::Strong)?;
                }
                Node::Release(..) | Node::WeakUntil(..) | Node::Always(_) => {
                    self.register(g, Kind::Weak)?;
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

    pub(super) fn discover_diamond(
        &mut self,
        r: Regex,
        phi: Formula,
        seen: &mut rustc_hash::FxHashSet<(Regex, Formula)>,
        stack: &mut Vec<Formula>,
    ) -> Res<()> {
        if !seen.insert((r, phi)) {
            return Ok(());
        }
        stack.push(phi);
        match self.arena.regex_node(r).clone() {
            RegexNode::Letter(p) => {
                stack.push(p);
                self.register(phi, Kind::Plain)?;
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
    pub(super) fn diamond(&mut self, r: Regex, phi: Formula) -> Res<Dd> {
        match self.arena.regex_node(r).clone() {
            RegexNode::Letter(p) => {
                let here = self.delta(p)?;
                if here == self.ff {
                    return Ok(here);
                }
                Ok(here.and(&self.obligation(phi, Kind::Plain)?)?)
            }
            RegexNode::Test(psi) => Ok(self.delta(psi)?.and(&self.delta(phi)?)?),
            RegexNode::Choice(x, y) => Ok(self.diamond(x, phi)?.or(&self.diamond(y, phi)?)?),
            RegexNode::Seq(x, y) => {
                let rest = self.arena.diamond(y, phi);
                self.diamond(x, rest)
            }
            RegexNode::Star(x) => {
                if self.visiting.contains(&(r, phi)) {
                    return Ok(self.ff.clone());
                }
                self.visiting.push((r, phi));
                let again = self.arena.diamond(r, phi);
                let result = self
                    .delta(phi)
                    .and_then(|now| Ok(now.or(&self.diamond(x, again)?)?));
                self.visiting.pop();
                result
            }
        }
    }

    /// The value of `f` at the end of the trace (position n, no letter left), given the memory
    /// of the last position.
    pub(super) fn at_end(&mut self, f: Formula) -> bool {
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

    pub(super) fn diamond_at_end(&mut self, r: Regex, phi: Formula) -> bool {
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

    /// Acceptance of a loaded state: its function with every obligation at its end-of-trace
    /// value, one path through its BDD. `memo` keeps the answer per node under the same rule as
    /// the compositions (across states when there is no past), so a new state usually costs one
    /// step down to a node answered before.
    pub(super) fn accepting(&mut self, obligations: &Dd, memo: &mut NodeMap<bool>) -> bool {
        obligations.with_manager_shared(|m, e| self.accepting_in(m, e, memo))
    }

    /// [`Progress::accepting`] under the manager's lock.
    pub(super) fn accepting_in<'id>(
        &mut self,
        m: &Mgr<'id>,
        root: DdRef<'_, DdEdge<'id>>,
        memo: &mut NodeMap<bool>,
    ) -> bool {
        let ob = self.obligation_base();
        let tt = self.tt_id;
        let mut path = std::mem::take(&mut self.path);
        // One lifetime for the root and the children met below it.
        let mut e = root;
        let value = loop {
            let id = node_id(e);
            if let Some(&a) = memo.get(id) {
                break a;
            }
            path.push(id);
            match m.get_node(e) {
                DdNode::Terminal(_) => break id == tt,
                DdNode::Inner(node) => {
                    let (f, kind) = self.obligations[node.level() as usize - ob];
                    let value = match kind {
                        Kind::Strong => false,
                        Kind::Weak => true,
                        Kind::Plain => self.at_end(f),
                    };
                    let (hi, lo) = Dd::cofactors_node((), node);
                    e = if value { hi } else { lo };
                }
            }
        };
        for id in path.drain(..) {
            memo.insert(id, value);
        }
        self.path = path;
        value
    }

    /// Compute the progression of obligation `i`, which a composition found missing (outside
    /// the manager's lock: it may add variables).
    pub(super) fn progress_obligation(&mut self, i: usize) -> Res<()> {
        let d = self.delta(self.obligations[i].0)?;
        if self.replacement.len() <= i {
            self.replacement.resize(i + 1, None);
        }
        self.replacement[i] = Some(d);
        Ok(())
    }

    /// When new implications between obligations were found, drop the progressions and
    /// compositions made so far: they hold literals closed under fewer implications than are
    /// now known.
    pub(super) fn refresh_if_implied(&mut self, memos: &mut Memos) {
        if self.implications_changed {
            self.implications_changed = false;
            self.forget_progressions();
            memos.forget_compositions();
        }
    }

    /// Drop every progression computed (they are recomputed when next needed).
    pub(super) fn forget_progressions(&mut self) {
        self.cache.clear();
        self.replacement.clear();
        self.mention_memo.clear();
        self.restricted.iter_mut().for_each(NodeMap::clear);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alphabet::Alphabet;
    use crate::minimize::{Algorithm, minimize_shared};
    use crate::translate::TranslateConfig;
    use crate::translate::direct::test_util::fresh;
    use std::sync::Arc;

    /// The conjunction of k fluents in their order is progressed in about k nodes; joining the
    /// operands in input order would make k²/2 (each joins above the result built so far, so
    /// the whole result is rebuilt below it).
    #[test]
    fn a_long_conjunction_of_fluents_costs_nodes_linear_in_its_length() {
        let k = 64;
        let mut arena = Arena::new();
        let names: Vec<String> = (0..k).map(|i| format!("b{i}")).collect();
        let atoms: Vec<Formula> = names.iter().map(|n| arena.atom_formula(n)).collect();
        let all = arena.and(atoms);
        let f = arena.eventually(all);
        let alphabet = Arc::new(Alphabet::new(names.iter().map(String::as_str)).unwrap());
        let config = TranslateConfig::default();
        let (d, c) = fresh(&mut arena, f, &alphabet, &config);
        assert_eq!(minimize_shared(d, Algorithm::Moore).num_states(), 2);
        assert!(c.peak_bdd_nodes < 4 * k, "{} nodes", c.peak_bdd_nodes);
    }
}
