//! flloat-style JSON traces: the whole input is one JSON list of steps, each a list of the true
//! fluents (`[["a"], [], ["a", "b"]]`), or a list of such traces for several.
//!
//! The input is one JSON value, so it is read whole (memory O(file size); use JSON Lines for
//! traces too long for memory); steps are then produced lazily from the text, so an error late
//! in the file still comes after the steps before it. Which shape a file has is decided before
//! parsing: it is a list of traces iff some array in it nests three deep (`[[[`). Hence `[[]]`
//! is one trace of one empty step, `[]` and an empty input are one empty trace, and a list of
//! traces that are all empty cannot be written in this format.

use std::io::BufRead;

use super::context::{Context, Event};
use super::error::{TraceError, TraceErrorKind};
use super::json::{Failure, Scan, Scanner};
use super::lines::column_of;
use super::valuation::Valuation;

const BYTE_ORDER_MARK: &[u8] = b"\xEF\xBB\xBF";

enum Phase {
    Start,
    /// Inside a trace's list of steps.
    Steps {
        first: bool,
    },
    /// Inside the outer list of a several-trace file.
    Traces {
        first: bool,
    },
    /// After the outer list: only white space may follow.
    After,
    Done,
}

pub(crate) struct FlloatReader<R> {
    input: R,
    text: String,
    pos: usize,
    phase: Phase,
    several: bool,
    scratch: String,
    lines: LineCounter,
}

impl<R: BufRead> FlloatReader<R> {
    pub(crate) fn new(input: R) -> Self {
        FlloatReader {
            input,
            text: String::new(),
            pos: 0,
            phase: Phase::Start,
            several: false,
            scratch: String::new(),
            lines: LineCounter::default(),
        }
    }

    pub(crate) fn next(&mut self, cx: &mut Context) -> Result<Option<Event>, TraceError> {
        loop {
            match self.phase {
                Phase::Start => match self.start(cx) {
                    Ok(Some(event)) => return Ok(Some(event)),
                    Ok(None) => continue,
                    Err(error) => {
                        self.phase = Phase::Done;
                        return Err(error);
                    }
                },
                Phase::Done => return Ok(None),
                Phase::Steps { .. } | Phase::Traces { .. } | Phase::After => {}
            }
            let mut scanner = Scanner::new(&self.text, self.pos);
            scanner.skip_ws();
            let outcome = match self.phase {
                Phase::Traces { first } => trace_item(&mut scanner, first).map(|phase| {
                    self.phase = phase;
                    None
                }),
                Phase::Steps { first } => {
                    let several = self.several;
                    step_item(&mut scanner, first, &mut cx.valuation, &mut self.scratch).map(
                        |(event, at)| {
                            self.phase = match event {
                                Event::Step => Phase::Steps { first: false },
                                Event::End if several => Phase::Traces { first: false },
                                Event::End => Phase::After,
                            };
                            Some((event, at))
                        },
                    )
                }
                _ => match scanner.peek() {
                    None => {
                        self.phase = Phase::Done;
                        return Ok(None);
                    }
                    Some(_) => Err(scanner.fail(TraceErrorKind::Syntax(format!(
                        "unexpected {} after the end of the trace list",
                        scanner.describe_value()
                    )))),
                },
            };
            self.pos = scanner.pos();
            match outcome {
                Ok(None) => {}
                Ok(Some((event, at))) => {
                    let line = self.lines.line(self.text.as_bytes(), at);
                    match event {
                        Event::Step => cx.step(line),
                        Event::End => cx.end_trace(line),
                    }
                    return Ok(Some(event));
                }
                Err(failure) => {
                    let after_list = matches!(self.phase, Phase::After);
                    self.phase = Phase::Done;
                    let (line, column) = self.lines.locate(self.text.as_bytes(), failure.pos);
                    let mut error = cx.error(line, Some(column), failure.kind);
                    // Text after the list belongs to no trace: name the last one.
                    if after_list {
                        error.trace = error.trace.saturating_sub(1).max(1);
                    }
                    return Err(error);
                }
            }
        }
    }

