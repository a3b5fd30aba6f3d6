//! Parameterised formula families for scaling studies and benchmarks.
//!
//! Each family builds its n-th member directly in an [`Arena`] (no text round trip) and states
//! its minimal DFA size in closed form where one is known (complete DFA, sinks counted, empty
//! trace rejected). The formulas are those the reference tools were benchmarked on (the
//! `tests/data/known-sizes.tsv` rows), so sizes and times compare across tools.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::syntax::{Arena, Formula};

/// A scalable family of formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Family {
    /// `F p1 & … & F pn`: 2^n states.
    ConjF,
    /// `G p1 & F p2 & … & F pn` (finite-synthesis-datasets pattern): 2^(n−1) + 1 states.
    GConjF,
    /// `G(p1 -> F q1) & … & G(pn -> F qn)`: 2^n + 1 states.
    GfResp,
    /// `p1 U (p2 U (… U pn))`: n + 1 states for n ≥ 2 (3 for n = 1: `p1` alone).
    NestedUntil,
    /// `p1 R (p2 R (… (pn R q)))`: n + 3 states (which release is the first still pending,
    /// the released and the failed sinks, and the initial state, which rejects the empty trace).
    ReleaseChain,
    /// `F(p1 & X[!] F(p2 & X[!] F(… & X[!] F pn)))`: p1, …, pn occur in this order, each after
    /// the previous one; n + 1 states in a chain (which is the next to occur, or all have).
    Sequence,
    /// A binary counter of n bits `c0 … c(n−1)`, 0 at the start and incremented at every step,
    /// that reaches all ones: 2^(n+1) + 1 states (the value read, whether all ones was read,
    /// the initial state and the sink; all ones is never read before it is reached).
    Counter,
    /// `<(true ; … ; true)*> end` (n letters in the loop): the trace's length is a multiple of n;
    /// n + 1 states in a cycle (the length modulo n, and the initial state, which rejects the
    /// empty trace).
    LengthMod,
    /// `X[!] X[!] … X[!] p` (n strong nexts): n + 3 states.
    Xn,
    /// `F(p & X[!]^n last)`: p holds n positions before the end; 2^(n+1) states.
    NthLast,
    /// Breakout with 2 rows and n columns, bricks cleared column by column (state fluents).
    BreakoutR2,
    /// Breakout with 3 rows and n columns.
    BreakoutR3,
    /// The same rule with `b_r_c` read as "brick hit now" events, 2 rows: 3n + 2 states (n ≥ 2).
    BreakoutEvR2,
    /// Bip on colours c1 … cn in order, no other bip in between: n + 2 states.
    Sapientino,
    /// Token-aware Sapientino with n colours of 2 cells: in colour order, bip once on every cell
    /// of the colour (any order, each exactly once, the cell named alone), no other bip:
    /// n·(2² − 1) + 2 states (per colour, which proper subset of its cells is done).
    SapientinoK2,
    /// The same with 3 cells per colour (Sapientino S3 at n = 7): n·(2³ − 1) + 2 states.
    SapientinoK3,
    /// Random conjunction of n response / mutual-exclusion / until clauses over up to 200 atoms
    /// (seeded; no closed form).
    RandomClauses,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 17] = [
        Family::ConjF,
        Family::GConjF,
        Family::GfResp,
        Family::NestedUntil,
        Family::ReleaseChain,
        Family::Sequence,
        Family::Counter,
        Family::LengthMod,
        Family::Xn,
        Family::NthLast,
        Family::BreakoutR2,
        Family::BreakoutR3,
        Family::BreakoutEvR2,
        Family::Sapientino,
        Family::SapientinoK2,
        Family::SapientinoK3,
        Family::RandomClauses,
    ];

    /// The family's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Family::ConjF => "conj_f",
            Family::GConjF => "g_conj_f",
            Family::GfResp => "gf_resp",
            Family::NestedUntil => "nested_until",
            Family::ReleaseChain => "release_chain",
            Family::Sequence => "sequence",
            Family::Counter => "counter",
            Family::LengthMod => "length_mod",
            Family::Xn => "xn",
            Family::NthLast => "nth_last",
            Family::BreakoutR2 => "breakout_r2",
            Family::BreakoutR3 => "breakout_r3",
            Family::BreakoutEvR2 => "breakout_ev_r2",
            Family::Sapientino => "sapientino",
            Family::SapientinoK2 => "sapientino_k2",
            Family::SapientinoK3 => "sapientino_k3",
            Family::RandomClauses => "random_clauses",
        }
    }

    /// The family of that name.
    ///
    /// ```
    /// use bolt::scale::Family;
    /// assert_eq!(Family::from_name("conj_f"), Some(Family::ConjF));
    /// ```
    pub fn from_name(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The minimal DFA size of member `n`, where a closed form is known.
    pub fn expected_states(self, n: usize) -> Option<u64> {
        let pow = |e: usize| 1u64.checked_shl(e as u32);
        match self {
            Family::ConjF => pow(n),
            Family::GConjF => pow(n.checked_sub(1)?).map(|p| p + 1 + u64::from(n == 1)),
            Family::GfResp => pow(n).map(|p| p + 1),
            Family::NestedUntil => Some(if n == 1 { 3 } else { n as u64 + 1 }),
            Family::ReleaseChain | Family::Xn => Some(n as u64 + 3),
            Family::Sequence | Family::LengthMod => Some(n as u64 + 1),
            Family::Counter => pow(n + 1).map(|p| p + 1),
            Family::NthLast => pow(n + 1),
            Family::BreakoutR2 | Family::BreakoutR3 => Some(if n == 1 { 2 } else { 3 }),
            Family::BreakoutEvR2 => Some(if n == 1 { 4 } else { 3 * n as u64 + 2 }),
            Family::Sapientino => Some(n as u64 + 2),
            Family::SapientinoK2 => Some(3 * n as u64 + 2),
            Family::SapientinoK3 => Some(7 * n as u64 + 2),
            Family::RandomClauses => None,
        }
    }

    /// Build member `n` (n ≥ 1) in `arena`; `seed` only matters for random families.
    ///
    /// ```
    /// use bolt::scale::Family;
    /// use bolt::syntax::Arena;
    /// use bolt::translate::{translate, TranslateConfig};
    /// let mut arena = Arena::new();
    /// let f = Family::NthLast.build(&mut arena, 3, 0);
    /// let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
    /// assert_eq!(Some(dfa.num_states() as u64), Family::NthLast.expected_states(3));
    /// ```
    pub fn build(self, arena: &mut Arena, n: usize, seed: u64) -> Formula {
        let n = n.max(1);
        match self {
            Family::ConjF => {
                let parts: Vec<Formula> = (1..=n)
                    .map(|i| eventually_atom(arena, &format!("p{i}")))
                    .collect();
                arena.and(parts)
            }
            Family::GConjF => {
                let p1 = arena.atom_formula("p1");
                let mut parts = vec![arena.always(p1)];
                parts.extend((2..=n).map(|i| eventually_atom(arena, &format!("p{i}"))));
                arena.and(parts)
            }
            Family::GfResp => {
                let parts: Vec<Formula> = (1..=n)
                    .map(|i| {
                        let p = arena.atom_formula(&format!("p{i}"));
                        let fq = eventually_atom(arena, &format!("q{i}"));
                        let imp = arena.implies(p, fq);
                        arena.always(imp)
                    })
                    .collect();
                arena.and(parts)
            }
            Family::NestedUntil => {
                let mut f = arena.atom_formula(&format!("p{n}"));
                for i in (1..n).rev() {
                    let p = arena.atom_formula(&format!("p{i}"));
                    f = arena.until(p, f);
                }
                f
            }
            Family::ReleaseChain => {
                let mut f = arena.atom_formula("q");
                for i in (1..=n).rev() {
                    let p = arena.atom_formula(&format!("p{i}"));
                    f = arena.release(p, f);
                }
                f
            }
            Family::Sequence => {
                let mut f = eventually_atom(arena, &format!("p{n}"));
                for i in (1..n).rev() {
                    let p = arena.atom_formula(&format!("p{i}"));
                    let then = arena.next(f);
                    let both = arena.and2(p, then);
                    f = arena.eventually(both);
                }
                f
            }
            Family::Counter => counter(arena, n),
            Family::LengthMod => {
                use crate::syntax::RegexNode;
                let any = arena.true_();
                let letter = arena.intern_regex(RegexNode::Letter(any));
                let mut lap = letter;
                for _ in 1..n {
                    lap = arena.intern_regex(RegexNode::Seq(lap, letter));
                }
                let laps = arena.intern_regex(RegexNode::Star(lap));
                let end = arena.intern(crate::syntax::Node::End);
                arena.diamond(laps, end)
            }
            Family::Xn => {
                let mut f = arena.atom_formula("p");
                for _ in 0..n {
                    f = arena.next(f);
                }
                f
            }
            Family::NthLast => {
                let mut f = arena.intern(crate::syntax::Node::Last);
                for _ in 0..n {
                    f = arena.next(f);
                }
                let p = arena.atom_formula("p");
                let body = arena.and2(p, f);
                arena.eventually(body)
            }
            Family::BreakoutR2 => breakout(arena, 2, n),
            Family::BreakoutR3 => breakout(arena, 3, n),
            Family::BreakoutEvR2 => breakout_events(arena, 2, n),
            Family::Sapientino => sapientino(arena, n),
            Family::SapientinoK2 => sapientino_cells(arena, n, 2),
            Family::SapientinoK3 => sapientino_cells(arena, n, 3),
            Family::RandomClauses => random_clauses(arena, n, seed),
        }
    }
}

