//! Walks over an [`Arena`]'s formulas and regular expressions and the structural questions
//! answered by them: children, sub-terms in post-order, atoms, tree size, past/future
//! classification.
//!
//! Every walk uses an explicit stack, never recursion: formulas and regular expressions can be
//! nested deeper than the call stack allows (the parser accepts up to
//! [`crate::syntax::MAX_DEPTH`], and programs build deeper ones). The post-order walks
//! ([`Arena::subformulas`], [`Arena::subregexes`]) share one generic walk and visit each
//! distinct (hash-consed) node once: O(distinct nodes + edges) time and memory. [`Arena::size`]
//! counts tree occurrences, memoized per distinct node, so it is linear in the DAG even when
//! the tree is exponentially larger.

use std::hash::Hash;

use rustc_hash::{FxHashMap, FxHashSet};

use super::{Arena, Atom, Formula, Node, Regex, RegexNode};

/// Every node reachable from `root`, each once, children before parents (children in the order
/// `children` gives them). `children(n, out)` appends the children of `n` to `out`.
fn post_order<T: Copy + Eq + Hash>(root: T, mut children: impl FnMut(T, &mut Vec<T>)) -> Vec<T> {
    let mut seen = FxHashSet::default();
    let mut order = Vec::new();
    let mut kids = Vec::new();
    let mut stack = vec![(root, false)];
    while let Some((n, expanded)) = stack.pop() {
        if expanded {
            order.push(n);
            continue;
        }
        if !seen.insert(n) {
            continue;
        }
        stack.push((n, true));
        kids.clear();
        children(n, &mut kids);
        // Reversed, so that the first child is popped (and finished) first.
        stack.extend(
            kids.iter()
                .rev()
                .filter(|k| !seen.contains(*k))
                .map(|&k| (k, false)),
        );
    }
    order
}

impl Arena {
    /// The direct children of a formula (regular expressions of LDLf modalities excluded; see
    /// [`Arena::regex_formulas`]).
    pub fn children(&self, f: Formula) -> Vec<Formula> {
        use Node::*;
        match self.node(f) {
            Atom(_) | True | False | Tt | Ff | Last | End | Start => vec![],
            Not(a)
            | Next(a)
            | WeakNext(a)
            | Eventually(a)
            | Always(a)
            | Yesterday(a)
            | WeakYesterday(a)
            | Once(a)
            | Historically(a)
            | Diamond(_, a)
            | Box(_, a) => vec![*a],
            And(cs) | Or(cs) => cs.to_vec(),
            Implies(a, b)
            | Equiv(a, b)
            | Xor(a, b)
            | Until(a, b)
            | Release(a, b)
            | WeakUntil(a, b)
            | StrongRelease(a, b)
            | Since(a, b) => vec![*a, *b],
        }
    }

    /// The formulas that occur directly in a regular expression (letters and tests), left to
    /// right, once per occurrence.
    pub fn regex_formulas(&self, r: Regex) -> Vec<Formula> {
        let mut out = Vec::new();
        // An explicit stack: regular expressions can be nested deeper than the call stack allows.
        let mut stack = vec![r];
        while let Some(r) = stack.pop() {
            match self.regex_node(r) {
                RegexNode::Letter(f) | RegexNode::Test(f) => out.push(*f),
                RegexNode::Seq(a, b) | RegexNode::Choice(a, b) => {
                    stack.push(*b);
                    stack.push(*a);
                }
                RegexNode::Star(a) => stack.push(*a),
            }
        }
        out
    }

    /// Every regular expression reachable from `r` (itself included, not through the formulas
    /// of tests), each once, children before parents: the order in which to rebuild `r` bottom
    /// up without recursion.
    ///
    /// ```
    /// use bolt::syntax::{Arena, RegexNode};
    /// let mut arena = bolt::syntax::Arena::new();
    /// let a = arena.atom_formula("a");
    /// let letter = arena.intern_regex(RegexNode::Letter(a));
    /// let star = arena.intern_regex(RegexNode::Star(letter));
    /// let seq = arena.intern_regex(RegexNode::Seq(star, letter));
    /// assert_eq!(arena.subregexes(seq), [letter, star, seq]);
    /// ```
    pub fn subregexes(&self, r: Regex) -> Vec<Regex> {
        post_order(r, |g, kids| match self.regex_node(g) {
            RegexNode::Letter(_) | RegexNode::Test(_) => {}
            RegexNode::Seq(a, b) | RegexNode::Choice(a, b) => kids.extend([*a, *b]),
            RegexNode::Star(a) => kids.push(*a),
        })
    }

    /// Every formula reachable from `f` (itself included, through regular expressions too),
    /// each once, children before parents.
    pub fn subformulas(&self, f: Formula) -> Vec<Formula> {
        post_order(f, |g, kids| {
            kids.extend(self.children(g));
            if let Node::Diamond(r, _) | Node::Box(r, _) = self.node(g) {
                kids.extend(self.regex_formulas(*r));
            }
        })
    }

