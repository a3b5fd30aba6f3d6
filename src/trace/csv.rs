//! CSV traces: a header of fluent names, then one row of booleans per step.
//!
//! Values are `0`, `1`, `true`, `false`, the words in any letter case, with spaces or tabs
//! around them allowed; a field may be double-quoted (`""` is a quote inside one) but may not
//! span lines. The column named `trace` (exactly) holds a trace id, unless `trace` is one of the
//! reader's fluents, in which case it is that fluent's column like any other: consecutive rows
//! with the same id form one trace, and a change of id starts the next one (ids need not be
//! unique; a reappearing id starts a new trace). Without an id column the file is one trace. Blank lines are
//! skipped; an empty file or a header alone is one empty trace. Read line by line in constant
//! memory; a row allocates nothing.

use std::io::BufRead;

use rustc_hash::FxHashSet;

use super::context::{Context, Event};
use super::error::{TraceError, TraceErrorKind};
use super::json::{Failure, Scan, describe_char};
use super::lines::{Line, Lines};
use super::valuation::Slot;

/// The name of the trace-id column (when no fluent has that name).
const TRACE_COLUMN: &str = "trace";

enum Column {
    Fluent(usize),
    Ignored,
    TraceId,
}

/// One field of a line: where its text starts, and its text (inside the quotes, `""` not yet
/// undoubled, if it was quoted).
struct Field<'a> {
    at: usize,
    text: &'a str,
    quoted: bool,
}

impl Field<'_> {
    /// The field's value, with `""` undoubled in a quoted field, appended to `out`.
    fn unquote_into(&self, out: &mut String) {
        if !self.quoted {
            out.push_str(self.text);
            return;
        }
        for (i, part) in self.text.split("\"\"").enumerate() {
            if i > 0 {
                out.push('"');
            }
            out.push_str(part);
        }
    }

    fn boolean(&self) -> Option<bool> {
        // Single digits first: they are what machine-written CSV holds.
        match self.text.as_bytes() {
            [b'1'] => Some(true),
            [b'0'] => Some(false),
            t if t.eq_ignore_ascii_case(b"true") => Some(true),
            t if t.eq_ignore_ascii_case(b"false") => Some(false),
            _ => None,
        }
    }

    fn describe(&self) -> String {
        if self.text.is_empty() {
            "an empty field (expected 0, 1, true or false)".to_owned()
        } else {
            format!("`{}` (expected 0, 1, true or false)", self.text)
        }
    }
}

pub(crate) struct CsvReader<R> {
    lines: Lines<R>,
    /// `None` until the header is read.
    columns: Option<Vec<Column>>,
    names: Vec<String>,
    trace_id: String,
    row_id: String,
    steps_in_trace: u64,
    /// A row already in the valuation, to return after the end of the previous trace.
    pending_row: Option<usize>,
    ended_any: bool,
    done: bool,
}

impl<R: BufRead> CsvReader<R> {
    pub(crate) fn new(lines: Lines<R>) -> Self {
        CsvReader {
            lines,
            columns: None,
            names: Vec::new(),
            trace_id: String::new(),
            row_id: String::new(),
            steps_in_trace: 0,
            pending_row: None,
            ended_any: false,
            done: false,
        }
    }

    pub(crate) fn lines_mut(&mut self) -> &mut Lines<R> {
        &mut self.lines
    }

    pub(crate) fn next(&mut self, cx: &mut Context) -> Result<Option<Event>, TraceError> {
        if let Some(line) = self.pending_row.take() {
            self.steps_in_trace += 1;
            cx.step(line);
            return Ok(Some(Event::Step));
        }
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
            if line.text.bytes().all(|b| b == b' ' || b == b'\t') {
                continue;
            }
            let Some(columns) = &self.columns else {
                let (columns, names) = header(&line, cx)?;
                self.columns = Some(columns);
                self.names = names;
                continue;
            };
            let row_id = &mut self.row_id;
            let names = &self.names;
            row_id.clear();
            cx.valuation.begin();
            let valuation = &mut cx.valuation;
            let mut extra_at = None;
            let mut id_read = false;
            let split = split(line.text, |i, field| {
                match columns.get(i) {
                    None => {
                        extra_at.get_or_insert(field.at);
                    }
                    Some(Column::TraceId) => {
                        field.unquote_into(row_id);
                        id_read = true;
                    }
                    Some(column) => {
                        let Some(value) = field.boolean() else {
                            return Err(Failure {
                                pos: field.at,
                                kind: TraceErrorKind::NotBoolean {
                                    fluent: names[i].clone(),
                                    found: field.describe(),
                                },
                            });
                        };
                        if let Column::Fluent(k) = column {
                            valuation.set_unchecked(*k, value);
                        }
                    }
                }
                Ok(())
            });
            let failure = match split {
                Err(failure) => Some(failure),
                Ok(found) if found != columns.len() => Some(Failure {
                    pos: extra_at.unwrap_or(line.text.len()),
                    kind: TraceErrorKind::FieldCount {
                        expected: columns.len(),
                        found,
                    },
                }),
                Ok(_) => None,
            };
            let starts_trace = id_read && self.steps_in_trace > 0 && self.row_id != self.trace_id;
            if let Some(failure) = failure {
                let mut error = cx.scan_failure(&line, failure);
                // A bad row whose id was read belongs to the trace that id starts.
                if starts_trace {
                    error.trace += 1;
                }
                return Err(error);
            }
            let number = line.number;
            if starts_trace {
                std::mem::swap(&mut self.row_id, &mut self.trace_id);
                self.steps_in_trace = 0;
                self.pending_row = Some(number);
                cx.end_trace(number);
                return Ok(Some(Event::End));
            }
            if self.steps_in_trace == 0 {
                std::mem::swap(&mut self.row_id, &mut self.trace_id);
            }
            self.steps_in_trace += 1;
            cx.step(number);
            return Ok(Some(Event::Step));
        }
    }
}