fn eventually_atom(arena: &mut Arena, name: &str) -> Formula {
    let p = arena.atom_formula(name);
    arena.eventually(p)
}

/// `!c0 & … & !c(n−1) & G(X[!] true -> (c0 <-> X[!] !c0) & ((c1 <-> X[!] c1) <-> !c0) & …
/// & ((ci <-> X[!] ci) <-> !(c0 & … & c(i−1))) & …) & F(c0 & … & c(n−1))`: bit i flips
/// exactly when the bits below it are all ones.
fn counter(arena: &mut Arena, n: usize) -> Formula {
    let bits: Vec<Formula> = (0..n)
        .map(|i| arena.atom_formula(&format!("c{i}")))
        .collect();
    let mut parts: Vec<Formula> = bits.iter().map(|&c| arena.not(c)).collect();
    let mut step = Vec::with_capacity(n);
    for (i, &c) in bits.iter().enumerate() {
        step.push(if i == 0 {
            let flipped = arena.not(c);
            let next = arena.next(flipped);
            arena.equiv(c, next)
        } else {
            let next = arena.next(c);
            let stays = arena.equiv(c, next);
            let lower = arena.and(bits[..i].iter().copied());
            let not_all = arena.not(lower);
            arena.equiv(stays, not_all)
        });
    }
    let truth = arena.true_();
    let not_last = arena.next(truth);
    let steps = arena.and(step);
    let rule = arena.implies(not_last, steps);
    parts.push(arena.always(rule));
    let all = arena.and(bits.iter().copied());
    parts.push(arena.eventually(all));
    arena.and(parts)
}

