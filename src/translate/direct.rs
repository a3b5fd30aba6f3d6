//! Direct translation by formula progression, symbolic over all letters at once.
//!
//! A state is a Boolean function over *obligations* — "formula ψ holds at the next position" —
//! plus the *memory* of past subformulas (their values at the previous position) and a `first`
//! flag. It is a BDD over variables laid out as `[fluents | first | memory | obligations]`, so a
//! state is kept up to propositional equivalence of its obligations.
//!
//! One step from state `S`: every obligation variable of `S` is replaced by the progression
//! `δ(ψ)` of its formula (a BDD over the fluents and the next obligations), the memory is updated
//! to the values the past subformulas take now, and the resulting BDD `T` is cut at the fluent
//! level: each distinct sub-diagram below the fluents is a successor state, and the part above
//! becomes the state's transition diagram. Without past, the last composition (that of the
//! state's root obligation) is cut as it is made ([`cut_ite`]), so the part of `T` above the
//! fluents, needed only to be cut, is never built. The alphabet's letters are never enumerated.
//!
//! The BDDs of progression live in an oxidd manager (shared nodes, O(1) equality and hashing),
//! one per translation (a [`Workspace`], shared by the temporal parts of the compositional
//! strategy, each with its own block of variables below the fluents): a state *is* its
//! function, a new state usually costs the few nodes it does not share with states found
//! before, and compositions and acceptance are memoized per node for the whole run when there
//! is no past (without past a node's composition is the same in every state). biodivine's
//! owned BDDs, used everywhere else, cost O(size) per operation and per comparison, which made
//! this loop quadratic on formulas with many states (measured in docs/scaling.md). The
//! obligations that progression can make are found before the first step, with the
//! implications between them, and their variables laid out weaker above stronger (see
//! [`Implications::level_order`]); an obligation found later gets a variable at the bottom.
//! When the node table is full the run moves its states to a manager with a larger one and
//! goes on.
//!
//! Chains of implications (nested untils or releases) cost one step per link: a state is the
//! closed literal of one obligation, which composes to that obligation's progression with no
//! work ([`compose`]), and a fixpoint's unfolding skips the obligations its literal absorbs
//! ([`Progress::unfold`]).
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

// A `Dd` hashes and compares by its manager and node; the interior mutability clippy sees is
// the node's reference count, which neither reads.
#![allow(clippy::mutable_key_type)]

use oxidd::bdd::{BDDFunction as Dd, BDDManagerRef};
use oxidd::util::Ref as DdRef;
use oxidd::{BooleanFunction, Function, HasLevel, InnerNode, Manager, ManagerRef, Node as DdNode};
use oxidd_core::LevelView;
use oxidd_core::util::Own;
use rustc_hash::FxHashMap;

use super::node_map::{NodeIndex, NodeMap, TripleMap};
use super::{TranslateConfig, TranslateError};
use crate::alphabet::Alphabet;
use crate::automaton::diagram::{Diagram, Ref, SharedDfa};
use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Atom, Formula, Node, Regex, RegexNode};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Kind {
    Strong,
    Weak,
    Plain,
}

/// Why a run stopped early.
#[derive(Debug)]
enum Fail {
    /// The manager's node table is full: the run moves to a larger one (during set-up, it
    /// starts again in one).
    Full,
    Error(TranslateError),
}

impl From<oxidd::error::OutOfMemory> for Fail {
    fn from(_: oxidd::error::OutOfMemory) -> Self {
        Fail::Full
    }
}

type Res<T> = Result<T, Fail>;

/// The manager and its edges, as seen under the manager's lock: the loops that run once per
/// state walk borrowed edges there, so that reading a node costs no reference counting, and key
/// their memos by node id (a node of a state's function lives as long as the state). Plain BDDs
/// carry no edge tag, hence the `()` given to `cofactors_node`.
type Mgr<'id> = <Dd as Function>::Manager<'id>;
type DdEdge<'id> = <Mgr<'id> as Manager>::Edge;

fn node_id(e: DdRef<'_, DdEdge<'_>>) -> u32 {
    e.node_id() as u32
}

/// Why a composition under the lock stopped.
enum Stop {
    Full,
    /// The progression of this obligation is not known yet: computed outside the lock (it may
    /// add variables), then the composition resumes from its memo.
    Need(usize),
}

/// Node tables: a small one first, then a large one when it fills, then 4× larger. oxidd
/// allocates a table of 2 MiB or more (2^17 nodes of 16 bytes) on transparent huge pages, whose
/// first touch zeroes 2 MiB: a manager with such a table measured 0.2–0.3 ms slower to make and
/// use (median of 41) than one just under the threshold, most of a small translation. A run
/// that fills the small table moves its states to the large one ([`move_to_larger`]). The
/// large table is only reserved (4 GiB of address space; pages are touched as nodes are made):
/// a second move, of 2^26 nodes, cost nth_last n = 24 about 50 s (135 s against 86 s).
const SMALL_NODES: usize = 1 << 16;
const LARGE_NODES: usize = 1 << 28;
const GROWTH: usize = 4;
const MAX_NODES: usize = 1 << 31;

/// The level of the top variable of `f` (`u32::MAX` for a constant).
fn top_level(f: &Dd) -> u32 {
    f.with_manager_shared(|m, e| level(m, e))
}

/// The level of the node of `e` under the manager's lock (`u32::MAX` for a constant).
fn level<'id>(m: &Mgr<'id>, e: DdRef<'_, DdEdge<'id>>) -> u32 {
    match m.get_node(e) {
        DdNode::Inner(node) => node.level(),
        DdNode::Terminal(_) => u32::MAX,
    }
}

/// The top variable of `f` and its cofactors (then, else), or `None` for a constant.
fn split(f: &Dd) -> Option<(usize, Dd, Dd)> {
    f.with_manager_shared(|m, e| {
        let level = match m.get_node(e) {
            DdNode::Inner(node) => node.level(),
            DdNode::Terminal(_) => return None,
        };
        let (hi, lo) = Dd::cofactors_edge(m, e)?;
        Some((
            level as usize,
            Dd::from_edge_ref(m, hi),
            Dd::from_edge_ref(m, lo),
        ))
    })
}

/// The progression machinery for one formula.
struct Progress<'a> {
    /// The caller's arena: progression interns the formulas it derives.
    arena: &'a mut Arena,
    ws: &'a mut Workspace,
    tt: Dd,
    ff: Dd,
    fluent_var: &'a FxHashMap<Atom, usize>,
    /// This run's first variable, the `first` flag; memory and obligations follow it.
    first_var: usize,
    /// Past subformulas whose previous value is remembered; memory variable
    /// `first_var + 1 + i`.
    memory: &'a [Formula],
    memory_index: FxHashMap<Formula, usize>,
    /// Whether a `first` flag (variable `k`) and memory are used at all.
    has_past: bool,
    obligations: Vec<(Formula, Kind)>,
    obligation_index: FxHashMap<(Formula, Kind), usize>,
    /// Which obligations imply which (see [`Progress::close`]).
    implications: Implications,
    /// Whether the obligations found before the first transition have their variables (see
    /// [`Progress::seal`]); later ones get theirs as they are found.
    sealed: bool,
    /// The closed literal of each obligation, once sealed, and the obligation of each closed
    /// literal's node (one of them, where several share it), whose composition is its
    /// progression (see [`compose`]).
    closed: Vec<Dd>,
    closed_of: NodeIndex,
    /// Whether a formula has past operators (asked of plain obligations' formulas).
    past: FxHashMap<Formula, bool>,
    /// What each formula's progression mentions of the obligations ([`Progress::mentions`]),
    /// and functions with every obligation set to false and to true ([`Progress::restrict`]);
    /// both cleared with the progressions.
    mention_memo: FxHashMap<Formula, Mentions>,
    restricted: [NodeMap<Dd>; 2],
    /// Set when implications were found after sealing: progressions computed before hold
    /// literals closed under fewer implications, so the transition is computed again (see
    /// `transition`).
    implications_changed: bool,
    cache: FxHashMap<Formula, Dd>,
    /// The progression of each obligation, for compositions (a copy of `cache`'s entries
    /// indexed by obligation, readable under the manager's lock).
    replacement: Vec<Option<Dd>>,
    /// The node id of `tt`, and a buffer for the path that `accepting` walks.
    tt_id: u32,
    path: Vec<u32>,
    visiting: Vec<(Regex, Formula)>,
    end_visiting: Vec<(Regex, Formula)>,
    /// Values of `first` and the memory for the state being expanded.
    first: bool,
    mem: Vec<bool>,
}

