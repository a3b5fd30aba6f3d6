//! The minimization algorithms against each other and against the unminimized DFA.
//!
//! For every input — the corpus formulas, random formulas, random hand-built DFAs (with
//! unreachable states, long cycles and sinks), and the binary counter — each algorithm's result
//! must accept the input's language (`product::equivalent`), all algorithms must find the same
//! number of states, minimizing again must change nothing, and on small results every two
//! states must be told apart by some word (a minimality check that shares no code with
//! minimization). The counter is also checked against its closed form 2^(n+1) + 1.

use std::sync::Arc;

use biodivine_lib_bdd::Bdd;
use bolt::alphabet::{Alphabet, FluentId};
use bolt::automaton::{Dfa, StateId};
use bolt::minimize::{Algorithm, MinimizeConfig, minimize};
use bolt::product::equivalent;
use bolt::syntax::print::display;
use bolt::syntax::random::{RandomConfig, random_formula};
use bolt::syntax::{Arena, Dialect, Formula, parse_formula};
use bolt::translate::{Strategy, TranslateConfig, Translator};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

#[path = "support/counter.rs"]
mod counter;

const ALGORITHMS: [Algorithm; 3] = [Algorithm::Moore, Algorithm::Hopcroft, Algorithm::Auto];

/// A DFA from its parts: state `s` is accepting iff `accepting[s]`, and `edges` lists
/// (from, guard, to) with guards of each state disjoint and complete.
fn dfa_from_edges(
    alphabet: &Arc<Alphabet>,
    accepting: &[bool],
    initial: u32,
    edges: Vec<(u32, Bdd, u32)>,
) -> Dfa {
    let mut d = Dfa::builder(alphabet.clone(), accepting.len(), StateId(initial));
    for (s, &a) in accepting.iter().enumerate() {
        d.set_accepting(StateId(s as u32), a);
    }
    for (from, guard, to) in edges {
        d.add_edge(StateId(from), guard, StateId(to));
    }
    d.build().unwrap()
}

/// Whether every two states of `d` accept different languages, by one equivalence check per
/// pair (the DFA restarted at each state).
fn all_states_distinct(d: &Dfa) -> bool {
    let at = |s: StateId| {
        let mut c = d.clone();
        c.set_initial(s);
        c
    };
    let starts: Vec<Dfa> = d.states().map(at).collect();
    for i in 0..starts.len() {
        for j in i + 1..starts.len() {
            if equivalent(&starts[i], &starts[j]).unwrap().is_none() {
                return false;
            }
        }
    }
    true
}

/// Every algorithm on `input`: same language, same size, idempotent; minimal by the pairwise
/// check when small. Returns the number of states.
fn check_all(input: &Dfa, what: &str) -> usize {
    input.validate().unwrap();
    let results: Vec<Dfa> = ALGORITHMS
        .iter()
        .map(|&a| minimize(input, &MinimizeConfig::new().algorithm(a)))
        .collect();
    let states = results[0].num_states();
    for (m, &algorithm) in results.iter().zip(&ALGORITHMS) {
        m.validate().unwrap();
        assert_eq!(
            equivalent(m, input).unwrap(),
            None,
            "{what}: {algorithm:?} changed the language"
        );
        assert_eq!(
            m.num_states(),
            states,
            "{what}: {algorithm:?} against Moore"
        );
        let again = minimize(m, &MinimizeConfig::new().algorithm(algorithm));
        assert_eq!(again.num_states(), states, "{what}: {algorithm:?} twice");
        assert_eq!(
            equivalent(&again, m).unwrap(),
            None,
            "{what}: {algorithm:?} twice"
        );
    }
    if states <= 24 {
        assert!(all_states_distinct(&results[1]), "{what}: not minimal");
    }
    states
}

fn alphabet_of(arena: &Arena, f: Formula) -> Arc<Alphabet> {
    let names: Vec<String> = arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect();
    Arc::new(Alphabet::new(names).unwrap())
}

/// The direct translation without minimization (the larger raw DFA), or `None` when the
/// formula is too large for a test.
fn raw(arena: &Arena, f: Formula) -> Option<Dfa> {
    let config = TranslateConfig {
        strategy: Strategy::Direct,
        max_states: 5_000,
        ..TranslateConfig::default()
    };
    Translator::new(config.clone())
        .alphabet(alphabet_of(arena, f).clone())
        .minimize(false)
        .translate(arena, f)
        .map(|t| t.dfa)
        .ok()
}

#[test]
fn corpus_formulas() {
    let text = include_str!("data/corpus.tsv");
    let mut checked = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let formula = line.split('\t').next().unwrap();
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, formula, Dialect::Default).unwrap();
        let raw = raw(&arena, f).unwrap();
        check_all(&raw, formula);
        checked += 1;
    }
    assert!(checked >= 55);
}

