//! Property tests of the trace readers: no input makes them panic or break the event protocol,
//! and random traces written by an independent test-side writer read back equal.
//!
//! The writers below vary everything the formats allow (arrays or objects, name order, escapes,
//! white space, CRLF, separators, quoting, letter case of booleans, column order) from a seeded
//! `Pcg64`, so a failure is reproducible from the proptest case alone.

use bolt::trace::{TraceEvent, TraceFormat, TraceReader, UnknownFluents, read_all};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Fluent names, some needing JSON escapes, CSV quotes, or several UTF-8 bytes.
const POOL: [&str; 8] = [
    "a",
    "b_1",
    "q\"uote",
    "back\\slash",
    "é",
    "x\u{1F600}",
    "with,comma",
    "sp ace",
];

const FORMATS: [TraceFormat; 3] = [
    TraceFormat::JsonLines,
    TraceFormat::Csv,
    TraceFormat::FlloatJson,
];

type Traces = Vec<Vec<Vec<bool>>>;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 512,
        rng_seed: RngSeed::Fixed(0x7ace),
        ..ProptestConfig::default()
    }
}

/// Read everything, checking the event protocol: valuations have one entry per fluent; a
/// stream that ends without error ended every trace (its last event is an end, and there is
/// one); after an error the reader stays finished.
fn drain(bytes: &[u8], format: TraceFormat, unknown: UnknownFluents) -> Result<(), TestCaseError> {
    let fluents = &POOL[..3];
    let mut reader = TraceReader::new(bytes, "fuzz", format, fluents, unknown);
    let mut last_was_end = false;
    let mut ends = 0;
    for _ in 0..100_000 {
        match reader.next_event() {
            Ok(Some(TraceEvent::Step(v))) => {
                prop_assert_eq!(v.len(), fluents.len());
                last_was_end = false;
            }
            Ok(Some(TraceEvent::EndOfTrace)) => {
                last_was_end = true;
                ends += 1;
            }
            Ok(None) => {
                prop_assert!(last_was_end && ends >= 1, "a trace was left open");
                prop_assert!(reader.next_event() == Ok(None));
                return Ok(());
            }
            Err(e) => {
                prop_assert!(e.line >= 1 && e.trace >= 1 && e.column != Some(0), "{}", e);
                prop_assert_eq!(e.source_name.as_str(), "fuzz");
                prop_assert!(reader.next_event() == Ok(None));
                return Ok(());
            }
        }
    }
    Err(TestCaseError::fail("the reader did not finish"))
}

/// Pieces of trace syntax (and of broken UTF-8), so that random text gets past the first byte.
const PIECES: [&[u8]; 30] = [
    b"[",
    b"]",
    b"{",
    b"}",
    b"\"",
    b",",
    b":",
    b"a",
    b"b_1",
    b"zz",
    "é".as_bytes(),
    b"\\",
    b"\\u",
    b"d83d",
    b"0061",
    b"true",
    b"false",
    b"null",
    b"1",
    b"0",
    b" ",
    b"\n",
    b"\r\n",
    b"\t",
    b"\"trace_end\"",
    b"trace",
    b"\xff",
    b"\xc3",
    b"\"a\"",
    b"\xEF\xBB\xBF",
];

fn pieces() -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(prop::sample::select(&PIECES[..]), 0..60).prop_map(|p| p.concat())
}

fn traces() -> impl Strategy<Value = (usize, Traces, u64)> {
    (1..=POOL.len()).prop_flat_map(|k| {
        let step = prop::collection::vec(any::<bool>(), k);
        let trace = prop::collection::vec(step, 0..6);
        (Just(k), prop::collection::vec(trace, 1..5), any::<u64>())
    })
}

/// A JSON string for `name`, escaping what must be and, at random, other characters as
/// `\uXXXX` (UTF-16, so non-BMP characters become surrogate pairs).
fn json_string(name: &str, rng: &mut Pcg64) -> String {
    let mut out = String::from("\"");
    for c in name.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str(if rng.random_bool(0.5) {
                "\\\\"
            } else {
                "\\u005c"
            }),
            _ if rng.random_bool(0.2) => {
                let mut units = [0u16; 2];
                for unit in c.encode_utf16(&mut units) {
                    out.push_str(&format!("\\u{unit:04x}"));
                }
            }
            _ => out.push(c),
        }
    }
    out.push('"');
    out
}