fn brick(arena: &mut Arena, r: usize, c: usize) -> Formula {
    arena.atom_formula(&format!("b_{r}_{c}"))
}

/// `G(any(c+1) -> all(c))` for consecutive columns, and `F(all bricks)`.
fn breakout(arena: &mut Arena, rows: usize, cols: usize) -> Formula {
    let mut parts = Vec::new();
    for c in 1..cols {
        let any: Vec<Formula> = (1..=rows).map(|r| brick(arena, r, c + 1)).collect();
        let all: Vec<Formula> = (1..=rows).map(|r| brick(arena, r, c)).collect();
        let (any, all) = (arena.or(any), arena.and(all));
        let imp = arena.implies(any, all);
        parts.push(arena.always(imp));
    }
    let everything: Vec<Formula> = (1..=cols)
        .flat_map(|c| (1..=rows).map(move |r| (r, c)))
        .map(|(r, c)| brick(arena, r, c))
        .collect();
    let all = arena.and(everything);
    parts.push(arena.eventually(all));
    arena.and(parts)
}

/// `(!b_r2_(c+1)) U b_r1_c` for all row pairs and consecutive columns, and `F b_r_last`.
fn breakout_events(arena: &mut Arena, rows: usize, cols: usize) -> Formula {
    let mut parts = Vec::new();
    for c in 1..cols {
        for r2 in 1..=rows {
            for r1 in 1..=rows {
                let later = brick(arena, r2, c + 1);
                let not_later = arena.not(later);
                let now = brick(arena, r1, c);
                parts.push(arena.until(not_later, now));
            }
        }
    }
    for r in 1..=rows {
        let b = brick(arena, r, cols);
        parts.push(arena.eventually(b));
    }
    arena.and(parts)
}

