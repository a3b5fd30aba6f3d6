//! Trace files: streaming readers for JSON Lines, CSV and flloat-style JSON traces.
//!
//! A [`TraceReader`] turns an input ([`BufRead`]: a file, stdin, a byte slice) into a stream of
//! [`TraceEvent`]s: the steps of a trace, each a valuation `&[bool]` indexed like the spec's
//! fluents, then the end of that trace, then the next trace. The exact rules of each format
//! (separators, empty traces, letter case, quoting) are in `docs/trace-formats.md`.
//!
//! Invariants, whatever the format:
//! - a valuation has one entry per known fluent, in the order given to [`TraceReader::new`]; a
//!   fluent the step does not mention is `false`; a name the spec does not know is an error
//!   unless [`UnknownFluents::Ignore`] is asked;
//! - every trace, the last one included, is closed by one [`TraceEvent::EndOfTrace`], and an
//!   empty input is exactly one empty trace;
//! - every malformed input is a [`TraceError`] naming the source, trace, line and column; no input
//!   makes a reader panic.
//!
//! Costs: JSON Lines and CSV are read line by line in constant memory (one line buffer, one
//! valuation, whatever the length of the trace) and allocate nothing per step once warm; lines
//! longer than [`DEFAULT_MAX_LINE_BYTES`] (adjustable) are rejected so a file without newlines
//! cannot exhaust memory. flloat JSON is a single JSON value and is read whole (memory O(file
//! size)), then parsed lazily step by step. A step costs one hash lookup per fluent name.
//!
//! [`write_trace`] writes one trace in any of the three formats, read back as written.
//!
//! The readers are bolt's own rather than built on serde_json or the csv crate because they
//! measure faster on the same inputs, and give one error type for the three formats that names
//! the trace, line, column and fluent at fault, with one valuation filled in place per step and
//! no allocation. `cargo bench --bench trace_libraries` compares them with careful readers
//! built on those crates (reused buffers, borrowed names, the same hash lookup): 10^6 steps over
//! 4, 16 and 64 fluents, bolt 1.4–1.6× faster on JSON Lines arrays, 1.8–2.1× on JSON Lines
//! objects, 1.6–2.7× on CSV and 1.8–2.5× on flloat JSON (2-core machine, load average 1–3).

mod context;
mod csv;
mod error;
mod flloat;
mod json;
mod jsonl;
mod lines;
mod valuation;
mod write;

use std::fmt;
use std::io::BufRead;
use std::path::Path;
use std::str::FromStr;

pub use error::{ParseTraceFormatError, TraceError, TraceErrorKind};
pub use write::write_trace;

use context::{Context, Event};
use lines::Lines;
use valuation::Valuation;

/// The longest line (in bytes, line ending excluded) the line formats accept by default: 16 MiB.
pub const DEFAULT_MAX_LINE_BYTES: usize = 1 << 24;

/// A trace file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TraceFormat {
    /// JSON Lines: one step per line, a JSON array of the true fluents or an object of
    /// fluent → boolean; traces separated by blank lines or `{"trace_end": true}`.
    JsonLines,
    /// CSV: a header of fluent names (and optionally a `trace` id column), one row per step.
    Csv,
    /// flloat-style JSON: one JSON list of steps (lists of true fluents), or a list of such.
    FlloatJson,
}

impl TraceFormat {
    /// The format a file name's extension stands for (`.jsonl`/`.ndjson`, `.csv`, `.json`, in
    /// any letter case), if any.
    ///
    /// ```
    /// use bolt::trace::TraceFormat;
    /// use std::path::Path;
    ///
    /// assert_eq!(TraceFormat::from_path(Path::new("runs/t1.ndjson")), Some(TraceFormat::JsonLines));
    /// assert_eq!(TraceFormat::from_path(Path::new("T.CSV")), Some(TraceFormat::Csv));
    /// assert_eq!(TraceFormat::from_path(Path::new("trace.json")), Some(TraceFormat::FlloatJson));
    /// assert_eq!(TraceFormat::from_path(Path::new("trace.txt")), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<TraceFormat> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "jsonl" | "ndjson" => Some(TraceFormat::JsonLines),
            "csv" => Some(TraceFormat::Csv),
            "json" => Some(TraceFormat::FlloatJson),
            _ => None,
        }
    }

    /// The canonical name, as accepted by [`FromStr`]: `jsonl`, `csv` or `json`.
    pub fn name(self) -> &'static str {
        match self {
            TraceFormat::JsonLines => "jsonl",
            TraceFormat::Csv => "csv",
            TraceFormat::FlloatJson => "json",
        }
    }
}