#[test]
fn random_formulas() {
    let config = RandomConfig {
        atoms: 3,
        max_depth: 5,
        ..RandomConfig::default()
    };
    let mut rng = Pcg64::seed_from_u64(22);
    let mut checked = 0;
    for _ in 0..300 {
        let mut arena = Arena::new();
        let f = random_formula(&mut arena, &mut rng, &config);
        if let Some(raw) = raw(&arena, f) {
            check_all(&raw, &display(&arena, f, Dialect::Default).to_string());
            checked += 1;
        }
    }
    assert!(checked >= 200, "{checked}");
}

/// A random complete DFA over `fluents` fluents with `n` states: each state either loops on
/// every letter (a sink) or splits on all cubes over a random subset of the fluents, each cube
/// to a random target. With `cycle`, state i also goes to i + 1 (mod n) on the cube of all
/// fluents false, so the states form one long cycle whose members are told apart far ahead.
fn random_dfa(rng: &mut Pcg64, fluents: u16, n: u32, cycle: bool) -> Dfa {
    let names: Vec<String> = (0..fluents).map(|i| format!("f{i}")).collect();
    let ab = Arc::new(Alphabet::new(&names).unwrap());
    let accepting: Vec<bool> = (0..n).map(|_| rng.random_bool(0.3)).collect();
    let mut edges = Vec::new();
    for s in 0..n {
        if !cycle && rng.random_bool(0.15) {
            edges.push((s, ab.tt(), s));
            continue;
        }
        let mut tested: Vec<FluentId> = (0..fluents)
            .map(FluentId)
            .filter(|_| rng.random_bool(0.6))
            .collect();
        if cycle && tested.is_empty() {
            tested.push(FluentId(0));
        }
        for cube in 0..1u32 << tested.len() {
            let guard = tested.iter().enumerate().fold(ab.tt(), |g, (k, &f)| {
                g.and(&ab.literal(f, cube >> k & 1 == 1))
            });
            let to = if cycle && cube == 0 {
                (s + 1) % n
            } else if cycle {
                // Mostly forward along the cycle, so that it stays long.
                (s + rng.random_range(0..3)) % n
            } else {
                rng.random_range(0..n)
            };
            edges.push((s, guard, to));
        }
    }
    dfa_from_edges(&ab, &accepting, rng.random_range(0..n), edges)
}

#[test]
fn random_dfas() {
    let mut rng = Pcg64::seed_from_u64(7);
    for round in 0..400 {
        let n = rng.random_range(1..=30);
        let fluents = rng.random_range(1..=3);
        let d = random_dfa(&mut rng, fluents, n, round % 2 == 1);
        check_all(&d, &format!("random DFA {round}"));
    }
}

/// Long cycles with one accepting state: Moore needs about one round per state.
#[test]
fn long_random_cycles() {
    let mut rng = Pcg64::seed_from_u64(8);
    for round in 0..20 {
        let n = rng.random_range(50..=400);
        let mut d = random_dfa(&mut rng, 2, n, true);
        for s in 0..n {
            d.set_accepting(StateId(s), s == 0);
        }
        check_all(&d, &format!("random cycle {round} of {n} states"));
    }
}

#[test]
fn counter_has_its_closed_form_size() {
    for n in 1..=7 {
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, &counter::counter(n), Dialect::Ltlf2dfa).unwrap();
        let alphabet = alphabet_of(&arena, f);
        let mut first: Option<Dfa> = None;
        for algorithm in ALGORITHMS {
            let config = TranslateConfig {
                minimization: algorithm,
                ..TranslateConfig::default()
            };
            let d = Translator::new(config.clone())
                .alphabet(alphabet.clone())
                .translate(&arena, f)
                .map(|t| t.dfa)
                .unwrap();
            assert_eq!(
                d.num_states(),
                counter::counter_states(n),
                "n = {n}, {algorithm:?}"
            );
            match &first {
                None => first = Some(d),
                Some(m) => assert_eq!(equivalent(m, &d).unwrap(), None, "n = {n}"),
            }
        }
        // The trace counting 0, 1, …, 2^n − 1 is accepted, and no prefix of it is.
        let m = first.unwrap();
        let bits = |v: usize| -> Vec<bool> {
            let mut l = vec![false; alphabet.len()];
            for i in 0..n {
                l[alphabet.fluent(&format!("c{i}")).unwrap().index()] = v >> i & 1 == 1;
            }
            l
        };
        let word: Vec<Vec<bool>> = (0..1usize << n).map(bits).collect();
        assert!(m.accepts(&word), "n = {n}");
        assert!(!m.accepts(&word[..word.len() - 1]), "n = {n}");
        assert!(!m.accepts(&word[1..]), "n = {n}");
        if n <= 3 {
            let raw = raw(&arena, f).unwrap();
            assert_eq!(
                check_all(&raw, &format!("counter {n}")),
                counter::counter_states(n)
            );
        }
    }
}
