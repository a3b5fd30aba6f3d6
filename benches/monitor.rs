//! Monitor stepping throughput, in letters (steps) per second, over 4, 16, 64 and 200 fluents.
//!
//! Specs, all translated by `bolt::translate` (minimal DFAs) over the full alphabet:
//! - `responses`: n/2 formulas `G (p_i -> F q_i)`, one DFA each, all in one monitor (so a step
//!   is n/2 DFA steps); also with explanations recorded (`responses_explain`);
//! - `any_request`: one formula `G ((r_1 | … | r_{n-1}) -> F ack)`, whose guards read every fluent
//!   (diagram walk, or a table at 4 fluents);
//! - `conjunction`: one DFA for the conjunction of the n/2 responses (4 states at n = 4, 256 at
//!   n = 16; beyond that the minimal DFA has 2^(n/2) states and is not built).
//!
//! Letters are random (each fluent true with probability 1/2, seeded), 2^16 distinct letters
//! cycled to 10^6 steps per iteration so that memory stays small at 200 fluents while the branch
//! predictor cannot learn the sequence. Run with `cargo bench --bench monitor`.
//!
//! `MONITOR_TIMING=1 cargo bench --bench monitor` instead prints a plain release-mode timing of
//! 10^7 steps of the `responses` monitors, grouped (the default, and with other table budgets)
//! and ungrouped (every formula stepped alone), in steps per second: the numbers of
//! docs/monitor.md.

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bolt::alphabet::Alphabet;
use bolt::automaton::Dfa;
use bolt::monitor::{Monitor, MonitorConfig};
use bolt::syntax::{Arena, Dialect, parse_formula};
use bolt::translate::{TranslateConfig, Translator};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const STEPS: usize = 1_000_000;
const DISTINCT_LETTERS: usize = 1 << 16;
const SIZES: [usize; 4] = [4, 16, 64, 200];

/// Letters of `n` fluents, flattened: letter `i` is `letters[i * n..(i + 1) * n]`.
fn random_letters(n: usize, seed: u64) -> Vec<bool> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..DISTINCT_LETTERS * n)
        .map(|_| rng.random_bool(0.5))
        .collect()
}

fn dfas(fluents: &[String], formulas: &[String]) -> Vec<Dfa> {
    let alphabet = Arc::new(Alphabet::new(fluents).expect("distinct fluent names"));
    let mut arena = Arena::new();
    formulas
        .iter()
        .map(|text| {
            let f = parse_formula(&mut arena, text, Dialect::Default)
                .expect("benchmark formulas parse");
            Translator::new(TranslateConfig::default())
                .alphabet(alphabet.clone())
                .translate(&arena, f)
                .map(|t| t.dfa)
                .expect("benchmark formulas translate")
        })
        .collect()
}

fn response_fluents(n: usize) -> Vec<String> {
    (0..n / 2)
        .flat_map(|i| [format!("p{i}"), format!("q{i}")])
        .collect()
}

fn responses(n: usize) -> Vec<String> {
    (0..n / 2).map(|i| format!("G (p{i} -> F q{i})")).collect()
}

fn run(c: &mut Criterion, group: &str, n: usize, dfas: &[Dfa], config: &MonitorConfig) {
    let mut monitor = Monitor::new(dfas, config).expect("one alphabet");
    let letters = random_letters(n, 42 + n as u64);
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(STEPS as u64));
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(3));
    g.bench_with_input(BenchmarkId::from_parameter(n), &letters, |b, letters| {
        b.iter(|| {
            monitor.reset();
            for chunk in letters.chunks_exact(n).cycle().take(STEPS) {
                monitor.step(black_box(chunk));
            }
            black_box(monitor.verdicts()[0])
        })
    });
    g.finish();
}

fn bench_monitor(c: &mut Criterion) {
    for n in SIZES {
        let d = dfas(&response_fluents(n), &responses(n));
        run(c, "monitor/responses", n, &d, &MonitorConfig::default());
        run(
            c,
            "monitor/responses_explain",
            n,
            &d,
            &MonitorConfig::default().explain(true),
        );
    }
    for n in SIZES {
        let mut fluents: Vec<String> = (1..n).map(|i| format!("r{i}")).collect();
        fluents.push("ack".into());
        let any: Vec<String> = (1..n).map(|i| format!("r{i}")).collect();
        let d = dfas(&fluents, &[format!("G (({}) -> F ack)", any.join(" | "))]);
        run(c, "monitor/any_request", n, &d, &MonitorConfig::default());
    }
    for n in [4, 16] {
        let d = dfas(&response_fluents(n), &[responses(n).join(" & ")]);
        run(c, "monitor/conjunction", n, &d, &MonitorConfig::default());
    }
}

/// Seconds for `steps` steps of a monitor built with `config`, cycling the letters.
fn time_steps(
    n: usize,
    dfas: &[Dfa],
    config: &MonitorConfig,
    letters: &[bool],
    steps: usize,
) -> f64 {
    let mut monitor = Monitor::new(dfas, config).expect("one alphabet");
    let start = Instant::now();
    for chunk in letters.chunks_exact(n).cycle().take(steps) {
        monitor.step(black_box(chunk));
    }
    black_box(monitor.verdicts()[0]);
    start.elapsed().as_secs_f64()
}

fn timing() {
    const TIMED_STEPS: usize = 10_000_000;
    println!("fluents formulas config                 groups  steps/s");
    for n in SIZES {
        let d = dfas(&response_fluents(n), &responses(n));
        let letters = random_letters(n, 42 + n as u64);
        let configs = [
            ("grouped (2^14 entries)", MonitorConfig::default()),
            (
                "grouped (2^12 entries)",
                MonitorConfig::default().group_max_entries(1 << 12),
            ),
            (
                "grouped (2^16 entries)",
                MonitorConfig::default().group_max_entries(1 << 16),
            ),
            ("ungrouped", MonitorConfig::default().group_max_entries(0)),
            ("grouped + explain", MonitorConfig::default().explain(true)),
        ];
        for (name, config) in configs {
            let groups = Monitor::new(&d, &config)
                .expect("one alphabet")
                .num_groups();
            let secs = time_steps(n, &d, &config, &letters, TIMED_STEPS);
            println!(
                "{n:>7} {:>8} {name:<22} {groups:>6} {:>8.2e}",
                d.len(),
                TIMED_STEPS as f64 / secs
            );
        }
    }
}

criterion_group!(benches, bench_monitor);

fn main() {
    if std::env::var_os("MONITOR_TIMING").is_some() {
        timing();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
