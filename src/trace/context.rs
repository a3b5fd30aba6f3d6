//! State shared by the format readers: the source name, the valuation, the trace counter, and
//! the turning of byte offsets into located [`TraceError`]s.

use super::error::{TraceError, TraceErrorKind};
use super::json::Failure;
use super::lines::{Line, LineFailure, column_of};
use super::valuation::Valuation;

/// What a format reader produced; the step itself is in `Context::valuation`.
pub(crate) enum Event {
    Step,
    End,
}

pub(crate) struct Context {
    pub(crate) source_name: String,
    pub(crate) valuation: Valuation,
    /// The 1-based index of the trace being read.
    pub(crate) trace: usize,
    /// The trace and line of the last event returned.
    pub(crate) event_trace: usize,
    pub(crate) event_line: usize,
}

impl Context {
    pub(crate) fn new(source_name: &str, valuation: Valuation) -> Self {
        Context {
            source_name: source_name.to_owned(),
            valuation,
            trace: 1,
            event_trace: 0,
            event_line: 0,
        }
    }

    pub(crate) fn step(&mut self, line: usize) {
        self.event_trace = self.trace;
        self.event_line = line;
    }

    pub(crate) fn end_trace(&mut self, line: usize) {
        self.step(line);
        self.trace += 1;
    }

    pub(crate) fn error(
        &self,
        line: usize,
        column: Option<usize>,
        kind: TraceErrorKind,
    ) -> TraceError {
        TraceError {
            source_name: self.source_name.clone(),
            trace: self.trace,
            line,
            column,
            kind,
        }
    }

    pub(crate) fn line_failure(&self, failure: LineFailure) -> TraceError {
        self.error(failure.line, failure.column, failure.kind)
    }

    /// A failure at a byte offset of `line`. Running out of text on a line that has a newline is
    /// a syntax error ("end of line"); only on an unterminated last line does the input itself
    /// end in the middle of a value.
    pub(crate) fn scan_failure(&self, line: &Line<'_>, failure: Failure) -> TraceError {
        let kind = match failure.kind {
            TraceErrorKind::UnexpectedEnd { expected } if line.terminated => {
                TraceErrorKind::Syntax(format!("unexpected end of line, expected {expected}"))
            }
            kind => kind,
        };
        self.error(
            line.number,
            Some(column_of(line.text.as_bytes(), failure.pos)),
            kind,
        )
    }
}