impl fmt::Display for TraceFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TraceFormat {
    type Err = ParseTraceFormatError;

    /// Parse a `--format` value: `jsonl` (also `jsonlines`, `ndjson`), `csv`, `json` (also
    /// `flloat`), in any letter case.
    ///
    /// ```
    /// use bolt::trace::TraceFormat;
    ///
    /// assert_eq!("NDJSON".parse(), Ok(TraceFormat::JsonLines));
    /// assert_eq!("flloat".parse(), Ok(TraceFormat::FlloatJson));
    /// assert!("yaml".parse::<TraceFormat>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "jsonl" | "jsonlines" | "ndjson" => Ok(TraceFormat::JsonLines),
            "csv" => Ok(TraceFormat::Csv),
            "json" | "flloat" => Ok(TraceFormat::FlloatJson),
            _ => Err(ParseTraceFormatError(s.to_owned())),
        }
    }
}

/// What to do with a fluent name in the trace that the spec does not know.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum UnknownFluents {
    /// Reject the trace (the default: a misspelt fluent would otherwise read as always false).
    #[default]
    Error,
    /// Skip the name (its values are still checked to be booleans).
    Ignore,
}

/// One event of a trace stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceEvent<'a> {
    /// The next step of the current trace: the value of each known fluent, in order.
    Step(&'a [bool]),
    /// The current trace is over; the next step, if any, starts the next trace.
    EndOfTrace,
}

enum Format<R> {
    JsonLines(jsonl::JsonlReader<R>),
    Csv(csv::CsvReader<R>),
    FlloatJson(flloat::FlloatReader<R>),
}

/// A streaming reader of trace files.
///
/// ```
/// use bolt::trace::{TraceEvent, TraceFormat, TraceReader, UnknownFluents};
///
/// let input = "[\"a\"]\n{\"a\": false, \"b\": true}\n\n[]\n";
/// let fluents = ["a".to_string(), "b".to_string()];
/// let mut reader = TraceReader::new(
///     input.as_bytes(), "example.jsonl", TraceFormat::JsonLines, &fluents, UnknownFluents::Error,
/// );
/// let mut traces = vec![vec![]];
/// while let Some(event) = reader.next_event()? {
///     match event {
///         TraceEvent::Step(valuation) => traces.last_mut().unwrap().push(valuation.to_vec()),
///         TraceEvent::EndOfTrace => traces.push(vec![]),
///     }
/// }
/// traces.pop(); // every trace is closed, so the last one pushed is the unused next one
/// assert_eq!(traces, [vec![vec![true, false], vec![false, true]], vec![vec![false, false]]]);
/// # Ok::<(), bolt::trace::TraceError>(())
/// ```
pub struct TraceReader<R> {
    context: Context,
    format: Format<R>,
    failed: bool,
}

impl<R: BufRead> TraceReader<R> {
    /// A reader of `input` in `format`, over the known `fluents` (valuations are indexed in
    /// this order). `source_name` is used in errors only (a path, or `<stdin>`).
    pub fn new<S: AsRef<str>>(
        input: R,
        source_name: &str,
        format: TraceFormat,
        fluents: &[S],
        unknown: UnknownFluents,
    ) -> Self {
        let context = Context::new(source_name, Valuation::new(fluents, unknown));
        let format = match format {
            TraceFormat::JsonLines => Format::JsonLines(jsonl::JsonlReader::new(Lines::new(
                input,
                DEFAULT_MAX_LINE_BYTES,
            ))),
            TraceFormat::Csv => Format::Csv(csv::CsvReader::new(Lines::new(
                input,
                DEFAULT_MAX_LINE_BYTES,
            ))),
            TraceFormat::FlloatJson => Format::FlloatJson(flloat::FlloatReader::new(input)),
        };
        TraceReader {
            context,
            format,
            failed: false,
        }
    }

