//! Orders of the fluents' BDD variables.
//!
//! The order matters enormously for large fluent sets: a guard such as "every brick of column
//! c is removed" is linear in size when the bricks of one column are adjacent, and can be
//! exponential when they are interleaved with unrelated fluents.
//!
//! - [`VariableOrder::FirstAppearance`] (default): left to right in the formula.
//! - [`VariableOrder::Given`]: the user's list (it must contain every atom; extra names are kept).
//! - [`VariableOrder::Clustered`]: a heuristic keeping related fluents together: fluents are
//!   grouped by the smallest temporal subformula (a "clause") that contains them, clauses taken
//!   in order of first appearance, and within a clause by first appearance; a fluent shared by
//!   several clauses is placed with the first one. For conjunctions of local rules (Breakout's
//!   column rules, Sapientino's per-colour clauses) this puts each rule's fluents side by side.

use rustc_hash::{FxHashMap, FxHashSet};

use super::TranslateError;
use crate::syntax::{Arena, Formula, Node};

/// How to order the fluents.
#[derive(Clone, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum VariableOrder {
    /// Left to right in the formula.
    #[default]
    FirstAppearance,
    /// Exactly this list.
    Given(Vec<String>),
    /// Related fluents together (see the module documentation).
    Clustered,
}

impl VariableOrder {
    /// The fluent names of `f` in this order.
    pub fn arrange(&self, arena: &Arena, f: Formula) -> Result<Vec<String>, TranslateError> {
        let atoms: Vec<String> = arena
            .atoms(f)
            .into_iter()
            .map(|a| arena.atom_name(a).to_owned())
            .collect();
        match self {
            VariableOrder::FirstAppearance => Ok(atoms),
            VariableOrder::Given(list) => {
                let listed: FxHashSet<&str> = list.iter().map(String::as_str).collect();
                if let Some(missing) = atoms.iter().find(|a| !listed.contains(a.as_str())) {
                    return Err(TranslateError::UnknownFluent(missing.clone()));
                }
                Ok(list.clone())
            }
            VariableOrder::Clustered => Ok(clustered(arena, f)),
        }
    }
}

fn is_temporal(node: &Node) -> bool {
    !(node.is_propositional_node() || matches!(node, Node::Tt | Node::Ff))
}

fn clustered(arena: &Arena, f: Formula) -> Vec<String> {
    // The clauses: the outermost temporal subformulas below the top Boolean structure, in order.
    let mut clauses = Vec::new();
    let mut stack = vec![f];
    let mut seen = FxHashSet::default();
    while let Some(g) = stack.pop() {
        if !seen.insert(g) {
            continue;
        }
        if is_temporal(arena.node(g)) {
            clauses.push(g);
        } else {
            let kids = arena.children(g);
            if kids.is_empty() {
                clauses.push(g);
            }
            stack.extend(kids.into_iter().rev());
        }
    }
    let mut placed: FxHashMap<String, usize> = FxHashMap::default();
    let mut out = Vec::new();
    for c in clauses {
        // Within a clause, atoms of one propositional subformula stay together too: a
        // post-order over the clause meets them consecutively.
        for a in arena.atoms(c) {
            let name = arena.atom_name(a).to_owned();
            if !placed.contains_key(&name) {
                placed.insert(name.clone(), out.len());
                out.push(name);
            }
        }
    }
    out
}
