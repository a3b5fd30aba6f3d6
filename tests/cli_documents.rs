//! `bolt translate` on spec documents and batches: one valid document per format (JSON set,
//! HOA stream, one DOT graph, MONA files under `-o DIR`), each automaton read back and checked
//! against the library's own translation; and exported JSON in place of a spec for `bolt check`
//! (same report as from the spec) and `bolt train` / `bolt run`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bolt::automaton::Dfa;
use bolt::export::read_automata;
use bolt::product::equivalent;

fn bolt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("the bolt binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bolt-docs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The spec's formulas as the library translates them: (name, reward, DFA).
fn library(path: &str) -> Vec<(String, f64, Dfa)> {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    common::spec_dfas(&text)
}

const SPEC: &str = "specs/minecraft.bolt";

#[test]
fn a_spec_exports_as_one_json_document_with_rewards() {
    let want = library(SPEC);
    let o = bolt(&["translate", SPEC, "--format", "json"]);
    assert!(o.status.success());
    let got = read_automata(&stdout(&o)).unwrap();
    assert_eq!(got.len(), want.len());
    for (g, (name, reward, d)) in got.iter().zip(&want) {
        assert_eq!((&g.name, g.reward), (name, Some(*reward)));
        assert_eq!(&g.dfa, d, "{name}");
    }
}

#[test]
fn a_spec_exports_as_a_hoa_stream_and_one_dot_graph() {
    let want = library(SPEC);
    let hoa = stdout(&bolt(&["translate", SPEC, "--format", "hoa"]));
    let parts: Vec<&str> = hoa.split_inclusive("--END--\n").collect();
    assert_eq!(parts.len(), want.len());
    for (part, (name, _, d)) in parts.iter().zip(&want) {
        assert!(part.contains(&format!("name: \"{name}: ")), "{name}");
        let back = common::read_hoa(part, d.alphabet());
        assert_eq!(equivalent(&back, d).unwrap(), None, "{name}");
    }
    let dot = stdout(&bolt(&["translate", SPEC, "--format", "dot"]));
    assert_eq!(dot.matches("digraph").count(), 1);
    for (k, (name, _, d)) in want.iter().enumerate() {
        let back = common::read_dot(&dot, d.alphabet(), Some(k));
        assert_eq!(equivalent(&back, d).unwrap(), None, "{name}");
    }
}

#[test]
fn mona_needs_a_directory_for_several_formulas() {
    let o = bolt(&["translate", SPEC, "--format", "mona"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("-o DIR"));
    let dir = scratch("mona");
    let o = bolt(&[
        "translate",
        SPEC,
        "--format",
        "mona",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let want = library(SPEC);
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    let mut names: Vec<String> = want.iter().map(|(n, _, _)| format!("{n}.dfa")).collect();
    names.sort();
    assert_eq!(files, names, "one file per formula, nothing else left");
    for (name, _, d) in &want {
        let text = std::fs::read_to_string(dir.join(format!("{name}.dfa"))).unwrap();
        let back = common::read_mona(&text, d.alphabet());
        assert_eq!(equivalent(&back, d).unwrap(), None, "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_batch_is_one_document_named_by_line() {
    let dir = scratch("batch");
    let batch = dir.join("formulas.txt");
    std::fs::write(&batch, "F a\n# skipped\nG(a -> X b)\n\na U b\n").unwrap();
    let out = dir.join("all.json");
    let o = bolt(&[
        "translate",
        "--batch",
        batch.to_str().unwrap(),
        "--format",
        "json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let got = read_automata(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let names: Vec<&str> = got.iter().map(|g| g.name.as_str()).collect();
    assert_eq!(names, ["line 1", "line 3", "line 5"]);
    assert!(got.iter().all(|g| g.reward.is_none()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_reads_exported_automata_like_the_spec() {
    let dir = scratch("check");
    let json = dir.join("minecraft.json");
    let o = bolt(&[
        "translate",
        SPEC,
        "--format",
        "json",
        "-o",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let trace = "tests/check_cli_data/minecraft.jsonl";
    let from_spec = bolt(&["check", SPEC, trace, "--format", "json"]);
    let from_json = bolt(&["check", json.to_str().unwrap(), trace, "--format", "json"]);
    assert_eq!(from_spec.status.code(), Some(1));
    assert_eq!(from_json.status.code(), from_spec.status.code());
    assert_eq!(stdout(&from_json), stdout(&from_spec));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn train_and_run_take_exported_automata() {
    let dir = scratch("train");
    let spec = dir.join("rgb.bolt");
    std::fs::write(
        &spec,
        "fluent red, green, blue;\nformula rgb reward 1: F(red & F(green & F blue));\n",
    )
    .unwrap();
    let json = dir.join("rgb.json");
    let o = bolt(&[
        "translate",
        spec.to_str().unwrap(),
        "--format",
        "json",
        "-o",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let out = dir.join("run");
    let o = bolt(&[
        "train",
        "gridworld",
        "--spec",
        json.to_str().unwrap(),
        "--algo",
        "crm",
        "--episodes",
        "300",
        "--eval-every",
        "25",
        "-D",
        "size=4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = bolt(&["run", out.join("policy.json").to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout(&o).contains("goal reached"), "{}", stdout(&o));
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"format\": \"bolt-dfa\", \"version\": 9}").unwrap();
    let o = bolt(&["train", "gridworld", "--spec", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