impl<'a> Progress<'a> {
    /// Progression for one run in `ws`, whose manager is made if there is none, with the run's
    /// `first` flag and memory variables added; and the manager's node count before the run.
    fn new(
        arena: &'a mut Arena,
        ws: &'a mut Workspace,
        fluent_var: &'a FxHashMap<Atom, usize>,
        memory: &'a [Formula],
        has_past: bool,
    ) -> Res<(Progress<'a>, usize)> {
        let (tt, ff, tt_id, nodes_before) = ws.constants()?;
        let first_var = ws.var.len();
        ws.add_vars(1 + memory.len())?;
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
            closed_of: NodeIndex::default(),
            past: FxHashMap::default(),
            mention_memo: FxHashMap::default(),
            restricted: Default::default(),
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

    fn memory_base(&self) -> usize {
        self.first_var + 1
    }
    fn obligation_base(&self) -> usize {
        self.first_var + 1 + self.memory.len()
    }

    fn constant(&self, b: bool) -> Dd {
        if b { self.tt.clone() } else { self.ff.clone() }
    }

    /// The closed literal of obligation `(f, kind)`, found now if new (see
    /// [`Progress::register`]).
    fn obligation(&mut self, f: Formula, kind: Kind) -> Res<Dd> {
        let i = self.register(f, kind)?;
        debug_assert!(
            self.sealed,
            "literals are asked for once the variables are laid out"
        );
        Ok(self.closed[i].clone())
    }

    /// The number of obligation `(f, kind)`, added if new: checked for implications against
    /// the others, and, once sealed, given a variable at the bottom of the order (and, if it
    /// brought implications, the closed literals are made again and `implications_changed`
    /// set).
    fn register(&mut self, f: Formula, kind: Kind) -> Res<usize> {
        if let Some(&i) = self.obligation_index.get(&(f, kind)) {
            return Ok(i);
        }
        let i = self.obligations.len();
        self.obligations.push((f, kind));
        self.obligation_index.insert((f, kind), i);
        let down = reach(self.arena, f, Side::Down);
        let up = reach(self.arena, f, Side::Up);
        let mut implications = std::mem::take(&mut self.implications);
        let changed = implications.add(i, down, up, |a, b| self.obligation_implies(a, b));
        self.implications = implications;
        if self.sealed {
            debug_assert_eq!(self.ws.var.len(), self.obligation_base() + i);
            self.ws.add_vars(1)?;
            let v = self.ws.var[self.obligation_base() + i].clone();
            self.closed_of
                .insert(v.with_manager_shared(|_, e| node_id(e)), i as u32);
            self.closed.push(v);
            if changed {
                self.close()?;
                self.implications_changed = true;
            }
        }
        Ok(i)
    }

    /// Lay out the variables of the obligations found so far (all that progression can make,
    /// see [`Progress::discover`]) in the order of [`Implications::level_order`], renumbering
    /// the obligations by level, and make their closed literals.
    fn seal(&mut self) -> Res<()> {
        let order = self.implications.level_order();
        let mut new_of = vec![0; order.len()];
        for (level, &old) in order.iter().enumerate() {
            new_of[old] = level;
        }
        self.implications.renumber(&new_of);
        self.obligations = order.iter().map(|&old| self.obligations[old]).collect();
        for i in self.obligation_index.values_mut() {
            *i = new_of[*i];
        }
        debug_assert_eq!(self.ws.var.len(), self.obligation_base());
        self.ws.add_vars(self.obligations.len())?;
        self.sealed = true;
        self.close()
    }

    /// Make the closed literal of every obligation: its variable or'ed with the obligations
    /// known, transitively, to imply it. Since implication is closed transitively, a function
    /// built from such literals is unchanged when each of its variables is replaced by its
    /// closed literal, so two states that agree on every assignment consistent with the
    /// implications (the only ones that occur) are the same BDD and so one state — nested
    /// untils would otherwise give 2^n propositionally distinct states. It also keeps
    /// transition BDDs small. Each group of obligations that imply one another gets the
    /// disjunction of its variables and of the closed literals of the groups implying it
    /// (made before it: [`Implications::groups`]), one disjunction per implication found.
    fn close(&mut self) -> Res<()> {
        let ob = self.obligation_base();
        let (groups, group_of) = self.implications.groups();
        let mut literal: Vec<Dd> = Vec::with_capacity(groups.len());
        for (g, members) in groups.iter().enumerate() {
            let mut lit = self.ff.clone();
            for &m in members.iter().rev() {
                lit = self.ws.var[ob + m].or(&lit)?;
            }
            for &m in members {
                for &a in &self.implications.implied_by[m] {
                    if group_of[a] != g {
                        lit = lit.or(&literal[group_of[a]])?;
                    }
                }
            }
            literal.push(lit);
        }
        self.closed = group_of.iter().map(|&g| literal[g].clone()).collect();
        self.closed_of.clear();
        for (i, lit) in self.closed.iter().enumerate() {
            self.closed_of
                .insert(lit.with_manager_shared(|_, e| node_id(e)), i as u32);
        }
        Ok(())
    }

    /// Does obligation `a` imply obligation `b` (checked syntactically, soundly)?
    fn obligation_implies(&mut self, a: usize, b: usize) -> bool {
        let ((fa, ka), (fb, kb)) = (self.obligations[a], self.obligations[b]);
        let letters = |p: &Self| implies_at_letters(p.arena, fa, fb, IMPLICATION_DEPTH);
        match (ka, kb) {
            (Kind::Strong, _) | (Kind::Weak, Kind::Weak) | (Kind::Plain, Kind::Weak) => {
                letters(self)
            }
            (Kind::Plain, Kind::Plain) => {
                letters(self)
                    && !self.has_past(fa)
                    && !self.has_past(fb)
                    && (!self.at_end(fa) || self.at_end(fb))
            }
            _ => false,
        }
    }

    fn has_past(&mut self, f: Formula) -> bool {
        let arena = &*self.arena;
        *self.past.entry(f).or_insert_with(|| arena.has_past(f))
    }

    fn remembered(&self, f: Formula) -> bool {
        self.memory_index.get(&f).is_some_and(|&i| self.mem[i])
    }

    /// `δ(f)`: the value of `f` at the current position (which has a letter), as a BDD over the
    /// fluents and the obligations for the next position.
    fn delta(&mut self, f: Formula) -> Res<Dd> {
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
    fn unfold(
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
    fn implies_known(&self, a: usize, b: usize) -> bool {
        a == b || self.implications.implied_by[b].contains(&a)
    }

    /// What `δ(f)` can mention of the obligations (see [`Mentions`]), memoized.
    fn mentions(&mut self, f: Formula) -> Mentions {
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
    fn join(&self, x: Mentions, y: Mentions) -> Mentions {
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
    fn restrict(&mut self, f: &Dd, value: bool) -> Res<Dd> {
        let ob = self.obligation_base() as u32;
        let memo = &mut self.restricted[usize::from(value)];
        f.with_manager_shared(|m, e| {
            restrict_in(m, e, ob, value, memo)?;
            Ok(memo[node_id(e)].clone())
        })
    }

    /// `δ` of a conjunction (`or` false) or disjunction (`or` true) of `cs`. The operands are
    /// combined deepest top variable first, so that each one joins a result lying below it:
    /// for the conjunction of k fluents in their order that is one node per operand, where
    /// the input order would rebuild the whole result each time (k²/2 nodes; measured on the
    /// Breakout families, whose bricks are conjunctions of hundreds of fluents).
    fn fold(&mut self, cs: &[Formula], or: bool) -> Res<Dd> {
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
    fn discover(&mut self, f: Formula) -> Res<()> {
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

    fn discover_diamond(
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
    fn diamond(&mut self, r: Regex, phi: Formula) -> Res<Dd> {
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

    /// With past: read `first` and the memory off a state (they are fixed along its top chain)
    /// and return the rest: the function over obligations.
    fn load_state(&mut self, s: Dd) -> Dd {
        self.first = true;
        self.mem.iter_mut().for_each(|m| *m = false);
        let ob = self.obligation_base();
        let mut p = s;
        while let Some((var, hi, lo)) = split(&p) {
            if var >= ob {
                break;
            }
            let value = lo == self.ff;
            if var == self.first_var {
                self.first = value;
            } else {
                let base = self.memory_base();
                self.mem[var - base] = value;
            }
            p = if value { hi } else { lo };
        }
        p
    }

    /// Acceptance of a loaded state: its function with every obligation at its end-of-trace
    /// value, one path through its BDD. `memo` keeps the answer per node under the same rule as
    /// the compositions (across states when there is no past), so a new state usually costs one
    /// step down to a node answered before.
    fn accepting(&mut self, obligations: &Dd, memo: &mut NodeMap<bool>) -> bool {
        obligations.with_manager_shared(|m, e| self.accepting_in(m, e, memo))
    }

    /// [`Progress::accepting`] under the manager's lock.
    fn accepting_in<'id>(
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

    /// With past: the transition BDD `T` of a loaded state, obligations composed with their
    /// progressions and conjoined with the memory update. Progressions read the memory, which
    /// differs from state to state, so nothing composed for another state is reused (without
    /// past, [`Progress::cut_transition_in`] keeps compositions across states instead).
    fn transition(&mut self, obligations: &Dd, memos: &mut Memos) -> Res<Dd> {
        self.forget_progressions();
        memos.forget_compositions();
        loop {
            self.refresh_if_implied(memos);
            let (ob, tt) = (self.obligation_base(), self.tt_id);
            let known = (&self.replacement[..], &self.closed_of);
            let memo = &mut memos.composed;
            let composed = obligations.with_manager_shared(|m, e| {
                compose(m, e, memo, known, (ob, tt))?;
                Ok(memo[node_id(e)].clone())
            });
            let mut t = match composed {
                Ok(t) => t,
                Err(Stop::Full) => return Err(Fail::Full),
                Err(Stop::Need(i)) => {
                    self.progress_obligation(i)?;
                    continue;
                }
            };
            if t != self.ff {
                t = t.and(&self.ws.var[self.first_var].not()?)?;
                for i in 0..self.memory.len() {
                    let now = self.delta(self.memory[i])?;
                    t = t.and(&self.ws.var[self.memory_base() + i].equiv(&now)?)?;
                }
            }
            if !self.implications_changed {
                return Ok(t);
            }
        }
    }

    /// Without past: the diagram of a state's transition, into `out`, under the manager's lock;
    /// `Ok(Err(i))` when the progression of obligation `i` is missing (the caller computes it
    /// outside the lock and calls again). The obligations below the root are composed by
    /// [`compose`], memoized for the whole run (progressions are the same in every state;
    /// `memos.cuts` is keyed by nodes that memo keeps alive, so they are cleared with it); the
    /// root's own composition `ite(δ(ψ), H, L)` is cut as it is made ([`cut_ite`]), so that its
    /// nodes above the fluents — one or more per state, garbage as soon as the state is
    /// expanded — are never made.
    fn cut_transition_in<'id>(
        &self,
        m: &Mgr<'id>,
        e: DdRef<'_, DdEdge<'id>>,
        memos: &mut Memos,
        out: &mut Diagram,
        states: &mut States,
    ) -> Res<Result<Ref, usize>> {
        let (k, ob, tt) = (self.ws.fluents, self.obligation_base(), self.tt_id);
        let replacement = &self.replacement;
        let known = (&replacement[..], &self.closed_of);
        let composed =
            |memos: &mut Memos, e| match compose(m, e, &mut memos.composed, known, (ob, tt)) {
                Ok(()) => Ok(Ok(())),
                Err(Stop::Need(i)) => Ok(Err(i)),
                Err(Stop::Full) => Err(Fail::Full),
            };
        let fresh = |id| !memos.composed.contains(id) && self.closed_of.get(id).is_none();
        let node = match m.get_node(e) {
            DdNode::Inner(node) if fresh(node_id(e)) => node,
            _ => {
                // A constant, a closed literal (composed to its progression), or the function
                // of a node composed for an earlier state.
                if let Err(i) = composed(memos, e)? {
                    return Ok(Err(i));
                }
                let t = memos.composed[node_id(e)].as_edge(m);
                return cut(m, t, k, out, &mut memos.cuts.top, states).map(Ok);
            }
        };
        let i = node.level() as usize - ob;
        let Some(r) = replacement.get(i).and_then(Option::as_ref) else {
            return Ok(Err(i));
        };
        let (hi, lo) = Dd::cofactors_node((), node);
        for child in [hi, lo] {
            if let Err(i) = composed(memos, child)? {
                return Ok(Err(i));
            }
        }
        // Borrowed from the memo, not cloned (a clone costs two atomic counts).
        let composed = &memos.composed;
        let args = [r, &composed[node_id(hi)], &composed[node_id(lo)]].map(|d| d.as_edge(m));
        cut_ite(m, args, k, tt, out, &mut memos.cuts, states).map(Ok)
    }

    /// Compute the progression of obligation `i`, which a composition found missing (outside
    /// the manager's lock: it may add variables).
    fn progress_obligation(&mut self, i: usize) -> Res<()> {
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
    fn refresh_if_implied(&mut self, memos: &mut Memos) {
        if self.implications_changed {
            self.implications_changed = false;
            self.forget_progressions();
            memos.forget_compositions();
        }
    }

    /// Drop every progression computed (they are recomputed when next needed).
    fn forget_progressions(&mut self) {
        self.cache.clear();
        self.replacement.clear();
        self.mention_memo.clear();
        self.restricted.iter_mut().for_each(NodeMap::clear);
    }
}

/// Replace every obligation variable of `e` (variable `ob + i` is obligation `i`) by its
/// progression `replacement[i]`, all at once (composition): one if-then-else per node not
/// already in `memo`, children first; `memo` then holds the result of `e`.
///
/// The closed literal of an obligation `b` (`closed_of` names its node) composes to `δ(b)`
/// itself, with no if-then-else: it is `b` or'ed with the obligations `a` known to imply it,
/// whose progressions lie below `δ(b)`. For every rule of [`implies_at_letters`] that proves
/// `a ⇒ b`, `δ(a) ≤ δ(b)` follows from the same rule for the operands (`δ` is monotone in
/// them) and, where it reaches an obligation (`X[!] x ⇒ X[!] y`, `a U b ⇒ c U d`, …), from
/// the closed literals, which order the obligations' variables as their implications do.
/// A state in a chain of n implications (nested untils, releases) is such a literal, and
/// composing it or'ed n progressions of n nodes each.
fn compose<'id>(
    m: &Mgr<'id>,
    e: DdRef<'_, DdEdge<'id>>,
    memo: &mut NodeMap<Dd>,
    (replacement, closed_of): (&[Option<Dd>], &NodeIndex),
    (ob, tt): (usize, u32),
) -> Result<(), Stop> {
    let id = node_id(e);
    if memo.contains(id) {
        return Ok(());
    }
    if let Some(j) = closed_of.get(id) {
        let Some(r) = replacement.get(j as usize).and_then(Option::as_ref) else {
            return Err(Stop::Need(j as usize));
        };
        memo.insert(id, r.clone());
        return Ok(());
    }
    let DdNode::Inner(node) = m.get_node(e) else {
        memo.insert(id, Dd::from_edge_ref(m, e));
        return Ok(());
    };
    let i = node.level() as usize - ob;
    let Some(r) = replacement.get(i).and_then(Option::as_ref) else {
        return Err(Stop::Need(i));
    };
    let (hi, lo) = Dd::cofactors_node((), node);
    compose(m, hi, memo, (replacement, closed_of), (ob, tt))?;
    compose(m, lo, memo, (replacement, closed_of), (ob, tt))?;
    let (h, l) = (&memo[node_id(hi)], &memo[node_id(lo)]);
    let edge = ite_above(m, [r, h, l].map(|d| d.as_edge(m)), tt, ITE_ABOVE_DEPTH)
        .map_err(|_| Stop::Full)?;
    memo.insert(id, Dd::from_edge(m, edge));
    Ok(())
}

/// How deep [`ite_above`] follows `f` before it leaves the rest to oxidd's `ite`.
const ITE_ABOVE_DEPTH: u32 = 4;

/// `ite(f, g, h)`, made node by node while the top variable `x` of `f` lies above those of `g`
/// and `h` (then it is `x ? ite(f₁, g, h) : ite(f₀, g, h)`: only `f` is followed, to
/// `depth`), and by oxidd's `ite` below (`tt` is the id of the constant true). What
/// progression meets most is of that kind — an obligation replaced by another one, the root of
/// a successor above the composed rest — and then costs one lookup in the unique table per
/// node, without the apply cache, whose entry locks and reference counts were a third of
/// oxidd's own time on nth_last (perf).
fn ite_above<'id>(
    m: &Mgr<'id>,
    [f, g, h]: [DdRef<'_, DdEdge<'id>>; 3],
    tt: u32,
    depth: u32,
) -> oxidd::util::AllocResult<Own<DdEdge<'id>>> {
    let node = match m.get_node(f) {
        DdNode::Inner(node) => node,
        DdNode::Terminal(_) => return Ok(m.clone_edge(if node_id(f) == tt { g } else { h })),
    };
    let x = node.level();
    if depth == 0 || g == h || x >= level(m, g) || x >= level(m, h) {
        return Dd::ite_edge(m, f, g, h);
    }
    let (f1, f0) = Dd::cofactors_node((), node);
    let hi = ite_above(m, [f1, g, h], tt, depth - 1)?;
    let lo = match ite_above(m, [f0, g, h], tt, depth - 1) {
        Ok(lo) => lo,
        Err(e) => {
            m.drop_edge(hi);
            return Err(e);
        }
    };
    if hi == lo {
        m.drop_edge(lo);
        return Ok(hi);
    }
    m.level(x)
        .get_or_insert(<Mgr<'id> as Manager>::InnerNode::new(x, [hi, lo]))
}

/// What the progression of a formula can mention of the obligations: whether any, and an
/// obligation that all of them imply (`weakest`) and one that implies all of them
/// (`strongest`), where one is known (through implications found directly, see
/// [`Progress::implies_known`]).
#[derive(Clone, Copy, Debug)]
struct Mentions {
    any: bool,
    weakest: Option<usize>,
    strongest: Option<usize>,
}

impl Mentions {
    const NONE: Mentions = Mentions {
        any: false,
        weakest: None,
        strongest: None,
    };
    const UNKNOWN: Mentions = Mentions {
        any: true,
        weakest: None,
        strongest: None,
    };
    fn one(i: usize) -> Mentions {
        Mentions {
            any: true,
            weakest: Some(i),
            strongest: Some(i),
        }
    }
}

/// `e` with every variable at level `ob` or below set to `value`, into `memo` (children first,
/// with an explicit stack: the depth is the number of fluents).
fn restrict_in<'id>(
    m: &Mgr<'id>,
    root: DdRef<'_, DdEdge<'id>>,
    ob: u32,
    value: bool,
    memo: &mut NodeMap<Dd>,
) -> oxidd::util::AllocResult<()> {
    let mut stack = vec![(root, false)];
    while let Some((e, ready)) = stack.pop() {
        let id = node_id(e);
        if memo.contains(id) {
            continue;
        }
        let DdNode::Inner(node) = m.get_node(e) else {
            memo.insert(id, Dd::from_edge_ref(m, e));
            continue;
        };
        let (hi, lo) = Dd::cofactors_node((), node);
        let level = node.level();
        let children: &[_] = if level >= ob {
            if value { &[hi] } else { &[lo] }
        } else {
            &[hi, lo]
        };
        if !ready {
            stack.push((e, true));
            stack.extend(children.iter().map(|&c| (c, false)));
            continue;
        }
        let result = if level >= ob {
            memo[node_id(children[0])].clone()
        } else {
            let (h, l) = (&memo[node_id(hi)], &memo[node_id(lo)]);
            if h == l {
                h.clone()
            } else {
                let node = <Mgr<'id> as Manager>::InnerNode::new(
                    level,
                    [m.clone_edge(h.as_edge(m)), m.clone_edge(l.as_edge(m))],
                );
                Dd::from_edge(m, m.level(level).get_or_insert(node)?)
            }
        };
        memo.insert(id, result);
    }
    Ok(())
}

/// How many steps down the two formulas [`implies_at_letters`] takes before it gives up.
const IMPLICATION_DEPTH: u32 = 8;

/// The implications known between obligations, and an index that finds the pairs worth
/// checking without trying every pair.
///
/// A proof of `a ⇒ b` by [`implies_at_letters`] follows, in every rule, one premise down to a
/// leaf (`a' = b'`, `b'` true or `a'` false): the successful operand of a conjunction or
/// disjunction, and the second operand of a pair of untils. Along that path `a'` moves only by
/// [`Side::Down`] steps and `b'` only by [`Side::Up`] steps, each at most
/// [`IMPLICATION_DEPTH`] times. So `a ⇒ b` can be proved only if the nodes that `a` reaches
/// down meet those that `b` reaches up (or one of them reaches its side's constant), and a new
/// obligation is checked only against the obligations whose reach meets its own: in a chain of
/// n untils about 17 each, where checking all pairs costs n²/2 proofs (a second at n = 1000).
#[derive(Default)]
struct Implications {
    /// For each obligation, those found to imply it (directly: not closed transitively).
    implied_by: Vec<Vec<usize>>,
    /// For each node, the obligations that reach it down, and those that reach it up.
    down: FxHashMap<Formula, Vec<usize>>,
    up: FxHashMap<Formula, Vec<usize>>,
    /// Obligations that reach false down (they may imply any obligation), or true up.
    down_wild: Vec<usize>,
    up_wild: Vec<usize>,
    /// Per obligation, the last search (two per new obligation) that collected it as a
    /// candidate, so that each is collected once without clearing the marks.
    mark: Vec<usize>,
}

/// The state of Tarjan's algorithm ([`Implications::groups`]); `calls` is its explicit call
/// stack, of vertices with the next edge to follow.
struct Tarjan {
    index: Vec<usize>,
    low: Vec<usize>,
    on_stack: Vec<bool>,
    stack: Vec<usize>,
    calls: Vec<(usize, usize)>,
    counter: usize,
}

impl Tarjan {
    fn visit(&mut self, v: usize) {
        (self.index[v], self.low[v]) = (self.counter, self.counter);
        self.counter += 1;
        self.stack.push(v);
        self.on_stack[v] = true;
        self.calls.push((v, 0));
    }
}

/// The two directions of [`Implications`]' reach.
#[derive(Clone, Copy)]
enum Side {
    /// From the implying formula: into a conjunct, under `G`, `F`, `X[!]` and `WX`, to the
    /// second operand of `U`, `R` and `M`.
    Down,
    /// From the implied formula: into a disjunct, under `F`, `G`, `X[!]` and `WX`, to the
    /// second operand of `U` and `W`.
    Up,
}

/// The nodes `f` reaches on `side` within [`IMPLICATION_DEPTH`] steps, and whether one of them
/// is the constant a proof can end on there (false down, true up).
fn reach(arena: &Arena, f: Formula, side: Side) -> (Vec<Formula>, bool) {
    let mut seen = rustc_hash::FxHashSet::default();
    seen.insert(f);
    let mut all = vec![f];
    let mut layer = 0..1;
    for _ in 0..IMPLICATION_DEPTH {
        for i in layer.clone() {
            let g = all[i];
            let mut step = |h: Formula| {
                if seen.insert(h) {
                    all.push(h);
                }
            };
            match (side, arena.node(g)) {
                (Side::Down, Node::And(cs)) | (Side::Up, Node::Or(cs)) => {
                    cs.iter().for_each(|&c| step(c))
                }
                (_, Node::Always(x) | Node::Eventually(x) | Node::Next(x) | Node::WeakNext(x))
                | (_, Node::Until(_, x))
                | (Side::Down, Node::Release(_, x) | Node::StrongRelease(_, x))
                | (Side::Up, Node::WeakUntil(_, x)) => step(*x),
                _ => {}
            }
        }
        layer = layer.end..all.len();
    }
    let constant = all.iter().any(|&g| match side {
        Side::Down => matches!(arena.node(g), Node::Ff | Node::False),
        Side::Up => matches!(arena.node(g), Node::Tt | Node::True),
    });
    (all, constant)
}

impl Implications {
    /// Check obligation `i` (the newest) against the others whose reach meets its own, with
    /// `implies(a, b)` deciding whether obligation `a` implies obligation `b`; record what
    /// holds, index `i`, and say whether an implication was found.
    fn add(
        &mut self,
        i: usize,
        (down, down_wild): (Vec<Formula>, bool),
        (up, up_wild): (Vec<Formula>, bool),
        mut implies: impl FnMut(usize, usize) -> bool,
    ) -> bool {
        debug_assert_eq!(self.implied_by.len(), i);
        self.implied_by.push(Vec::new());
        self.mark.push(usize::MAX);
        let mut changed = false;
        // `i ⇒ j`: i's reach down meets j's reach up; then `j ⇒ i` the other way round.
        for (search, mine, wild, theirs, their_wild, i_implies) in [
            (2 * i, &down, down_wild, &self.up, &self.up_wild, true),
            (2 * i + 1, &up, up_wild, &self.down, &self.down_wild, false),
        ] {
            let mut candidates: Vec<usize> = Vec::new();
            let mut take = |j: usize, mark: &mut Vec<usize>| {
                if mark[j] != search {
                    mark[j] = search;
                    candidates.push(j);
                }
            };
            if wild {
                (0..i).for_each(|j| take(j, &mut self.mark));
            } else {
                for x in mine {
                    for &j in theirs.get(x).into_iter().flatten() {
                        take(j, &mut self.mark);
                    }
                }
                their_wild.iter().for_each(|&j| take(j, &mut self.mark));
            }
            for j in candidates {
                let (a, b) = if i_implies { (i, j) } else { (j, i) };
                if implies(a, b) {
                    self.implied_by[b].push(a);
                    changed = true;
                }
            }
        }
        for x in down {
            self.down.entry(x).or_default().push(i);
        }
        for x in up {
            self.up.entry(x).or_default().push(i);
        }
        if down_wild {
            self.down_wild.push(i);
        }
        if up_wild {
            self.up_wild.push(i);
        }
        changed
    }

    /// The obligations in groups that imply one another (the strongly connected components of
    /// "implied by"), each group after every group with a member implying one of its own
    /// (Tarjan's algorithm, with an explicit stack); and the group of each obligation.
    fn groups(&self) -> (Vec<Vec<usize>>, Vec<usize>) {
        let n = self.implied_by.len();
        let mut t = Tarjan {
            index: vec![usize::MAX; n],
            low: vec![0; n],
            on_stack: vec![false; n],
            stack: Vec::new(),
            calls: Vec::new(),
            counter: 0,
        };
        let mut groups = Vec::new();
        let mut group_of = vec![0; n];
        for root in 0..n {
            if t.index[root] != usize::MAX {
                continue;
            }
            t.visit(root);
            while let Some(&mut (v, ref mut edge)) = t.calls.last_mut() {
                if let Some(&w) = self.implied_by[v].get(*edge) {
                    *edge += 1;
                    if t.index[w] == usize::MAX {
                        t.visit(w);
                    } else if t.on_stack[w] {
                        t.low[v] = t.low[v].min(t.index[w]);
                    }
                    continue;
                }
                t.calls.pop();
                if let Some(&(u, _)) = t.calls.last() {
                    t.low[u] = t.low[u].min(t.low[v]);
                }
                if t.low[v] == t.index[v] {
                    let mut group = Vec::new();
                    while let Some(w) = t.stack.pop() {
                        t.on_stack[w] = false;
                        group_of[w] = groups.len();
                        group.push(w);
                        if w == v {
                            break;
                        }
                    }
                    group.sort_unstable();
                    groups.push(group);
                }
            }
        }
        (groups, group_of)
    }

    /// An order of the obligations' variables with every obligation above those that imply
    /// it (the weaker above the stronger), otherwise in the order they were found: the closed
    /// literal of an obligation (see [`Progress::close`]) is then its variable over the
    /// closed literals of those that imply it, so in a chain of implications (nested untils
    /// or releases) each closed literal is one node on top of the next one's, and the
    /// composition of a state is one if-then-else on top of that of another state. In the
    /// order found, the chain of releases `p1 R (p2 R … (pn R q))` has its strongest obligation
    /// on top: every closed literal is a chain of its own and costs its state n compositions
    /// (n = 200: 106 s). `order[level] = obligation`.
    fn level_order(&self) -> Vec<usize> {
        let (groups, group_of) = self.groups();
        // Group g must come after the groups of the obligations its members imply.
        let mut later: Vec<Vec<usize>> = vec![Vec::new(); groups.len()];
        let mut waiting = vec![0usize; groups.len()];
        for (b, by) in self.implied_by.iter().enumerate() {
            for &a in by {
                let (gb, ga) = (group_of[b], group_of[a]);
                if ga != gb {
                    later[gb].push(ga);
                    waiting[ga] += 1;
                }
            }
        }
        let mut ready: std::collections::BinaryHeap<std::cmp::Reverse<(usize, usize)>> = groups
            .iter()
            .enumerate()
            .filter(|&(g, _)| waiting[g] == 0)
            .map(|(g, members)| std::cmp::Reverse((members[0], g)))
            .collect();
        let mut order = Vec::with_capacity(self.implied_by.len());
        while let Some(std::cmp::Reverse((_, g))) = ready.pop() {
            order.extend_from_slice(&groups[g]);
            for &h in &later[g] {
                waiting[h] -= 1;
                if waiting[h] == 0 {
                    ready.push(std::cmp::Reverse((groups[h][0], h)));
                }
            }
        }
        order
    }

    /// Renumber the obligations: obligation `old` becomes `new_of[old]`.
    fn renumber(&mut self, new_of: &[usize]) {
        let mut implied_by = vec![Vec::new(); new_of.len()];
        for (old, by) in std::mem::take(&mut self.implied_by).into_iter().enumerate() {
            implied_by[new_of[old]] = by.into_iter().map(|a| new_of[a]).collect();
        }
        self.implied_by = implied_by;
        let lists = self.down.values_mut().chain(self.up.values_mut());
        for list in lists.chain([&mut self.down_wild, &mut self.up_wild]) {
            list.iter_mut().for_each(|i| *i = new_of[*i]);
        }
        self.mark.iter_mut().for_each(|m| *m = usize::MAX);
    }
}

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

/// The states found so far, by their function; state 0 (the initial state) is kept apart from
/// the index, which is keyed by the node of each function (kept alive by `function`).
struct States {
    function: Vec<Dd>,
    index: NodeIndex,
    /// Whether `index` holds the initial state's function, so that a later state with that
    /// function is the initial state itself: when the initial state's acceptance is that of its
    /// function (it differs only when the empty trace is excluded and the function accepts at
    /// the end). Kept apart otherwise, such a later state was a second copy of the initial
    /// state, and the constructed DFA one state short of minimal (nth_last: 2^(n+1) + 1 states,
    /// and minimization rebuilt its whole diagram through a unique table to merge the two).
    initial_indexed: bool,
    max: usize,
}

impl States {
    /// The leaf of the state whose function is `e`, added if new.
    fn leaf<'id>(&mut self, m: &Mgr<'id>, e: DdRef<'_, DdEdge<'id>>) -> Res<Ref> {
        if let Some(id) = self.index.get(node_id(e)) {
            return Ok(Ref::leaf(id));
        }
        if self.function.len() >= self.max {
            return Err(Fail::Error(TranslateError::TooManyStates(self.max)));
        }
        let id = self.function.len() as u32;
        self.function.push(Dd::from_edge_ref(m, e));
        self.index.insert(node_id(e), id);
        Ok(Ref::leaf(id))
    }

    /// [`States::leaf`] for a function just made, owned: kept as the new state's function, or
    /// given back to the manager (a borrowed edge would be counted again for a new state, and
    /// the owned one released besides).
    fn leaf_owned<'id>(&mut self, m: &Mgr<'id>, e: Own<DdEdge<'id>>) -> Res<Ref> {
        let known = self.index.get(node_id(e.borrowed()));
        if known.is_some() || self.function.len() >= self.max {
            m.drop_edge(e);
            return match known {
                Some(id) => Ok(Ref::leaf(id)),
                None => Err(Fail::Error(TranslateError::TooManyStates(self.max))),
            };
        }
        let id = self.function.len() as u32;
        self.index.insert(node_id(e.borrowed()), id);
        self.function.push(Dd::from_edge(m, e));
        Ok(Ref::leaf(id))
    }
}

/// The diagram of `e` above the fluent variables (`var < k`), into `out`; each distinct
/// sub-function below them is a successor, a leaf of `states`. `top` memoizes the nodes of this
/// transition.
fn cut<'id>(
    m: &Mgr<'id>,
    e: DdRef<'_, DdEdge<'id>>,
    k: usize,
    out: &mut Diagram,
    top: &mut NodeMap<Ref>,
    states: &mut States,
) -> Res<Ref> {
    match m.get_node(e) {
        DdNode::Inner(node) if (node.level() as usize) < k => {
            if let Some(&r) = top.get(node_id(e)) {
                return Ok(r);
            }
            let (hi, lo) = Dd::cofactors_node((), node);
            let h = cut(m, hi, k, out, top, states)?;
            let l = cut(m, lo, k, out, top, states)?;
            let r = out.mk(node.level() as u16, l, h);
            top.insert(node_id(e), r);
            Ok(r)
        }
        _ => states.leaf(m, e),
    }
}

/// The diagram of `ite(f, g, h)` above the fluent variables, as [`cut`] gives it, without
/// making that function's nodes above the fluents (which are only ever cut: a state's
/// transition is its last composition, `ite(δ(ψ), H, L)` for the obligation ψ at its root).
/// Below the fluents each distinct `ite` of the cofactors is a successor, made and added to
/// `states`. `cuts.triples` keys the triples met, by node ids that the compositions keep
/// alive, the root's included: states that differ only in obligations that die at the next
/// letter share their transition (in nth_last, half of the states: with or without `last`
/// pending), and without the root in the memo nth_last n = 20 measured 2.5 → 3.2 s.
#[allow(clippy::too_many_arguments)]
fn cut_ite<'a, 'id>(
    m: &'a Mgr<'id>,
    [f, g, h]: [DdRef<'a, DdEdge<'id>>; 3],
    k: usize,
    tt: u32,
    out: &mut Diagram,
    cuts: &mut Cuts,
    states: &mut States,
) -> Res<Ref> {
    let id = node_id(f);
    if id == tt || g == h {
        return cut(m, g, k, out, &mut cuts.top, states);
    }
    if level(m, f) == u32::MAX {
        // `f` is false.
        return cut(m, h, k, out, &mut cuts.top, states);
    }
    let v = level(m, f).min(level(m, g)).min(level(m, h));
    if v as usize >= k {
        return states.leaf_owned(m, ite_above(m, [f, g, h], tt, ITE_ABOVE_DEPTH)?);
    }
    let key = (id, node_id(g), node_id(h));
    if let Some(&r) = cuts.triples.get(key) {
        return Ok(r);
    }
    let split = |e: DdRef<'a, DdEdge<'id>>| -> (DdRef<'a, DdEdge<'id>>, DdRef<'a, DdEdge<'id>>) {
        match m.get_node(e) {
            DdNode::Inner(node) if node.level() == v => {
                let (hi, lo) = Dd::cofactors_node((), node);
                (hi, lo)
            }
            _ => (e, e),
        }
    };
    let ((f1, f0), (g1, g0), (h1, h0)) = (split(f), split(g), split(h));
    let hi = cut_ite(m, [f1, g1, h1], k, tt, out, cuts, states)?;
    let lo = cut_ite(m, [f0, g0, h0], k, tt, out, cuts, states)?;
    let r = out.mk(v as u16, lo, hi);
    cuts.triples.insert_new(key, r);
    Ok(r)
}

/// Figures of one construction, for scaling studies.
pub(crate) struct Construction {
    pub peak_bdd_nodes: usize,
    pub obligations: usize,
    /// The constructed DFA is minimal already (so the translation does not minimize it again).
    pub minimal: bool,
    /// How many times progression moved its states to a larger node table.
    pub moves: usize,
}

/// The BDD manager that the progression runs of one translation share, with the functions of
/// its variables (the fluents first, then each run's block). One per translation, because
/// creating a manager starts its worker and garbage-collection threads (about 0.2 ms,
/// measured), which the compositional strategy would otherwise pay once per temporal part.
pub(crate) struct Workspace {
    fluents: usize,
    /// Node table size of the next manager, and the largest allowed.
    nodes: usize,
    max_nodes: usize,
    manager: Option<BDDManagerRef>,
    /// The function of each variable (its level: the manager never reorders).
    var: Vec<Dd>,
}

impl Workspace {
    /// A workspace for translations over `alphabet` (no manager is made until one is needed).
    pub(crate) fn new(alphabet: &Alphabet) -> Workspace {
        Workspace::with_nodes(alphabet, SMALL_NODES, MAX_NODES)
    }

    fn with_nodes(alphabet: &Alphabet, nodes: usize, max_nodes: usize) -> Workspace {
        Workspace {
            fluents: alphabet.len(),
            nodes,
            max_nodes,
            manager: None,
            var: Vec::new(),
        }
    }

    /// The manager, made with the fluent variables if there is none.
    fn manager(&mut self) -> Res<BDDManagerRef> {
        if self.manager.is_none() {
            self.manager = Some(oxidd::bdd::new_manager(self.nodes, 1 << 12, 1));
            self.var.clear();
            self.add_vars(self.fluents)?;
        }
        Ok(self.manager.clone().expect("made above"))
    }

    /// The manager's constants `tt` and `ff`, the node id of `tt` and the manager's node count
    /// (`approx_num_inner_nodes`, one counter: the exact count locks every level), making the
    /// manager if there is none. No handle on the manager is kept: after a move the full one
    /// must be freed.
    fn constants(&mut self) -> Res<(Dd, Dd, u32, usize)> {
        let (tt, ff, nodes) = self
            .manager()?
            .with_manager_shared(|m| (Dd::t(m), Dd::f(m), m.approx_num_inner_nodes()));
        let tt_id = tt.with_manager_shared(|_, e| node_id(e));
        Ok((tt, ff, tt_id, nodes))
    }

    /// `n` fresh variables at the bottom of the order.
    fn add_vars(&mut self, n: usize) -> Res<()> {
        let manager = self
            .manager
            .as_ref()
            .expect("variables are added to a manager");
        let fresh = manager.with_manager_exclusive(|m| {
            let vars = m.add_vars(n as u32);
            oxidd::util::AllocResult::from_iter(vars.map(|v| Dd::var(m, v)))
        })?;
        self.var.extend::<Vec<Dd>>(fresh);
        Ok(())
    }

    /// Drop the full manager so that the next one is larger; false if it cannot grow.
    fn grow(&mut self) -> bool {
        self.manager = None;
        self.var.clear();
        if self.nodes >= self.max_nodes {
            return false;
        }
        let next = if self.nodes < LARGE_NODES {
            LARGE_NODES
        } else {
            self.nodes.saturating_mul(GROWTH)
        };
        self.nodes = next.min(self.max_nodes);
        true
    }
}

pub(crate) fn translate_direct(
    ws: &mut Workspace,
    arena: &mut Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
    at_last: bool,
) -> Result<(SharedDfa, Construction), TranslateError> {
    debug_assert_eq!(ws.fluents, alphabet.len());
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
    let run = Run {
        root,
        fluent_var: &fluent_var,
        memory: &memory,
        has_past: arena.has_past(root),
        config,
    };
    // A table too small for the set-up itself (before any state is expanded) starts the run again.
    loop {
        match run.run(ws, arena) {
            Err(Fail::Full) if ws.grow() => {}
            Err(Fail::Full) => return Err(TranslateError::OutOfNodes(ws.nodes)),
            Err(Fail::Error(e)) => return Err(e),
            Ok(done) => return Ok(done),
        }
    }
}

/// What one run of progression needs besides the arena and the workspace.
struct Run<'a> {
    root: Formula,
    fluent_var: &'a FxHashMap<Atom, usize>,
    memory: &'a [Formula],
    has_past: bool,
    config: &'a TranslateConfig,
}

impl Run<'_> {
    fn run(&self, ws: &mut Workspace, arena: &mut Arena) -> Res<(SharedDfa, Construction)> {
        let (mut p, nodes_before) =
            Progress::new(arena, ws, self.fluent_var, self.memory, self.has_past)?;
        let first_var = p.first_var;

        // State 0 is the initial state, kept apart from every other state because it alone
        // decides the empty trace (a later state with the same obligations may accept where it
        // must not), unless its acceptance is that of its function (`States::initial_indexed`). Without
        // past, a formula's value at the end is a constant, so "the root holds here" is the
        // strong or weak obligation of the root by that value — the very variable that a later
        // state holding the root again has (`F φ` re-entering `F φ`), which makes the two
        // states one function; with past, end values read the memory, and the root is plain.
        let root_kind = match (self.has_past, p.at_end(self.root)) {
            (true, _) => Kind::Plain,
            (false, true) => Kind::Weak,
            (false, false) => Kind::Strong,
        };
        p.register(self.root, root_kind)?;
        p.discover(self.root)?;
        p.seal()?;
        let root_obligation = p.obligation(self.root, root_kind)?;
        let accepts_at_end = p.accepting(&root_obligation, &mut NodeMap::default());
        let initial_accepting = match self.config.empty_trace {
            EmptyTrace::Exclude => false,
            EmptyTrace::Include => accepts_at_end,
        };
        let mut initial_state = root_obligation;
        if self.has_past {
            initial_state = initial_state.and(&p.ws.var[first_var])?;
            for i in 0..self.memory.len() {
                initial_state = initial_state.and(&p.ws.var[first_var + 1 + i].not()?)?;
            }
        }

        let initial_indexed = accepts_at_end == initial_accepting;
        let mut index = NodeIndex::default();
        if initial_indexed {
            index.insert(initial_state.with_manager_shared(|_, e| node_id(e)), 0);
        }
        let mut states = States {
            function: vec![initial_state],
            index,
            initial_indexed,
            max: self.config.max_states,
        };
        let mut out = SharedDfa::default();
        let mut memos = Memos::default();
        let mut nodes_before = nodes_before;
        let mut moves = 0;
        let mut next = 0;
        let mut done = 0;
        while next < states.function.len() {
            let step = if p.has_past {
                done = out.diagram.len();
                let step = expand(
                    &mut p,
                    &mut states,
                    &mut out,
                    &mut memos,
                    next,
                    initial_accepting,
                );
                step.map(|()| next += 1)
            } else {
                let at = (&mut next, &mut done);
                expand_all(
                    &mut p,
                    &mut states,
                    &mut out,
                    &mut memos,
                    at,
                    initial_accepting,
                )
            };
            match step {
                Ok(()) => {}
                Err(Fail::Full) => {
                    // The state is expanded again in the larger table, with the states found so
                    // far (those its partial cut found included: it finds them again, with the
                    // same numbers) and none of the diagram nodes its partial cut made.
                    out.diagram.truncate(done);
                    memos = Memos::default();
                    nodes_before = move_to_larger(&mut p, &mut states)?;
                    moves += 1;
                }
                Err(e) => return Err(e),
            }
        }
        let nodes_after =
            p.ws.manager()?
                .with_manager_shared(|m| m.approx_num_inner_nodes());
        Ok((
            out,
            Construction {
                peak_bdd_nodes: nodes_after.saturating_sub(nodes_before),
                obligations: p.obligations.len(),
                minimal: false,
                moves,
            },
        ))
    }
}

