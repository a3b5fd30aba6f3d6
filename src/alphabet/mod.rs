//! The fluent universe: one BDD variable per fluent, and guards over them.
//!
//! This is the only module that builds fluent BDDs from names. An [`Alphabet`] owns one
//! `BddVariableSet` (anonymous variables, so any fluent name is allowed) and the name ↔ variable
//! map; guards are `Bdd`s over that set. Two automata can only be combined when they share an
//! alphabet with the same names in the same order ([`Alphabet::same_as`]): BDDs of two sets of the
//! same size but another name order would combine silently and wrongly.
//!
//! Evaluating a guard on a valuation walks one root-to-leaf path of the BDD and allocates nothing.

use std::fmt;

use biodivine_lib_bdd::{Bdd, BddPointer, BddVariable, BddVariableSet};
use rustc_hash::FxHashMap;

/// Index of a fluent in an [`Alphabet`].
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct FluentId(pub u16);

impl FluentId {
    /// The index as a `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An error building an alphabet.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum AlphabetError {
    /// The same fluent name was given twice.
    #[error("fluent `{0}` is listed twice")]
    Duplicate(String),
    /// More fluents than BDD variables available.
    #[error("{0} fluents is more than the {max} a BDD variable set can hold", max = u16::MAX - 1)]
    TooMany(usize),
}

/// A finite set of fluents in a fixed order, with one BDD variable each.
///
/// ```
/// use bolt::alphabet::Alphabet;
/// let ab = Alphabet::new(["a", "b"]).unwrap();
/// let a = ab.fluent("a").unwrap();
/// let g = ab.literal(a, true).and(&ab.literal(ab.fluent("b").unwrap(), false));
/// assert!(ab.eval(&g, &[true, false]));
/// assert!(!ab.eval(&g, &[true, true]));
/// assert_eq!(ab.guard_to_string(&g), "a & !b");
/// ```
#[derive(Clone)]
pub struct Alphabet {
    names: Vec<String>,
    index: FxHashMap<String, FluentId>,
    vars: BddVariableSet,
    var_list: Vec<BddVariable>,
}

impl fmt::Debug for Alphabet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("Alphabet").field(&self.names).finish()
    }
}

impl Alphabet {
    /// An alphabet of these fluents, in this order (the BDD variable order).
    pub fn new<S: AsRef<str>>(names: impl IntoIterator<Item = S>) -> Result<Self, AlphabetError> {
        let names: Vec<String> = names.into_iter().map(|s| s.as_ref().to_owned()).collect();
        if names.len() >= u16::MAX as usize {
            return Err(AlphabetError::TooMany(names.len()));
        }
        let mut index = FxHashMap::default();
        for (i, n) in names.iter().enumerate() {
            if index.insert(n.clone(), FluentId(i as u16)).is_some() {
                return Err(AlphabetError::Duplicate(n.clone()));
            }
        }
        let vars = BddVariableSet::new_anonymous(names.len() as u16);
        let var_list = vars.variables();
        Ok(Alphabet {
            names,
            index,
            vars,
            var_list,
        })
    }

    /// Number of fluents.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when there are no fluents.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The fluent names in variable order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The name of a fluent.
    pub fn name(&self, f: FluentId) -> &str {
        &self.names[f.index()]
    }

    /// The fluent of that name.
    pub fn fluent(&self, name: &str) -> Option<FluentId> {
        self.index.get(name).copied()
    }

    /// True when both alphabets have the same fluents in the same order, so their guards mix.
    pub fn same_as(&self, other: &Alphabet) -> bool {
        self.names == other.names
    }

    /// The BDD variable set (for code that builds guards with biodivine directly).
    pub fn variable_set(&self) -> &BddVariableSet {
        &self.vars
    }

    /// The BDD variable of a fluent.
    pub fn variable(&self, f: FluentId) -> BddVariable {
        self.var_list[f.index()]
    }

    /// The guard `true` (every letter).
    pub fn tt(&self) -> Bdd {
        self.vars.mk_true()
    }

    /// The guard `false` (no letter).
    pub fn ff(&self) -> Bdd {
        self.vars.mk_false()
    }

    /// The guard "fluent `f` is `value`".
    pub fn literal(&self, f: FluentId, value: bool) -> Bdd {
        self.vars.mk_literal(self.variable(f), value)
    }

    /// The guard of exactly one letter (a full valuation, `valuation[i]` for fluent `i`).
    pub fn letter(&self, valuation: &[bool]) -> Bdd {
        let mut g = self.tt();
        for (i, &v) in valuation.iter().enumerate().rev() {
            g = g.and(&self.literal(FluentId(i as u16), v));
        }
        g
    }

    /// Does the letter `valuation` (one bool per fluent, in order) satisfy `guard`? Walks one
    /// path of the BDD: O(number of fluents) at most, no allocation.
    pub fn eval(&self, guard: &Bdd, valuation: &[bool]) -> bool {
        eval_bdd(guard, valuation)
    }

    /// A guard as a compact Boolean formula (a disjunction of cubes, not minterms): `a & !b | c`.
    pub fn guard_to_string(&self, guard: &Bdd) -> String {
        if guard.is_true() {
            return "true".into();
        }
        if guard.is_false() {
            return "false".into();
        }
        let cubes: Vec<String> = guard
            .to_optimized_dnf()
            .iter()
            .map(|clause| {
                let lits: Vec<String> = clause
                    .to_values()
                    .into_iter()
                    .map(|(v, b)| {
                        let name = &self.names[v.to_index()];
                        if b { name.clone() } else { format!("!{name}") }
                    })
                    .collect();
                if lits.is_empty() {
                    "true".into()
                } else {
                    lits.join(" & ")
                }
            })
            .collect();
        cubes.join(" | ")
    }

    /// Some letter satisfying `guard`, as a valuation, or `None` when the guard is `false`.
    /// Fluents the guard does not constrain are `false`.
    pub fn some_letter(&self, guard: &Bdd) -> Option<Vec<bool>> {
        let clause = guard.first_clause()?;
        let mut v = vec![false; self.len()];
        for (var, b) in clause.to_values() {
            v[var.to_index()] = b;
        }
        Some(v)
    }
}

/// Evaluate a BDD on a full valuation indexed by variable, walking from the root.
pub(crate) fn eval_bdd(bdd: &Bdd, valuation: &[bool]) -> bool {
    let mut node: BddPointer = bdd.root_pointer();
    loop {
        if let Some(b) = node.as_bool() {
            return b;
        }
        let var = bdd.var_of(node).to_index();
        node = if valuation.get(var).copied().unwrap_or(false) {
            bdd.high_link_of(node)
        } else {
            bdd.low_link_of(node)
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicate_names_are_rejected() {
        assert_eq!(
            Alphabet::new(["a", "a"]).unwrap_err(),
            AlphabetError::Duplicate("a".into())
        );
    }

    #[test]
    fn odd_names_are_fine() {
        let ab = Alphabet::new(["a b", "x&y", "!"]).unwrap();
        assert_eq!(ab.fluent("x&y"), Some(FluentId(1)));
    }

    #[test]
    fn letter_guard_holds_on_exactly_that_letter() {
        let ab = Alphabet::new(["a", "b", "c"]).unwrap();
        let g = ab.letter(&[true, false, true]);
        for bits in 0..8u8 {
            let v: Vec<bool> = (0..3).map(|i| bits >> i & 1 == 1).collect();
            assert_eq!(ab.eval(&g, &v), v == [true, false, true]);
        }
        assert_eq!(ab.some_letter(&g), Some(vec![true, false, true]));
    }
}