/// The columns of a header line, and their names.
fn header(line: &Line<'_>, cx: &Context) -> Result<(Vec<Column>, Vec<String>), TraceError> {
    let mut columns = Vec::new();
    let mut names = Vec::new();
    let mut seen = FxHashSet::default();
    split(line.text, |_, field| {
        let mut name = String::new();
        field.unquote_into(&mut name);
        let fail = |kind| {
            Err(Failure {
                pos: field.at,
                kind,
            })
        };
        if name.is_empty() {
            return fail(TraceErrorKind::Syntax(
                "empty column name in the header".to_owned(),
            ));
        }
        if !seen.insert(name.clone()) {
            return fail(TraceErrorKind::DuplicateColumn(name));
        }
        // A fluent named `trace` keeps its name: the id column is `trace` only otherwise.
        let column = match cx.valuation.slot(&name) {
            Ok(Slot::Known(i)) => Column::Fluent(i),
            _ if name == TRACE_COLUMN => Column::TraceId,
            Ok(Slot::Ignored) => Column::Ignored,
            Err(kind) => return fail(kind),
        };
        columns.push(column);
        names.push(name);
        Ok(())
    })
    .map_err(|failure| cx.scan_failure(line, failure))?;
    Ok((columns, names))
}

/// Split `line` at commas, calling `visit` with each field's index and field; returns the
/// number of fields (an empty line has one, empty, field).
fn split<'a>(line: &'a str, mut visit: impl FnMut(usize, Field<'a>) -> Scan<()>) -> Scan<usize> {
    let bytes = line.as_bytes();
    let skip_blanks = |mut pos: usize| {
        while let Some(b' ' | b'\t') = bytes.get(pos) {
            pos += 1;
        }
        pos
    };
    let mut pos = 0;
    let mut count = 0;
    loop {
        pos = skip_blanks(pos);
        let field = if bytes.get(pos) == Some(&b'"') {
            let start = pos + 1;
            pos = start;
            loop {
                match bytes.get(pos) {
                    None => {
                        let expected = "`\"` to close the quoted field".to_owned();
                        return Err(Failure {
                            pos,
                            kind: TraceErrorKind::UnexpectedEnd { expected },
                        });
                    }
                    Some(b'"') if bytes.get(pos + 1) == Some(&b'"') => pos += 2,
                    Some(b'"') => break,
                    Some(_) => pos += 1,
                }
            }
            let field = Field {
                at: start - 1,
                text: &line[start..pos],
                quoted: true,
            };
            pos = skip_blanks(pos + 1);
            if let Some(&b) = bytes.get(pos).filter(|&&b| b != b',') {
                let found = line[pos..]
                    .chars()
                    .next()
                    .map_or_else(|| char::from(b).to_string(), describe_char);
                return Err(Failure {
                    pos,
                    kind: TraceErrorKind::Syntax(format!(
                        "expected `,` after a quoted field, found {found}"
                    )),
                });
            }
            field
        } else {
            let start = pos;
            while let Some(&b) = bytes.get(pos) {
                match b {
                    b',' => break,
                    b'"' => {
                        return Err(Failure {
                            pos,
                            kind: TraceErrorKind::Syntax(
                                "a `\"` inside an unquoted field (quote the whole field)"
                                    .to_owned(),
                            ),
                        });
                    }
                    _ => pos += 1,
                }
            }
            let mut end = pos;
            while end > start && matches!(bytes[end - 1], b' ' | b'\t') {
                end -= 1;
            }
            Field {
                at: start,
                text: &line[start..end],
                quoted: false,
            }
        };
        visit(count, field)?;
        count += 1;
        if pos >= bytes.len() {
            return Ok(count);
        }
        pos += 1;
    }
}

#[cfg(test)]
mod tests {
    use crate::trace::{TraceFormat, UnknownFluents, read_all};

    fn read(text: &str, fluents: &[&str], unknown: UnknownFluents) -> Vec<Vec<Vec<bool>>> {
        read_all(text.as_bytes(), "t.csv", TraceFormat::Csv, fluents, unknown).unwrap()
    }

    #[test]
    fn the_trace_column_is_a_fluent_when_the_reader_has_one_of_that_name() {
        let text = "trace,a\n1,1\n0,0\n";
        let as_fluent = read(text, &["trace", "a"], UnknownFluents::Error);
        assert_eq!(as_fluent, [vec![vec![true, true], vec![false, false]]]);
        // Otherwise it holds ids: `1` then `0` are two traces, ignoring unknown names or not.
        for unknown in [UnknownFluents::Error, UnknownFluents::Ignore] {
            let as_ids = read(text, &["a"], unknown);
            assert_eq!(as_ids, [vec![vec![true]], vec![vec![false]]]);
        }
    }
}