/// The memos of one run, valid for one manager: compositions, acceptance per node, and the
/// cut of transitions into diagram nodes (kept across states as long as the compositions whose
/// nodes key it: a sub-function below some fluents met again in another state's transition is
/// the same part of the diagram, and for states with many successors, such as the subsets of
/// `F a1 & … & F an`, most of a transition's cut is met again).
#[derive(Default)]
struct Memos {
    composed: NodeMap<Dd>,
    accepted: NodeMap<bool>,
    cuts: Cuts,
}

/// The cut of transitions into diagram nodes: per node above the fluents ([`cut`]) and per
/// triple of [`cut_ite`].
#[derive(Default)]
struct Cuts {
    top: NodeMap<Ref>,
    triples: TripleMap<Ref>,
}

impl Memos {
    fn forget_compositions(&mut self) {
        self.composed.clear();
        self.cuts.top.clear();
        self.cuts.triples.clear();
    }
}

/// With past: expand state `next`: its acceptance, its transition and the transition's
/// diagram, pushed to `out` only once all three are known (a full node table leaves `out` as it
/// was, but for diagram nodes, which the caller truncates).
fn expand(
    p: &mut Progress<'_>,
    states: &mut States,
    out: &mut SharedDfa,
    memos: &mut Memos,
    next: usize,
    initial_accepting: bool,
) -> Res<()> {
    let obligations = p.load_state(states.function[next].clone());
    // End-of-trace values of plain obligations read the memory.
    memos.accepted.clear();
    let accepting = if next == 0 {
        initial_accepting
    } else {
        p.accepting(&obligations, &mut memos.accepted)
    };
    let t = p.transition(&obligations, memos)?;
    let k = p.ws.fluents;
    let root =
        t.with_manager_shared(|m, e| cut(m, e, k, &mut out.diagram, &mut memos.cuts.top, states))?;
    out.accepting.push(accepting);
    out.roots.push(root);
    Ok(())
}

