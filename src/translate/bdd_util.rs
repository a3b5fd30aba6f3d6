//! Small BDD helpers for the translator: canonical sub-diagrams and path decomposition.
//!
//! biodivine's `Bdd` is an owned node vector whose equality is structural. The translator keeps
//! its states as BDDs and interns them by equality, so every state BDD is rebuilt here in one
//! fixed layout (terminals first, then a depth-first post-order visiting low before high): two
//! BDDs of the same function then have identical vectors whatever operations produced them.

use biodivine_lib_bdd::{Bdd, BddNode, BddPointer};

/// The function rooted at `root` inside `bdd`, as a standalone BDD in canonical layout.
/// Cost: O(size of the sub-diagram).
pub(crate) fn canonical_at(bdd: &Bdd, root: BddPointer) -> Bdd {
    let nodes = bdd.clone().to_nodes();
    let zero = nodes[0];
    if root.is_zero() {
        return Bdd::from_nodes(&[zero]).unwrap_or_else(|_| bdd.clone());
    }
    let one = if nodes.len() > 1 {
        nodes[1]
    } else {
        BddNode::mk_one(zero.var.to_index() as u16)
    };
    let mut out: Vec<BddNode> = vec![zero, one];
    if root.is_one() {
        return Bdd::from_nodes(&out).unwrap_or_else(|_| bdd.clone());
    }
    let mut new_index: Vec<u32> = vec![u32::MAX; nodes.len()];
    new_index[0] = 0;
    new_index[1] = 1;
    let mut stack: Vec<(BddPointer, bool)> = vec![(root, false)];
    while let Some((p, expanded)) = stack.pop() {
        let i = p.to_index();
        if new_index[i] != u32::MAX {
            continue;
        }
        let n = nodes[i];
        if expanded {
            let lo = BddPointer::from_index(new_index[n.low_link.to_index()] as usize);
            let hi = BddPointer::from_index(new_index[n.high_link.to_index()] as usize);
            new_index[i] = out.len() as u32;
            out.push(BddNode::mk_node(n.var, lo, hi));
        } else {
            stack.push((p, true));
            // Pushed high first so that low is finished first: low-before-high post-order.
            if new_index[n.high_link.to_index()] == u32::MAX {
                stack.push((n.high_link, false));
            }
            if new_index[n.low_link.to_index()] == u32::MAX {
                stack.push((n.low_link, false));
            }
        }
    }
    Bdd::from_nodes(&out).unwrap_or_else(|_| bdd.clone())
}

/// The canonical layout of a whole BDD.
pub(crate) fn canonical(bdd: &Bdd) -> Bdd {
    canonical_at(bdd, bdd.root_pointer())
}

/// Split `bdd` at the first node whose variable index is `>= boundary` (or a terminal): returns,
/// for every such boundary node, the set of assignments of the variables `< boundary` that lead
/// to it, as a BDD built by `literal(var_index, value)` in the caller's variable set.
///
/// The boundary nodes of a reduced BDD are pairwise different functions, so the returned guards
/// are pairwise disjoint and cover every assignment. Cost: O(nodes above the boundary) BDD
/// operations on guards.
pub(crate) fn split_at_level(
    bdd: &Bdd,
    boundary: usize,
    tt: &Bdd,
    literal: impl Fn(usize, bool) -> Bdd,
) -> Vec<(BddPointer, Bdd)> {
    let size = bdd.size();
    let root = bdd.root_pointer();
    let is_inner = |p: BddPointer| !p.is_terminal() && bdd.var_of(p).to_index() < boundary;
    let mut guard: Vec<Option<Bdd>> = vec![None; size];
    guard[root.to_index()] = Some(tt.clone());
    let mut boundaries: Vec<BddPointer> = Vec::new();
    // Node vectors are in post-order (children before parents), so walking indices downwards
    // meets every parent before its children and a node's guard is complete when it is reached.
    for i in (0..size).rev() {
        let p = BddPointer::from_index(i);
        let Some(g) = guard[i].take() else { continue };
        if is_inner(p) {
            let var = bdd.var_of(p).to_index();
            for (child, value) in [(bdd.low_link_of(p), false), (bdd.high_link_of(p), true)] {
                let part = g.and(&literal(var, value));
                let slot = &mut guard[child.to_index()];
                *slot = Some(match slot.take() {
                    Some(old) => old.or(&part),
                    None => part,
                });
            }
        } else {
            boundaries.push(p);
            guard[i] = Some(g);
        }
    }
    boundaries
        .into_iter()
        .filter_map(|p| guard[p.to_index()].take().map(|g| (p, g)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use biodivine_lib_bdd::BddVariableSet;

    #[test]
    fn canonical_layout_is_independent_of_construction() {
        let vars = BddVariableSet::new_anonymous(4);
        let v = vars.variables();
        let a = vars.mk_var(v[0]);
        let b = vars.mk_var(v[1]);
        let c = vars.mk_var(v[3]);
        let f1 = a.and(&b).or(&c);
        let f2 = c.or(&b.and(&a)).not().not();
        let f3 = a.not().or(&b.not()).not().or(&c);
        assert_eq!(canonical(&f1), canonical(&f2));
        assert_eq!(canonical(&f1), canonical(&f3));
        assert_eq!(canonical(&f1).size(), f1.size());
    }

    #[test]
    fn split_gives_disjoint_complete_guards_to_each_cofactor() {
        let vars = BddVariableSet::new_anonymous(4);
        let v = vars.variables();
        let lit = |i: usize, b: bool| vars.mk_literal(v[i], b);
        // (x0 & s2) | (!x0 & x1 & s3): boundary at variable 2.
        let f = lit(0, true)
            .and(&lit(2, true))
            .or(&lit(0, false).and(&lit(1, true)).and(&lit(3, true)));
        let parts = split_at_level(&f, 2, &vars.mk_true(), lit);
        assert_eq!(parts.len(), 3);
        let mut union = vars.mk_false();
        for (i, (_, g)) in parts.iter().enumerate() {
            for (_, h) in &parts[..i] {
                assert!(g.and(h).is_false());
            }
            union = union.or(g);
        }
        assert!(union.is_true());
        for (p, g) in &parts {
            let sub = canonical_at(&f, *p);
            let w = g.sat_witness().unwrap();
            let restricted = f.restrict(&[(v[0], w.value(v[0])), (v[1], w.value(v[1]))]);
            assert_eq!(canonical(&restricted), sub);
        }
    }
}