    /// The atoms of `f` in order of first appearance (left to right).
    ///
    /// ```
    /// let mut arena = bolt::syntax::Arena::new();
    /// let (b, a) = (arena.atom_formula("b"), arena.atom_formula("a"));
    /// let f = arena.until(b, a);
    /// let names: Vec<_> = arena.atoms(f).into_iter().map(|x| arena.atom_name(x).to_owned()).collect();
    /// assert_eq!(names, ["b", "a"]);
    /// ```
    pub fn atoms(&self, f: Formula) -> Vec<Atom> {
        let mut seen = FxHashSet::default();
        let mut out = Vec::new();
        for g in self.subformulas(f) {
            if let Node::Atom(a) = self.node(g)
                && seen.insert(*a)
            {
                out.push(*a);
            }
        }
        // `subformulas` is a post-order, which visits leaves left to right.
        out
    }

    /// The size of `f` as a tree: the number of operators and leaves, counting shared
    /// subformulas once per occurrence (regular expressions included), saturating at `u64::MAX`.
    pub fn size(&self, f: Formula) -> u64 {
        let mut memo: FxHashMap<Formula, u64> = FxHashMap::default();
        for g in self.subformulas(f) {
            let own: u64 = match self.node(g) {
                Node::Diamond(r, _) | Node::Box(r, _) => self.regex_size(*r, &memo),
                _ => 0,
            };
            let kids: u64 = self
                .children(g)
                .iter()
                .fold(0u64, |acc, k| acc.saturating_add(memo[k]));
            memo.insert(g, own.saturating_add(kids).saturating_add(1));
        }
        memo[&f]
    }

    fn regex_size(&self, r: Regex, memo: &FxHashMap<Formula, u64>) -> u64 {
        let mut sizes: FxHashMap<Regex, u64> = FxHashMap::default();
        for g in self.subregexes(r) {
            let size = match self.regex_node(g) {
                RegexNode::Letter(f) | RegexNode::Test(f) => memo[f],
                RegexNode::Seq(a, b) | RegexNode::Choice(a, b) => sizes[a].saturating_add(sizes[b]),
                RegexNode::Star(a) => sizes[a],
            };
            sizes.insert(g, size.saturating_add(1));
        }
        sizes[&r]
    }

    /// True when `f` contains a past operator (`Y WY S O H start`).
    pub fn has_past(&self, f: Formula) -> bool {
        self.subformulas(f).into_iter().any(|g| {
            matches!(
                self.node(g),
                Node::Yesterday(_)
                    | Node::WeakYesterday(_)
                    | Node::Since(..)
                    | Node::Once(_)
                    | Node::Historically(_)
                    | Node::Start
            )
        })
    }

    /// True when `f` contains a future temporal operator, an LDLf modality, `last` or `end`.
    pub fn has_future(&self, f: Formula) -> bool {
        self.subformulas(f).into_iter().any(|g| {
            matches!(
                self.node(g),
                Node::Next(_)
                    | Node::WeakNext(_)
                    | Node::Until(..)
                    | Node::Release(..)
                    | Node::WeakUntil(..)
                    | Node::StrongRelease(..)
                    | Node::Eventually(_)
                    | Node::Always(_)
                    | Node::Diamond(..)
                    | Node::Box(..)
                    | Node::Last
                    | Node::End
            )
        })
    }

    /// Pure past (`docs/semantics.md`): at least one past operator and no future one. A pure-past
    /// formula holds on a non-empty trace iff it holds at its last position.
    pub fn is_pure_past(&self, f: Formula) -> bool {
        self.has_past(f) && !self.has_future(f)
    }

    /// True when `f` is propositional: atoms, `true`, `false` and Boolean connectives only.
    pub fn is_propositional(&self, f: Formula) -> bool {
        self.subformulas(f)
            .into_iter()
            .all(|g| self.node(g).is_propositional_node())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_counts_tree_occurrences() {
        let mut ar = Arena::new();
        let a = ar.atom_formula("a");
        let na = ar.not(a);
        let f = ar.until(na, na);
        assert_eq!(ar.size(f), 5);
    }

    #[test]
    fn pure_past_classification() {
        let mut ar = Arena::new();
        let a = ar.atom_formula("a");
        let ya = ar.yesterday(a);
        assert!(ar.is_pure_past(ya));
        assert!(!ar.is_pure_past(a));
        let fya = ar.eventually(ya);
        assert!(!ar.is_pure_past(fya));
        assert!(ar.is_propositional(a));
    }

    #[test]
    fn deep_formula_traversal_does_not_overflow() {
        let mut ar = Arena::new();
        let mut f = ar.atom_formula("a");
        for _ in 0..200_000 {
            f = ar.not(f);
        }
        assert_eq!(ar.size(f), 200_001);
        assert_eq!(ar.atoms(f).len(), 1);
    }
}
