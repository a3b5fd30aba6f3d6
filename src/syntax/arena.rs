//! The formula arena: hash-consed formulas and regular expressions with interned atoms.
//!
//! Every formula lives in an [`Arena`] and is named by a [`Formula`], a small copyable id.
//! Structurally equal formulas are interned once, so `==` and hashing on [`Formula`] are O(1)
//! and a formula's id never changes. Ids from two arenas must never be mixed: an id only means
//! something in the arena that made it (there is no global arena, by design).
//!
//! Invariants kept by the constructors:
//! - `And` and `Or` are n-ary with at least two children, flattened (no `And` child of an `And`),
//!   duplicate children removed, children in first-appearance order (so printing keeps the
//!   user's order and the printed text parses back to the same id);
//! - nothing else is rewritten: constants, negations and temporal operators are kept as written.
//!   Simplification is a separate pass ([`crate::syntax::simplify`]).

use rustc_hash::FxHashMap;

/// An interned atom (fluent name) of an [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Atom(pub(crate) u32);

impl Atom {
    /// The index of this atom in its arena (atoms are numbered 0, 1, … in interning order).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A hash-consed formula of an [`Arena`]: equal ids mean structurally equal formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Formula(pub(crate) u32);

impl Formula {
    /// The index of this formula in its arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A hash-consed LDLf regular expression of an [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Regex(pub(crate) u32);

impl Regex {
    /// The index of this regular expression in its arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One formula node. The semantics of each variant is the table of `docs/semantics.md`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A fluent: true at `i` iff `i < n` and the fluent is in the letter `ℓi`.
    Atom(Atom),
    /// Propositional `true`: holds at `i < n` (needs a letter).
    True,
    /// Propositional `false`: never holds.
    False,
    /// Logical `tt`: holds everywhere, the end included.
    Tt,
    /// Logical `ff`: never holds.
    Ff,
    /// `last`: `i = n − 1`.
    Last,
    /// `end`: `i = n`.
    End,
    /// `start` / `first`: `i = 0`.
    Start,
    /// `!φ`.
    Not(Formula),
    /// `φ1 & … & φk`, k ≥ 2.
    And(Box<[Formula]>),
    /// `φ1 | … | φk`, k ≥ 2.
    Or(Box<[Formula]>),
    /// `φ -> ψ`.
    Implies(Formula, Formula),
    /// `φ <-> ψ`.
    Equiv(Formula, Formula),
    /// `φ ^ ψ`.
    Xor(Formula, Formula),
    /// Strong next `X[!] φ`.
    Next(Formula),
    /// Weak next `WX φ` (plain `X` and `N` in the default dialect).
    WeakNext(Formula),
    /// `φ U ψ`.
    Until(Formula, Formula),
    /// `φ R ψ` (also `V`).
    Release(Formula, Formula),
    /// `φ W ψ`.
    WeakUntil(Formula, Formula),
    /// `φ M ψ`.
    StrongRelease(Formula, Formula),
    /// `F φ`.
    Eventually(Formula),
    /// `G φ`.
    Always(Formula),
    /// LDLf `<ρ>φ`.
    Diamond(Regex, Formula),
    /// LDLf `[ρ]φ`.
    Box(Regex, Formula),
    /// `Y φ`.
    Yesterday(Formula),
    /// `WY φ`.
    WeakYesterday(Formula),
    /// `φ S ψ`.
    Since(Formula, Formula),
    /// `O φ`.
    Once(Formula),
    /// `H φ`.
    Historically(Formula),
}

impl Node {
    /// Whether this node is an atom, `true`, `false` or a Boolean connective: a formula is
    /// propositional when all its nodes are ([`Arena::is_propositional`]).
    ///
    /// ```
    /// use bolt::syntax::{Arena, Node};
    /// let mut arena = Arena::new();
    /// let a = arena.atom_formula("a");
    /// let fa = arena.eventually(a);
    /// assert!(arena.node(a).is_propositional_node());
    /// assert!(!arena.node(fa).is_propositional_node());
    /// ```
    pub fn is_propositional_node(&self) -> bool {
        matches!(
            self,
            Node::Atom(_)
                | Node::True
                | Node::False
                | Node::Not(_)
                | Node::And(_)
                | Node::Or(_)
                | Node::Implies(..)
                | Node::Equiv(..)
                | Node::Xor(..)
        )
    }
}

/// One regular-expression node of LDLf.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum RegexNode {
    /// A propositional formula read as one letter.
    Letter(Formula),
    /// A test `φ?`.
    Test(Formula),
    /// `ρ ; σ`.
    Seq(Regex, Regex),
    /// `ρ + σ`.
    Choice(Regex, Regex),
    /// `ρ*`.
    Star(Regex),
}

/// Owner of formulas, regular expressions and atom names.
///
/// ```
/// use bolt::syntax::{Arena, Node};
/// let mut arena = Arena::new();
/// let a = arena.atom_formula("a");
/// let b = arena.atom_formula("b");
/// let f1 = arena.until(a, b);
/// let f2 = arena.until(a, b);
/// assert_eq!(f1, f2); // hash-consed: one node
/// assert!(matches!(arena.node(f1), Node::Until(..)));
/// ```
#[derive(Default, Clone)]
pub struct Arena {
    nodes: Vec<Node>,
    index: FxHashMap<Node, Formula>,
    regexes: Vec<RegexNode>,
    regex_index: FxHashMap<RegexNode, Regex>,
    atom_names: Vec<String>,
    atom_index: FxHashMap<String, Atom>,
}

impl Arena {
    /// An empty arena.
    pub fn new() -> Self {
        Self::default()
    }