    /// Set the longest line (in bytes) the line formats accept; flloat JSON has no lines and
    /// ignores it.
    pub fn with_max_line_bytes(mut self, max_line_bytes: usize) -> Self {
        match &mut self.format {
            Format::JsonLines(reader) => reader.lines_mut().set_max_line_bytes(max_line_bytes),
            Format::Csv(reader) => reader.lines_mut().set_max_line_bytes(max_line_bytes),
            Format::FlloatJson(_) => {}
        }
        self
    }

    /// The next event: a step of the current trace, or the end of a trace; `None` at the end
    /// of the input. After an error the reader is finished and returns `None`.
    pub fn next_event(&mut self) -> Result<Option<TraceEvent<'_>>, TraceError> {
        if self.failed {
            return Ok(None);
        }
        let cx = &mut self.context;
        let event = match &mut self.format {
            Format::JsonLines(reader) => reader.next(cx),
            Format::Csv(reader) => reader.next(cx),
            Format::FlloatJson(reader) => reader.next(cx),
        };
        match event {
            Ok(Some(Event::Step)) => Ok(Some(TraceEvent::Step(self.context.valuation.values()))),
            Ok(Some(Event::End)) => Ok(Some(TraceEvent::EndOfTrace)),
            Ok(None) => Ok(None),
            Err(error) => {
                self.failed = true;
                Err(error)
            }
        }
    }

    /// The 1-based index of the trace the last event belongs to (0 before the first event).
    pub fn trace_index(&self) -> usize {
        self.context.event_trace
    }

    /// The 1-based line of the last event: the step's line, or where the end of the trace was
    /// found (its separator, the first row of the next CSV trace, its `]`, or the last line;
    /// 0 for an input without lines).
    pub fn line(&self) -> usize {
        self.context.event_line
    }

    /// The number of known fluents, the length of every valuation.
    pub fn num_fluents(&self) -> usize {
        self.context.valuation.values().len()
    }

    /// The source name given to [`TraceReader::new`].
    pub fn source_name(&self) -> &str {
        &self.context.source_name
    }
}

/// Read every trace of `input` into memory: traces, of steps, of valuations. Convenient for
/// small files and tests; use [`TraceReader`] to stream.
///
/// ```
/// use bolt::trace::{TraceFormat, UnknownFluents, read_all};
///
/// let csv = "a,b,trace\n1,0,t1\nTRUE,false,t1\n0,1,t2\n";
/// let traces = read_all(csv.as_bytes(), "t.csv", TraceFormat::Csv, &["a", "b"], UnknownFluents::Error)?;
/// assert_eq!(traces, [vec![vec![true, false], vec![true, false]], vec![vec![false, true]]]);
/// # Ok::<(), bolt::trace::TraceError>(())
/// ```
pub fn read_all<R: BufRead, S: AsRef<str>>(
    input: R,
    source_name: &str,
    format: TraceFormat,
    fluents: &[S],
    unknown: UnknownFluents,
) -> Result<Vec<Vec<Vec<bool>>>, TraceError> {
    let mut reader = TraceReader::new(input, source_name, format, fluents, unknown);
    let mut traces = Vec::new();
    let mut current = Vec::new();
    while let Some(event) = reader.next_event()? {
        match event {
            TraceEvent::Step(valuation) => current.push(valuation.to_vec()),
            TraceEvent::EndOfTrace => traces.push(std::mem::take(&mut current)),
        }
    }
    Ok(traces)
}
