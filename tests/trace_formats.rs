//! Hand-written trace files in every format, read back against valuations worked out by hand.
//!
//! Fluents are `a, b, c` unless a test says otherwise, so a step is written `[a, b, c]` as
//! booleans; `T`/`F` below are shorthands.

use bolt::trace::{
    TraceError, TraceErrorKind, TraceEvent, TraceFormat, TraceReader, UnknownFluents, read_all,
};

const T: bool = true;
const F: bool = false;
const ABC: [&str; 3] = ["a", "b", "c"];

type Traces = Vec<Vec<Vec<bool>>>;

fn read(format: TraceFormat, text: &str) -> Result<Traces, TraceError> {
    read_all(text.as_bytes(), "test", format, &ABC, UnknownFluents::Error)
}

fn read_ok(format: TraceFormat, text: &str) -> Traces {
    match read(format, text) {
        Ok(traces) => traces,
        Err(e) => panic!("{format} input {text:?} was rejected: {e}"),
    }
}

fn jsonl(text: &str) -> Traces {
    read_ok(TraceFormat::JsonLines, text)
}

fn csv(text: &str) -> Traces {
    read_ok(TraceFormat::Csv, text)
}

fn flloat(text: &str) -> Traces {
    read_ok(TraceFormat::FlloatJson, text)
}

/// One empty trace: what every empty input means.
fn one_empty() -> Traces {
    vec![vec![]]
}

#[test]
fn jsonl_single_trace_of_arrays() {
    let traces = jsonl("[\"a\"]\n[]\n[\"c\", \"b\"]\n");
    assert_eq!(traces, [vec![vec![T, F, F], vec![F, F, F], vec![F, T, T]]]);
}

#[test]
fn jsonl_objects_with_false_values() {
    let traces =
        jsonl("{\"a\": true, \"b\": false}\n{\"c\": false}\n{}\n{\"c\":true,\"a\":true}\n");
    assert_eq!(
        traces,
        [vec![
            vec![T, F, F],
            vec![F, F, F],
            vec![F, F, F],
            vec![T, F, T]
        ]]
    );
}

#[test]
fn jsonl_blank_lines_separate_and_collapse() {
    // One blank line separates; a run of them is one separator; leading and trailing blank lines
    // (spaces and tabs count as blank) start nothing.
    let expected = vec![vec![vec![T, F, F]], vec![vec![F, T, F], vec![F, F, T]]];
    assert_eq!(jsonl("[\"a\"]\n\n[\"b\"]\n[\"c\"]\n"), expected);
    assert_eq!(
        jsonl("\n \n[\"a\"]\n\n\t\n\n[\"b\"]\n[\"c\"]\n\n\n"),
        expected
    );
}

#[test]
fn jsonl_trace_end_markers() {
    // Every marker ends the current trace, even an empty one; a marker at the end adds nothing.
    let text =
        "[\"a\"]\n{\"trace_end\": true}\n{ \"trace_end\" : true }\n[\"b\"]\n{\"trace_end\":true}\n";
    assert_eq!(
        jsonl(text),
        [vec![vec![T, F, F]], vec![], vec![vec![F, T, F]]]
    );
    // A marker then a blank line: the blank line has no step to end.
    assert_eq!(
        jsonl("[\"a\"]\n{\"trace_end\": true}\n\n[\"b\"]\n"),
        [vec![vec![T, F, F]], vec![vec![F, T, F]]]
    );
    assert_eq!(jsonl("{\"trace_end\": true}\n"), one_empty());
    assert_eq!(
        jsonl("{\"trace_end\": true}\n{\"trace_end\": true}\n"),
        [Vec::<Vec<bool>>::new(), vec![]]
    );
}

#[test]
fn jsonl_empty_inputs_are_one_empty_trace() {
    assert_eq!(jsonl(""), one_empty());
    assert_eq!(jsonl("\n\n \n"), one_empty());
}

