//! The evaluator of `π, i ⊨ φ`, written straight from the table of `docs/semantics.md`.
//!
//! Every subformula gets a *truth table*: one `bool` per position `0..=n` of the trace, where
//! `n = trace.len()` and position `n` is the end, where no letter is left. Tables are computed
//! children first (by iterating [`Arena::subformulas`], so formulas nested thousands deep do not
//! recurse), and each operator's table is computed from its children's tables by the clause of
//! the table, read literally: derived operators (`R`, `W`, `M`, `F`, `G`, `[ρ]`, `O`, `H`) are
//! computed through the definitions the table gives them (for example `φ R ψ` as
//! `¬(¬φ U ¬ψ)`), not through hand-derived shortcuts.
//!
//! LDLf modalities use the *pre-image* of the path relation: `<ρ>φ` holds at `i` iff `i` is in
//! `pre(ρ, T) = {i : ∃ j ∈ T, (i, j) ∈ R(ρ)}` with `T` the positions where `φ` holds. By the
//! definition of `R`: `pre(ϕ, T) = {i < n : ℓi ⊨ ϕ, i+1 ∈ T}`, `pre(ψ?, T) = {i ∈ T : π, i ⊨ ψ}`,
//! `pre(ρ+σ, T) = pre(ρ, T) ∪ pre(σ, T)`, `pre(ρ;σ, T) = pre(ρ, pre(σ, T))` and, as `R(ρ*)` is
//! the union of the powers of `R(ρ)`, `pre(ρ*, T)` is the least fixpoint of
//! `X = T ∪ pre(ρ, X)`. The fixpoint grows a set of positions, so it terminates after at most
//! `n + 1` rounds even when `ρ` can loop without reading a letter (`(a?)*`).
//!
//! A letter `ϕ` of a regular expression is propositional by the grammar; `ℓi ⊨ ϕ` is then the
//! same as `π, i ⊨ ϕ` for `i < n`, which is how it is evaluated (so a non-propositional letter
//! built by hand is read at `i < n` by the table).
//!
//! Cost: `O(|φ| · n)` time and memory, except that a modality costs `O(|ρ| · n)` per fixpoint
//! round of each star, so nested stars multiply by `n + 1` each. Nothing recurses over the
//! formula or its regular expressions: tables are computed children first, and pre-images run on
//! an explicit stack.

use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Atom, Formula, Node, Regex, RegexNode};
use rustc_hash::FxHashMap;

