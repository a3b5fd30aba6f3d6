//! Operations on oxidd's nodes that progression needs beyond oxidd's own, made under the
//! manager's lock: composition (every obligation variable replaced by its progression), an
//! if-then-else made node by node above its arguments, and the restriction of every obligation
//! variable to a constant.
//!
//! Under the lock, the loops that run once per state walk borrowed edges, so that reading a node
//! costs no reference counting, and key their memos by node id (a node of a state's function
//! lives as long as the state).
//!
//! Invariants: memos keyed by node id hold nodes that something else keeps alive (the states,
//! the progressions); every node made is reduced (distinct children) and hash-consed in oxidd's
//! unique table.
//!
//! Costs: one if-then-else per node composed, memoized; [`ite_above`] costs one unique-table
//! lookup per node it makes, without the apply cache.

use oxidd::bdd::BDDFunction as Dd;
use oxidd::util::Ref as DdRef;
use oxidd::{BooleanFunction, Function, HasLevel, InnerNode, Manager, Node as DdNode};
use oxidd_core::LevelView;
use oxidd_core::util::Own;

use super::node_map::{NodeIndex, NodeMap};

/// The manager and its edges, as seen under the manager's lock: the loops that run once per
/// state walk borrowed edges there, so that reading a node costs no reference counting, and key
/// their memos by node id (a node of a state's function lives as long as the state). Plain BDDs
/// carry no edge tag, hence the `()` given to `cofactors_node`.
pub(super) type Mgr<'id> = <Dd as Function>::Manager<'id>;
pub(super) type DdEdge<'id> = <Mgr<'id> as Manager>::Edge;

pub(super) fn node_id(e: DdRef<'_, DdEdge<'_>>) -> u32 {
    e.node_id() as u32
}

/// Why a composition under the lock stopped.
pub(super) enum Stop {
    Full,
    /// The progression of this obligation is not known yet: computed outside the lock (it may
    /// add variables), then the composition resumes from its memo.
    Need(usize),
}

/// The level of the top variable of `f` (`u32::MAX` for a constant).
pub(super) fn top_level(f: &Dd) -> u32 {
    f.with_manager_shared(|m, e| level(m, e))
}

/// The level of the node of `e` under the manager's lock (`u32::MAX` for a constant).
pub(super) fn level<'id>(m: &Mgr<'id>, e: DdRef<'_, DdEdge<'id>>) -> u32 {
    match m.get_node(e) {
        DdNode::Inner(node) => node.level(),
        DdNode::Terminal(_) => u32::MAX,
    }
}

/// The top variable of `f` and its cofactors (then, else), or `None` for a constant.
pub(super) fn split(f: &Dd) -> Option<(usize, Dd, Dd)> {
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

/// Replace every obligation variable of `e` (variable `ob + i` is obligation `i`) by its
/// progression `replacement[i]`, all at once (composition): one if-then-else per node not
/// already in `memo`, children first; `memo` then holds the result of `e`.
///
/// The closed literal of an obligation `b` (`closed_of` names its node) composes to `δ(b)`
/// itself, with no if-then-else: it is `b` or'ed with the obligations `a` known to imply it,
/// whose progressions lie below `δ(b)`. For every rule of
/// [`implies_at_letters`](super::entailment::implies_at_letters) that proves `a ⇒ b`,
/// `δ(a) ≤ δ(b)` follows from the same rule for the operands (`δ` is monotone in them) and,
/// where it reaches an obligation (`X[!] x ⇒ X[!] y`, `a U b ⇒ c U d`, …), from the closed
/// literals themselves (that of `x` lies below that of `y` when `x ⇒ y` is recorded). A state
/// in a chain of n implications (nested untils, releases) is such a literal, and composing it
/// node by node or'ed up to n progressions of up to n nodes each.
pub(super) fn compose<'id>(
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
pub(super) const ITE_ABOVE_DEPTH: u32 = 4;

/// `ite(f, g, h)`, made node by node while the top variable `x` of `f` lies above those of `g`
/// and `h` (then it is `x ? ite(f₁, g, h) : ite(f₀, g, h)`: only `f` is followed, to
/// `depth`), and by oxidd's `ite` below (`tt` is the id of the constant true). What
/// progression meets most is of that kind — an obligation replaced by another one, the root of
/// a successor above the composed rest — and then costs one lookup in the unique table per
/// node, without the apply cache, whose entry locks and reference counts were a third of
/// oxidd's own time on nth_last (perf).
pub(super) fn ite_above<'id>(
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
    let (lg, lh) = (level(m, g), level(m, h));
    if lh == u32::MAX && node_id(g) == tt && node_id(h) != tt {
        // `ite(f, true, false)` is `f`, which need not be made again node by node: a
        // successor below the fluents is often a sub-function of `δ(ψ)` itself.
        return Ok(m.clone_edge(f));
    }
    if depth == 0 || g == h || x >= lg || x >= lh {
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

/// `e` with every variable at level `ob` or below set to `value`, into `memo` (children first,
/// with an explicit stack: the depth is the number of fluents).
pub(super) fn restrict_in<'id>(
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

#[cfg(test)]
mod tests {
    use super::*;
    use oxidd::ManagerRef;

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
    /// oxidd's `ite` after zero or more nodes), constants included (`ite(f, true, false)`,
    /// answered without making a node).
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
        let (mut made_above, mut identities) = (0, 0);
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
            // Constant else-branches too: `ite(f, true, false)` is `f` itself, and
            // `ite(f, true, true)` is not.
            let h = match round % 5 {
                0 => ff.clone(),
                1 => tt.clone(),
                _ => h,
            };
            if g == tt && h == ff {
                identities += 1;
            }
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
        assert!(
            identities > 10,
            "ite(f, true, false) met {identities} times"
        );
    }
}