#[test]
fn jsonl_last_line_without_newline_and_crlf() {
    assert_eq!(
        jsonl("[\"a\"]\n[\"b\"]"),
        [vec![vec![T, F, F], vec![F, T, F]]]
    );
    assert_eq!(
        jsonl("[\"a\"]\r\n\r\n[\"b\"]\r\n"),
        [vec![vec![T, F, F]], vec![vec![F, T, F]]]
    );
}

#[test]
fn jsonl_escapes_and_byte_order_mark() {
    // `\u0061` is `a`, `\"` is a quote, `\ud83d\ude00` is U+1F600 as a surrogate pair.
    let fluents = ["a", "q\"", "x\u{1F600}"];
    let text = "\u{FEFF}[\"\\u0061\"]\n[\"q\\\"\", \"x\\ud83d\\ude00\"]\n{\"x\u{1F600}\": true}\n";
    let traces = read_all(
        text.as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &fluents,
        UnknownFluents::Error,
    );
    assert_eq!(
        traces,
        Ok(vec![vec![vec![T, F, F], vec![F, T, T], vec![F, F, T]]])
    );
}

#[test]
fn jsonl_unknown_fluents_by_policy() {
    let text = "[\"a\", \"zz\"]\n{\"zz\": true, \"b\": true}\n";
    let error = read(TraceFormat::JsonLines, text).unwrap_err();
    assert_eq!(error.kind, TraceErrorKind::UnknownFluent("zz".into()));
    let ignored = read_all(
        text.as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &ABC,
        UnknownFluents::Ignore,
    );
    assert_eq!(ignored, Ok(vec![vec![vec![T, F, F], vec![F, T, F]]]));
    // Ignored names still need boolean values.
    let bad = read_all(
        "{\"zz\": 1}\n".as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &ABC,
        UnknownFluents::Ignore,
    );
    assert!(matches!(
        bad.unwrap_err().kind,
        TraceErrorKind::NotBoolean { .. }
    ));
}

#[test]
fn jsonl_duplicate_names_in_a_step_are_errors() {
    for text in [
        "[\"a\", \"a\"]\n",
        "{\"a\": true, \"a\": true}\n",
        "{\"b\": false, \"b\": true}\n",
    ] {
        let error = read(TraceFormat::JsonLines, text).unwrap_err();
        assert!(
            matches!(error.kind, TraceErrorKind::DuplicateFluent(_)),
            "{text:?}: {error}"
        );
    }
}

#[test]
fn csv_single_trace_with_every_spelling_of_booleans() {
    let traces = csv("a,b,c\n1,0,0\ntrue,FALSE,True\n0, 1 ,false\n");
    assert_eq!(traces, [vec![vec![T, F, F], vec![T, F, T], vec![F, T, F]]]);
}

#[test]
fn csv_columns_in_any_order_and_subset() {
    // Column `c` then `a`; `b` is not mentioned, so it is false.
    assert_eq!(csv("c,a\n1,0\n0,1\n"), [vec![vec![F, F, T], vec![T, F, F]]]);
}

#[test]
fn csv_trace_column() {
    // Ids 1,1,2,1: a change of id starts the next trace, so the second `1` is a third trace.
    let traces = csv("trace,a,b\n1,1,0\n1,0,0\n2,1,1\n1,0,1\n");
    let expected = vec![
        vec![vec![T, F, F], vec![F, F, F]],
        vec![vec![T, T, F]],
        vec![vec![F, T, F]],
    ];
    assert_eq!(traces, expected);
    // The id column may be anywhere and ids may be quoted: `"x"` and `x` are the same id.
    assert_eq!(
        csv("a,trace\n1,\"x\"\n0,x\n1,y\n"),
        [vec![vec![T, F, F], vec![F, F, F]], vec![vec![T, F, F]]]
    );
}