/// Truth tables of formulas on one trace, memoized across calls.
///
/// Use it to ask many questions about one trace: each subformula's table is computed once.
///
/// ```
/// use bolt::semantics::Evaluator;
/// use bolt::syntax::Arena;
/// let mut arena = Arena::new();
/// let a = arena.atom("a");
/// let fa = arena.atom_formula("a");
/// let f = arena.eventually(fa);
/// let trace = vec![vec![], vec![a]];
/// let mut ev = Evaluator::new(&arena, &trace);
/// // `F a` holds at 0 and 1 (a is in ℓ1), not at the end (2).
/// assert_eq!(ev.table(f), &[true, true, false]);
/// ```
pub struct Evaluator<'a> {
    arena: &'a Arena,
    trace: &'a [Vec<Atom>],
    tables: FxHashMap<Formula, Vec<bool>>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator of formulas of `arena` on `trace` (step `i` lists the atoms true in `ℓi`).
    pub fn new(arena: &'a Arena, trace: &'a [Vec<Atom>]) -> Self {
        Evaluator {
            arena,
            trace,
            tables: FxHashMap::default(),
        }
    }

    /// The length `n` of the trace.
    pub fn len(&self) -> usize {
        self.trace.len()
    }

    /// True when the trace is empty (`n = 0`).
    pub fn is_empty(&self) -> bool {
        self.trace.is_empty()
    }

    /// The truth table of `f`: entry `i` is `π, i ⊨ f`, for every position `i ∈ [0, n]`.
    ///
    /// Cost: see the module documentation; a second call on `f` or on a formula sharing
    /// subformulas with it reuses the tables already computed.
    pub fn table(&mut self, f: Formula) -> &[bool] {
        if !self.tables.contains_key(&f) {
            for g in self.arena.subformulas(f) {
                if !self.tables.contains_key(&g) {
                    let t = self.compute(g);
                    self.tables.insert(g, t);
                }
            }
        }
        &self.tables[&f]
    }

    /// `π, i ⊨ f`.
    ///
    /// # Panics
    /// If `i > n`: positions beyond the end do not exist.
    pub fn holds_at(&mut self, f: Formula, i: usize) -> bool {
        assert!(
            i <= self.trace.len(),
            "position {i} is beyond the end {} of the trace",
            self.trace.len()
        );
        self.table(f)[i]
    }

    /// The whole-trace verdict of `f` (`docs/semantics.md`, "Whether a trace satisfies a
    /// formula"): see [`holds`].
    pub fn holds(&mut self, f: Formula, mode: EmptyTrace) -> bool {
        let n = self.trace.len();
        if self.arena.is_pure_past(f) {
            // Pure past speaks of the trace seen so far, read at its last position; ε has none.
            n > 0 && self.table(f)[n - 1]
        } else if n == 0 && mode == EmptyTrace::Exclude {
            false
        } else {
            self.table(f)[0]
        }
    }

    fn get(&self, f: Formula) -> &[bool] {
        &self.tables[&f]
    }

    fn compute(&self, g: Formula) -> Vec<bool> {
        let n = self.trace.len();
        let positions = 0..=n;
        match self.arena.node(g) {
            Node::Atom(a) => positions
                .map(|i| i < n && self.trace[i].contains(a))
                .collect(),
            Node::True => positions.map(|i| i < n).collect(),
            Node::False | Node::Ff => vec![false; n + 1],
            Node::Tt => vec![true; n + 1],
            Node::Last => positions.map(|i| i + 1 == n).collect(),
            Node::End => positions.map(|i| i == n).collect(),
            Node::Start => positions.map(|i| i == 0).collect(),
            Node::Not(a) => not(self.get(*a)),
            Node::And(cs) => positions
                .map(|i| cs.iter().all(|c| self.get(*c)[i]))
                .collect(),
            Node::Or(cs) => positions
                .map(|i| cs.iter().any(|c| self.get(*c)[i]))
                .collect(),
            Node::Implies(a, b) => {
                let (a, b) = (self.get(*a), self.get(*b));
                positions.map(|i| !a[i] || b[i]).collect()
            }
            Node::Equiv(a, b) => {
                let (a, b) = (self.get(*a), self.get(*b));
                positions.map(|i| a[i] == b[i]).collect()
            }
            Node::Xor(a, b) => {
                let (a, b) = (self.get(*a), self.get(*b));
                positions.map(|i| a[i] != b[i]).collect()
            }
            Node::Next(a) => {
                let a = self.get(*a);
                positions.map(|i| i + 1 < n && a[i + 1]).collect()
            }
            Node::WeakNext(a) => {
                let a = self.get(*a);
                positions.map(|i| i + 1 >= n || a[i + 1]).collect()
            }
            Node::Until(a, b) => until(self.get(*a), self.get(*b)),
            Node::Release(a, b) => release(self.get(*a), self.get(*b)),
            Node::WeakUntil(a, b) => {
                let (a, b) = (self.get(*a), self.get(*b));
                or(&until(a, b), &always(a))
            }
            Node::StrongRelease(a, b) => {
                let (a, b) = (self.get(*a), self.get(*b));
                until(b, &and(a, b))
            }
            Node::Eventually(a) => eventually(self.get(*a)),
            Node::Always(a) => always(self.get(*a)),
            Node::Diamond(r, a) => self.pre(*r, self.get(*a).to_vec()),
            Node::Box(r, a) => not(&self.pre(*r, not(self.get(*a)))),
            Node::Yesterday(a) => {
                let a = self.get(*a);
                positions.map(|i| i > 0 && a[i - 1]).collect()
            }
            Node::WeakYesterday(a) => {
                let a = self.get(*a);
                positions.map(|i| i == 0 || a[i - 1]).collect()
            }
            Node::Since(a, b) => since(self.get(*a), self.get(*b)),
            Node::Once(a) => once(self.get(*a)),
            Node::Historically(a) => not(&once(&not(self.get(*a)))),
        }
    }

    /// `{i : ∃ j ∈ target, (i, j) ∈ R(r)}`, as a table over `0..=n`.
    ///
    /// The equations of the module documentation, run on two explicit stacks (jobs, and the
    /// tables they exchange) so that deeply nested regular expressions do not recurse: `Pre(ρ)`
    /// replaces the table on top by its pre-image under `ρ`; the other jobs are the second half
    /// of a choice, the union that ends it, and one round of a star's fixpoint.
    fn pre(&self, r: Regex, target: Vec<bool>) -> Vec<bool> {
        enum Job {
            Pre(Regex),
            /// Below the top: the target; on top: `pre(ρ, target)`. Then `pre(σ, target)`.
            ChoiceSecond(Regex),
            /// The two tables on top: their union.
            Union,
            /// Below the top: the positions reached so far; on top: `pre(ρ, reached)`.
            StarRound(Regex),
        }
        let n = self.trace.len();
        let mut jobs = vec![Job::Pre(r)];
        let mut tables = vec![target];
        // Each job consumes the tables its description says, which the jobs before it pushed.
        let pop = |tables: &mut Vec<Vec<bool>>| tables.pop().unwrap_or_else(|| vec![false; n + 1]);
        while let Some(job) = jobs.pop() {
            match job {
                Job::Pre(r) => match self.arena.regex_node(r) {
                    RegexNode::Letter(phi) => {
                        let phi = self.get(*phi);
                        let target = pop(&mut tables);
                        tables.push((0..=n).map(|i| i < n && phi[i] && target[i + 1]).collect());
                    }
                    RegexNode::Test(psi) => {
                        let target = pop(&mut tables);
                        tables.push(and(self.get(*psi), &target));
                    }
                    RegexNode::Choice(a, b) => {
                        let target = pop(&mut tables);
                        tables.push(target.clone());
                        tables.push(target);
                        jobs.push(Job::ChoiceSecond(*b));
                        jobs.push(Job::Pre(*a));
                    }
                    // pre(ρ;σ, T) = pre(ρ, pre(σ, T)): σ's job runs first.
                    RegexNode::Seq(a, b) => {
                        jobs.push(Job::Pre(*a));
                        jobs.push(Job::Pre(*b));
                    }
                    RegexNode::Star(a) => {
                        let reached = pop(&mut tables);
                        tables.push(reached.clone());
                        tables.push(reached);
                        jobs.push(Job::StarRound(*a));
                        jobs.push(Job::Pre(*a));
                    }
                },
                Job::ChoiceSecond(b) => {
                    let first = pop(&mut tables);
                    let target = pop(&mut tables);
                    tables.push(first);
                    tables.push(target);
                    jobs.push(Job::Union);
                    jobs.push(Job::Pre(b));
                }
                Job::Union => {
                    let second = pop(&mut tables);
                    let first = pop(&mut tables);
                    tables.push(or(&first, &second));
                }
                // X = T ∪ pre(ρ, X), from X = T, until nothing is added.
                Job::StarRound(a) => {
                    let step = pop(&mut tables);
                    let reached = pop(&mut tables);
                    let next = or(&reached, &step);
                    if next == reached {
                        tables.push(reached);
                    } else {
                        tables.push(next.clone());
                        tables.push(next);
                        jobs.push(Job::StarRound(a));
                        jobs.push(Job::Pre(a));
                    }
                }
            }
        }
        pop(&mut tables)
    }
}

