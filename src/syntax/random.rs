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
//! [`random_nested`] draws formulas as deep as wanted along one path, for tests of deep
//! formulas.
//!
//! Cost: the formula of [`random_formula`] is a tree of depth at most `max_depth` whose nodes
//! stop with probability 3/10 each, so its expected size stays small for the depths tests use
//! (≤ 8) and grows exponentially beyond; [`random_nested`] is linear in its depth. Generation
//! runs on an explicit stack (no recursion), in the order of draws of a depth-first generator.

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

/// A random formula nested exactly `depth` operators deep along one path, its *spine*: each
/// spine operator is drawn from the families `config` enables, the spine continues through one
/// of its formula operands (drawn at random), and the other operands are drawn as by
/// [`random_formula`]; the spine ends in a random leaf. With `past` alone the formula is pure
/// past, as for [`random_formula`].
///
/// This makes formulas as deep as wanted (a hundred thousand levels and more) whose size stays
/// linear in `depth`: `random_formula` with a large `max_depth` would grow exponentially instead.
/// Cost: linear in the size of the result; nothing recurses.
///
/// ```
/// use bolt::syntax::Arena;
/// use bolt::syntax::random::{RandomConfig, random_nested};
/// use rand::SeedableRng;
/// let mut arena = Arena::new();
/// let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
/// let config = RandomConfig { max_depth: 1, ..RandomConfig::default() };
/// let f = random_nested(&mut arena, &mut rng, &config, 1000);
/// assert!(arena.size(f) > 1000);
/// ```
pub fn random_nested(
    arena: &mut Arena,
    rng: &mut impl Rng,
    config: &RandomConfig,
    depth: usize,
) -> Formula {
    let atoms = atom_pool(arena, config.atoms);
    let mut g = Generator {
        arena,
        rng,
        config,
        atoms,
    };
    let ops = g.ops();
    // Top-down: each spine operator with its other operands and the spine's place among them.
    let mut spine: Vec<(Op, Vec<Formula>, usize, Option<Regex>)> = Vec::with_capacity(depth);
    for _ in 0..depth {
        let op = g.pick(&ops);
        let k = match op {
            Op::And | Op::Or => g.rng.random_range(2..=3),
            _ => op_arity(op),
        };
        let at = g.rng.random_range(0..k);
        let regex = matches!(op, Op::Diamond | Op::Box)
            .then(|| g.regex(config.max_depth.min(3), config.max_depth));
        let others = (1..k).map(|_| g.formula(config.max_depth)).collect();
        spine.push((op, others, at, regex));
    }
    let mut f = g.leaf();
    for (op, mut operands, at, regex) in spine.into_iter().rev() {
        operands.insert(at, f);
        f = combine(g.arena, op, &operands, regex);
    }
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

/// Work of the generator's explicit stack. A draw task makes its random choices when it runs
/// and schedules its operands; the `Build` it schedules below them combines their values.
/// Operands are scheduled so that they run left to right, which makes the sequence of draws that
/// of a recursive depth-first generator.
enum Task {
    Formula(usize),
    /// A regular expression of depth at most `.0` whose tests have depth below `.1`.
    Regex(usize, usize),
    /// A propositional formula (a letter of a regular expression).
    Propositional(usize),
    Build(Make),
}

/// How a `Build` combines the values on top of the stack.
#[derive(Clone, Copy)]
enum Make {
    /// An operator of formulas over `k` formula operands (and a regular expression first, for
    /// a modality).
    Op(Op, usize),
    Seq,
    Choice,
    Star,
    Letter,
    Test,
}

#[derive(Clone, Copy)]
enum Val {
    F(Formula),
    R(Regex),
}

impl<R: Rng> Generator<'_, R> {
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.rng.random_range(0..items.len())]
    }

    fn ops(&self) -> Vec<Op> {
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
        ops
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
        match self.run(Task::Formula(depth)) {
            Val::F(f) => f,
            Val::R(_) => self.arena.tt(),
        }
    }

    fn regex(&mut self, depth: usize, test_depth: usize) -> Regex {
        match self.run(Task::Regex(depth, test_depth)) {
            Val::R(r) => r,
            Val::F(f) => self.arena.intern_regex(RegexNode::Test(f)),
        }
    }

    /// Run `first` and everything it schedules; its value.
    fn run(&mut self, first: Task) -> Val {
        let mut tasks = vec![first];
        let mut vals: Vec<Val> = Vec::new();
        while let Some(task) = tasks.pop() {
            match task {
                Task::Formula(depth) => self.draw_formula(depth, &mut tasks, &mut vals),
                Task::Regex(depth, test_depth) => self.draw_regex(depth, test_depth, &mut tasks),
                Task::Propositional(depth) => self.draw_propositional(depth, &mut tasks, &mut vals),
                Task::Build(make) => {
                    let v = self.build(make, &mut vals);
                    vals.push(v);
                }
            }
        }
        vals.pop().unwrap_or_else(|| Val::F(self.arena.tt()))
    }

    fn draw_formula(&mut self, depth: usize, tasks: &mut Vec<Task>, vals: &mut Vec<Val>) {
        if depth == 0 || self.rng.random_bool(0.3) {
            let f = self.leaf();
            vals.push(Val::F(f));
            return;
        }
        let ops = self.ops();
        let op = self.pick(&ops);
        let d = depth - 1;
        let k = match op {
            Op::And | Op::Or => self.rng.random_range(2..=3),
            _ => op_arity(op),
        };
        tasks.push(Task::Build(Make::Op(op, k)));
        tasks.extend((0..k).map(|_| Task::Formula(d)));
        if matches!(op, Op::Diamond | Op::Box) {
            // The regular expression is drawn before the formula.
            tasks.push(Task::Regex(d.min(3), d));
        }
    }

    fn draw_regex(&mut self, depth: usize, test_depth: usize, tasks: &mut Vec<Task>) {
        if depth == 0 || self.rng.random_bool(0.35) {
            if self.rng.random_bool(0.7) {
                tasks.push(Task::Build(Make::Letter));
                tasks.push(Task::Propositional(2));
            } else {
                tasks.push(Task::Build(Make::Test));
                tasks.push(Task::Formula(test_depth.saturating_sub(1)));
            }
            return;
        }
        let d = depth - 1;
        let (make, k) = match self.rng.random_range(0..3) {
            0 => (Make::Seq, 2),
            1 => (Make::Choice, 2),
            _ => (Make::Star, 1),
        };
        tasks.push(Task::Build(make));
        tasks.extend((0..k).map(|_| Task::Regex(d, test_depth)));
    }

    fn draw_propositional(&mut self, depth: usize, tasks: &mut Vec<Task>, vals: &mut Vec<Val>) {
        if depth == 0 || self.rng.random_bool(0.4) {
            if !self.atoms.is_empty() && self.rng.random_bool(0.8) {
                let a = self.atoms[self.rng.random_range(0..self.atoms.len())];
                vals.push(Val::F(self.arena.intern(Node::Atom(a))));
                return;
            }
            let node = if self.rng.random_bool(0.7) {
                Node::True
            } else {
                Node::False
            };
            vals.push(Val::F(self.arena.intern(node)));
            return;
        }
        let op = self.pick(&BOOLEAN);
        // A letter's `&` and `|` are binary.
        let k = if matches!(op, Op::Not) { 1 } else { 2 };
        tasks.push(Task::Build(Make::Op(op, k)));
        tasks.extend((0..k).map(|_| Task::Propositional(depth - 1)));
    }

    fn build(&mut self, make: Make, vals: &mut Vec<Val>) -> Val {
        match make {
            Make::Op(op, k) => {
                let base = vals.len().saturating_sub(k);
                let fs: Vec<Formula> = vals
                    .split_off(base)
                    .into_iter()
                    .map(|v| match v {
                        Val::F(f) => f,
                        Val::R(_) => self.arena.tt(),
                    })
                    .collect();
                let r = matches!(op, Op::Diamond | Op::Box).then(|| pop_regex(vals, self.arena));
                Val::F(combine(self.arena, op, &fs, r))
            }
            Make::Seq | Make::Choice => {
                let b = pop_regex(vals, self.arena);
                let a = pop_regex(vals, self.arena);
                let node = if matches!(make, Make::Seq) {
                    RegexNode::Seq(a, b)
                } else {
                    RegexNode::Choice(a, b)
                };
                Val::R(self.arena.intern_regex(node))
            }
            Make::Star => {
                let a = pop_regex(vals, self.arena);
                Val::R(self.arena.intern_regex(RegexNode::Star(a)))
            }
            Make::Letter | Make::Test => {
                let f = match vals.pop() {
                    Some(Val::F(f)) => f,
                    _ => self.arena.true_(),
                };
                let node = if matches!(make, Make::Letter) {
                    RegexNode::Letter(f)
                } else {
                    RegexNode::Test(f)
                };
                Val::R(self.arena.intern_regex(node))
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

/// The regular expression on top of `vals` (every `Build` finds its operands there).
fn pop_regex(vals: &mut Vec<Val>, arena: &mut Arena) -> Regex {
    match vals.pop() {
        Some(Val::R(r)) => r,
        Some(Val::F(f)) => arena.intern_regex(RegexNode::Test(f)),
        None => {
            let tt = arena.tt();
            arena.intern_regex(RegexNode::Test(tt))
        }
    }
}

/// The number of formula operands of `op` (`&` and `|` are drawn with two or three).
fn op_arity(op: Op) -> usize {
    match op {
        Op::Not
        | Op::Next
        | Op::WeakNext
        | Op::Eventually
        | Op::Always
        | Op::Yesterday
        | Op::WeakYesterday
        | Op::Once
        | Op::Historically
        | Op::Diamond
        | Op::Box => 1,
        _ => 2,
    }
}

/// `op` over the formulas `fs` (and the regular expression `r` of a modality).
fn combine(arena: &mut Arena, op: Op, fs: &[Formula], r: Option<Regex>) -> Formula {
    let (a, b) = (fs[0], fs.get(1).copied().unwrap_or(fs[0]));
    match (op, r) {
        (Op::Diamond, Some(r)) => arena.diamond(r, a),
        (Op::Box, Some(r)) => arena.box_(r, a),
        (Op::And, _) => arena.and(fs.iter().copied()),
        (Op::Or, _) => arena.or(fs.iter().copied()),
        (Op::Not, _) => arena.not(a),
        (op, _) => arena.intern(match op {
            Op::Next => Node::Next(a),
            Op::WeakNext => Node::WeakNext(a),
            Op::Eventually => Node::Eventually(a),
            Op::Always => Node::Always(a),
            Op::Yesterday => Node::Yesterday(a),
            Op::WeakYesterday => Node::WeakYesterday(a),
            Op::Once => Node::Once(a),
            Op::Historically => Node::Historically(a),
            Op::Implies => Node::Implies(a, b),
            Op::Equiv => Node::Equiv(a, b),
            Op::Xor => Node::Xor(a, b),
            Op::Until => Node::Until(a, b),
            Op::Release => Node::Release(a, b),
            Op::WeakUntil => Node::WeakUntil(a, b),
            Op::StrongRelease => Node::StrongRelease(a, b),
            _ => Node::Since(a, b),
        }),
    }
}
