//! Trace reading throughput: 10^6 steps over 4, 16 and 64 fluents, each fluent true with
//! probability 1/2 (seeded), in every format, read from memory so the parser alone is timed.
//!
//! Run with `cargo bench --bench trace_read`; throughput is reported in steps per second.

use std::hint::black_box;
use std::time::Duration;

use bolt::trace::{TraceEvent, TraceFormat, TraceReader, UnknownFluents};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const STEPS: usize = 1_000_000;

/// How a benchmark input is written.
#[derive(Clone, Copy)]
enum Layout {
    JsonArrays,
    JsonObjects,
    Csv,
    Flloat,
}

impl Layout {
    fn name(self) -> &'static str {
        match self {
            Layout::JsonArrays => "jsonl_arrays",
            Layout::JsonObjects => "jsonl_objects",
            Layout::Csv => "csv",
            Layout::Flloat => "flloat_json",
        }
    }

    fn format(self) -> TraceFormat {
        match self {
            Layout::JsonArrays | Layout::JsonObjects => TraceFormat::JsonLines,
            Layout::Csv => TraceFormat::Csv,
            Layout::Flloat => TraceFormat::FlloatJson,
        }
    }
}

fn input(layout: Layout, fluents: &[String], rng: &mut Pcg64) -> Vec<u8> {
    let mut out = String::new();
    match layout {
        Layout::Csv => out += &(fluents.join(",") + "\n"),
        Layout::Flloat => out.push('['),
        Layout::JsonArrays | Layout::JsonObjects => {}
    }
    for step in 0..STEPS {
        let values: Vec<bool> = fluents.iter().map(|_| rng.random_bool(0.5)).collect();
        match layout {
            Layout::JsonArrays | Layout::Flloat => {
                let names: Vec<String> = fluents
                    .iter()
                    .zip(&values)
                    .filter(|(_, v)| **v)
                    .map(|(n, _)| format!("\"{n}\""))
                    .collect();
                if matches!(layout, Layout::Flloat) && step > 0 {
                    out.push(',');
                }
                out += &format!("[{}]", names.join(","));
            }
            Layout::JsonObjects => {
                let entries: Vec<String> = fluents
                    .iter()
                    .zip(&values)
                    .map(|(n, v)| format!("\"{n}\":{v}"))
                    .collect();
                out += &format!("{{{}}}", entries.join(","));
            }
            Layout::Csv => {
                let row: Vec<&str> = values.iter().map(|&v| if v { "1" } else { "0" }).collect();
                out += &row.join(",");
            }
        }
        if !matches!(layout, Layout::Flloat) {
            out.push('\n');
        }
    }
    if matches!(layout, Layout::Flloat) {
        out += "]\n";
    }
    out.into_bytes()
}

fn read(bytes: &[u8], format: TraceFormat, fluents: &[String]) -> usize {
    let mut reader = TraceReader::new(bytes, "bench", format, fluents, UnknownFluents::Error);
    let mut trues = 0;
    while let Ok(Some(event)) = reader.next_event() {
        if let TraceEvent::Step(v) = event {
            trues += usize::from(v[0]);
        }
    }
    trues
}

fn trace_read(c: &mut Criterion) {
    let mut group = c.benchmark_group("trace_read");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    group.throughput(Throughput::Elements(STEPS as u64));
    let mut rng = Pcg64::seed_from_u64(2019);
    for layout in [
        Layout::JsonArrays,
        Layout::JsonObjects,
        Layout::Csv,
        Layout::Flloat,
    ] {
        for n in [4, 16, 64] {
            let fluents: Vec<String> = (0..n).map(|i| format!("f{i}")).collect();
            let bytes = input(layout, &fluents, &mut rng);
            group.bench_with_input(BenchmarkId::new(layout.name(), n), &bytes, |b, bytes| {
                b.iter(|| read(black_box(bytes), layout.format(), &fluents))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, trace_read);
criterion_main!(benches);
