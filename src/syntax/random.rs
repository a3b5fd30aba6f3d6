//! Random formulas and traces for property tests and benchmarks.
//!
//! [`random_formula`] draws a formula over the atoms `p0, p1, …` from the operators a
//! [`RandomConfig`] enables; [`random_trace`] draws letters over given atoms. Both are
//! deterministic functions of the random generator's state, so a seeded `rand_pcg::Pcg64` makes
//! every test reproducible.
//!
//! Coverage: every [`Node`] kind can be drawn when its family is enabled — the constants `true`,
//! `false`, `tt`, `ff` always; `last` and `end` with `future` or `ldlf`; `start` with `past`; all
//! Boolean connectives always; regular expressions with letters, tests (whose formulas may hold
//! anything enabled, modalities and past operators included), sequence, choice and star.
//! Letters of regular expressions are propositional, as the grammar requires.
//!
//! Cost: the formula is a tree of depth at most `max_depth` whose nodes stop with probability
//! 3/10 each, so its expected size stays small for the depths tests use (≤ 8); generation
//! recurses once per level of depth.

use super::{Arena, Atom, Formula, Node, Regex, RegexNode};
use rand::Rng;

/// Which formulas [`random_formula`] draws.
///
/// `future` enables the LTLf future operators (`X[!] WX U R W M F G`) and `last`/`end`; `ldlf`
/// the modalities `<ρ>φ` and `[ρ]φ` (and `last`/`end`); `past` the past operators
/// (`Y WY S O H`) and `start`. With `past` alone the formula is pure past: when the draw has no
/// past operator, it is wrapped in one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RandomConfig {
    /// Number of atoms, named `p0 … p(atoms−1)`; with 0 only constants are drawn as leaves.
    pub atoms: usize,
    /// Maximal nesting depth of operators (0 gives a leaf).
    pub max_depth: usize,
    /// Draw LTLf future operators.
    pub future: bool,
    /// Draw past operators.
    pub past: bool,
    /// Draw LDLf modalities.
    pub ldlf: bool,
}

impl Default for RandomConfig {
    /// Three atoms, depth 4, every family enabled.
    fn default() -> Self {
        RandomConfig {
            atoms: 3,
            max_depth: 4,
            future: true,
            past: true,
            ldlf: true,
        }
    }
}

/// The atoms `p0 … p(count−1)` of `arena`, interned if needed: the atoms of
/// [`random_formula`] with `config.atoms = count`, to pass to [`random_trace`].
pub fn atom_pool(arena: &mut Arena, count: usize) -> Vec<Atom> {
    (0..count).map(|k| arena.atom(&format!("p{k}"))).collect()
}

/// A random formula of `arena` drawn as `config` says.
///
/// ```
/// use bolt::syntax::Arena;
/// use bolt::syntax::random::{RandomConfig, random_formula};
/// use rand::SeedableRng;
/// let mut arena = Arena::new();
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
/// let config = RandomConfig { atoms: 2, max_depth: 3, future: false, past: true, ldlf: false };
/// let f = random_formula(&mut arena, &mut rng, &config);
/// assert!(arena.is_pure_past(f));
/// ```
pub fn random_formula(arena: &mut Arena, rng: &mut impl Rng, config: &RandomConfig) -> Formula {
    let atoms = atom_pool(arena, config.atoms);
    let mut g = Generator {
        arena,
        rng,
        config,
        atoms,
    };
    let f = g.formula(config.max_depth);
    if config.past && !config.future && !config.ldlf && !g.arena.is_pure_past(f) {
        return g.past_unary(f);
    }
    f
}

/// A random trace of `len` letters, each atom of `atoms` in each letter with probability 1/2.
///
/// ```
/// use bolt::syntax::Arena;
/// use bolt::syntax::random::{atom_pool, random_trace};
/// use rand::SeedableRng;
/// let mut arena = Arena::new();
/// let atoms = atom_pool(&mut arena, 2);
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
/// let trace = random_trace(&mut rng, &atoms, 5);
/// assert_eq!(trace.len(), 5);
/// assert!(trace.iter().flatten().all(|a| atoms.contains(a)));
/// ```
pub fn random_trace(rng: &mut impl Rng, atoms: &[Atom], len: usize) -> Vec<Vec<Atom>> {
    (0..len)
        .map(|_| {
            atoms
                .iter()
                .copied()
                .filter(|_| rng.random_bool(0.5))
                .collect()
        })
        .collect()
}

#[derive(Clone, Copy)]
enum Op {
    Not,
    And,
    Or,
    Implies,
    Equiv,
    Xor,
    Next,
    WeakNext,
    Until,
    Release,
    WeakUntil,
    StrongRelease,
    Eventually,
    Always,
    Diamond,
    Box,
    Yesterday,
    WeakYesterday,
    Since,
    Once,
    Historically,
}

const BOOLEAN: [Op; 6] = [Op::Not, Op::And, Op::Or, Op::Implies, Op::Equiv, Op::Xor];
const FUTURE: [Op; 8] = [
    Op::Next,
    Op::WeakNext,
    Op::Until,
    Op::Release,
    Op::WeakUntil,
    Op::StrongRelease,
    Op::Eventually,
    Op::Always,
];
const LDLF: [Op; 2] = [Op::Diamond, Op::Box];
const PAST: [Op; 5] = [
    Op::Yesterday,
    Op::WeakYesterday,
    Op::Since,
    Op::Once,
    Op::Historically,
];

struct Generator<'a, R> {
    arena: &'a mut Arena,
    rng: &'a mut R,
    config: &'a RandomConfig,
    atoms: Vec<Atom>,
}