/// `(!bip) U (c1 & bip & X[!]((!bip) U (c2 & bip & …)))`.
fn sapientino(arena: &mut Arena, n: usize) -> Formula {
    let bip = arena.atom_formula("bip");
    let no_bip = arena.not(bip);
    let cn = arena.atom_formula(&format!("c{n}"));
    let target = arena.and([cn, bip]);
    let mut f = arena.until(no_bip, target);
    for i in (1..n).rev() {
        let ci = arena.atom_formula(&format!("c{i}"));
        let next = arena.next(f);
        let target = arena.and([ci, bip, next]);
        f = arena.until(no_bip, target);
    }
    f
}

/// `<ρ1 ; … ; ρn> tt` where ρi is the choice, over the orders of colour i's k cells, of the
/// sequences `(!bip)* ; only(i, σ1) ; … ; (!bip)* ; only(i, σk)`; `only(i, j)` is a bip on cell
/// `c{i}_{j}` with every other cell fluent false (the robot stands on one cell).
fn sapientino_cells(arena: &mut Arena, colours: usize, k: usize) -> Formula {
    use crate::syntax::RegexNode;
    let bip = arena.atom_formula("bip");
    let cells: Vec<Vec<Formula>> = (1..=colours)
        .map(|i| {
            (1..=k)
                .map(|j| arena.atom_formula(&format!("c{i}_{j}")))
                .collect()
        })
        .collect();
    let no_bip = arena.not(bip);
    let quiet_letter = arena.intern_regex(RegexNode::Letter(no_bip));
    let quiet = arena.intern_regex(RegexNode::Star(quiet_letter));
    let all: Vec<Formula> = cells.iter().flatten().copied().collect();
    let only = |arena: &mut Arena, i: usize, j: usize| {
        let mut parts = vec![bip, cells[i][j]];
        for &other in all.iter().filter(|&&c| c != cells[i][j]) {
            parts.push(arena.not(other));
        }
        let letter = arena.and(parts);
        let step = arena.intern_regex(RegexNode::Letter(letter));
        arena.intern_regex(RegexNode::Seq(quiet, step))
    };
    let mut whole: Option<crate::syntax::Regex> = None;
    for i in 0..colours {
        let mut colour: Option<crate::syntax::Regex> = None;
        for order in permutations(k) {
            let mut seq: Option<crate::syntax::Regex> = None;
            for j in order {
                let step = only(arena, i, j);
                seq = Some(match seq {
                    None => step,
                    Some(s) => arena.intern_regex(RegexNode::Seq(s, step)),
                });
            }
            if let Some(seq) = seq {
                colour = Some(match colour {
                    None => seq,
                    Some(c) => arena.intern_regex(RegexNode::Choice(c, seq)),
                });
            }
        }
        if let Some(colour) = colour {
            whole = Some(match whole {
                None => colour,
                Some(w) => arena.intern_regex(RegexNode::Seq(w, colour)),
            });
        }
    }
    let tt = arena.tt();
    match whole {
        Some(r) => arena.diamond(r, tt),
        None => tt,
    }
}

/// Every order of `0..k`.
fn permutations(k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for rest in permutations(k - 1) {
        for pos in 0..=rest.len() {
            let mut p = rest.clone();
            p.insert(pos, k - 1);
            out.push(p);
        }
    }
    out
}

/// n clauses over min(200, 4n) atoms `a0 …`, each a response `G(x -> F y)`, a mutual exclusion
/// `G !(x & y)` or an until `x U y`, with atoms and kinds drawn from `seed`.
fn random_clauses(arena: &mut Arena, n: usize, seed: u64) -> Formula {
    let mut rng = Pcg64::seed_from_u64(seed);
    let atoms = (4 * n).clamp(2, 200);
    let mut parts = Vec::with_capacity(n);
    for _ in 0..n {
        let x = rng.random_range(0..atoms);
        let mut y = rng.random_range(0..atoms - 1);
        if y >= x {
            y += 1;
        }
        let (x, y) = (
            arena.atom_formula(&format!("a{x}")),
            arena.atom_formula(&format!("a{y}")),
        );
        let clause = match rng.random_range(0..3) {
            0 => {
                let fy = arena.eventually(y);
                let imp = arena.implies(x, fy);
                arena.always(imp)
            }
            1 => {
                let both = arena.and2(x, y);
                let never = arena.not(both);
                arena.always(never)
            }
            _ => arena.until(x, y),
        };
        parts.push(clause);
    }
    arena.and(parts)
}
