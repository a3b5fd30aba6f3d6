//! The monitor against independent computations on random DFAs and random words.
//!
//! - The compiled step (table and diagram) agrees with `Dfa::step` on every letter of small
//!   alphabets, for random DFAs whose guards mention random subsets of the fluents.
//! - The monitor's verdicts after every prefix agree with `Dfa::run` for acceptance and with a
//!   brute-force search over all continuations (up to the number of states, which reaches every
//!   reachable state) for permanence; the permanence step and the violating prefix agree with
//!   the first prefix that the brute force finds permanent.

use std::sync::Arc;

use biodivine_lib_bdd::Bdd;
use bolt::alphabet::{Alphabet, FluentId};
use bolt::automaton::{Dfa, StateId};
use bolt::monitor::{CompileConfig, CompiledDfa, Monitor, MonitorConfig, Verdict};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn letter_of(bits: u32, k: usize) -> Vec<bool> {
    (0..k).map(|i| bits >> i & 1 == 1).collect()
}

/// A random complete DFA: every state's letters are cut by a random decision tree over random
/// fluents (so guards have varied supports), each leaf sent to a random target. Some states are
/// made self-looping sinks so that both kinds of permanence occur.
fn random_dfa(rng: &mut Pcg64, ab: &Arc<Alphabet>, states: usize) -> Dfa {
    let mut d = Dfa::builder(
        ab.clone(),
        states,
        StateId(rng.random_range(0..states as u32)),
    );
    for s in 0..states as u32 {
        d.set_accepting(StateId(s), rng.random_bool(0.5));
        if rng.random_bool(0.2) {
            d.add_edge(StateId(s), ab.tt(), StateId(s));
            continue;
        }
        let mut leaves = Vec::new();
        cut(rng, ab, ab.tt(), 0, &mut leaves);
        for g in leaves {
            d.add_edge(StateId(s), g, StateId(rng.random_range(0..states as u32)));
        }
    }
    d.build()
        .expect("random DFAs are complete and deterministic by construction")
}

fn cut(rng: &mut Pcg64, ab: &Alphabet, cube: Bdd, depth: usize, out: &mut Vec<Bdd>) {
    if depth >= 4 || rng.random_bool(0.3) {
        out.push(cube);
        return;
    }
    let f = FluentId(rng.random_range(0..ab.len() as u16));
    for value in [false, true] {
        let c = cube.and(&ab.literal(f, value));
        if !c.is_false() {
            cut(rng, ab, c, depth + 1, out);
        }
    }
}

#[test]
fn compiled_step_agrees_with_dfa_step_on_every_letter() {
    let mut rng = Pcg64::seed_from_u64(7);
    for round in 0..200 {
        let k = 1 + round % 6;
        let names: Vec<String> = (0..k).map(|i| format!("p{i}")).collect();
        let ab = Arc::new(Alphabet::new(&names).unwrap());
        let states = 1 + rng.random_range(0..8);
        let d = random_dfa(&mut rng, &ab, states);
        let table = CompiledDfa::new(&d, &CompileConfig::default()).unwrap();
        let diagram = CompiledDfa::new(&d, &CompileConfig::default().table_max_fluents(0)).unwrap();
        assert!(table.has_table() && !diagram.has_table());
        for s in d.states() {
            for bits in 0..1u32 << k {
                let l = letter_of(bits, k);
                let want = d.step(s, &l);
                assert_eq!(
                    table.step(s, &l),
                    want,
                    "round {round}, state {s:?}, letter {l:?} (table)"
                );
                assert_eq!(
                    diagram.step(s, &l),
                    want,
                    "round {round}, state {s:?}, letter {l:?} (diagram)"
                );
                // The verdict packed in a table entry is the target's verdict class.
                for c in [&table, &diagram] {
                    assert_eq!(c.step_with_verdict(s, &l), (want, c.verdict_of(want)));
                }
            }
        }
    }
}

#[test]
fn tested_fluents_determine_the_transition_and_decisive_ones_flip_it() {
    // Whatever the untested fluents are, the letter goes to the same state: flip each untested
    // fluent and check `Dfa::step` does not change.
    let mut rng = Pcg64::seed_from_u64(11);
    let k = 5;
    let names: Vec<String> = (0..k).map(|i| format!("p{i}")).collect();
    let ab = Arc::new(Alphabet::new(&names).unwrap());
    let (mut tested, mut decisive) = (Vec::new(), Vec::new());
    for _ in 0..50 {
        let d = random_dfa(&mut rng, &ab, 5);
        let c = CompiledDfa::new(&d, &CompileConfig::default()).unwrap();
        for s in d.states() {
            for bits in 0..1u32 << k {
                let l = letter_of(bits, k);
                let t = c.step_explained(s, &l, &mut tested);
                for f in 0..k {
                    if tested.iter().all(|&(g, _)| g.index() != f) {
                        let mut flipped = l.clone();
                        flipped[f] = !flipped[f];
                        assert_eq!(d.step(s, &flipped), t);
                    }
                }
                for &(g, v) in &tested {
                    assert_eq!(l[g.index()], v);
                }
                // A tested fluent is decisive iff flipping it alone changes `Dfa::step`.
                let mut scratch = l.clone();
                c.decisive_fluents(s, &mut scratch, &tested, &mut decisive);
                assert_eq!(scratch, l);
                let want: Vec<(FluentId, bool)> = tested
                    .iter()
                    .copied()
                    .filter(|&(g, _)| {
                        let mut flipped = l.clone();
                        flipped[g.index()] = !flipped[g.index()];
                        d.step(s, &flipped) != t
                    })
                    .collect();
                assert_eq!(decisive, want);
            }
        }
    }
}