#[test]
fn csv_empty_inputs_blank_lines_and_quotes() {
    assert_eq!(csv(""), one_empty());
    assert_eq!(csv("a,b,c\n"), one_empty());
    assert_eq!(csv("a,b,c"), one_empty());
    assert_eq!(
        csv("\na,b\n\n1,1\n \n0,1\n\n"),
        [vec![vec![T, T, F], vec![F, T, F]]]
    );
    assert_eq!(csv("\"a\",\"b\"\r\n\"1\", 0\r\n"), [vec![vec![T, F, F]]]);
    let fluents = ["x,y", "q\""];
    let text = "\"x,y\",\"q\"\"\"\n1,0\n0,1";
    let traces = read_all(
        text.as_bytes(),
        "t",
        TraceFormat::Csv,
        &fluents,
        UnknownFluents::Error,
    );
    assert_eq!(traces, Ok(vec![vec![vec![T, F], vec![F, T]]]));
}

#[test]
fn csv_unknown_columns_by_policy() {
    let text = "a,zz\n1,1\n0,0\n";
    let error = read(TraceFormat::Csv, text).unwrap_err();
    assert_eq!((error.line, error.column), (1, Some(3)));
    assert_eq!(error.kind, TraceErrorKind::UnknownFluent("zz".into()));
    let ignored = read_all(
        text.as_bytes(),
        "t",
        TraceFormat::Csv,
        &ABC,
        UnknownFluents::Ignore,
    );
    assert_eq!(ignored, Ok(vec![vec![vec![T, F, F], vec![F, F, F]]]));
    let bad = read_all(
        "a,zz\n1,x\n".as_bytes(),
        "t",
        TraceFormat::Csv,
        &ABC,
        UnknownFluents::Ignore,
    );
    assert!(matches!(
        bad.unwrap_err().kind,
        TraceErrorKind::NotBoolean { .. }
    ));
}

#[test]
fn flloat_single_trace() {
    assert_eq!(
        flloat("[[\"a\"], [], [\"a\", \"b\"]]"),
        [vec![vec![T, F, F], vec![F, F, F], vec![T, T, F]]]
    );
    assert_eq!(
        flloat("[\n  [\"c\"],\n  []\n]\n"),
        [vec![vec![F, F, T], vec![F, F, F]]]
    );
}

#[test]
fn flloat_several_traces() {
    // Three deep, so a list of traces; the middle one is empty.
    let traces = flloat("[[[\"a\"]], [], [[], [\"c\"]]]");
    assert_eq!(
        traces,
        [
            vec![vec![T, F, F]],
            vec![],
            vec![vec![F, F, F], vec![F, F, T]]
        ]
    );
}

#[test]
fn flloat_empty_and_shallow_inputs() {
    assert_eq!(flloat(""), one_empty());
    assert_eq!(flloat(" \n"), one_empty());
    assert_eq!(flloat("[]"), one_empty());
    // Two deep only: one trace of one empty step (a bracket inside a string does not count).
    assert_eq!(flloat("[[]]"), [vec![vec![F, F, F]]]);
    let fluents = ["[[["];
    let traces = read_all(
        "[[\"[[[\"]]".as_bytes(),
        "t",
        TraceFormat::FlloatJson,
        &fluents,
        UnknownFluents::Error,
    );
    assert_eq!(traces, Ok(vec![vec![vec![T]]]));
}

/// The trace ∅, {a, c}, {b}, {a} written three ways, and a second trace {c} for the formats that
/// hold several.
#[test]
fn the_three_formats_agree() {
    let expected = vec![
        vec![vec![F, F, F], vec![T, F, T], vec![F, T, F], vec![T, F, F]],
        vec![vec![F, F, T]],
    ];
    let jsonl_text = "[]\n[\"a\", \"c\"]\n{\"b\": true, \"a\": false}\n[\"a\"]\n\n{\"c\": true}\n";
    let csv_text = "trace,a,b,c\n0,0,0,0\n0,1,0,1\n0,0,1,0\n0,1,0,0\n1,0,0,1\n";
    let flloat_text = "[[[], [\"a\", \"c\"], [\"b\"], [\"a\"]], [[\"c\"]]]";
    assert_eq!(jsonl(jsonl_text), expected);
    assert_eq!(csv(csv_text), expected);
    assert_eq!(flloat(flloat_text), expected);
}

