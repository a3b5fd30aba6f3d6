//! Small BDD helpers: canonical sub-diagrams.
//!
//! biodivine's `Bdd` is an owned node vector whose equality is structural. Guards and states that are
//! compared or hashed are rebuilt here in one
//! fixed layout (terminals first, then a depth-first post-order visiting low before high): two
//! BDDs of the same function then have identical vectors whatever operations produced them.

use biodivine_lib_bdd::{Bdd, BddNode, BddPointer};

/// The function rooted at `root` in a reduced node vector (the zero terminal at 0, the one
/// terminal at 1 if present, children at smaller indices than their parents), as a standalone
/// BDD in canonical layout. Cost: O(nodes below `root`).
pub(crate) fn canonical_nodes(nodes: &[BddNode], root: BddPointer) -> Bdd {
    let zero = nodes[0];
    if root.is_zero() {
        return valid(&[zero]);
    }
    let one = if nodes.len() > 1 {
        nodes[1]
    } else {
        BddNode::mk_one(zero.var.to_index() as u16)
    };
    let mut out: Vec<BddNode> = vec![zero, one];
    if root.is_one() {
        return valid(&out);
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
    valid(&out)
}

/// A node vector built here from a valid one keeps biodivine's invariants (terminals first,
/// children before parents, variables increasing downwards), so `from_nodes` cannot fail.
fn valid(nodes: &[BddNode]) -> Bdd {
    Bdd::from_nodes(nodes).expect("a node vector copied from a valid BDD is valid")
}

/// The canonical layout of a whole BDD (used by tests to check that layouts are canonical).
#[cfg(test)]
pub(crate) fn canonical(bdd: &Bdd) -> Bdd {
    canonical_nodes(&bdd.clone().to_nodes(), bdd.root_pointer())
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
}
