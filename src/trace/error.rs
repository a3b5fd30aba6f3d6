//! Errors of the trace readers: where (source, trace, line, column) and why.
//!
//! Every error a reader returns is located: the source name given to the reader, the 1-based
//! index of the trace being read, the 1-based line, and the 1-based column counted in Unicode
//! characters (not bytes) when a column makes sense. The [`Display`](std::fmt::Display) form is
//! `source:line:column: message (trace N)`, the shape editors and CI logs recognise.

use std::fmt;

/// A malformed trace file, located.
///
/// ```
/// use bolt::trace::{TraceFormat, TraceReader, UnknownFluents};
///
/// let input = "[\"a\"]\n[\"a\", 3]\n";
/// let fluents = ["a"];
/// let mut reader = TraceReader::new(
///     input.as_bytes(), "t.jsonl", TraceFormat::JsonLines, &fluents, UnknownFluents::Error,
/// );
/// assert!(reader.next_event().is_ok());
/// let error = reader.next_event().unwrap_err();
/// assert_eq!((error.trace, error.line, error.column), (1, 2, Some(7)));
/// assert_eq!(
///     error.to_string(),
///     "t.jsonl:2:7: expected a fluent name (a JSON string), found a number (trace 1)",
/// );
/// ```
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct TraceError {
    /// The name of the input, as given to the reader (a path, or `<stdin>`).
    pub source_name: String,
    /// The 1-based index of the trace being read when the error was found.
    pub trace: usize,
    /// The 1-based line of the error.
    pub line: usize,
    /// The 1-based column of the error in characters, when known (not for read failures).
    pub column: Option<usize>,
    /// What is wrong.
    pub kind: TraceErrorKind,
}

impl TraceError {
    /// The message alone, without the location (`kind`'s text).
    pub fn message(&self) -> String {
        self.kind.to_string()
    }
}

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:", self.source_name, self.line)?;
        if let Some(column) = self.column {
            write!(f, "{column}:")?;
        }
        write!(f, " {} (trace {})", self.kind, self.trace)
    }
}

/// Why a trace file was rejected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TraceErrorKind {
    /// Reading the input failed.
    #[error("read error: {0}")]
    Io(String),
    /// The bytes are not UTF-8.
    #[error("invalid UTF-8")]
    InvalidUtf8,
    /// A line (JSON Lines, CSV) is longer than the reader's limit.
    #[error("line longer than {0} bytes")]
    LineTooLong(usize),
    /// Malformed JSON or CSV; the text says what was found and what was expected.
    #[error("{0}")]
    Syntax(String),
    /// The input ends in the middle of a value (an unterminated string, array, object or quoted
    /// field on the last line, or a flloat list that is never closed).
    #[error("the input ends in the middle of a value: expected {expected}")]
    UnexpectedEnd {
        /// What would have completed the value.
        expected: String,
    },
    /// A JSON Lines line that is neither an array nor an object.
    #[error(
        "a step must be a JSON array of fluent names or an object of fluent to boolean, found {0}"
    )]
    NotAStep(String),
    /// A fluent the spec does not know (and the policy is [`UnknownFluents::Error`](super::UnknownFluents::Error)).
    #[error("unknown fluent `{0}`")]
    UnknownFluent(String),
    /// The same fluent twice in one step.
    #[error("fluent `{0}` given twice in one step")]
    DuplicateFluent(String),
    /// A value that is not a boolean.
    #[error("the value of `{fluent}` must be a boolean, found {found}")]
    NotBoolean {
        /// The fluent (or CSV column) whose value is wrong.
        fluent: String,
        /// What was found instead.
        found: String,
    },
    /// A `trace_end` marker that is not exactly `{"trace_end": true}`.
    #[error("bad trace separator: {0}")]
    BadTraceEnd(String),
    /// A CSV header that names a column twice.
    #[error("column `{0}` appears twice in the header")]
    DuplicateColumn(String),
    /// A CSV row with another number of fields than the header.
    #[error("the header has {expected} fields but this row has {found}")]
    FieldCount {
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
}

/// A `--format` value that names no trace format.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown trace format `{0}` (expected jsonl, csv or json)")]
pub struct ParseTraceFormatError(pub String);