#[test]
fn events_and_positions_of_a_stream() {
    let text = "[\"a\"]\n\n[\"b\"]\n";
    let mut reader = TraceReader::new(
        text.as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &ABC,
        UnknownFluents::Error,
    );
    let mut seen = Vec::new();
    while let Some(event) = reader.next_event().unwrap() {
        let event = match event {
            TraceEvent::Step(v) => format!("step {v:?}"),
            TraceEvent::EndOfTrace => "end".to_owned(),
        };
        seen.push((event, reader.trace_index(), reader.line()));
    }
    let expected = [
        ("step [true, false, false]", 1, 1),
        ("end", 1, 2),
        ("step [false, true, false]", 2, 3),
        ("end", 2, 3),
    ];
    let expected: Vec<_> = expected
        .iter()
        .map(|&(e, t, l)| (e.to_owned(), t, l))
        .collect();
    assert_eq!(seen, expected);
    assert_eq!(reader.num_fluents(), 3);
}

#[test]
fn a_failed_reader_is_finished() {
    let mut reader = TraceReader::new(
        "[1]\n[\"a\"]\n".as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &ABC,
        UnknownFluents::Error,
    );
    assert!(reader.next_event().is_err());
    assert_eq!(reader.next_event(), Ok(None));
}

/// An input that yields `lines` copies of `line`, then fails: a reader that streams returns every
/// step before the failure, one that read the whole input first would fail at once.
struct ThenFail {
    line: &'static [u8],
    lines: usize,
    offset: usize,
}

impl std::io::Read for ThenFail {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.lines == 0 {
            return Err(std::io::Error::other("disk on fire"));
        }
        let rest = &self.line[self.offset..];
        let n = rest.len().min(buf.len());
        buf[..n].copy_from_slice(&rest[..n]);
        self.offset += n;
        if self.offset == self.line.len() {
            self.offset = 0;
            self.lines -= 1;
        }
        Ok(n)
    }
}

#[test]
fn line_formats_stream() {
    for (format, header, line) in [
        (TraceFormat::JsonLines, &b""[..], &b"[\"a\"]\n"[..]),
        (TraceFormat::Csv, &b"a\n"[..], &b"1\n"[..]),
    ] {
        let lines = 100_000;
        let header_lines = header.len() / 2;
        let input = std::io::Read::chain(
            header,
            ThenFail {
                line,
                lines,
                offset: 0,
            },
        );
        let input = std::io::BufReader::new(input);
        let mut reader = TraceReader::new(input, "s", format, &["a"], UnknownFluents::Error);
        let mut steps = 0;
        let error = loop {
            match reader.next_event() {
                Ok(Some(TraceEvent::Step(v))) => {
                    assert_eq!(v, [true]);
                    steps += 1;
                }
                Ok(other) => panic!("unexpected {other:?}"),
                Err(e) => break e,
            }
        };
        assert_eq!(steps, lines);
        assert!(matches!(error.kind, TraceErrorKind::Io(_)), "{error}");
        assert_eq!(error.line, header_lines + lines + 1);
    }
}

#[test]
fn long_lines_are_refused() {
    let reader = TraceReader::new(
        "[\"abcdef\"]\n".as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &ABC,
        UnknownFluents::Error,
    );
    let mut reader = reader.with_max_line_bytes(8);
    let error = reader.next_event().unwrap_err();
    assert_eq!(
        (error.line, error.kind),
        (1, TraceErrorKind::LineTooLong(8))
    );
    // A line of exactly the limit (newline excluded) is fine.
    let reader = TraceReader::new(
        "[\"a\"]\n".as_bytes(),
        "t",
        TraceFormat::JsonLines,
        &ABC,
        UnknownFluents::Error,
    );
    let mut reader = reader.with_max_line_bytes(5);
    assert!(matches!(reader.next_event(), Ok(Some(TraceEvent::Step(_)))));
}
