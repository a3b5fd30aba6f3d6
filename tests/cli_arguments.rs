//! Arguments `bolt` must not misread: missing files taken for formulas, unknown or repeated
//! options, the CSV `trace` column, state limits, standard input, variable orders, and policies
//! whose spec was edited.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn bolt_in(dir: &Path, args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run bolt");
    if let Some(mut input) = child.stdin.take() {
        // bolt may exit before reading (a usage error): a closed pipe is fine.
        let _ = input.write_all(stdin.as_bytes());
    }
    child.wait_with_output().unwrap()
}

fn out(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 2 with `needle` in the message.
fn refused(o: &Output, needle: &str) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout {} stderr {}",
        out(o),
        err(o)
    );
    assert!(
        err(o).contains(needle),
        "expected `{needle}` in: {}",
        err(o)
    );
}

#[test]
fn a_missing_file_or_a_directory_is_not_taken_for_a_formula() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("adir")).unwrap();
    std::fs::write(d.join("t.jsonl"), "[\"a\"]\n").unwrap();
    refused(
        &bolt_in(d, &["translate", "spec_v2"], ""),
        "no such file `spec_v2`",
    );
    refused(&bolt_in(d, &["parse", "adir"], ""), "is a directory");
    refused(&bolt_in(d, &["translate", "adir"], ""), "is a directory");
    refused(
        &bolt_in(d, &["check", "nosuch.bolt", "t.jsonl"], ""),
        "no such file `nosuch.bolt`",
    );
    refused(
        &bolt_in(d, &["eval", "specs/x.bolt", "t.jsonl"], ""),
        "no such file",
    );
    // The formula of one atom is written in parentheses; a file of that name is read.
    let atom = bolt_in(d, &["parse", "(spec_v2)"], "");
    assert!(atom.status.success(), "{}", err(&atom));
    assert_eq!(out(&atom).lines().next(), Some("spec_v2"));
    std::fs::write(d.join("spec_v2"), "F b").unwrap();
    let file = bolt_in(d, &["parse", "spec_v2"], "");
    assert_eq!(out(&file).lines().next(), Some("F b"));
    // Formula text with operators is read as before.
    let text = bolt_in(d, &["eval", "F a", "t.jsonl"], "");
    assert_eq!(out(&text).trim(), "true");
}

#[test]
fn unknown_and_repeated_options_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("f"), "F a\n").unwrap();
    std::fs::write(d.join("t.jsonl"), "[\"a\"]\n").unwrap();
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/breakout.bolt");
    let o = bolt_in(d, &["translate", "F a", "--batch", "f"], "");
    refused(&o, "cannot be used with");
    refused(
        &bolt_in(d, &["eval", "F a", "t.jsonl", "-D", "n=3"], ""),
        "-D",
    );
    refused(&bolt_in(d, &["parse", "F a", "-D", "n=3"], ""), "-D");
    refused(
        &bolt_in(d, &["translate", "--batch", "f", "-D", "n=3"], ""),
        "-D",
    );
    let twice = bolt_in(d, &["parse", spec, "-D", "rows=2", "-D", "rows=3"], "");
    refused(&twice, "given twice");
    refused(
        &bolt_in(d, &["scale", "xn", "--n", "1", "--repeat", "0"], ""),
        "--repeat",
    );
    refused(
        &bolt_in(d, &["translate", "F a", "--max-states", "0"], ""),
        "--max-states",
    );
    for (env, define) in [
        ("gridworld", "bogus=1"),
        ("minecraft", "bogus=1"),
        ("breakout", "row=2"),
        ("breakout", "rows=2,cols=3"),
    ] {
        let o = bolt_in(
            d,
            &["train", env, "-D", define, "--episodes", "1", "--out", "o"],
            "",
        );
        assert_eq!(o.status.code(), Some(2), "{env} -D {define}: {}", err(&o));
    }
    let o = bolt_in(
        d,
        &[
            "train",
            "breakout",
            "-D",
            "rows=2",
            "-D",
            "rows=3",
            "--episodes",
            "1",
            "--out",
            "o",
        ],
        "",
    );
    refused(&o, "given twice");
    assert!(
        !d.join("o").exists(),
        "a refused run creates no output directory"
    );
}

#[test]
fn train_options_go_to_the_environment_and_the_spec() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // `rows` is both a Breakout option and a parameter of its spec; `fire` only an option.
    let o = bolt_in(
        d,
        &[
            "train",
            "breakout",
            "-D",
            "rows=2",
            "-D",
            "cols=3",
            "-D",
            "fire=1",
            "--episodes",
            "2",
        ],
        "",
    );
    assert!(o.status.success(), "{}", err(&o));
    let policy: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("bolt-run/policy.json")).unwrap())
            .unwrap();
    let meta = &policy["meta"];
    assert_eq!(meta["env_options"]["rows"], "2");
    assert_eq!(meta["env_options"]["fire"], "1");
    let overrides = meta["bolt_source"]["overrides"].to_string();
    assert!(
        overrides.contains("rows") && !overrides.contains("fire"),
        "{overrides}"
    );
}

