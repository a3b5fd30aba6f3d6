//! bolt's trace readers against readers built on the general-purpose crates (serde_json, csv),
//! on the same inputs: 10^6 steps over 4, 16 and 64 fluents, each fluent true with probability
//! 1/2 (seeded), read from memory.
//!
//! The library readers are written the way a careful user of those crates would write them: one
//! reused record or line buffer, names borrowed from the input where the crate allows it, each
//! name looked up in a hash map of the known fluents, and the same valuation filled in. Both
//! sides compute the same checksum (the number of steps whose first fluent is true), which the
//! benchmark checks before timing, so neither side can skip work.
//!
//! Run with `cargo bench --bench trace_libraries`; throughput is reported in steps per second.

use std::borrow::Cow;
use std::hint::black_box;
use std::io::BufRead;
use std::time::Duration;

use bolt::trace::{TraceEvent, TraceFormat, TraceReader, UnknownFluents};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rustc_hash::FxHashMap;

const STEPS: usize = 1_000_000;

#[derive(Clone, Copy)]
enum Layout {
    JsonArrays,
    JsonObjects,
    Csv,
    Flloat,
}

impl Layout {
    const ALL: [Layout; 4] = [
        Layout::JsonArrays,
        Layout::JsonObjects,
        Layout::Csv,
        Layout::Flloat,
    ];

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

/// bolt's reader: the checksum over every step.
fn bolt_reader(bytes: &[u8], format: TraceFormat, fluents: &[String]) -> usize {
    let mut reader = TraceReader::new(bytes, "bench", format, fluents, UnknownFluents::Error);
    let mut trues = 0;
    while let Ok(Some(event)) = reader.next_event() {
        if let TraceEvent::Step(v) = event {
            trues += usize::from(v[0]);
        }
    }
    trues
}

/// The known fluents by name, and a valuation to fill.
struct Universe {
    index: FxHashMap<String, usize>,
    valuation: Vec<bool>,
}

impl Universe {
    fn new(fluents: &[String]) -> Universe {
        Universe {
            index: fluents
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), i))
                .collect(),
            valuation: vec![false; fluents.len()],
        }
    }

    fn set(&mut self, name: &str, value: bool) -> Option<()> {
        let &i = self.index.get(name)?;
        self.valuation[i] = value;
        Some(())
    }

    fn clear(&mut self) {
        self.valuation.iter_mut().for_each(|v| *v = false);
    }
}

/// One JSON Lines step deserialized by serde_json straight into the valuation: an array of
/// true fluent names or an object of fluent -> boolean, names borrowed when they have no escapes.
struct StepSeed<'u>(&'u mut Universe);

impl<'de> serde::de::DeserializeSeed<'de> for StepSeed<'_> {
    type Value = bool;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<bool, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for StepSeed<'_> {
    type Value = bool;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of fluent names or an object of fluent -> boolean")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<bool, A::Error> {
        let mut known = true;
        while let Some(name) = seq.next_element::<Cow<'de, str>>()? {
            known &= self.0.set(&name, true).is_some();
        }
        Ok(known)
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<bool, A::Error> {
        let mut known = true;
        while let Some((name, value)) = map.next_entry::<Cow<'de, str>, bool>()? {
            known &= self.0.set(&name, value).is_some();
        }
        Ok(known)
    }
}

/// JSON Lines through serde_json, one line buffer reused.
fn serde_jsonl(bytes: &[u8], fluents: &[String]) -> usize {
    use serde::de::DeserializeSeed;
    let mut universe = Universe::new(fluents);
    let mut reader = bytes;
    let mut line = String::new();
    let mut trues = 0;
    loop {
        line.clear();
        match reader.read_line(&mut line) {
            Ok(0) | Err(_) => break,
            Ok(_) => {}
        }
        if line.trim().is_empty() {
            continue;
        }
        universe.clear();
        let mut de = serde_json::Deserializer::from_str(&line);
        match StepSeed(&mut universe).deserialize(&mut de) {
            Ok(true) if de.end().is_ok() => {}
            _ => return usize::MAX,
        }
        trues += usize::from(universe.valuation[0]);
    }
    trues
}

/// flloat JSON through serde_json: the whole document at once, names borrowed.
fn serde_flloat(bytes: &[u8], fluents: &[String]) -> usize {
    let mut universe = Universe::new(fluents);
    let Ok(steps) = serde_json::from_slice::<Vec<Vec<Cow<str>>>>(bytes) else {
        return usize::MAX;
    };
    let mut trues = 0;
    for step in &steps {
        universe.clear();
        if !step.iter().all(|n| universe.set(n, true).is_some()) {
            return usize::MAX;
        }
        trues += usize::from(universe.valuation[0]);
    }
    trues
}

/// CSV through the csv crate, one byte record reused.
fn csv_crate(bytes: &[u8], fluents: &[String]) -> usize {
    let mut universe = Universe::new(fluents);
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let Ok(header) = reader.byte_headers() else {
        return usize::MAX;
    };
    let columns: Option<Vec<usize>> = header
        .iter()
        .map(|h| {
            std::str::from_utf8(h)
                .ok()
                .and_then(|h| universe.index.get(h).copied())
        })
        .collect();
    let Some(columns) = columns else {
        return usize::MAX;
    };
    let mut record = csv::ByteRecord::new();
    let mut trues = 0;
    while let Ok(true) = reader.read_byte_record(&mut record) {
        for (field, &column) in record.iter().zip(&columns) {
            universe.valuation[column] = match field {
                b"1" => true,
                b"0" => false,
                f if f.eq_ignore_ascii_case(b"true") => true,
                f if f.eq_ignore_ascii_case(b"false") => false,
                _ => return usize::MAX,
            };
        }
        trues += usize::from(universe.valuation[0]);
    }
    trues
}

fn library_reader(layout: Layout, bytes: &[u8], fluents: &[String]) -> usize {
    match layout {
        Layout::JsonArrays | Layout::JsonObjects => serde_jsonl(bytes, fluents),
        Layout::Csv => csv_crate(bytes, fluents),
        Layout::Flloat => serde_flloat(bytes, fluents),
    }
}

fn trace_libraries(c: &mut Criterion) {
    let mut group = c.benchmark_group("trace_libraries");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    group.throughput(Throughput::Elements(STEPS as u64));
    let mut rng = Pcg64::seed_from_u64(2019);
    for layout in Layout::ALL {
        for n in [4, 16, 64] {
            let fluents: Vec<String> = (0..n).map(|i| format!("f{i}")).collect();
            let bytes = input(layout, &fluents, &mut rng);
            let ours = bolt_reader(&bytes, layout.format(), &fluents);
            let theirs = library_reader(layout, &bytes, &fluents);
            assert_eq!(
                ours,
                theirs,
                "{} over {n}: the readers disagree",
                layout.name()
            );
            let id = format!("{}/{n}", layout.name());
            group.bench_with_input(BenchmarkId::new("bolt", &id), &bytes, |b, bytes| {
                b.iter(|| bolt_reader(black_box(bytes), layout.format(), &fluents))
            });
            group.bench_with_input(BenchmarkId::new("library", &id), &bytes, |b, bytes| {
                b.iter(|| library_reader(layout, black_box(bytes), &fluents))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, trace_libraries);
criterion_main!(benches);
