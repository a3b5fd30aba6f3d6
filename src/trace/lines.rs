//! Line-by-line input for the line formats (JSON Lines, CSV), in constant memory.
//!
//! One buffer is reused for every line, so memory is bounded by the longest line, which is
//! itself capped (`max_line_bytes`) so that a file without newlines cannot exhaust memory.
//! A line ends at `\n`; one `\r` before it is dropped (CRLF files); a UTF-8 byte order mark at
//! the start of the input is skipped. Each line is checked to be UTF-8 before it is parsed.

use std::io::{BufRead, Read};

use super::error::TraceErrorKind;

const BYTE_ORDER_MARK: &[u8] = b"\xEF\xBB\xBF";

/// A located failure while reading a line: 1-based line, 1-based column if known.
pub(crate) struct LineFailure {
    pub(crate) line: usize,
    pub(crate) column: Option<usize>,
    pub(crate) kind: TraceErrorKind,
}

/// One line of the input, borrowed from the reader's buffer.
pub(crate) struct Line<'a> {
    /// The text, without the line ending (and without a byte order mark on line 1).
    pub(crate) text: &'a str,
    /// The 1-based line number.
    pub(crate) number: usize,
    /// Whether a newline ended it (false only for a last line without one).
    pub(crate) terminated: bool,
}

/// The lines of a [`BufRead`].
pub(crate) struct Lines<R> {
    input: R,
    buffer: Vec<u8>,
    /// Start of the current line's text in `buffer` (3 after a byte order mark on line 1).
    start: usize,
    line: usize,
    max_line_bytes: usize,
}

impl<R: BufRead> Lines<R> {
    pub(crate) fn new(input: R, max_line_bytes: usize) -> Self {
        Lines {
            input,
            buffer: Vec::new(),
            start: 0,
            line: 0,
            max_line_bytes,
        }
    }

    pub(crate) fn set_max_line_bytes(&mut self, max_line_bytes: usize) {
        self.max_line_bytes = max_line_bytes;
    }

    /// The 1-based number of the last line read (0 before the first).
    pub(crate) fn line(&self) -> usize {
        self.line
    }

    /// The next line without its line ending, or `None` at the end of the input.
    pub(crate) fn next_line(&mut self) -> Result<Option<Line<'_>>, LineFailure> {
        self.buffer.clear();
        let limit = u64::try_from(self.max_line_bytes)
            .unwrap_or(u64::MAX)
            .saturating_add(1);
        let read = (&mut self.input)
            .take(limit)
            .read_until(b'\n', &mut self.buffer);
        let line = self.line + 1;
        match read {
            Ok(0) => return Ok(None),
            Ok(_) => {}
            Err(e) => {
                return Err(LineFailure {
                    line,
                    column: None,
                    kind: TraceErrorKind::Io(e.to_string()),
                });
            }
        }
        self.line = line;
        let terminated = self.buffer.last() == Some(&b'\n');
        if terminated {
            self.buffer.pop();
            if self.buffer.last() == Some(&b'\r') {
                self.buffer.pop();
            }
        } else if self.buffer.len() > self.max_line_bytes {
            return Err(LineFailure {
                line,
                column: None,
                kind: TraceErrorKind::LineTooLong(self.max_line_bytes),
            });
        }
        self.start = if line == 1 && self.buffer.starts_with(BYTE_ORDER_MARK) {
            3
        } else {
            0
        };
        let text = &self.buffer[self.start..];
        match std::str::from_utf8(text) {
            Ok(text) => Ok(Some(Line {
                text,
                number: line,
                terminated,
            })),
            Err(e) => Err(LineFailure {
                line,
                column: Some(column_of(text, e.valid_up_to())),
                kind: TraceErrorKind::InvalidUtf8,
            }),
        }
    }
}

/// The 1-based column, in characters, of byte `offset` of `line`; `offset` is a character
/// boundary or the end of the line (one past its last character).
pub(crate) fn column_of(line: &[u8], offset: usize) -> usize {
    let end = offset.min(line.len());
    line[..end].iter().filter(|&&b| (b & 0xC0) != 0x80).count() + 1
}