/// Without past: expand the states from `*next` on, as [`expand`] does, under one lock of the
/// manager for as many states as it can (each lock, and each handle on a function cloned and
/// dropped outside it, costs atomic counts: a tenth of nth_last's time, measured); it is left
/// only to compute a missing progression. `*next` is the state being expanded and `*done` the
/// diagram's length before it, for the caller to resume after a full node table.
fn expand_all(
    p: &mut Progress<'_>,
    states: &mut States,
    out: &mut SharedDfa,
    memos: &mut Memos,
    (next, done): (&mut usize, &mut usize),
    initial_accepting: bool,
) -> Res<()> {
    loop {
        p.refresh_if_implied(memos);
        let handle = p.tt.clone();
        let step = handle.with_manager_shared(|m, _| -> Res<Option<usize>> {
            while *next < states.function.len() {
                *done = out.diagram.len();
                let own = m.clone_edge(states.function[*next].as_edge(m));
                let e = own.borrowed();
                let accepting = if *next == 0 {
                    initial_accepting
                } else {
                    p.accepting_in(m, e, &mut memos.accepted)
                };
                let root = p.cut_transition_in(m, e, memos, &mut out.diagram, states);
                m.drop_edge(own);
                match root? {
                    Ok(root) => {
                        out.accepting.push(accepting);
                        out.roots.push(root);
                        *next += 1;
                    }
                    Err(i) => return Ok(Some(i)),
                }
            }
            Ok(None)
        })?;
        match step {
            None => return Ok(()),
            Some(i) => p.progress_obligation(i)?,
        }
    }
}