fn not(a: &[bool]) -> Vec<bool> {
    a.iter().map(|x| !x).collect()
}

fn and(a: &[bool], b: &[bool]) -> Vec<bool> {
    a.iter().zip(b).map(|(x, y)| *x && *y).collect()
}

fn or(a: &[bool], b: &[bool]) -> Vec<bool> {
    a.iter().zip(b).map(|(x, y)| *x || *y).collect()
}

/// `φ U ψ`: some `j ∈ [i, n)` has `ψ` and every `k ∈ [i, j)` has `φ`. Read backwards: at the
/// end there is no such `j`; before it, either `j = i` or `φ` holds at `i` and `j > i` works
/// from `i + 1`.
fn until(a: &[bool], b: &[bool]) -> Vec<bool> {
    let n = a.len() - 1;
    let mut u = vec![false; n + 1];
    for i in (0..n).rev() {
        u[i] = b[i] || (a[i] && u[i + 1]);
    }
    u
}

/// `φ R ψ = ¬(¬φ U ¬ψ)`.
fn release(a: &[bool], b: &[bool]) -> Vec<bool> {
    not(&until(&not(a), &not(b)))
}

/// `F φ = true U φ`, with `true` the propositional constant (it holds exactly where `i < n`).
fn eventually(a: &[bool]) -> Vec<bool> {
    let n = a.len() - 1;
    let true_: Vec<bool> = (0..=n).map(|i| i < n).collect();
    until(&true_, a)
}

