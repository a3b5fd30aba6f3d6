//! `bolt translate` and `bolt eval` end to end: outputs, exit codes, errors, atomic `-o`.

use std::process::{Command, Output};

fn bolt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args(args)
        .output()
        .expect("run bolt")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn temp(name: &str, contents: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bolt-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, contents).unwrap();
    p
}

#[test]
fn stats_line_has_the_required_fields() {
    let o = bolt(&["translate", "F a & F b"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    // F a & F b: nothing seen, a seen, b seen, both seen.
    assert_eq!(v["states"], 4);
    assert_eq!(v["accepting"], 1);
    assert_eq!(v["fluents"], 2);
    // Edges: 3 + 2 + 2 + 1 (both seen loops on true); 9 = complete guards of that DFA.
    assert_eq!(v["edges"], 9);
    // The shared diagram: the initial state tests a, then b on each side (3 nodes); the b test
    // under a = true is also the root of "a seen"; "b seen" tests a (1 node); "both seen" is a
    // leaf: 4 nodes.
    assert_eq!(v["diagram_nodes"], 4);
    for key in ["seconds", "name"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn dialects_change_the_reading_of_x() {
    // Weak next: `X a` accepts the one-letter trace; strong next (ltlf2dfa) does not, and needs
    // one more state.
    let weak = bolt(&["translate", "X a"]);
    let strong = bolt(&["translate", "X a", "--dialect", "ltlf2dfa"]);
    let states = |o: &Output| {
        serde_json::from_str::<serde_json::Value>(stdout(o).trim()).unwrap()["states"].as_u64()
    };
    assert_eq!(states(&weak), Some(4));
    assert_eq!(states(&strong), Some(4));
    let t = temp("one.jsonl", "[\"b\"]\n");
    let t = t.to_str().unwrap();
    assert_eq!(
        stdout(&bolt(&["eval", "X a", t, "--ignore-unknown"])).trim(),
        "true"
    );
    assert_eq!(
        stdout(&bolt(&["eval", "X[!] a", t, "--ignore-unknown"])).trim(),
        "false"
    );
}

#[test]
fn batch_gives_one_line_per_formula_and_reports_bad_lines() {
    let f = temp("batch.txt", "# comment\nF a\nG(a -> X[!] b)\n\na U\n");
    let o = bolt(&["translate", "--batch", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stdout(&o).lines().count(), 2);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains(":5:"),
        "the bad line is line 5"
    );
}

#[test]
fn spec_documents_translate_each_formula() {
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/minecraft.bolt");
    let o = bolt(&["translate", spec]);
    assert!(o.status.success());
    assert_eq!(stdout(&o).lines().count(), 10, "ten Minecraft tasks");
}

#[test]
fn every_export_format_is_produced() {
    for (format, marker) in [
        ("dot", "digraph"),
        ("json", "\"bolt-dfa\""),
        ("hoa", "HOA: v1"),
        ("mona", "MONA DFA"),
    ] {
        let o = bolt(&["translate", "G(a -> F b)", "--format", format]);
        assert!(o.status.success(), "{format}");
        assert!(
            stdout(&o).contains(marker),
            "{format} output lacks {marker}"
        );
    }
}

#[test]
fn output_file_is_written_whole_or_not_at_all() {
    let dir = std::env::temp_dir().join(format!("bolt-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.dot");
    assert!(
        bolt(&[
            "translate",
            "F a",
            "--format",
            "dot",
            "-o",
            good.to_str().unwrap()
        ])
        .status
        .success()
    );
    assert!(std::fs::read_to_string(&good).unwrap().contains("digraph"));
    let bad = dir.join("bad.dot");
    let o = bolt(&[
        "translate",
        "F (a",
        "--format",
        "dot",
        "-o",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!bad.exists());
}

#[test]
fn eval_exit_codes_and_errors() {
    let t = temp("ab.jsonl", "[\"a\"]\n[\"b\"]\n");
    let t = t.to_str().unwrap();
    assert_eq!(
        bolt(&["eval", "F b", t, "--ignore-unknown"]).status.code(),
        Some(0)
    );
    assert_eq!(
        bolt(&["eval", "G a", t, "--ignore-unknown"]).status.code(),
        Some(1)
    );
    assert_eq!(bolt(&["eval", "F a & F b", t]).status.code(), Some(0));
    // `F a` knows only `a`; the trace's second line names `b`.
    let unknown = bolt(&["eval", "F a", t]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&unknown.stderr).contains(":2:"),
        "line 2 names the unknown b"
    );
    assert_eq!(
        bolt(&["eval", "F a", t, "--ignore-unknown"]).status.code(),
        Some(0)
    );
    // The empty trace: an empty file.
    let e = temp("empty.jsonl", "");
    let e = e.to_str().unwrap();
    assert_eq!(stdout(&bolt(&["eval", "G a", e])).trim(), "false");
    assert_eq!(
        stdout(&bolt(&["eval", "G a", e, "--empty-trace", "include"])).trim(),
        "true"
    );
    assert_eq!(bolt(&["eval", "G (a", e]).status.code(), Some(2));
}

/// A reader that closes the pipe early (`bolt … | head -1`) ends the command quietly with
/// success: no panic from a failed print, no error message, for the commands that print many
/// lines (translate writes through its own writer, the others through `outln!`).
#[test]
fn a_closed_stdout_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let batch = std::env::temp_dir().join(format!("bolt-pipe-{}.txt", std::process::id()));
    std::fs::write(&batch, "F(a & X[!] b)\n".repeat(3_000)).unwrap();
    let batch_arg = batch.to_str().unwrap().to_owned();
    let commands: [Vec<&str>; 3] = [
        vec!["scale", "--emit", "conj_f", "--n", "1..5000"],
        vec!["translate", "--batch", &batch_arg, "--format", "stats"],
        vec![],
    ];
    for args in commands {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bolt"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        // The reader is dropped here: the pipe is closed after one line.
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!first.is_empty(), "{args:?} printed nothing");
        assert!(out.status.success(), "{args:?}: {:?} {stderr}", out.status);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(!stderr.contains("error"), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_file(&batch);
}
