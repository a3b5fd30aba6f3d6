//! Rendering of located errors (parse, spec, trace) for the terminal, with codespan-reporting.
//!
//! Library errors carry byte spans; this is the one place that turns them into
//! `file:line:column` with the offending line and a marker. The output is bounded whatever the
//! input: when the lines the span covers are longer than [`MAX_LINE`] bytes or [`MAX_REGION`] in
//! all, only the first is shown, as a window of about [`CONTEXT`] characters on each side of the
//! error with `…` where it is cut, and the marker covers at most [`CONTEXT`] characters of the
//! span; line and column are those of the whole text. Cost: linear in the text before the error
//! (to count lines and columns).

use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::{Error, Files, SimpleFile};
use codespan_reporting::term::{self, Config};

use bolt::syntax::Span;

/// Lines up to this many bytes are shown whole.
pub const MAX_LINE: usize = 200;

/// Spans over lines up to this many bytes in all are shown whole (codespan marks every line).
pub const MAX_REGION: usize = 4000;

/// Characters shown on each side of the error on a longer line.
pub const CONTEXT: usize = 60;

/// Render an error located at `span` in `source` (named `name`) as text with the offending
/// line and a marker, plus notes (for example "expected one of …").
pub fn render(name: &str, source: &str, span: Span, message: &str, notes: &[String]) -> String {
    let start = floor_char(source, span.start.min(source.len()));
    let end = floor_char(source, span.end.clamp(start, source.len()));
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[start..]
        .find('\n')
        .map_or(source.len(), |i| start + i);
    let diagnostic = |range: std::ops::Range<usize>| {
        Diagnostic::error()
            .with_message(message)
            .with_labels(vec![Label::primary((), range)])
            .with_notes(notes.to_vec())
    };
    // The lines the span covers, shown whole when they are few and short.
    let last_line_end = source[end..].find('\n').map_or(source.len(), |i| end + i);
    let region = &source[line_start..last_line_end];
    let whole = region.len() <= MAX_REGION && region.lines().all(|l| l.len() <= MAX_LINE);
    let mut out = term::termcolor::NoColor::new(Vec::new());
    let emitted = if whole {
        let file = SimpleFile::new(name, source);
        term::emit(&mut out, &Config::default(), &file, &diagnostic(start..end))
    } else {
        let window = Window::new(name, source, start, end, line_start, line_end);
        let range = window.label.clone();
        term::emit(&mut out, &Config::default(), &window, &diagnostic(range))
    };
    if emitted.is_err() {
        return format!("{name}: {message}");
    }
    String::from_utf8_lossy(&out.into_inner()).into_owned()
}

/// The largest char boundary of `s` at or before `i`.
fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// `n` characters forward from `i` (or the end of `s`).
fn chars_forward(s: &str, i: usize, n: usize) -> usize {
    s[i..].char_indices().nth(n).map_or(s.len(), |(k, _)| i + k)
}

/// `n` characters back from `i` (or the start).
fn chars_back(s: &str, i: usize, n: usize) -> usize {
    s[..i]
        .char_indices()
        .rev()
        .nth(n.saturating_sub(1))
        .map_or(0, |(k, _)| k)
}

/// A cut-out of one long line, seen by codespan as a one-line file whose line and columns are
/// those of the whole text.
struct Window<'a> {
    name: &'a str,
    /// `…` + the window + `…`.
    shown: String,
    /// Where the error is, in `shown`.
    label: std::ops::Range<usize>,
    /// The line's number in the whole text (1-based).
    line_number: usize,
    /// The column (1-based, in characters) of the first byte of the window, and that byte's
    /// offset in `shown`.
    first_column: usize,
    offset: usize,
}