    /// Intern a fluent name.
    pub fn atom(&mut self, name: &str) -> Atom {
        if let Some(&a) = self.atom_index.get(name) {
            return a;
        }
        let a = Atom(self.atom_names.len() as u32);
        self.atom_names.push(name.to_owned());
        self.atom_index.insert(name.to_owned(), a);
        a
    }

    /// The atom of that name, if it was interned.
    pub fn find_atom(&self, name: &str) -> Option<Atom> {
        self.atom_index.get(name).copied()
    }

    /// The name of an atom.
    pub fn atom_name(&self, atom: Atom) -> &str {
        &self.atom_names[atom.index()]
    }

    /// Number of atoms interned so far.
    pub fn atom_count(&self) -> usize {
        self.atom_names.len()
    }

    /// Number of formula nodes interned so far.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when no formula has been interned.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node of a formula.
    pub fn node(&self, f: Formula) -> &Node {
        &self.nodes[f.index()]
    }

    /// The node of a regular expression.
    pub fn regex_node(&self, r: Regex) -> &RegexNode {
        &self.regexes[r.index()]
    }

    /// Intern a node as it is (no flattening); prefer the named constructors.
    pub fn intern(&mut self, node: Node) -> Formula {
        if let Some(&f) = self.index.get(&node) {
            return f;
        }
        let f = Formula(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.index.insert(node, f);
        f
    }

    /// Intern a regular-expression node.
    pub fn intern_regex(&mut self, node: RegexNode) -> Regex {
        if let Some(&r) = self.regex_index.get(&node) {
            return r;
        }
        let r = Regex(self.regexes.len() as u32);
        self.regexes.push(node.clone());
        self.regex_index.insert(node, r);
        r
    }

    /// The formula made of one atom.
    pub fn atom_formula(&mut self, name: &str) -> Formula {
        let a = self.atom(name);
        self.intern(Node::Atom(a))
    }

    /// Propositional `true`.
    pub fn true_(&mut self) -> Formula {
        self.intern(Node::True)
    }
    /// Propositional `false`.
    pub fn false_(&mut self) -> Formula {
        self.intern(Node::False)
    }
    /// Logical `tt`.
    pub fn tt(&mut self) -> Formula {
        self.intern(Node::Tt)
    }
    /// Logical `ff`.
    pub fn ff(&mut self) -> Formula {
        self.intern(Node::Ff)
    }
    /// `!f`.
    pub fn not(&mut self, f: Formula) -> Formula {
        self.intern(Node::Not(f))
    }

    /// `f1 & … & fk`, flattened and without duplicates; one child is returned as it is and no
    /// child gives `tt`.
    pub fn and(&mut self, fs: impl IntoIterator<Item = Formula>) -> Formula {
        let children = self.flatten(fs, true);
        match children.len() {
            0 => self.tt(),
            1 => children[0],
            _ => self.intern(Node::And(children.into_boxed_slice())),
        }
    }

    /// `f1 | … | fk`, flattened and without duplicates; one child is returned as it is and no
    /// child gives `ff`.
    pub fn or(&mut self, fs: impl IntoIterator<Item = Formula>) -> Formula {
        let children = self.flatten(fs, false);
        match children.len() {
            0 => self.ff(),
            1 => children[0],
            _ => self.intern(Node::Or(children.into_boxed_slice())),
        }
    }

    fn flatten(&self, fs: impl IntoIterator<Item = Formula>, conj: bool) -> Vec<Formula> {
        let mut out: Vec<Formula> = Vec::new();
        let mut seen = rustc_hash::FxHashSet::default();
        let mut push = |f: Formula, out: &mut Vec<Formula>| {
            if seen.insert(f) {
                out.push(f);
            }
        };
        for f in fs {
            match (self.node(f), conj) {
                (Node::And(cs), true) | (Node::Or(cs), false) => {
                    for &c in cs.iter() {
                        push(c, &mut out);
                    }
                }
                _ => push(f, &mut out),
            }
        }
        out
    }

    /// `a & b`.
    pub fn and2(&mut self, a: Formula, b: Formula) -> Formula {
        self.and([a, b])
    }
    /// `a | b`.
    pub fn or2(&mut self, a: Formula, b: Formula) -> Formula {
        self.or([a, b])
    }
    /// `a -> b`.
    pub fn implies(&mut self, a: Formula, b: Formula) -> Formula {
        self.intern(Node::Implies(a, b))
    }
    /// `a <-> b`.
    pub fn equiv(&mut self, a: Formula, b: Formula) -> Formula {
        self.intern(Node::Equiv(a, b))
    }
    /// `a ^ b`.
    pub fn xor(&mut self, a: Formula, b: Formula) -> Formula {
        self.intern(Node::Xor(a, b))
    }
    /// Strong next `X[!] f`.
    pub fn next(&mut self, f: Formula) -> Formula {
        self.intern(Node::Next(f))
    }
    /// Weak next `WX f`.
    pub fn weak_next(&mut self, f: Formula) -> Formula {
        self.intern(Node::WeakNext(f))
    }
    /// `a U b`.
    pub fn until(&mut self, a: Formula, b: Formula) -> Formula {
        self.intern(Node::Until(a, b))
    }
    /// `a R b`.
    pub fn release(&mut self, a: Formula, b: Formula) -> Formula {
        self.intern(Node::Release(a, b))
    }
    /// `F f`.
    pub fn eventually(&mut self, f: Formula) -> Formula {
        self.intern(Node::Eventually(f))
    }
    /// `G f`.
    pub fn always(&mut self, f: Formula) -> Formula {
        self.intern(Node::Always(f))
    }
    /// `<r> f`.
    pub fn diamond(&mut self, r: Regex, f: Formula) -> Formula {
        self.intern(Node::Diamond(r, f))
    }
    /// `[r] f`.
    pub fn box_(&mut self, r: Regex, f: Formula) -> Formula {
        self.intern(Node::Box(r, f))
    }
    /// `Y f`.
    pub fn yesterday(&mut self, f: Formula) -> Formula {
        self.intern(Node::Yesterday(f))
    }
    /// `a S b`.
    pub fn since(&mut self, a: Formula, b: Formula) -> Formula {
        self.intern(Node::Since(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_nodes() {
        let mut ar = Arena::new();
        let a = ar.atom_formula("a");
        let b = ar.atom_formula("b");
        let x = ar.until(a, b);
        let y = ar.until(a, b);
        assert_eq!(x, y);
        let z = ar.until(b, a);
        assert_ne!(x, z);
    }

    #[test]
    fn and_flattens_and_dedups_in_order() {
        let mut ar = Arena::new();
        let a = ar.atom_formula("a");
        let b = ar.atom_formula("b");
        let c = ar.atom_formula("c");
        let bc = ar.and2(b, c);
        let f = ar.and([a, bc, a]);
        assert_eq!(ar.node(f), &Node::And(vec![a, b, c].into_boxed_slice()));
        assert_eq!(ar.and([a]), a);
    }
}
