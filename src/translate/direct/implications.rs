//! Obligations and the implications between them.
//!
//! An obligation is a formula with a kind ([`Kind`]), one BDD variable each. When obligation `a`
//! implies obligation `b` at every position with a letter (checked syntactically, soundly, by
//! [`implies_at_letters`](super::entailment::implies_at_letters)), only assignments with
//! `a → b` occur, and an obligation enters a BDD as its *closed literal*: its variable or'ed
//! with the obligations known, transitively, to imply it. A function built from closed literals is unchanged when each variable is replaced by
//! its closed literal, so two states that agree on every assignment consistent with the
//! implications are the same BDD and so one state — nested untils would otherwise give 2^n
//! propositionally distinct states.
//!
//! The obligations that progression can make are registered before the first step (their
//! Fischer–Ladner closure), so that the implications are all known before any transition is
//! built (built with missing ones, a transition BDD can be exponentially larger than the closed
//! one); then their variables are laid out weaker above stronger, those on propositional
//! formulas in the fluents' order ([`Implications::level_order`]).
//! An obligation found later gets a variable at the bottom; if it brings implications, the
//! closed literals are made again and the progressions computed so far are dropped.
//!
//! Invariants: obligation `i` is variable `obligation_base + i`; `implied_by` holds the
//! implications found directly (each checked pair), the closed literals their transitive
//! closure; `δ(a) ≤ δ(b)` as BDDs for every implication recorded (what lets a closed literal
//! compose to its own progression, see [`compose`](super::kernel::compose)).
//!
//! Costs: a new obligation is checked only against those whose reach meets its own (about 17 per
//! link of a chain of untils, where all pairs cost n²/2 proofs); the closure is one disjunction
//! per implication found, over Tarjan's components.

use oxidd::bdd::BDDFunction as Dd;
use oxidd::{BooleanFunction, Function};
use rustc_hash::FxHashMap;

use super::Res;
use super::entailment::{IMPLICATION_DEPTH, Side, implies_at_letters, reach};
use super::kernel::node_id;
use super::progression::Progress;
use crate::syntax::{Formula, Node};

/// The kind of an obligation, which decides only its value at the end of the trace: strong
/// (`X[!]ψ`, false there), weak (`WX ψ`, true there) or plain (LDLf `<ϕ>ψ`: ψ at the next
/// position, which may be the end).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Kind {
    Strong,
    Weak,
    Plain,
}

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
pub(super) struct Implications {
    /// For each obligation, those found to imply it (directly: not closed transitively).
    pub(super) implied_by: Vec<Vec<usize>>,
    /// For each node, the obligations that reach it down, and those that reach it up.
    pub(super) down: FxHashMap<Formula, Vec<usize>>,
    pub(super) up: FxHashMap<Formula, Vec<usize>>,
    /// Obligations that reach false down (they may imply any obligation), or true up.
    pub(super) down_wild: Vec<usize>,
    pub(super) up_wild: Vec<usize>,
    /// Per obligation, the last search (two per new obligation) that collected it as a
    /// candidate, so that each is collected once without clearing the marks.
    pub(super) mark: Vec<usize>,
}

/// The state of Tarjan's algorithm ([`Implications::groups`]); `calls` is its explicit call
/// stack, of vertices with the next edge to follow.
pub(super) struct Tarjan {
    pub(super) index: Vec<usize>,
    pub(super) low: Vec<usize>,
    pub(super) on_stack: Vec<bool>,
    pub(super) stack: Vec<usize>,
    pub(super) calls: Vec<(usize, usize)>,
    pub(super) counter: usize,
}

impl Tarjan {
    pub(super) fn visit(&mut self, v: usize) {
        (self.index[v], self.low[v]) = (self.counter, self.counter);
        self.counter += 1;
        self.stack.push(v);
        self.on_stack[v] = true;
        self.calls.push((v, 0));
    }
}

