//! Malformed trace files: the exact kind, trace, line and column of each error.
//!
//! Columns are 1-based and count characters; each expected position is worked out in the
//! comment beside it (0-based character indexes of the offending line, plus one).

use bolt::trace::{TraceError, TraceErrorKind, TraceFormat, UnknownFluents, read_all};

const FLUENTS: [&str; 4] = ["a", "b", "c", "é"];

fn error(format: TraceFormat, text: &[u8]) -> TraceError {
    match read_all(text, "in.txt", format, &FLUENTS, UnknownFluents::Error) {
        Ok(traces) => panic!(
            "{format} input {:?} was accepted: {traces:?}",
            String::from_utf8_lossy(text)
        ),
        Err(e) => e,
    }
}

/// Asserts trace, line and column, and returns the kind for further checks.
fn at(format: TraceFormat, text: &str, trace: usize, line: usize, column: usize) -> TraceErrorKind {
    let e = error(format, text.as_bytes());
    assert_eq!(
        (e.trace, e.line, e.column),
        (trace, line, Some(column)),
        "{text:?}: {e}"
    );
    e.kind
}

fn syntax(kind: &TraceErrorKind, words: &str) -> bool {
    matches!(kind, TraceErrorKind::Syntax(message) if message.contains(words))
}

const JSONL: TraceFormat = TraceFormat::JsonLines;
const CSV: TraceFormat = TraceFormat::Csv;
const FLLOAT: TraceFormat = TraceFormat::FlloatJson;

#[test]
fn display_is_file_line_column_message() {
    // `["b" "c"]`: the second string starts at index 5.
    let e = error(JSONL, b"[\"a\"]\n[\"b\" \"c\"]\n");
    assert_eq!(
        e.to_string(),
        "in.txt:2:6: expected `,` or `]`, found `\"` (trace 1)"
    );
    assert_eq!(e.message(), "expected `,` or `]`, found `\"`");
}

#[test]
fn jsonl_malformed_lines() {
    // `["a"] x`: `x` at index 6.
    assert!(syntax(&at(JSONL, "[\"a\"] x\n", 1, 1, 7), "after the step"));
    // `["a",]`: `]` at index 5 where a name must be.
    assert!(syntax(&at(JSONL, "[\"a\",]\n", 1, 1, 6), "fluent name"));
    // `{"a" true}`: `t` at index 5 where `:` must be.
    assert!(syntax(&at(JSONL, "{\"a\" true}\n", 1, 1, 6), "`:`"));
    // `["\q"]`: the backslash at index 2.
    assert!(syntax(&at(JSONL, "[\"\\q\"]\n", 1, 1, 3), "escape"));
    // `["\ud800"]`: a lone high surrogate, escape at index 2.
    assert!(syntax(&at(JSONL, "[\"\\ud800\"]\n", 1, 1, 3), "surrogate"));
    // A tab inside a string is a control character: at index 3.
    assert!(syntax(
        &at(JSONL, "[\"a\tb\"]\n", 1, 1, 4),
        "control character"
    ));
}

#[test]
fn jsonl_lines_that_are_not_steps() {
    for (text, found) in [
        ("42\n", "a number"),
        ("\"a\"\n", "a string"),
        ("null\n", "`null`"),
        ("true\n", "`true`"),
    ] {
        assert_eq!(
            at(JSONL, text, 1, 1, 1),
            TraceErrorKind::NotAStep(found.into()),
            "{text:?}"
        );
    }
    // After a blank line the bad line is in trace 2; after two spaces it is at column 3.
    assert_eq!(
        at(JSONL, "[]\n\n  7\n", 2, 3, 3),
        TraceErrorKind::NotAStep("a number".into())
    );
}