fn space(rng: &mut Pcg64) -> &'static str {
    [" ", "", "", "\t", "  "][rng.random_range(0..5)]
}

fn newline(rng: &mut Pcg64) -> &'static str {
    if rng.random_bool(0.2) { "\r\n" } else { "\n" }
}

/// The names true in `step`, shuffled.
fn true_names<'a>(fluents: &[&'a str], step: &[bool], rng: &mut Pcg64) -> Vec<&'a str> {
    let mut names: Vec<_> = fluents
        .iter()
        .zip(step)
        .filter(|&(_, &v)| v)
        .map(|(&n, _)| n)
        .collect();
    names.shuffle(rng);
    names
}

fn jsonl_step(fluents: &[&str], step: &[bool], rng: &mut Pcg64) -> String {
    let (open, close) = (space(rng), space(rng));
    if rng.random_bool(0.5) {
        let names: Vec<_> = true_names(fluents, step, rng)
            .iter()
            .map(|n| json_string(n, rng))
            .collect();
        let sep = format!("{},{}", space(rng), space(rng));
        format!("{open}[{}]{close}", names.join(&sep))
    } else {
        // Every true fluent, and each false one with probability 1/2.
        let mut entries: Vec<_> = fluents
            .iter()
            .zip(step)
            .filter(|&(_, &v)| v || rng.random_bool(0.5))
            .map(|(&n, &v)| (n, v))
            .collect();
        entries.shuffle(rng);
        let entries: Vec<_> = entries
            .iter()
            .map(|&(n, v)| format!("{}{}:{}{v}", json_string(n, rng), space(rng), space(rng)))
            .collect();
        format!("{open}{{{}}}{close}", entries.join(", "))
    }
}

fn write_jsonl(fluents: &[&str], traces: &Traces, rng: &mut Pcg64) -> String {
    let marker = "{\"trace_end\": true}";
    let mut out = String::new();
    for (t, trace) in traces.iter().enumerate() {
        for step in trace {
            out += &jsonl_step(fluents, step, rng);
            out += newline(rng);
        }
        let last = t + 1 == traces.len();
        if last {
            // An empty last trace after others needs its marker; otherwise it is optional.
            if (trace.is_empty() && traces.len() > 1) || rng.random_bool(0.3) {
                out += marker;
                out += newline(rng);
            }
        } else if !trace.is_empty() && rng.random_bool(0.5) {
            for _ in 0..rng.random_range(1..3) {
                out += space(rng);
                out += newline(rng);
            }
        } else {
            out += marker;
            out += newline(rng);
        }
    }
    if out.ends_with('\n') && !out.ends_with("\n\n") && rng.random_bool(0.3) {
        out.pop();
        if out.ends_with('\r') {
            out.pop();
        }
    }
    out
}

fn csv_field(text: &str, rng: &mut Pcg64) -> String {
    if text.contains([',', '"', ' ']) || rng.random_bool(0.2) {
        format!(
            "{}\"{}\"{}",
            space(rng),
            text.replace('"', "\"\""),
            space(rng)
        )
    } else {
        format!("{}{text}{}", space(rng), space(rng))
    }
}