impl<R: Rng> Generator<'_, R> {
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.rng.random_range(0..items.len())]
    }

    fn leaf(&mut self) -> Formula {
        if !self.atoms.is_empty() && self.rng.random_bool(0.6) {
            let a = self.atoms[self.rng.random_range(0..self.atoms.len())];
            return self.arena.intern(Node::Atom(a));
        }
        let mut leaves = vec![Node::True, Node::False, Node::Tt, Node::Ff];
        if self.config.future || self.config.ldlf {
            leaves.extend([Node::Last, Node::End]);
        }
        if self.config.past {
            leaves.push(Node::Start);
        }
        let node = leaves.swap_remove(self.rng.random_range(0..leaves.len()));
        self.arena.intern(node)
    }

    fn formula(&mut self, depth: usize) -> Formula {
        if depth == 0 || self.rng.random_bool(0.3) {
            return self.leaf();
        }
        let mut ops: Vec<Op> = BOOLEAN.to_vec();
        if self.config.future {
            ops.extend(FUTURE);
        }
        if self.config.ldlf {
            ops.extend(LDLF);
        }
        if self.config.past {
            ops.extend(PAST);
        }
        let op = self.pick(&ops);
        let d = depth - 1;
        match op {
            Op::Not => {
                let a = self.formula(d);
                self.arena.not(a)
            }
            Op::And | Op::Or => {
                let k = self.rng.random_range(2..=3);
                let cs: Vec<Formula> = (0..k).map(|_| self.formula(d)).collect();
                if matches!(op, Op::And) {
                    self.arena.and(cs)
                } else {
                    self.arena.or(cs)
                }
            }
            Op::Diamond | Op::Box => {
                let r = self.regex(d.min(3), d);
                let a = self.formula(d);
                if matches!(op, Op::Diamond) {
                    self.arena.diamond(r, a)
                } else {
                    self.arena.box_(r, a)
                }
            }
            Op::Next
            | Op::WeakNext
            | Op::Eventually
            | Op::Always
            | Op::Yesterday
            | Op::WeakYesterday
            | Op::Once
            | Op::Historically => {
                let a = self.formula(d);
                self.arena.intern(match op {
                    Op::Next => Node::Next(a),
                    Op::WeakNext => Node::WeakNext(a),
                    Op::Eventually => Node::Eventually(a),
                    Op::Always => Node::Always(a),
                    Op::Yesterday => Node::Yesterday(a),
                    Op::WeakYesterday => Node::WeakYesterday(a),
                    Op::Once => Node::Once(a),
                    _ => Node::Historically(a),
                })
            }
            Op::Implies
            | Op::Equiv
            | Op::Xor
            | Op::Until
            | Op::Release
            | Op::WeakUntil
            | Op::StrongRelease
            | Op::Since => {
                let a = self.formula(d);
                let b = self.formula(d);
                self.arena.intern(match op {
                    Op::Implies => Node::Implies(a, b),
                    Op::Equiv => Node::Equiv(a, b),
                    Op::Xor => Node::Xor(a, b),
                    Op::Until => Node::Until(a, b),
                    Op::Release => Node::Release(a, b),
                    Op::WeakUntil => Node::WeakUntil(a, b),
                    Op::StrongRelease => Node::StrongRelease(a, b),
                    _ => Node::Since(a, b),
                })
            }
        }
    }

    /// A regular expression of depth at most `depth` whose tests have depth below `test_depth`.
    fn regex(&mut self, depth: usize, test_depth: usize) -> Regex {
        if depth == 0 || self.rng.random_bool(0.35) {
            let node = if self.rng.random_bool(0.7) {
                RegexNode::Letter(self.propositional(2))
            } else {
                RegexNode::Test(self.formula(test_depth.saturating_sub(1)))
            };
            return self.arena.intern_regex(node);
        }
        let d = depth - 1;
        let node = match self.rng.random_range(0..3) {
            0 => RegexNode::Seq(self.regex(d, test_depth), self.regex(d, test_depth)),
            1 => RegexNode::Choice(self.regex(d, test_depth), self.regex(d, test_depth)),
            _ => RegexNode::Star(self.regex(d, test_depth)),
        };
        self.arena.intern_regex(node)
    }

    /// A propositional formula (a letter of a regular expression).
    fn propositional(&mut self, depth: usize) -> Formula {
        if depth == 0 || self.rng.random_bool(0.4) {
            if !self.atoms.is_empty() && self.rng.random_bool(0.8) {
                let a = self.atoms[self.rng.random_range(0..self.atoms.len())];
                return self.arena.intern(Node::Atom(a));
            }
            let node = if self.rng.random_bool(0.7) {
                Node::True
            } else {
                Node::False
            };
            return self.arena.intern(node);
        }
        let d = depth - 1;
        let op = self.pick(&BOOLEAN);
        match op {
            Op::Not => {
                let a = self.propositional(d);
                self.arena.not(a)
            }
            _ => {
                let a = self.propositional(d);
                let b = self.propositional(d);
                match op {
                    Op::And => self.arena.and2(a, b),
                    Op::Or => self.arena.or2(a, b),
                    Op::Implies => self.arena.implies(a, b),
                    Op::Equiv => self.arena.equiv(a, b),
                    _ => self.arena.xor(a, b),
                }
            }
        }
    }

    fn past_unary(&mut self, f: Formula) -> Formula {
        let node = match self.rng.random_range(0..4) {
            0 => Node::Yesterday(f),
            1 => Node::WeakYesterday(f),
            2 => Node::Once(f),
            _ => Node::Historically(f),
        };
        self.arena.intern(node)
    }
}
