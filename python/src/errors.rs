//! Python exceptions of the package, and the located messages they carry.
//!
//! Every error bolt reports is raised as a subclass of `bolt.BoltError`. Errors with a place in
//! some text (formula and spec syntax, trace files) carry the same rendering as the `bolt`
//! command prints: the message, `name:line:column`, the offending line with a marker, and the
//! expected tokens; the exception also has `span` (byte offsets), `line` and `column` (1-based)
//! attributes so that editors and notebooks can point at the place themselves.

use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, Config};
use pyo3::prelude::*;

use bolt::syntax::Span;

pyo3::create_exception!(
    bolt,
    BoltError,
    pyo3::exceptions::PyException,
    "Base class of every error bolt raises."
);
pyo3::create_exception!(
    bolt,
    ParseError,
    BoltError,
    "A formula or spec document did not parse; `str(e)` shows the place, as the `bolt` command does."
);
pyo3::create_exception!(
    bolt,
    SpecError,
    ParseError,
    "A spec document is malformed or does not expand (undeclared names, bad parameters)."
);
pyo3::create_exception!(
    bolt,
    TranslateError,
    BoltError,
    "A formula could not be translated (state limit, unsupported operator nesting, alphabet)."
);
pyo3::create_exception!(
    bolt,
    TraceError,
    BoltError,
    "A trace or letter is malformed (unknown fluent, wrong shape, malformed trace file)."
);
pyo3::create_exception!(
    bolt,
    AutomatonError,
    BoltError,
    "A DFA could not be read, exported or combined (malformed JSON, different alphabets)."
);

/// Render an error at `span` of `source` (named `name`) as the `bolt` command does: message,
/// `name:line:column`, the line with a marker, and "expected …" notes. No trailing newline.
pub fn render(name: &str, source: &str, span: Span, message: &str, expected: &[String]) -> String {
    let notes = match expected {
        [] => Vec::new(),
        [one] => vec![format!("expected {one}")],
        many => vec![format!("expected one of {}", many.join(", "))],
    };
    let file = SimpleFile::new(name, source);
    let start = span.start.min(source.len());
    let end = span.end.clamp(start, source.len());
    let diagnostic = Diagnostic::error()
        .with_message(message)
        .with_labels(vec![Label::primary((), start..end)])
        .with_notes(notes);
    let mut out = term::termcolor::NoColor::new(Vec::new());
    if term::emit(&mut out, &Config::default(), &file, &diagnostic).is_err() {
        return format!("{name}: {message}");
    }
    String::from_utf8_lossy(&out.into_inner())
        .trim_end()
        .to_owned()
}

/// 1-based line and column (in characters) of byte offset `at` in `source`.
fn line_column(source: &str, at: usize) -> (usize, usize) {
    let at = at.min(source.len());
    let before = source.get(..at).unwrap_or(source);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// A located syntax error of kind `E` (ParseError or SpecError), with its attributes set.
pub fn located<E: pyo3::PyTypeInfo>(
    py: Python<'_>,
    name: &str,
    source: &str,
    span: Span,
    message: &str,
    expected: &[String],
) -> PyErr {
    let err = PyErr::new::<E, _>(render(name, source, span, message, expected));
    let (line, column) = line_column(source, span.start);
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail in practice; if it did, the
    // message alone is still the whole report.
    let _ = value.setattr("message", message);
    let _ = value.setattr("span", (span.start, span.end));
    let _ = value.setattr("line", line);
    let _ = value.setattr("column", column);
    let _ = value.setattr("expected", expected.to_vec());
    err
}

/// A trace file error, located as the `bolt check` command prints it.
pub fn trace_file(py: Python<'_>, e: &bolt::trace::TraceError) -> PyErr {
    let err = TraceError::new_err(e.to_string());
    let value = err.value(py);
    let _ = value.setattr("message", e.message());
    let _ = value.setattr("trace", e.trace);
    let _ = value.setattr("line", e.line);
    let _ = value.setattr("column", e.column);
    err
}

/// A `ValueError` for an option given a value it does not take (dialect, strategy, …).
pub fn bad_option(message: String) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(message)
}
