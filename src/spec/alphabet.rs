//! The one alphabet of a spec document: which fluents its DFAs read, in which BDD variable
//! order.
//!
//! Every formula of a document is translated over the same alphabet, so that all its DFAs read
//! the same letters (the monitor of `bolt check` steps them together, the bolt senses one
//! environment for all of them): every declared fluent, used or not, arranged by the variable
//! order. For [`VariableOrder::FirstAppearance`] that is declaration order (a fluent first
//! appears in the document where it is declared); for [`VariableOrder::Given`] the given list
//! (which must name every fluent the formulas use) followed by the other declared fluents; for
//! [`VariableOrder::Clustered`] the clusters of the formulas, in document order, followed by
//! the unused fluents. A lone formula is the document that declares exactly its atoms, in first
//! appearance, so the rule gives it what [`VariableOrder::arrange`] gives. Cost: linear in the
//! formulas and the fluents.

use rustc_hash::FxHashSet;

use super::Spec;
use crate::alphabet::Alphabet;
use crate::syntax::{Arena, Formula};
use crate::translate::{TranslateError, VariableOrder};

/// The fluents of `formulas`' DFAs in variable order, when the document declares `fluents` (in
/// declaration order; for a lone formula, its atoms in first appearance).
///
/// ```
/// use bolt::spec::{Spec, fluent_order};
/// use bolt::translate::VariableOrder;
/// let spec = Spec::parse("fluent a, b, c;\nformula f reward 1: F (c & b);", &[]).unwrap();
/// let ids: Vec<_> = spec.formulas.iter().map(|f| f.formula).collect();
/// let given = VariableOrder::Given(vec!["b".into(), "c".into()]);
/// assert_eq!(fluent_order(&spec.arena, &ids, &spec.fluents, &given).unwrap(), ["b", "c", "a"]);
/// assert_eq!(spec.fluent_order(&VariableOrder::FirstAppearance).unwrap(), ["a", "b", "c"]);
/// ```
pub fn fluent_order(
    arena: &Arena,
    formulas: &[Formula],
    fluents: &[String],
    order: &VariableOrder,
) -> Result<Vec<String>, TranslateError> {
    let mut out: Vec<String> = Vec::with_capacity(fluents.len());
    if !matches!(order, VariableOrder::FirstAppearance) {
        let mut placed: FxHashSet<String> = FxHashSet::default();
        for &f in formulas {
            for name in order.arrange(arena, f)? {
                if placed.insert(name.clone()) {
                    out.push(name);
                }
            }
        }
        out.extend(fluents.iter().filter(|n| !placed.contains(*n)).cloned());
        return Ok(out);
    }
    out.extend(fluents.iter().cloned());
    Ok(out)
}

impl Spec {
    /// The fluents of this document's DFAs in variable order (see the module documentation).
    pub fn fluent_order(&self, order: &VariableOrder) -> Result<Vec<String>, TranslateError> {
        let ids: Vec<Formula> = self.formulas.iter().map(|f| f.formula).collect();
        fluent_order(&self.arena, &ids, &self.fluents, order)
    }

    /// The alphabet of this document's DFAs: [`Spec::fluent_order`] as an [`Alphabet`].
    pub fn alphabet(&self, order: &VariableOrder) -> Result<Alphabet, TranslateError> {
        Ok(Alphabet::new(self.fluent_order(order)?)?)
    }
}