fn write_csv(fluents: &[&str], traces: &Traces, rng: &mut Pcg64) -> String {
    // Columns: every fluent, except at random one that is never true (its absence means false).
    let mut columns: Vec<Option<usize>> = (0..fluents.len())
        .filter(|&i| traces.iter().flatten().any(|s| s[i]) || rng.random_bool(0.7))
        .map(Some)
        .collect();
    if traces.len() > 1 || rng.random_bool(0.5) {
        columns.push(None);
    }
    columns.shuffle(rng);
    let nl = newline(rng);
    let header: Vec<_> = columns
        .iter()
        .map(|c| csv_field(c.map_or("trace", |i| fluents[i]), rng))
        .collect();
    let mut out = header.join(",") + nl;
    for (t, trace) in traces.iter().enumerate() {
        for step in trace {
            let row: Vec<_> = columns
                .iter()
                .map(|c| match c {
                    None => csv_field(&format!("t{t}"), rng),
                    Some(i) => {
                        let spellings = if step[*i] {
                            ["1", "true", "TRUE", "True"]
                        } else {
                            ["0", "false", "FALSE", "fAlSe"]
                        };
                        csv_field(spellings[rng.random_range(0..4)], rng)
                    }
                })
                .collect();
            out += &row.join(",");
            out += nl;
            if rng.random_bool(0.1) {
                out += nl;
            }
        }
    }
    out
}

fn write_flloat(fluents: &[&str], traces: &Traces, rng: &mut Pcg64) -> String {
    let ws = |rng: &mut Pcg64| [" ", "", "\n", "\r\n  ", "\t"][rng.random_range(0..5)];
    let write_trace = |trace: &Vec<Vec<bool>>, rng: &mut Pcg64| {
        let steps: Vec<_> = trace
            .iter()
            .map(|step| {
                let names: Vec<_> = true_names(fluents, step, rng)
                    .iter()
                    .map(|n| json_string(n, rng))
                    .collect();
                format!("[{}]", names.join(&format!(",{}", ws(rng))))
            })
            .collect();
        format!(
            "[{}{}{}]",
            ws(rng),
            steps.join(&format!("{},", ws(rng))),
            ws(rng)
        )
    };
    let several = traces.len() > 1 || (!traces[0].is_empty() && rng.random_bool(0.5));
    let body = if several {
        let all: Vec<_> = traces.iter().map(|t| write_trace(t, rng)).collect();
        format!("[{}]", all.join(","))
    } else {
        write_trace(&traces[0], rng)
    };
    format!("{}{body}{}", ws(rng), ws(rng))
}

/// What each format can hold of `traces`: CSV has no empty traces (but an empty file is one),
/// flloat cannot hold several traces that are all empty.
fn representable(format: TraceFormat, traces: &Traces) -> Option<Traces> {
    match format {
        TraceFormat::JsonLines => Some(traces.clone()),
        TraceFormat::Csv => {
            let kept: Traces = traces.iter().filter(|t| !t.is_empty()).cloned().collect();
            Some(if kept.is_empty() { vec![vec![]] } else { kept })
        }
        TraceFormat::FlloatJson => {
            (traces.len() == 1 || traces.iter().any(|t| !t.is_empty())).then(|| traces.clone())
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_never_panic(
        bytes in prop::collection::vec(any::<u8>(), 0..200),
        format in prop::sample::select(&FORMATS[..]),
        ignore in any::<bool>(),
    ) {
        let unknown = if ignore { UnknownFluents::Ignore } else { UnknownFluents::Error };
        drain(&bytes, format, unknown)?;
    }

    #[test]
    fn trace_like_text_never_panics(
        bytes in pieces(),
        format in prop::sample::select(&FORMATS[..]),
        ignore in any::<bool>(),
    ) {
        let unknown = if ignore { UnknownFluents::Ignore } else { UnknownFluents::Error };
        drain(&bytes, format, unknown)?;
    }

    #[test]
    fn written_traces_read_back_equal((k, traces, seed) in traces()) {
        let fluents = &POOL[..k];
        let mut rng = Pcg64::seed_from_u64(seed);
        for format in FORMATS {
            let Some(expected) = representable(format, &traces) else { continue };
            let text = match format {
                TraceFormat::JsonLines => write_jsonl(fluents, &expected, &mut rng),
                TraceFormat::Csv => write_csv(fluents, &expected, &mut rng),
                TraceFormat::FlloatJson => write_flloat(fluents, &expected, &mut rng),
            };
            let read = read_all(text.as_bytes(), "rt", format, fluents, UnknownFluents::Error);
            prop_assert_eq!(read, Ok(expected), "{} text:\n{}", format, text);
        }
    }
}