/// State functions outside any manager: nodes children first, each `(level, then, else)` with
/// children as indices into `nodes` or the constants [`P_TRUE`] and [`P_FALSE`].
struct Portable {
    nodes: Vec<(u32, u32, u32)>,
    roots: Vec<u32>,
}

const P_TRUE: u32 = u32::MAX;
const P_FALSE: u32 = u32::MAX - 1;

impl Portable {
    fn export(functions: &[Dd], tt_id: u32) -> Portable {
        let mut out = Portable {
            nodes: Vec::new(),
            roots: Vec::with_capacity(functions.len()),
        };
        let Some(first) = functions.first() else {
            return out;
        };
        let mut index: FxHashMap<u32, u32> = FxHashMap::default();
        first.with_manager_shared(|m, _| {
            for f in functions {
                let root = out.node(m, f.as_edge(m), tt_id, &mut index);
                out.roots.push(root);
            }
        });
        out
    }

    fn node<'id>(
        &mut self,
        m: &Mgr<'id>,
        e: DdRef<'_, DdEdge<'id>>,
        tt_id: u32,
        index: &mut FxHashMap<u32, u32>,
    ) -> u32 {
        let id = node_id(e);
        if let Some(&i) = index.get(&id) {
            return i;
        }
        let i = match m.get_node(e) {
            DdNode::Terminal(_) if id == tt_id => P_TRUE,
            DdNode::Terminal(_) => P_FALSE,
            DdNode::Inner(node) => {
                let (hi, lo) = Dd::cofactors_node((), node);
                let (h, l) = (
                    self.node(m, hi, tt_id, index),
                    self.node(m, lo, tt_id, index),
                );
                self.nodes.push((node.level(), h, l));
                self.nodes.len() as u32 - 1
            }
        };
        index.insert(id, i);
        i
    }

    /// The functions again, each node at level `level(l)` for its old level `l`, made directly
    /// in the new manager's unique table (its children are made first and lie below it, as
    /// they did), under one lock.
    fn import(&self, tt: &Dd, ff: &Dd, level: impl Fn(u32) -> u32) -> Res<Vec<Dd>> {
        tt.with_manager_shared(|m, _| {
            let mut built: Vec<Dd> = Vec::with_capacity(self.nodes.len());
            for &(l, h, e) in &self.nodes {
                let child = |i: u32| match i {
                    P_TRUE => tt.as_edge(m),
                    P_FALSE => ff.as_edge(m),
                    i => built[i as usize].as_edge(m),
                };
                let level = level(l);
                let node = <Mgr<'_> as Manager>::InnerNode::new(
                    level,
                    [m.clone_edge(child(h)), m.clone_edge(child(e))],
                );
                let f = m.level(level).get_or_insert(node)?;
                built.push(Dd::from_edge(m, f));
            }
            let get = |i: u32| match i {
                P_TRUE => tt.clone(),
                P_FALSE => ff.clone(),
                i => built[i as usize].clone(),
            };
            Ok(self.roots.iter().map(|&r| get(r)).collect())
        })
    }
}