impl<'a> Window<'a> {
    fn new(
        name: &'a str,
        source: &str,
        start: usize,
        end: usize,
        line_start: usize,
        line_end: usize,
    ) -> Self {
        let from = chars_back(source, start, CONTEXT).max(line_start);
        let marked_end = end.min(line_end).min(chars_forward(source, start, CONTEXT));
        let to = chars_forward(source, marked_end.max(start), CONTEXT).min(line_end);
        let before = if from > line_start { "…" } else { "" };
        let after = if to < line_end { "…" } else { "" };
        let shown = format!("{before}{}{after}", &source[from..to]);
        let offset = before.len();
        Window {
            name,
            label: offset + start - from..offset + marked_end.max(start) - from,
            shown,
            line_number: source[..start].matches('\n').count() + 1,
            first_column: source[line_start..from].chars().count() + 1,
            offset,
        }
    }
}

impl<'a> Files<'a> for Window<'_> {
    type FileId = ();
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, (): ()) -> Result<&'a str, Error> {
        Ok(self.name)
    }

    fn source(&'a self, (): ()) -> Result<&'a str, Error> {
        Ok(&self.shown)
    }

    fn line_index(&'a self, (): (), _byte_index: usize) -> Result<usize, Error> {
        Ok(0)
    }

    fn line_number(&'a self, (): (), _line_index: usize) -> Result<usize, Error> {
        Ok(self.line_number)
    }

    fn column_number(
        &'a self,
        (): (),
        _line_index: usize,
        byte_index: usize,
    ) -> Result<usize, Error> {
        let at = byte_index.clamp(self.offset, self.shown.len());
        let into = self
            .shown
            .get(self.offset..at)
            .map_or(0, |s| s.chars().count());
        Ok(self.first_column + into)
    }

    fn line_range(&'a self, (): (), line_index: usize) -> Result<std::ops::Range<usize>, Error> {
        match line_index {
            0 => Ok(0..self.shown.len()),
            max => Err(Error::LineTooLarge { given: max, max: 0 }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_lines_are_shown_whole() {
        let text = "a &\nb c";
        let out = render("f", text, Span::new(6, 7), "unexpected `c`", &[]);
        assert!(out.contains("f:2:3"), "{out}");
        assert!(out.contains("b c"), "{out}");
    }

    #[test]
    fn a_long_line_is_windowed_with_its_true_position() {
        let n = 1_000_000;
        let text = format!("{}) {}", "a & ".repeat(n / 4), "b & ".repeat(n / 4));
        let at = n; // the `)`
        let out = render(
            "big.ltlf",
            &text,
            Span::new(at, at + 1),
            "unexpected `)`",
            &[],
        );
        assert!(out.len() < 1000, "{} bytes:\n{out}", out.len());
        assert!(out.contains(&format!("big.ltlf:1:{}", at + 1)), "{out}");
        assert!(out.contains("…a & a & a &"), "{out}");
        assert!(out.contains(") b & b"), "{out}");
        // The marker stands under the `)`.
        let shown = out.lines().find(|l| l.contains(") b &")).unwrap();
        let marker = out.lines().find(|l| l.contains('^')).unwrap();
        let col = |s: &str, c: char| s.chars().position(|x| x == c).unwrap();
        assert_eq!(col(shown, ')'), col(marker, '^'));
    }

    #[test]
    fn a_long_span_is_marked_in_part() {
        let text = format!("formula f reward 1: {};", "a | ".repeat(100_000) + "a");
        let out = render("s.bolt", &text, Span::new(0, text.len()), "twice", &[]);
        assert!(out.len() < 1000, "{} bytes", out.len());
        assert!(out.contains("s.bolt:1:1"), "{out}");
        assert!(out.matches('^').count() <= CONTEXT + 1, "{out}");
    }

    #[test]
    fn multibyte_text_and_errors_at_the_end() {
        let text = format!("{}é", "ü".repeat(10_000));
        let out = render("u", &text, Span::new(text.len(), text.len()), "end", &[]);
        assert!(out.contains("u:1:10002"), "{out}");
        assert!(out.len() < 1000);
        // A span that does not fall on a char boundary is moved back to one.
        let out = render("u", &text, Span::new(3, 5), "inside", &[]);
        assert!(out.contains("u:1:2"), "{out}");
    }
}