/// Brute force: do all words of length ≤ `depth` from `s` end in states whose acceptance is
/// `accepting`? With `depth` = number of states this covers every reachable state.
fn all_continuations(d: &Dfa, s: StateId, k: usize, depth: usize, accepting: bool) -> bool {
    if d.is_accepting(s) != accepting {
        return false;
    }
    depth == 0
        || (0..1u32 << k).all(|bits| {
            all_continuations(d, d.step(s, &letter_of(bits, k)), k, depth - 1, accepting)
        })
}

fn brute_verdict(d: &Dfa, s: StateId, k: usize) -> Verdict {
    let n = d.num_states();
    if all_continuations(d, s, k, n, true) {
        Verdict::PermanentlySatisfied
    } else if all_continuations(d, s, k, n, false) {
        Verdict::PermanentlyViolated
    } else if d.is_accepting(s) {
        Verdict::CurrentlySatisfied
    } else {
        Verdict::CurrentlyViolated
    }
}

#[test]
fn monitor_agrees_with_run_and_brute_force_permanence() {
    let mut rng = Pcg64::seed_from_u64(2024);
    let mut seen = [false; 4];
    for round in 0..300 {
        let k = 1 + round % 2;
        let names: Vec<String> = (0..k).map(|i| format!("p{i}")).collect();
        let ab = Arc::new(Alphabet::new(&names).unwrap());
        let dfas: Vec<Dfa> = (0..3)
            .map(|_| {
                let states = 1 + rng.random_range(0..5);
                random_dfa(&mut rng, &ab, states)
            })
            .collect();
        let mut m = Monitor::new(&dfas, &MonitorConfig::default().explain(true)).unwrap();
        let len = rng.random_range(0..12);
        let word: Vec<Vec<bool>> = (0..len)
            .map(|_| letter_of(rng.random_range(0..1u32 << k), k))
            .collect();
        let mut first_permanent: Vec<Option<u64>> = vec![None; dfas.len()];
        for step in 0..=len {
            if step > 0 {
                m.step(&word[step - 1]);
            }
            for (i, d) in dfas.iter().enumerate() {
                let s = d.run(&word[..step]);
                let want = brute_verdict(d, s, k);
                seen[want as usize] = true;
                assert_eq!(m.states()[i], s);
                assert_eq!(
                    m.verdicts()[i],
                    want,
                    "round {round}, formula {i}, prefix {step}"
                );
                assert_eq!(m.verdicts()[i].is_satisfied(), d.accepts(&word[..step]));
                if want.is_permanent() && first_permanent[i].is_none() {
                    first_permanent[i] = Some(step as u64);
                }
                assert_eq!(m.permanent_at()[i], first_permanent[i]);
                let violating = match want {
                    Verdict::PermanentlyViolated => first_permanent[i],
                    Verdict::CurrentlyViolated => Some(step as u64),
                    _ => None,
                };
                assert_eq!(m.violating_prefix(i), violating);
                let why = m.explain(i);
                assert_eq!(why.as_ref().map(|e| e.violating_prefix), violating);
                if let Some(why) = why {
                    // The path's runs cover the positions 0..=violating prefix in order, each run
                    // starts in the state the DFA reaches there, and the path ends where the
                    // violating prefix leads.
                    let total: u64 = why.path.iter().map(|p| p.repeat).sum();
                    assert_eq!(total, why.violating_prefix + 1);
                    assert_eq!(
                        why.elided_segments, 0,
                        "64 runs are kept and words are short"
                    );
                    let mut next = 0;
                    for seg in &why.path {
                        assert_eq!(seg.from, next);
                        assert_eq!(d.run(&word[..seg.from as usize]), seg.state);
                        next += seg.repeat;
                    }
                    let end = d.run(&word[..why.violating_prefix as usize]);
                    assert_eq!(why.path.last().map(|p| p.state), Some(end));
                }
            }
        }
    }
    assert_eq!(seen, [true; 4], "every verdict occurs in the random sample");
}

#[test]
fn reset_returns_to_the_empty_prefix() {
    let mut rng = Pcg64::seed_from_u64(5);
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let dfas: Vec<Dfa> = (0..4).map(|_| random_dfa(&mut rng, &ab, 4)).collect();
    let mut m = Monitor::new(&dfas, &MonitorConfig::default()).unwrap();
    let fresh: Vec<Verdict> = m.verdicts().to_vec();
    for _ in 0..20 {
        m.step(&[rng.random_bool(0.5), rng.random_bool(0.5)]);
    }
    m.reset();
    assert_eq!(m.verdicts(), &fresh[..]);
    assert_eq!(m.steps(), 0);
    let initials: Vec<StateId> = dfas.iter().map(Dfa::initial).collect();
    assert_eq!(m.states(), &initials[..]);
}
