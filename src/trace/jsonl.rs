//! JSON Lines traces: one step per line, traces separated by blank lines or `{"trace_end": true}`.
//!
//! Reads line by line: memory is one line buffer and one valuation, whatever the trace length.
//! Separator rules (also in `docs/trace-formats.md`): a `trace_end` line always ends the current
//! trace, even an empty one; a blank line ends the current trace only if it has a step, so runs
//! of blank lines, and blank lines at the start or the end of the file, start nothing; at the end
//! of the input the current trace is ended if it has a step or if no trace was ended before (an
//! empty file is one empty trace).

use std::io::BufRead;

use super::context::{Context, Event};
use super::error::TraceError;
use super::json::{LineKind, Scanner};
use super::lines::Lines;

pub(crate) struct JsonlReader<R> {
    lines: Lines<R>,
    scratch: String,
    steps_in_trace: u64,
    ended_any: bool,
    done: bool,
}

impl<R: BufRead> JsonlReader<R> {
    pub(crate) fn new(lines: Lines<R>) -> Self {
        JsonlReader {
            lines,
            scratch: String::new(),
            steps_in_trace: 0,
            ended_any: false,
            done: false,
        }
    }

    pub(crate) fn lines_mut(&mut self) -> &mut Lines<R> {
        &mut self.lines
    }

    pub(crate) fn next(&mut self, cx: &mut Context) -> Result<Option<Event>, TraceError> {
        loop {
            if self.done {
                return Ok(None);
            }
            let line = match self.lines.next_line() {
                Ok(Some(line)) => line,
                Ok(None) => {
                    self.done = true;
                    if self.steps_in_trace > 0 || !self.ended_any {
                        self.ended_any = true;
                        cx.end_trace(self.lines.line());
                        return Ok(Some(Event::End));
                    }
                    return Ok(None);
                }
                Err(failure) => return Err(cx.line_failure(failure)),
            };
            let mut scanner = Scanner::new(line.text, 0);
            let kind = match scanner.line(&mut cx.valuation, &mut self.scratch) {
                Ok(kind) => kind,
                Err(failure) => return Err(cx.scan_failure(&line, failure)),
            };
            match kind {
                LineKind::Blank if self.steps_in_trace == 0 => {}
                LineKind::Blank | LineKind::TraceEnd => {
                    self.steps_in_trace = 0;
                    self.ended_any = true;
                    cx.end_trace(line.number);
                    return Ok(Some(Event::End));
                }
                LineKind::Step => {
                    self.steps_in_trace += 1;
                    cx.step(line.number);
                    return Ok(Some(Event::Step));
                }
            }
        }
    }
}