#[test]
fn jsonl_unknown_fluent_and_bad_values() {
    // `["a", "zz"]`: the string `"zz"` starts at index 6; trace 2 after the marker.
    let text = "[\"a\"]\n{\"trace_end\": true}\n[\"a\", \"zz\"]\n";
    assert_eq!(
        at(JSONL, text, 2, 3, 7),
        TraceErrorKind::UnknownFluent("zz".into())
    );
    // `{"a": 1}`: the value at index 6.
    let kind = at(JSONL, "{\"a\": 1}\n", 1, 1, 7);
    assert_eq!(
        kind,
        TraceErrorKind::NotBoolean {
            fluent: "a".into(),
            found: "a number".into()
        }
    );
    // `{"é": "yes"}`: `é` is one character, so the value is at character index 7 (byte 8).
    let kind = at(JSONL, "{\"é\": \"yes\"}\n", 1, 1, 7);
    assert_eq!(
        kind,
        TraceErrorKind::NotBoolean {
            fluent: "é".into(),
            found: "a string".into()
        }
    );
    // `["é", 1]`: the number at character index 6.
    assert!(syntax(
        &at(JSONL, "[\"é\", 1]\n", 1, 1, 7),
        "found a number"
    ));
    // `["b","b"]`: the second `"b"` at index 5.
    assert_eq!(
        at(JSONL, "[\"b\",\"b\"]\n", 1, 1, 6),
        TraceErrorKind::DuplicateFluent("b".into())
    );
}

#[test]
fn jsonl_bad_trace_end() {
    // `{"trace_end": false}`: the value at index 14.
    assert!(
        matches!(at(JSONL, "{\"trace_end\": false}\n", 1, 1, 15), TraceErrorKind::BadTraceEnd(m) if m.contains("`false`"))
    );
    assert!(
        matches!(at(JSONL, "{\"trace_end\": 1}\n", 1, 1, 15), TraceErrorKind::BadTraceEnd(m) if m.contains("a number"))
    );
    // `{"a": true, "trace_end": true}`: the key `"trace_end"` at index 12.
    assert!(
        matches!(at(JSONL, "{\"a\": true, \"trace_end\": true}\n", 1, 1, 13), TraceErrorKind::BadTraceEnd(m) if m.contains("only key"))
    );
    // `{"trace_end": true, "a": true}`: reported at the marker's key, index 1.
    assert!(matches!(
        at(JSONL, "{\"trace_end\": true, \"a\": true}\n", 1, 1, 2),
        TraceErrorKind::BadTraceEnd(_)
    ));
}

#[test]
fn jsonl_input_ending_in_the_middle() {
    // No newline after `["a"`: the input ends there, at index 4.
    assert!(matches!(
        at(JSONL, "[]\n[\"a\"", 1, 2, 5),
        TraceErrorKind::UnexpectedEnd { .. }
    ));
    // The same with a newline is a malformed line, not an early end of input.
    assert!(syntax(
        &at(JSONL, "[]\n[\"a\"\n", 1, 2, 5),
        "unexpected end of line"
    ));
    // An unterminated string on the last line: the end is at index 3.
    assert!(matches!(
        at(JSONL, "[\"ab", 1, 1, 5),
        TraceErrorKind::UnexpectedEnd { .. }
    ));
}

#[test]
fn invalid_utf8_in_every_format() {
    // `["\xff"]`: the bad byte at index 2 of line 2.
    let e = error(JSONL, b"[\"a\"]\n[\"\xff\"]\n");
    assert_eq!(
        (e.line, e.column, e.kind),
        (2, Some(3), TraceErrorKind::InvalidUtf8)
    );
    // `é,\xff`: `é` is one character, so the bad byte is at character index 2 of line 1.
    let e = error(
        CSV,
        "é,"
            .bytes()
            .chain([0xff, b'\n'])
            .collect::<Vec<_>>()
            .as_slice(),
    );
    assert_eq!(
        (e.line, e.column, e.kind),
        (1, Some(3), TraceErrorKind::InvalidUtf8)
    );
    // flloat: line 2 is `  ["\xc3"]`, a truncated two-byte character at index 4.
    let e = error(FLLOAT, b"[\n  [\"\xc3\"]]\n");
    assert_eq!(
        (e.line, e.column, e.kind),
        (2, Some(5), TraceErrorKind::InvalidUtf8)
    );
}

#[test]
fn csv_header_errors() {
    // `a,b,a`: the second `a` at index 4.
    assert_eq!(
        at(CSV, "a,b,a\n1,0,1\n", 1, 1, 5),
        TraceErrorKind::DuplicateColumn("a".into())
    );
    assert_eq!(
        at(CSV, "trace,a,trace\n", 1, 1, 9),
        TraceErrorKind::DuplicateColumn("trace".into())
    );
    // `a,,b`: the empty name at index 2.
    assert!(syntax(&at(CSV, "a,,b\n", 1, 1, 3), "empty column name"));
    // `a, zz`: `zz` at index 3 (leading blanks are not part of the field).
    assert_eq!(
        at(CSV, "a, zz\n", 1, 1, 4),
        TraceErrorKind::UnknownFluent("zz".into())
    );
}

