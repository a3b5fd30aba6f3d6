//! Rendering of located errors (parse, spec, trace) for the terminal, with codespan-reporting.
//!
//! Library errors carry byte spans; this is the one place that turns them into
//! `file:line:column` with the offending line and a marker.

use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, Config};

use bolt::syntax::Span;

/// Render an error located at `span` in `source` (named `name`) as text with the offending
/// line and a marker, plus notes (for example "expected one of …").
pub fn render(name: &str, source: &str, span: Span, message: &str, notes: &[String]) -> String {
    let file = SimpleFile::new(name, source);
    let start = span.start.min(source.len());
    let end = span.end.clamp(start, source.len());
    let diagnostic = Diagnostic::error()
        .with_message(message)
        .with_labels(vec![Label::primary((), start..end)])
        .with_notes(notes.to_vec());
    let mut out = term::termcolor::NoColor::new(Vec::new());
    if term::emit(&mut out, &Config::default(), &file, &diagnostic).is_err() {
        return format!("{name}: {message}");
    }
    String::from_utf8_lossy(&out.into_inner()).into_owned()
}