/// Every option an environment lists is one it reads: a value out of range is refused.
#[test]
fn listed_environment_options_are_read() {
    for entry in bolt::env::registry() {
        for option in entry.options {
            let mut o = bolt::env::EnvOptions::new();
            o.insert((*option).to_owned(), "999999".to_owned());
            assert!((entry.make)(&o).is_err(), "{} ignores {option}", entry.name);
        }
    }
}

#[test]
fn a_fluent_named_trace_is_read_as_a_fluent_in_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("tr.csv"), "trace\n1\n1\n").unwrap();
    std::fs::write(d.join("tr.jsonl"), "[\"trace\"]\n[\"trace\"]\n").unwrap();
    let csv = bolt_in(d, &["check", "G trace", "tr.csv"], "");
    let jsonl = bolt_in(d, &["check", "G trace", "tr.jsonl"], "");
    assert_eq!(jsonl.status.code(), Some(0), "{}", out(&jsonl));
    assert_eq!(csv.status.code(), Some(0), "{}", out(&csv));
    // Without such a fluent the column holds trace ids: two traces here.
    std::fs::write(d.join("ids.csv"), "trace,a\nx,1\ny,0\n").unwrap();
    let ids = bolt_in(d, &["check", "(a)", "ids.csv"], "");
    assert!(
        out(&ids).contains("1 of 2 checks satisfied"),
        "{}",
        out(&ids)
    );
}

#[test]
fn check_and_train_take_a_state_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("t.jsonl"), "[\"a\"]\n").unwrap();
    let limited = bolt_in(
        d,
        &["check", "F a & F b", "t.jsonl", "--max-states", "2"],
        "",
    );
    refused(&limited, "more than 2 states");
    let o = bolt_in(
        d,
        &["check", "F a & F b", "t.jsonl", "--max-states", "10"],
        "",
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    let o = bolt_in(
        d,
        &[
            "train",
            "gridworld",
            "--episodes",
            "1",
            "--max-states",
            "2",
            "--out",
            "o",
        ],
        "",
    );
    refused(&o, "more than 2 states");
    assert!(!d.join("o").exists());
}

#[test]
fn standard_input_is_read_once_and_eval_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = bolt_in(d, &["eval", "a U b", "-"], "[\"a\"]\n[\"b\"]\n");
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(out(&o).trim(), "true");
    let o = bolt_in(
        d,
        &["eval", "a U b", "-", "--trace-format", "csv"],
        "a,b\n1,0\n",
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    refused(
        &bolt_in(d, &["check", "F a", "-", "-"], "[\"a\"]\n"),
        "more than once",
    );
}

#[test]
fn order_lists_are_trimmed_and_empty_names_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = bolt_in(d, &["translate", "a & X b", "--order-list", "b, a"], "");
    assert!(o.status.success(), "{}", err(&o));
    refused(
        &bolt_in(d, &["translate", "a & b", "--order-list", ",a,b"], ""),
        "empty",
    );
    refused(
        &bolt_in(d, &["translate", "a & b", "--order-list", "a,b,a"], ""),
        "twice",
    );
}

#[test]
fn run_refuses_a_policy_whose_spec_was_edited_and_says_each_error_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = bolt_in(
        d,
        &["train", "gridworld", "--episodes", "3", "--out", "r"],
        "",
    );
    assert!(o.status.success(), "{}", err(&o));
    let text = std::fs::read_to_string(d.join("r/policy.json")).unwrap();
    let edited = text.replace("F (red & F (green & F blue))", "F red");
    assert_ne!(edited, text);
    std::fs::write(d.join("r/edited.json"), edited).unwrap();
    refused(
        &bolt_in(d, &["run", "r/edited.json"], ""),
        "spec was changed",
    );
    std::fs::write(d.join("r/trunc.json"), &text[..text.len() / 2]).unwrap();
    let o = bolt_in(d, &["run", "r/trunc.json"], "");
    assert_eq!(o.status.code(), Some(2));
    let message = err(&o);
    let first = message.lines().next().unwrap_or_default();
    let cause = first.rsplit(": ").next().unwrap_or_default();
    assert_eq!(first.matches(cause).count(), 1, "said twice: {first}");
    assert!(bolt_in(d, &["run", "r/policy.json"], "").status.success());
}