/// `G φ = ¬F¬φ`.
fn always(a: &[bool]) -> Vec<bool> {
    not(&eventually(&not(a)))
}

/// `φ S ψ`: some `j ≤ i` has `ψ` and every `k ∈ (j, i]` has `φ`. Read forwards: at 0 only
/// `j = 0`; later either `j = i` or `φ` holds at `i` and `j < i` works at `i − 1`.
fn since(a: &[bool], b: &[bool]) -> Vec<bool> {
    let mut s = vec![false; a.len()];
    for i in 0..a.len() {
        s[i] = b[i] || (i > 0 && a[i] && s[i - 1]);
    }
    s
}

/// `O φ = tt S φ`.
fn once(a: &[bool]) -> Vec<bool> {
    since(&vec![true; a.len()], a)
}

/// `π, i ⊨ f` for a position `i ∈ [0, n]` of `trace` (`n = trace.len()`; `i = n` is the end).
///
/// Builds the truth tables of `f`'s subformulas on `trace`; to ask several questions about one
/// trace, keep an [`Evaluator`] instead.
///
/// # Panics
/// If `i > trace.len()`.
///
/// ```
/// use bolt::semantics::holds_at;
/// use bolt::syntax::Arena;
/// let mut arena = Arena::new();
/// let a = arena.atom("a");
/// let fa = arena.atom_formula("a");
/// let not_a = arena.not(fa);
/// let trace = vec![vec![a]];
/// assert!(holds_at(&arena, fa, &trace, 0)); // a ∈ ℓ0
/// assert!(!holds_at(&arena, fa, &trace, 1)); // no letter at the end
/// assert!(holds_at(&arena, not_a, &trace, 1)); // table negation: `!a` holds at the end
/// ```
pub fn holds_at(arena: &Arena, f: Formula, trace: &[Vec<Atom>], i: usize) -> bool {
    Evaluator::new(arena, trace).holds_at(f, i)
}

/// Whether `trace` satisfies `f` as a whole (`docs/semantics.md`, "Whether a trace satisfies a
/// formula").
///
/// A pure-past formula ([`Arena::is_pure_past`]) holds on a non-empty trace iff it holds at the
/// last position `n − 1`, and never on the empty trace. Every other formula holds iff it holds at
/// 0, except that with [`EmptyTrace::Exclude`] the empty trace is always rejected.
///
/// ```
/// use bolt::semantics::{EmptyTrace, holds};
/// use bolt::syntax::Arena;
/// let mut arena = Arena::new();
/// let a = arena.atom("a");
/// let fa = arena.atom_formula("a");
/// let ga = arena.always(fa);
/// let ya = arena.yesterday(fa);
/// assert!(holds(&arena, ga, &[], EmptyTrace::Include)); // G a holds at the end of ε
/// assert!(!holds(&arena, ga, &[], EmptyTrace::Exclude));
/// assert!(holds(&arena, ya, &[vec![a], vec![]], EmptyTrace::Exclude)); // read at n − 1 = 1
/// ```
pub fn holds(arena: &Arena, f: Formula, trace: &[Vec<Atom>], mode: EmptyTrace) -> bool {
    Evaluator::new(arena, trace).holds(f, mode)
}
