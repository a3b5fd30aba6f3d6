//! Minimization cost per state: a table, not a statistical benchmark.
//!
//! `cargo bench --bench minimize` prints, for the binary counter (2^(n+1) + 1 states, one
//! cycle; `tests/support/counter.rs`) at n = 10 … 16, the whole translation (compositional,
//! which minimizes every part and product) with each minimization algorithm, and then the
//! same for members of the scaling families. Times are the best of three, wall clock and
//! process CPU time (the CPU column is the one to read on a loaded machine). Moore is skipped
//! on the counter past n = 12, where it needs one round per state (minutes).
//!
//! Arguments (after `--`): `counter` or `families` to print only one table; for the counter,
//! one size or a range (`counter 12 14`).

use std::sync::Arc;
use std::time::Instant;

use bolt::alphabet::Alphabet;
use bolt::minimize::{Algorithm, MinimizeConfig, minimize};
use bolt::scale::Family;
use bolt::syntax::{Arena, Dialect, Formula, parse_formula};
use bolt::translate::{TranslateConfig, Translator};

#[path = "../tests/support/counter.rs"]
mod counter;

const ALGORITHMS: [Algorithm; 3] = [Algorithm::Auto, Algorithm::Moore, Algorithm::Hopcroft];

fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `clock_gettime` writes one `timespec` into the valid pointer it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// (states, best wall seconds, best CPU seconds) of three translations.
fn measure(arena: &Arena, f: Formula, algorithm: Algorithm) -> (usize, f64, f64) {
    let alphabet = Arc::new(Alphabet::new(names(arena, f)).expect("family alphabets are valid"));
    let config = TranslateConfig {
        minimization: algorithm,
        ..TranslateConfig::default()
    };
    let (mut wall, mut cpu, mut states) = (f64::INFINITY, f64::INFINITY, 0);
    for _ in 0..3 {
        let (w, c) = (Instant::now(), cpu_seconds());
        let dfa = Translator::new(config.clone())
            .alphabet(alphabet.clone())
            .translate(arena, f)
            .map(|t| t.dfa)
            .expect("translates");
        wall = wall.min(w.elapsed().as_secs_f64());
        cpu = cpu.min(cpu_seconds() - c);
        states = dfa.num_states();
        drop(dfa);
    }
    (states, wall, cpu)
}

/// Best (wall, CPU) seconds of three runs of `f`.
fn best_of_three(mut f: impl FnMut()) -> (f64, f64) {
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..3 {
        let (w, c) = (Instant::now(), cpu_seconds());
        f();
        wall = wall.min(w.elapsed().as_secs_f64());
        cpu = cpu.min(cpu_seconds() - c);
    }
    (wall, cpu)
}

fn counter_table(sizes: std::ops::RangeInclusive<usize>) {
    println!("counter: whole translation, and minimization alone of its minimal DFA (a cycle of");
    println!("2^(n+1) + 1 states); best of 3. The G(…) part alone (construction, minimal by");
    println!("itself, 2^n + 2 states) is the `G part` column.");
    println!(
        "| n | states | algorithm | wall s | CPU s | CPU µs/state | minimize CPU s | minimize CPU µs/state | G part CPU s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for n in sizes {
        let mut arena = Arena::new();
        let text = counter::counter(n);
        let f = parse_formula(&mut arena, &text, Dialect::Ltlf2dfa).expect("counter parses");
        let g_text = &text[text.find("G(").expect("has G")..text.rfind(" & F(").expect("has F")];
        let g = parse_formula(&mut arena, g_text, Dialect::Ltlf2dfa).expect("G part parses");
        let (_, _, g_cpu) = measure(&arena, g, Algorithm::Auto);
        for algorithm in ALGORITHMS {
            if algorithm == Algorithm::Moore && n > 12 {
                continue;
            }
            let (states, wall, cpu) = measure(&arena, f, algorithm);
            assert_eq!(states, counter::counter_states(n));
            let config = TranslateConfig::default();
            let alphabet = Arc::new(Alphabet::new(names(&arena, f)).expect("valid"));
            let minimal = Translator::new(config.clone())
                .alphabet(alphabet.clone())
                .translate(&arena, f)
                .map(|t| t.dfa)
                .expect("ok");
            let (_, min_cpu) = best_of_three(|| {
                assert_eq!(
                    minimize(&minimal, &MinimizeConfig::new().algorithm(algorithm)).num_states(),
                    states
                );
            });
            let per_state = |s: f64| s * 1e6 / states as f64;
            println!(
                "| {n} | {states} | {algorithm:?} | {wall:.4} | {cpu:.4} | {:.2} | {min_cpu:.4} | {:.2} | {g_cpu:.4} |",
                per_state(cpu),
                per_state(min_cpu)
            );
        }
    }
}

fn names(arena: &Arena, f: Formula) -> Vec<String> {
    arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect()
}

fn families_table() {
    println!("families: whole translation, best of 3");
    println!("| family | n | states | algorithm | wall s | CPU s |");
    println!("|---|---|---|---|---|---|");
    for (family, n) in [
        (Family::ConjF, 16),
        (Family::GConjF, 14),
        (Family::GfResp, 12),
        (Family::NestedUntil, 100),
        (Family::Xn, 128),
        (Family::NthLast, 16),
        (Family::BreakoutR2, 96),
        (Family::BreakoutR3, 64),
        (Family::BreakoutEvR2, 64),
        (Family::Sapientino, 128),
        (Family::SapientinoK3, 16),
        (Family::RandomClauses, 24),
    ] {
        let mut arena = Arena::new();
        let f = family.build(&mut arena, n, 1);
        for algorithm in ALGORITHMS {
            let (states, wall, cpu) = measure(&arena, f, algorithm);
            println!(
                "| {} | {n} | {states} | {algorithm:?} | {wall:.4} | {cpu:.4} |",
                family.name()
            );
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let wants = |t: &str| args.is_empty() || args.iter().any(|o| o == t);
    let sizes: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if wants("counter") {
        match sizes[..] {
            [n] => counter_table(n..=n),
            [lo, hi, ..] => counter_table(lo..=hi),
            [] => counter_table(10..=16),
        }
    }
    if wants("families") {
        families_table();
    }
}