impl Implications {
    /// Check obligation `i` (the newest) against the others whose reach meets its own, with
    /// `implies(a, b)` deciding whether obligation `a` implies obligation `b`; record what
    /// holds, index `i`, and say whether an implication was found.
    pub(super) fn add(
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
    pub(super) fn groups(&self) -> (Vec<Vec<usize>>, Vec<usize>) {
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
    /// it (the weaker above the stronger), otherwise by `rank` (the order found, but for the
    /// obligations on propositional formulas: see [`Progress::ranks`]). The closed
    /// literal of an obligation (see [`Progress::close`]) is then its variable over the
    /// closed literals of those that imply it, so in a chain of implications (nested untils
    /// or releases) each closed literal is one node on top of the next one's, and the
    /// composition of a state is one if-then-else on top of that of another state. In the
    /// order found, the chain of releases `p1 R (p2 R … (pn R q))` has its strongest obligation
    /// on top: every closed literal is a chain of its own and costs its state n compositions
    /// (n = 200: 106 s). `order[level] = obligation`.
    pub(super) fn level_order(&self, rank: &[usize]) -> Vec<usize> {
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
        // A group's key: the lowest rank of its members.
        let key = |g: usize| {
            let r = groups[g]
                .iter()
                .map(|&i| rank[i])
                .min()
                .unwrap_or(usize::MAX);
            std::cmp::Reverse((r, g))
        };
        let mut ready: std::collections::BinaryHeap<std::cmp::Reverse<(usize, usize)>> = (0
            ..groups.len())
            .filter(|&g| waiting[g] == 0)
            .map(key)
            .collect();
        let mut order = Vec::with_capacity(self.implied_by.len());
        while let Some(std::cmp::Reverse((_, g))) = ready.pop() {
            order.extend_from_slice(&groups[g]);
            for &h in &later[g] {
                waiting[h] -= 1;
                if waiting[h] == 0 {
                    ready.push(key(h));
                }
            }
        }
        order
    }

    /// Renumber the obligations: obligation `old` becomes `new_of[old]`.
    pub(super) fn renumber(&mut self, new_of: &[usize]) {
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

impl<'a> Progress<'a> {
    /// The closed literal of obligation `(f, kind)`, found now if new (see
    /// [`Progress::register`]).
    pub(super) fn obligation(&mut self, f: Formula, kind: Kind) -> Res<Dd> {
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
    pub(super) fn register(&mut self, f: Formula, kind: Kind) -> Res<usize> {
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
    pub(super) fn seal(&mut self) -> Res<()> {
        let rank = self.ranks();
        let order = self.implications.level_order(&rank);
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

    /// The rank of each obligation in the layout ([`Implications::level_order`]): its number
    /// (the order found), except that the obligations on propositional formulas take the
    /// numbers of their group sorted by the first fluent (lowest variable) their formula reads.
    /// Their progressions are functions of the fluents alone, so that laid out in the fluents'
    /// order a state holding several of them (`X c1 ∧ X c2 ∧ … ∧ X cn`) composes to one node on
    /// top of the composed rest per obligation, where the reverse order rebuilds the rest below
    /// each fluent (n²/2 nodes per state). Other obligations progress to functions that read
    /// obligations too, below every fluent, and keep their places. One pass over the
    /// subformulas of all the obligations, each visited once.
    fn ranks(&self) -> Vec<usize> {
        // Per subformula: the first fluent it reads (`u32::MAX` for none) and whether it is
        // propositional.
        let mut seen: FxHashMap<Formula, (u32, bool)> = FxHashMap::default();
        let mut stack = Vec::new();
        let mut propositional = Vec::new();
        for (i, &(f, _)) in self.obligations.iter().enumerate() {
            stack.push((f, false));
            while let Some((g, ready)) = stack.pop() {
                if seen.contains_key(&g) {
                    continue;
                }
                let children = self.arena.children(g);
                if !ready {
                    stack.push((g, true));
                    stack.extend(children.into_iter().map(|c| (c, false)));
                    continue;
                }
                let node = self.arena.node(g);
                let own = match node {
                    Node::Atom(a) => self.fluent_var.get(a).map_or(u32::MAX, |&v| v as u32),
                    _ => u32::MAX,
                };
                let connective = node.is_propositional_node();
                let (mut first, mut prop) = (own, connective);
                for c in &children {
                    let (cf, cp) = seen[c];
                    first = first.min(cf);
                    prop &= cp;
                }
                seen.insert(g, (first, prop));
            }
            let (first, prop) = seen[&f];
            if prop {
                propositional.push((first, i));
            }
        }
        let mut rank: Vec<usize> = (0..self.obligations.len()).collect();
        let slots: Vec<usize> = propositional.iter().map(|&(_, i)| i).collect();
        propositional.sort_unstable();
        for (&(_, i), slot) in propositional.iter().zip(slots) {
            rank[i] = slot;
        }
        rank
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
    pub(super) fn close(&mut self) -> Res<()> {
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
    pub(super) fn obligation_implies(&mut self, a: usize, b: usize) -> bool {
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

    pub(super) fn has_past(&mut self, f: Formula) -> bool {
        let arena = &*self.arena;
        *self.past.entry(f).or_insert_with(|| arena.has_past(f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alphabet::Alphabet;
    use crate::syntax::{Arena, Node};
    use crate::translate::TranslateConfig;
    use crate::translate::direct::test_util::{fresh, with_progress_of};
    use std::sync::Arc;

    /// A state holding `X c0 ∧ … ∧ X c(k-1)` composes to the conjunction of the fluents, one
    /// node per obligation when their variables follow the fluents' order, whatever the order
    /// in which they were found (the last first, here): in the reverse order each fluent is
    /// joined below the conjunction of the others, k²/2 nodes.
    #[test]
    fn obligations_on_fluents_are_laid_out_in_the_fluents_order() {
        let k = 64;
        let mut arena = Arena::new();
        let names: Vec<String> = (0..k).map(|i| format!("c{i}")).collect();
        let nexts: Vec<Formula> = names
            .iter()
            .map(|n| {
                let a = arena.atom_formula(n);
                arena.next(a)
            })
            .collect();
        let f = arena.and(nexts);
        let alphabet = Arc::new(Alphabet::new(names.iter().map(String::as_str)).unwrap());
        let (d, c) = fresh(&mut arena, f, &alphabet, &TranslateConfig::default());
        // The initial state, the conjunction, the accepting sink and the rejecting one.
        assert_eq!(d.num_states(), 4);
        assert!(c.peak_bdd_nodes < 4 * k, "{} nodes", c.peak_bdd_nodes);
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
    /// closed literal compose to its own obligation's progression (see `kernel::compose`).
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

    /// In chains of n untils, of n releases and of n eventualities (`sequence`) every
    /// obligation implies the next, so each state is a closed literal and each unfolding of an
    /// until or a release is absorbed: the nodes made stay linear in n (quadratic when every
    /// pair of the chain's literals is joined, or when the eventualities seen so far are a
    /// disjunction of their own).
    #[test]
    fn chains_of_untils_and_releases_make_linear_nodes() {
        use crate::scale::Family;
        for family in [Family::NestedUntil, Family::ReleaseChain, Family::Sequence] {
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
}
