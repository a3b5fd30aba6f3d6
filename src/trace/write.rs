//! Writing one trace in a bolt trace format, so that a trace bolt computes (the witness of
//! `bolt sat`, the counterexample of `bolt valid`, …) reads back through [`super::TraceReader`]
//! as the same valuations.
//!
//! What each format gets (the rules are in `docs/trace-formats.md`):
//! - JSON Lines: one line per step, the array of its true fluents; the empty trace is the marker
//!   line `{"trace_end": true}`.
//! - CSV: a header `trace,FLUENT…` and one row `1,0|1…` per step (the `trace` column makes a
//!   step over no fluents a row); the empty trace is the header alone. A fluent named `trace`
//!   cannot be a CSV column, so it is an error.
//! - flloat JSON: one list of steps, each the list of its true fluents (`[]` is the empty trace).
//!
//! Costs: O(steps × fluents) time; the writer holds nothing but the output.

use std::io::{self, Write};

use super::TraceFormat;

/// Write `trace` (one valuation per step, indexed like `fluents`) to `out` in `format`.
/// Errors: a valuation of the wrong length or a CSV fluent named `trace` (`InvalidInput`), and
/// the output's own errors.
///
/// ```
/// use bolt::trace::{TraceFormat, UnknownFluents, read_all, write_trace};
/// let fluents = ["a", "b"];
/// let trace = vec![vec![true, false], vec![false, false]];
/// let mut text = Vec::new();
/// write_trace(&mut text, TraceFormat::JsonLines, &fluents, &trace)?;
/// assert_eq!(String::from_utf8_lossy(&text), "[\"a\"]\n[]\n");
/// let back = read_all(&text[..], "w.jsonl", TraceFormat::JsonLines, &fluents, UnknownFluents::Error);
/// assert_eq!(back.unwrap(), [trace]);
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn write_trace<W: Write, S: AsRef<str>>(
    mut out: W,
    format: TraceFormat,
    fluents: &[S],
    trace: &[Vec<bool>],
) -> io::Result<()> {
    if let Some(step) = trace.iter().find(|s| s.len() != fluents.len()) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "a step has {} values for {} fluents",
                step.len(),
                fluents.len()
            ),
        ));
    }
    let true_names = |step: &[bool]| -> Vec<&str> {
        fluents
            .iter()
            .zip(step)
            .filter(|(_, v)| **v)
            .map(|(f, _)| f.as_ref())
            .collect()
    };
    match format {
        TraceFormat::JsonLines => {
            if trace.is_empty() {
                writeln!(out, "{{\"trace_end\": true}}")?;
            }
            for step in trace {
                serde_json::to_writer(&mut out, &true_names(step))?;
                writeln!(out)?;
            }
        }
        TraceFormat::FlloatJson => {
            let steps: Vec<Vec<&str>> = trace.iter().map(|s| true_names(s)).collect();
            serde_json::to_writer(&mut out, &steps)?;
            writeln!(out)?;
        }
        TraceFormat::Csv => {
            if fluents.iter().any(|f| f.as_ref() == "trace") {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    "a fluent named `trace` cannot be a CSV column (the name is reserved); use \
                     JSON Lines",
                ));
            }
            let mut w = ::csv::Writer::from_writer(&mut out);
            let header = std::iter::once("trace").chain(fluents.iter().map(AsRef::as_ref));
            w.write_record(header).map_err(io::Error::other)?;
            for step in trace {
                let row =
                    std::iter::once("1").chain(step.iter().map(|&v| if v { "1" } else { "0" }));
                w.write_record(row).map_err(io::Error::other)?;
            }
            w.flush()?;
        }
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};

    use super::*;
    use crate::trace::{UnknownFluents, read_all};

    /// Every format reads back what it wrote: random traces (the empty one included) over
    /// names that need quoting or escaping.
    #[test]
    fn every_format_reads_back_what_it_wrote() {
        let names = ["a", "b c", "d,e", "q\"uote", "ü", "x_1"];
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for format in [
            TraceFormat::JsonLines,
            TraceFormat::Csv,
            TraceFormat::FlloatJson,
        ] {
            for round in 0..200 {
                let n = rng.random_range(0..=names.len());
                let fluents = &names[..n];
                let len = if round == 0 {
                    0
                } else {
                    rng.random_range(0..6)
                };
                let trace: Vec<Vec<bool>> = (0..len)
                    .map(|_| (0..n).map(|_| rng.random()).collect())
                    .collect();
                let mut text = Vec::new();
                write_trace(&mut text, format, fluents, &trace).unwrap();
                let back = read_all(&text[..], "w", format, fluents, UnknownFluents::Error)
                    .unwrap_or_else(|e| {
                        panic!("{format}: {e}\n{}", String::from_utf8_lossy(&text))
                    });
                assert_eq!(
                    back,
                    [trace],
                    "{format}:\n{}",
                    String::from_utf8_lossy(&text)
                );
            }
        }
    }

    #[test]
    fn bad_steps_and_a_csv_fluent_named_trace_are_refused() {
        let mut out = Vec::new();
        let short = write_trace(&mut out, TraceFormat::JsonLines, &["a", "b"], &[vec![true]]);
        assert_eq!(short.unwrap_err().kind(), io::ErrorKind::InvalidInput);
        let reserved = write_trace(&mut out, TraceFormat::Csv, &["trace"], &[vec![true]]);
        assert_eq!(reserved.unwrap_err().kind(), io::ErrorKind::InvalidInput);
        assert!(out.is_empty());
    }
}