#[test]
fn csv_row_errors() {
    // `1,0,1` under a 2-column header: the extra field at index 4.
    assert_eq!(
        at(CSV, "a,b\n1,0,1\n", 1, 2, 5),
        TraceErrorKind::FieldCount {
            expected: 2,
            found: 3
        }
    );
    // `1` alone: reported at the end of the line, index 1.
    assert_eq!(
        at(CSV, "a,b\n1,0\n1\n", 1, 3, 2),
        TraceErrorKind::FieldCount {
            expected: 2,
            found: 1
        }
    );
    // `1, maybe`: the value at index 3.
    let kind = at(CSV, "a,b\n1, maybe\n", 1, 2, 4);
    assert!(
        matches!(kind, TraceErrorKind::NotBoolean { fluent, found } if fluent == "b" && found.contains("`maybe`"))
    );
    // `1,`: an empty value at index 2.
    assert!(
        matches!(at(CSV, "a,b\n1,\n", 1, 2, 3), TraceErrorKind::NotBoolean { found, .. } if found.contains("empty"))
    );
    // `1,"0`: an unterminated quote on the last line ends the input in the middle, at index 4.
    assert!(matches!(
        at(CSV, "a,b\n1,\"0", 1, 2, 5),
        TraceErrorKind::UnexpectedEnd { .. }
    ));
    assert!(syntax(
        &at(CSV, "a,b\n1,\"0\n", 1, 2, 5),
        "unexpected end of line"
    ));
    // `1,"0"x`: text after a quoted field, at index 5.
    assert!(syntax(
        &at(CSV, "a,b\n1,\"0\"x\n", 1, 2, 6),
        "after a quoted field"
    ));
    // `1,0"`: a quote inside an unquoted field, at index 3.
    assert!(syntax(
        &at(CSV, "a,b\n1,0\"\n", 1, 2, 4),
        "inside an unquoted field"
    ));
}

#[test]
fn csv_errors_name_the_trace_of_the_row() {
    // Row 3 has id `y`, so it would start trace 2; its bad value is at index 2.
    assert!(matches!(
        at(CSV, "trace,a\nx,1\ny,2\n", 2, 3, 3),
        TraceErrorKind::NotBoolean { .. }
    ));
    // Same id: still trace 1.
    assert!(matches!(
        at(CSV, "trace,a\nx,1\nx,2\n", 1, 3, 3),
        TraceErrorKind::NotBoolean { .. }
    ));
}

#[test]
fn flloat_errors() {
    // Line 3 is `  ["b", 3]`: the number at index 8.
    assert!(syntax(
        &at(FLLOAT, "[\n  [\"a\"],\n  [\"b\", 3]\n]\n", 1, 3, 9),
        "found a number"
    ));
    // `[["a"]`: never closed; the end is at index 6.
    assert!(matches!(
        at(FLLOAT, "[[\"a\"]", 1, 1, 7),
        TraceErrorKind::UnexpectedEnd { .. }
    ));
    // In the second trace, `["zz"]`'s string at index 19.
    let text = "[[[\"a\"]], [[\"b\"], [\"zz\"]]]";
    assert_eq!(
        at(FLLOAT, text, 2, 1, 20),
        TraceErrorKind::UnknownFluent("zz".into())
    );
    // `[] x`: content after the list, at index 3.
    assert!(syntax(&at(FLLOAT, "[] x", 1, 1, 4), "after the end"));
    // A step must be a list: `{` at index 1.
    assert!(syntax(&at(FLLOAT, "[{\"a\": true}]", 1, 1, 2), "a step"));
    // Not a list at all.
    assert!(syntax(
        &at(FLLOAT, "{\"a\": true}", 1, 1, 1),
        "expected `[`"
    ));
    // Three deep, so a list of traces, but the first trace holds a name: index 2.
    assert!(syntax(
        &at(FLLOAT, "[[\"a\"], [[\"b\"]]]", 1, 1, 3),
        "a step"
    ));
}