    /// Read the whole input, check it is UTF-8, and open the outer list; an input of only
    /// white space is one empty trace, whose end this returns.
    fn start(&mut self, cx: &mut Context) -> Result<Option<Event>, TraceError> {
        let mut bytes = Vec::new();
        if let Err(e) = self.input.read_to_end(&mut bytes) {
            return Err(cx.error(1, None, TraceErrorKind::Io(e.to_string())));
        }
        let bom = if bytes.starts_with(BYTE_ORDER_MARK) {
            BYTE_ORDER_MARK.len()
        } else {
            0
        };
        self.lines = LineCounter::starting_at(bom);
        self.text = match String::from_utf8(bytes) {
            Ok(text) => text,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let (line, column) = self.lines.locate(e.as_bytes(), at);
                return Err(cx.error(line, Some(column), TraceErrorKind::InvalidUtf8));
            }
        };
        let mut scanner = Scanner::new(&self.text, bom);
        scanner.skip_ws();
        self.pos = scanner.pos();
        match scanner.peek() {
            None => {
                self.phase = Phase::Done;
                let line = self.lines.line(self.text.as_bytes(), self.pos);
                cx.end_trace(line);
                Ok(Some(Event::End))
            }
            Some(b'[') => {
                self.several = nests_three_deep(&self.text.as_bytes()[self.pos..]);
                self.pos += 1;
                self.phase = if self.several {
                    Phase::Traces { first: true }
                } else {
                    Phase::Steps { first: true }
                };
                Ok(None)
            }
            Some(_) => {
                let kind = TraceErrorKind::Syntax(format!(
                    "expected `[` (a flloat trace is a JSON list of steps), found {}",
                    scanner.describe_value()
                ));
                let (line, column) = self.lines.locate(self.text.as_bytes(), self.pos);
                Err(cx.error(line, Some(column), kind))
            }
        }
    }
}

/// The separator before an item of a list (none before the first), or the list's `]`.
/// Returns whether the list closed.
fn separator(scanner: &mut Scanner<'_>, first: bool) -> Scan<bool> {
    if scanner.peek() == Some(b']') && first {
        scanner.bump();
        return Ok(true);
    }
    if !first {
        match scanner.peek() {
            Some(b',') => {
                scanner.bump();
                scanner.skip_ws();
            }
            Some(b']') => {
                scanner.bump();
                return Ok(true);
            }
            _ => return Err(scanner.unexpected("`,` or `]`")),
        }
    }
    Ok(false)
}

/// In the outer list: open the next trace, or close the list.
fn trace_item(scanner: &mut Scanner<'_>, first: bool) -> Scan<Phase> {
    if separator(scanner, first)? {
        return Ok(Phase::After);
    }
    if scanner.peek() != Some(b'[') {
        return Err(not_a_list(scanner, "a trace (a JSON list of steps)"));
    }
    scanner.bump();
    Ok(Phase::Steps { first: true })
}

/// In a trace: the next step, or the end of the trace; with the byte offset of the step's `[`
/// or of the trace's `]`.
fn step_item(
    scanner: &mut Scanner<'_>,
    first: bool,
    valuation: &mut Valuation,
    scratch: &mut String,
) -> Scan<(Event, usize)> {
    let at = scanner.pos();
    if separator(scanner, first)? {
        return Ok((Event::End, at));
    }
    let at = scanner.pos();
    if scanner.peek() != Some(b'[') {
        return Err(not_a_list(scanner, "a step (a JSON list of fluent names)"));
    }
    valuation.begin();
    scanner.set(valuation, scratch)?;
    Ok((Event::Step, at))
}

fn not_a_list(scanner: &Scanner<'_>, expected: &str) -> Failure {
    if scanner.peek().is_none() {
        return scanner.unexpected(expected);
    }
    scanner.fail(TraceErrorKind::Syntax(format!(
        "expected {expected}, found {}",
        scanner.describe_value()
    )))
}

/// Whether some array nests three deep, brackets inside strings not counted (the text need not
/// be well formed: this only chooses how to parse it).
fn nests_three_deep(bytes: &[u8]) -> bool {
    let mut depth = 0usize;
    let mut in_string = false;
    let mut escaped = false;
    for &b in bytes {
        if in_string {
            match b {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'[' => {
                depth += 1;
                if depth >= 3 {
                    return true;
                }
            }
            b']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    false
}

/// Line and column of byte offsets that only grow, in O(text) in total.
#[derive(Default)]
struct LineCounter {
    counted: usize,
    newlines: usize,
    line_start: usize,
}

impl LineCounter {
    /// A counter whose line 1 starts at byte `start` (after a byte order mark).
    fn starting_at(start: usize) -> Self {
        LineCounter {
            counted: start,
            newlines: 0,
            line_start: start,
        }
    }

    /// The 1-based line of byte `pos` of `bytes`, in time linear in the distance from the
    /// previous call's `pos` (events only need the line).
    fn line(&mut self, bytes: &[u8], pos: usize) -> usize {
        let pos = pos.min(bytes.len());
        if pos < self.counted {
            *self = LineCounter::default();
        }
        for (i, &b) in bytes.iter().enumerate().take(pos).skip(self.counted) {
            if b == b'\n' {
                self.newlines += 1;
                self.line_start = i + 1;
            }
        }
        self.counted = pos;
        self.newlines + 1
    }

    /// The 1-based line and column (in characters) of byte `pos` of `bytes`; the column costs
    /// time linear in the length of the line, so it is only computed for errors.
    fn locate(&mut self, bytes: &[u8], pos: usize) -> (usize, usize) {
        let pos = pos.min(bytes.len());
        let line = self.line(bytes, pos);
        (
            line,
            column_of(&bytes[self.line_start..], pos - self.line_start),
        )
    }
}