/// Move the run to a manager with a larger node table, keeping every state found and every
/// obligation: the states' functions are copied out of the full manager and rebuilt in the new
/// one, with the run's block of variables first after the fluents. Returns the new manager's
/// node count before the states were rebuilt (the base of the run's node statistic).
fn move_to_larger(p: &mut Progress<'_>, states: &mut States) -> Res<usize> {
    let portable = Portable::export(&states.function, p.tt_id);
    states.function.clear();
    states.index.clear();
    p.forget_progressions();
    let old_first = p.first_var as u32;
    loop {
        if !p.ws.grow() {
            return Err(Fail::Error(TranslateError::OutOfNodes(p.ws.nodes)));
        }
        match rebuild(p, &portable, old_first) {
            Ok((functions, before)) => {
                let first = if states.initial_indexed { 0 } else { 1 };
                for (i, f) in functions.iter().enumerate().skip(first) {
                    let id = f.with_manager_shared(|_, e| node_id(e));
                    states.index.insert(id, i as u32);
                }
                states.function = functions;
                return Ok(before);
            }
            Err(Fail::Full) => continue,
            Err(e) => return Err(e),
        }
    }
}

/// The states of `portable` in the workspace's new manager, with the run's block (which began
/// at `old_first`) right after the fluents; and the manager's node count before them.
fn rebuild(p: &mut Progress<'_>, portable: &Portable, old_first: u32) -> Res<(Vec<Dd>, usize)> {
    let (tt, ff, tt_id, before) = p.ws.constants()?;
    (p.tt, p.ff, p.tt_id) = (tt, ff, tt_id);
    p.first_var = p.ws.var.len();
    p.ws.add_vars(1 + p.memory.len() + p.obligations.len())?;
    p.close()?;
    let (fluents, first) = (p.ws.fluents as u32, p.first_var as u32);
    let level = |l: u32| {
        if l < fluents {
            l
        } else {
            l - old_first + first
        }
    };
    Ok((portable.import(&p.tt, &p.ff, level)?, before))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimize::{Algorithm, minimize_shared};

    /// `F(p ∧ X^n last)` with its alphabet: 2^(n+1) states, about 5 · 2^n progression nodes.
    fn nth_last(n: usize) -> (Arena, Formula, Arc<Alphabet>) {
        let mut arena = Arena::new();
        let p = arena.atom_formula("p");
        let mut x = arena.intern(Node::Last);
        for _ in 0..n {
            x = arena.next(x);
        }
        let body = arena.and2(p, x);
        let f = arena.eventually(body);
        let alphabet = Arc::new(Alphabet::new(["p"]).unwrap());
        (arena, f, alphabet)
    }

    /// A formula's arena, root, alphabet (its atoms in order of appearance) and atom names.
    fn parsed(text: &str) -> (Arena, Formula, Arc<Alphabet>, Vec<String>) {
        let mut arena = Arena::new();
        let f = crate::syntax::parse_formula(&mut arena, text, crate::syntax::Dialect::Default)
            .unwrap();
        let names: Vec<String> = arena
            .atoms(f)
            .into_iter()
            .map(|a| arena.atom_name(a).to_owned())
            .collect();
        let alphabet = Arc::new(Alphabet::new(names.iter().map(String::as_str)).unwrap());
        (arena, f, alphabet, names)
    }

    /// A direct translation in a workspace of its own (the result before minimization).
    fn fresh(
        arena: &mut Arena,
        f: Formula,
        alphabet: &Arc<Alphabet>,
        config: &TranslateConfig,
    ) -> (SharedDfa, Construction) {
        translate_direct(
            &mut Workspace::new(alphabet),
            arena,
            f,
            alphabet,
            config,
            false,
        )
        .unwrap()
    }

    fn run(ws: &mut Workspace, n: usize) -> Result<SharedDfa, TranslateError> {
        let (mut arena, f, alphabet) = nth_last(n);
        let config = TranslateConfig::default();
        translate_direct(ws, &mut arena, f, &alphabet, &config, false).map(|(d, _)| d)
    }

    #[test]
    fn a_full_node_table_is_retried_larger_with_the_same_result() {
        let (_, _, alphabet) = nth_last(0);
        let roomy = run(&mut Workspace::new(&alphabet), 7).unwrap();
        let mut tight = Workspace::with_nodes(&alphabet, 16, 1 << 20);
        let retried = run(&mut tight, 7).unwrap();
        assert!(
            tight.nodes > 16,
            "the first table was too small and had to grow"
        );
        // The state {F(p ∧ X^7 last)} reached later is the initial state itself.
        assert_eq!(retried.num_states(), 1 << 8);
        assert_eq!(retried.roots, roomy.roots);
        assert_eq!(retried.accepting, roomy.accepting);
        assert_eq!(retried.diagram.nodes(), roomy.diagram.nodes());
    }

    /// A later state with the initial state's function is the initial state itself exactly
    /// when their acceptance agrees; the constructed DFAs here are then minimal as built (state
    /// counts: 2^(n+1) for `F(p ∧ X^n last)`; `G a` keeps its initial state apart only when
    /// the empty trace is excluded, since the state reached on `a` accepts it).
    #[test]
    fn the_initial_state_is_kept_apart_only_when_its_acceptance_differs() {
        let cases = [
            ("F(p & X[!] X[!] last)", EmptyTrace::Exclude, 8),
            ("F(p & X[!] X[!] last)", EmptyTrace::Include, 8),
            ("G a", EmptyTrace::Exclude, 3),
            ("G a", EmptyTrace::Include, 2),
            // Initial o_U (again on a ∧ ¬b), o_c, o_U ∨ o_c, and the two sinks.
            ("a U (b & X[!] c)", EmptyTrace::Include, 5),
        ];
        for (text, empty_trace, states) in cases {
            let (mut arena, f, alphabet, _) = parsed(text);
            let config = TranslateConfig {
                empty_trace,
                ..TranslateConfig::default()
            };
            let (raw, _) = fresh(&mut arena, f, &alphabet, &config);
            assert_eq!(raw.num_states(), states, "{text} {empty_trace:?}");
            let minimal = minimize_shared(raw, Algorithm::Moore);
            assert_eq!(minimal.num_states(), states, "{text} {empty_trace:?}");
        }
    }

    /// Tables big enough to start a run but not to finish it make progression move its states
    /// to a larger table mid-run (not start over); the result must be the very diagram, state
    /// numbering and acceptance of a roomy run, with past operators and LDLf too (their states
    /// hold the `first` flag and memory, whose variables move with them), and after another
    /// run in the same workspace (the moved variables then change levels).
    #[test]
    fn moving_to_a_larger_table_mid_run_changes_nothing() {
        let formulas = [
            "F(p & X[!] X[!] X[!] X[!] X[!] X[!] X[!] last)",
            "G(a -> O b) & F(c & Y a)",
            "<(a ; b)* ; c>tt | G(a -> F b)",
        ];
        let mut moves = 0;
        for text in formulas {
            let (mut arena, f, alphabet, names) = parsed(text);
            let config = TranslateConfig::default();
            let (roomy, _) = fresh(&mut arena.clone(), f, &alphabet, &config);
            // A run before it in the same workspace (as in the compositional strategy) puts its
            // variables after that run's block, and a move puts them right after the fluents.
            let earlier = arena.atom_formula(&names[0]);
            let earlier = arena.eventually(earlier);
            for first in [24, 32, 48, 64, 96, 128, 192, 256] {
                let mut ws = Workspace::with_nodes(&alphabet, first, 1 << 20);
                translate_direct(
                    &mut ws,
                    &mut arena.clone(),
                    earlier,
                    &alphabet,
                    &config,
                    false,
                )
                .unwrap();
                let (tight, c) =
                    translate_direct(&mut ws, &mut arena.clone(), f, &alphabet, &config, false)
                        .unwrap();
                moves += c.moves;
                assert_eq!(tight.roots, roomy.roots, "{text}, first table {first}");
                assert_eq!(
                    tight.accepting, roomy.accepting,
                    "{text}, first table {first}"
                );
                assert_eq!(tight.diagram.nodes(), roomy.diagram.nodes(), "{text}");
            }
        }
        assert!(moves > 5, "the tight tables moved mid-run ({moves} moves)");
    }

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

    /// A random function of depth at most `depth` over `vars`.
    fn random_function(vars: &[Dd], rng: &mut rand_pcg::Pcg64, depth: u32) -> Dd {
        use rand::Rng;
        if depth == 0 || rng.random_range(0..4) == 0 {
            let v = &vars[rng.random_range(0..vars.len())];
            return if rng.random_range(0..2) == 0 {
                v.clone()
            } else {
                v.not().unwrap()
            };
        }
        let a = random_function(vars, rng, depth - 1);
        let b = random_function(vars, rng, depth - 1);
        match rng.random_range(0..3) {
            0 => a.and(&b).unwrap(),
            1 => a.or(&b).unwrap(),
            _ => a.xor(&b).unwrap(),
        }
    }

    /// `ite_above` against oxidd's own `ite` on random functions: with `f` over the upper
    /// variables and `g`, `h` over the lower ones (the case it makes node by node, down to its
    /// depth and past it) and with all three over all variables (where it hands over to
    /// oxidd's `ite` after zero or more nodes), constants included.
    #[test]
    fn ite_above_agrees_with_oxidds_ite() {
        use rand::SeedableRng;
        let manager = oxidd::bdd::new_manager(1 << 16, 1 << 10, 1);
        let (vars, tt, ff) = manager.with_manager_exclusive(|m| {
            let vars: Vec<Dd> = m.add_vars(10).map(|v| Dd::var(m, v).unwrap()).collect();
            (vars, Dd::t(m), Dd::f(m))
        });
        let tt_id = tt.with_manager_shared(|_, e| node_id(e));
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let mut made_above = 0;
        for round in 0..600 {
            let (upper, lower) = if round % 2 == 0 {
                (&vars[..5], &vars[5..])
            } else {
                (&vars[..], &vars[..])
            };
            let f = random_function(upper, &mut rng, 5);
            let pick = |rng: &mut rand_pcg::Pcg64| match round % 7 {
                0 => tt.clone(),
                1 => ff.clone(),
                _ => random_function(lower, rng, 4),
            };
            let (g, h) = (pick(&mut rng), random_function(lower, &mut rng, 4));
            let expected = f.ite(&g, &h).unwrap();
            let got = f.with_manager_shared(|m, fe| {
                let e = ite_above(m, [fe, g.as_edge(m), h.as_edge(m)], tt_id, ITE_ABOVE_DEPTH);
                Dd::from_edge(m, e.unwrap())
            });
            assert!(got == expected, "round {round}");
            if round % 2 == 0 && top_level(&f) < top_level(&g).min(top_level(&h)) {
                made_above += 1;
            }
        }
        assert!(
            made_above > 200,
            "the node-by-node case was met {made_above} times"
        );
    }

    /// A progression set up for `f` as a run sets it up: obligations registered from the root
    /// and discovered, variables laid out.
    fn with_progress<T>(text: &str, body: impl FnOnce(&mut Progress<'_>, Formula) -> T) -> T {
        let (mut arena, f, alphabet, _) = parsed(text);
        with_progress_of(&mut arena, f, &alphabet, body)
    }

    fn with_progress_of<T>(
        arena: &mut Arena,
        f: Formula,
        alphabet: &Arc<Alphabet>,
        body: impl FnOnce(&mut Progress<'_>, Formula) -> T,
    ) -> T {
        let fluent_var: FxHashMap<Atom, usize> = arena
            .atoms(f)
            .into_iter()
            .map(|a| (a, alphabet.fluent(arena.atom_name(a)).unwrap().index()))
            .collect();
        let memory = memory_of(arena, f).unwrap();
        let has_past = arena.has_past(f);
        let mut ws = Workspace::new(alphabet);
        let Ok((mut p, _)) = Progress::new(arena, &mut ws, &fluent_var, &memory, has_past) else {
            panic!("a fresh manager holds the set-up");
        };
        let kind = if p.at_end(f) {
            Kind::Weak
        } else {
            Kind::Strong
        };
        assert!(p.register(f, kind).is_ok());
        assert!(p.discover(f).is_ok());
        assert!(p.seal().is_ok());
        body(&mut p, f)
    }

    /// The reach index finds exactly the implications that checking every ordered pair finds,
    /// over the subformulas of random formulas (as if each were an obligation).
    #[test]
    fn the_reach_index_finds_every_implication_that_all_pairs_find() {
        use crate::syntax::random::{RandomConfig, random_formula};
        use rand::SeedableRng;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
        let config = RandomConfig {
            atoms: 2,
            max_depth: 6,
            ldlf: false,
            ..RandomConfig::default()
        };
        let mut found = 0;
        for _ in 0..300 {
            let mut arena = Arena::new();
            let f = random_formula(&mut arena, &mut rng, &config);
            let subs = arena.subformulas(f);
            let proves = |a: usize, b: usize| {
                implies_at_letters(&arena, subs[a], subs[b], IMPLICATION_DEPTH)
            };
            let mut index = Implications::default();
            for (i, &g) in subs.iter().enumerate() {
                let (down, up) = (reach(&arena, g, Side::Down), reach(&arena, g, Side::Up));
                index.add(i, down, up, proves);
            }
            for b in 0..subs.len() {
                let mut by_index = index.implied_by[b].clone();
                by_index.sort_unstable();
                let all: Vec<usize> = (0..subs.len())
                    .filter(|&a| a != b && proves(a, b))
                    .collect();
                assert_eq!(
                    by_index,
                    all,
                    "{}",
                    crate::syntax::print::to_string(&arena, f, crate::syntax::Dialect::Default)
                );
                found += all.len();
            }
        }
        assert!(found > 500, "{found} implications found");
    }

    /// For every implication `a ⇒ b` recorded between obligations, `δ(a) ≤ δ(b)`: what lets a
    /// closed literal compose to its own obligation's progression ([`compose`]).
    #[test]
    fn progressions_follow_the_implications_recorded() {
        use crate::syntax::random::{RandomConfig, random_formula};
        use rand::SeedableRng;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(9);
        let config = RandomConfig {
            atoms: 2,
            max_depth: 6,
            past: false,
            ..RandomConfig::default()
        };
        let mut checked = 0;
        for _ in 0..300 {
            let mut arena = Arena::new();
            let f = random_formula(&mut arena, &mut rng, &config);
            let alphabet = Arc::new(Alphabet::new(["p0", "p1"]).unwrap());
            checked += with_progress_of(&mut arena, f, &alphabet, |p, _| {
                let mut checked = 0;
                for b in 0..p.obligations.len() {
                    for a in p.implications.implied_by[b].clone() {
                        let (da, db) = (p.delta(p.obligations[a].0), p.delta(p.obligations[b].0));
                        let (Ok(da), Ok(db)) = (da, db) else {
                            panic!("the manager holds small progressions");
                        };
                        assert!(da.imp(&db).unwrap() == p.tt, "{a} ⇒ {b}");
                        checked += 1;
                    }
                }
                checked
            });
        }
        assert!(checked > 100, "{checked} implications checked");
    }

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

    /// In chains of n untils and of n releases every obligation implies the next, so each
    /// state is a closed literal and each unfolding is absorbed: the nodes made stay linear in
    /// n (quadratic when every pair of the chain's literals is joined).
    #[test]
    fn chains_of_untils_and_releases_make_linear_nodes() {
        use crate::scale::Family;
        for family in [Family::NestedUntil, Family::ReleaseChain] {
            for n in [100, 400] {
                let mut arena = Arena::new();
                let f = family.build(&mut arena, n, 0);
                let names: Vec<String> = arena
                    .atoms(f)
                    .into_iter()
                    .map(|a| arena.atom_name(a).to_owned())
                    .collect();
                let alphabet = Arc::new(Alphabet::new(names.iter().map(String::as_str)).unwrap());
                let (d, c) = fresh(&mut arena, f, &alphabet, &TranslateConfig::default());
                assert_eq!(d.num_states() as u64, family.expected_states(n).unwrap());
                assert!(
                    c.peak_bdd_nodes < 16 * n,
                    "{family:?} {n}: {}",
                    c.peak_bdd_nodes
                );
                // Every link's unfolding is absorbed.
                with_progress_of(&mut arena, f, &alphabet, |p, _| {
                    for (i, &(g, _)) in p.obligations.clone().iter().enumerate() {
                        let (or, b) = match *p.arena.node(g) {
                            Node::Until(_, b) => (true, b),
                            Node::Release(_, b) => (false, b),
                            _ => continue,
                        };
                        let m = p.mentions(b);
                        let absorbed = match (or, m.weakest, m.strongest) {
                            _ if !m.any => true,
                            (true, Some(w), _) => p.implies_known(w, i),
                            (false, _, Some(s)) => p.implies_known(i, s),
                            _ => false,
                        };
                        assert!(absorbed, "{family:?} {n}: obligation {i}");
                    }
                });
            }
        }
    }

    #[test]
    fn a_node_table_that_cannot_grow_enough_is_a_typed_error() {
        let (_, _, alphabet) = nth_last(0);
        let mut ws = Workspace::with_nodes(&alphabet, 16, 64);
        assert!(matches!(
            run(&mut ws, 9),
            Err(TranslateError::OutOfNodes(64))
        ));
    }

    #[test]
    fn runs_sharing_a_workspace_equal_runs_in_fresh_ones() {
        let (_, _, alphabet) = nth_last(0);
        let mut shared = Workspace::new(&alphabet);
        for n in [3, 1, 4] {
            let a = run(&mut shared, n).unwrap();
            let b = run(&mut Workspace::new(&alphabet), n).unwrap();
            let (a, b) = (
                minimize_shared(a, Algorithm::Moore),
                minimize_shared(b, Algorithm::Moore),
            );
            assert_eq!(a.num_states(), 1 << (n + 1));
            assert_eq!((a.roots, a.accepting), (b.roots, b.accepting));
        }
    }
}
