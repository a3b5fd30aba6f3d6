//! Golden tests of `bolt check` on hand-written traces for `specs/cocktail.bolt` and
//! `specs/minecraft.bolt`, and on formula texts.
//!
//! Every expected verdict was worked out by hand from the formula's meaning (the reasons are in
//! the comments). State numbers in paths are the translator's business (the minimal DFA is unique
//! only up to renaming), so golden texts are compared after [`canonical`] renames states in order
//! of first appearance: which positions share a state is checked, not the numbers.

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn bolt(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the bolt binary runs");
    child
        .stdin
        .take()
        .expect("piped stdin")
        .write_all(stdin.as_bytes())
        .expect("stdin accepts the input");
    child.wait_with_output().expect("bolt finishes")
}

/// Rename every `q<digits>` state token to `s<k>`, k its rank of first appearance in `text`.
fn canonical(text: &str) -> String {
    let mut names: Vec<String> = Vec::new();
    let mut out = String::new();
    let mut rest = text;
    while let Some(pos) = rest.find('q') {
        let (before, from_q) = rest.split_at(pos);
        out.push_str(before);
        let digits = from_q[1..].chars().take_while(char::is_ascii_digit).count();
        let starts_word = !out
            .chars()
            .last()
            .is_some_and(|c| c.is_alphanumeric() || c == '_');
        if digits > 0 && starts_word {
            let token = &from_q[..1 + digits];
            let k = names.iter().position(|n| n == token).unwrap_or_else(|| {
                names.push(token.to_owned());
                names.len() - 1
            });
            out.push_str(&format!("s{k}"));
            rest = &from_q[1 + digits..];
        } else {
            out.push('q');
            rest = &from_q[1..];
        }
    }
    out.push_str(rest);
    out
}

#[test]
fn canonical_renames_states_by_first_appearance() {
    assert_eq!(
        canonical("q0 → q16 → q0, deliver_q1 q8"),
        "s0 → s1 → s0, deliver_q1 s2"
    );
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("UTF-8 output")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("UTF-8 errors")
}

/// The cocktail party formula: each of john and mary gets exactly one drink and one snack, and
/// no minor gets beer.
/// - trace 1: coke and chips to john (a minor: coke is fine), beer and biscuits to mary (not a
///   minor). Everything served once: satisfied, but another delivery would break it, so only
///   currently.
/// - trace 2: beer to john while he is a minor: `G !(john_minor & deliver_beer_john)` fails at
///   step 1 for good. Flipping either `deliver_beer_john` or `john_minor` alone avoids that, and
///   no other single fluent does.
/// - trace 3: john is served, mary is not: currently violated, the whole 2-step prefix. At step 2
///   (from "john has his drink") a second drink for john, no snack for him, or anything for mary
///   would each lead elsewhere; `deliver_biscuits_john` is not tested because `chips` already
///   made the snack, and `mary_minor` is not tested because mary gets no beer.
/// - trace 4: coke to john twice: `G (drink_john -> WX G !drink_john)` fails at step 2, and only
///   the repeated drink decided it.
const COCKTAIL_TEXT: &str = "\
tests/check_cli_data/cocktail.jsonl, trace 1: 4 steps
  serve_everyone: currently satisfied
tests/check_cli_data/cocktail.jsonl, trace 2: 2 steps
  serve_everyone: permanently violated, permanent at step 1
    shortest violating prefix: 1 step
    path: q0 (step 0) → q16 (step 1)
    step 1 decided by: deliver_beer_john=true, john_minor=true
    step 1 tested: deliver_coke_john=false, deliver_beer_john=true, deliver_chips_john=false, deliver_biscuits_john=false, deliver_coke_mary=false, deliver_beer_mary=false, deliver_chips_mary=false, deliver_biscuits_mary=false, john_minor=true
tests/check_cli_data/cocktail.jsonl, trace 3: 2 steps
  serve_everyone: currently violated
    shortest violating prefix: 2 steps
    path: q0 (step 0) → q8 (step 1) → q12 (step 2)
    step 2 decided by: deliver_coke_john=false, deliver_beer_john=false, deliver_chips_john=true, deliver_coke_mary=false, deliver_beer_mary=false, deliver_chips_mary=false, deliver_biscuits_mary=false
    step 2 tested: deliver_coke_john=false, deliver_beer_john=false, deliver_chips_john=true, deliver_coke_mary=false, deliver_beer_mary=false, deliver_chips_mary=false, deliver_biscuits_mary=false
tests/check_cli_data/cocktail.jsonl, trace 4: 3 steps
  serve_everyone: permanently violated, permanent at step 2
    shortest violating prefix: 2 steps
    path: q0 (step 0) → q8 (step 1) → q16 (step 2)
    step 2 decided by: deliver_coke_john=true
    step 2 tested: deliver_coke_john=true
1 of 4 checks satisfied
";

#[test]
fn cocktail_text_golden() {
    let o = bolt(
        &[
            "check",
            "specs/cocktail.bolt",
            "tests/check_cli_data/cocktail.jsonl",
        ],
        "",
    );
    assert_eq!(stderr(&o), "");
    assert_eq!(canonical(&stdout(&o)), canonical(COCKTAIL_TEXT));
    assert_eq!(o.status.code(), Some(1), "some trace violates the formula");
}

#[test]
fn cocktail_json_lines() {
    let o = bolt(
        &[
            "check",
            "specs/cocktail.bolt",
            "tests/check_cli_data/cocktail.jsonl",
            "--format",
            "json",
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(1));
    let reports: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    assert_eq!(reports.len(), 4);
    let summary: Vec<(u64, &str, serde_json::Value, serde_json::Value)> = reports
        .iter()
        .map(|r| {
            let f = &r["results"][0];
            (
                r["steps"].as_u64().unwrap(),
                f["verdict"].as_str().unwrap(),
                f["permanent_at"].clone(),
                f["violating_prefix"].clone(),
            )
        })
        .collect();
    use serde_json::json;
    assert_eq!(
        summary,
        vec![
            (4, "currently_satisfied", json!(null), json!(null)),
            (2, "permanently_violated", json!(1), json!(1)),
            (2, "currently_violated", json!(null), json!(2)),
            (3, "permanently_violated", json!(2), json!(2)),
        ]
    );
    let why = &reports[1]["results"][0]["explanation"];
    assert_eq!(
        why["decisive"],
        json!([{"fluent": "deliver_beer_john", "value": true}, {"fluent": "john_minor", "value": true}])
    );
    assert_eq!(why["path"][0], json!({"state": 0, "from": 0, "repeat": 1}));
    assert_eq!(reports[0]["event"], "trace");
    assert_eq!(reports[0]["trace"], 1);
}

#[test]
fn csv_traces_give_the_same_verdicts() {
    // The CSV file holds the shapes of cocktail traces 2 (beer to a minor, then nothing) and 3
    // (coke, then chips to john): permanently violated at 1, currently violated at 2.
    let o = bolt(
        &[
            "check",
            "specs/cocktail.bolt",
            "tests/check_cli_data/cocktail.csv",
            "--format",
            "json",
        ],
        "",
    );
    let verdicts: Vec<String> = stdout(&o)
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            format!(
                "{} {}",
                v["results"][0]["verdict"], v["results"][0]["violating_prefix"]
            )
        })
        .collect();
    assert_eq!(
        verdicts,
        ["\"permanently_violated\" 1", "\"currently_violated\" 2"]
    );
}

#[test]
fn minecraft_permanent_satisfaction() {
    // Trace 1 of minecraft.jsonl: wood, nothing, toolshed, workbench with grass.
    // make_plank = wood then later toolshed: done at step 3, for good. make_stick = wood then
    // later workbench: done at step 4. make_cloth = grass then later factory: grass only at the
    // last step, so currently violated over the whole 4 steps.
    let o = bolt(
        &[
            "check",
            "specs/minecraft.bolt",
            "tests/check_cli_data/minecraft.jsonl",
            "--format",
            "json",
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(1));
    let first: serde_json::Value =
        serde_json::from_str(stdout(&o).lines().next().unwrap()).unwrap();
    let by_name = |name: &str| {
        first["results"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["formula"] == name)
            .unwrap()
            .clone()
    };
    assert_eq!(by_name("make_plank")["verdict"], "permanently_satisfied");
    assert_eq!(by_name("make_plank")["permanent_at"], 3);
    assert_eq!(by_name("make_stick")["permanent_at"], 4);
    let cloth = by_name("make_cloth");
    assert_eq!(cloth["verdict"], "currently_violated");
    assert_eq!(cloth["violating_prefix"], 4);
    // The grass at step 4 is what moved make_cloth out of its initial state.
    assert_eq!(
        cloth["explanation"]["decisive"],
        serde_json::json!([{"fluent": "get_grass", "value": true}])
    );
}

#[test]
fn empty_trace_modes() {
    // `G !a` on the empty trace: standard LTLf (exclude) rejects ε, but the one-letter
    // continuation {} is accepted, so currently violated; include mode accepts ε.
    let ex = bolt(&["check", "G !a", "tests/check_cli_data/empty.jsonl"], "");
    assert_eq!(
        stdout(&ex),
        "tests/check_cli_data/empty.jsonl, trace 1: 0 steps\n  formula: currently violated\n    \
         shortest violating prefix: 0 steps\n    path: q0 (step 0)\n0 of 1 check satisfied\n"
    );
    assert_eq!(ex.status.code(), Some(1));
    let inc = bolt(
        &[
            "check",
            "G !a",
            "tests/check_cli_data/empty.jsonl",
            "--empty-trace",
            "include",
        ],
        "",
    );
    assert_eq!(
        stdout(&inc),
        "tests/check_cli_data/empty.jsonl, trace 1: 0 steps\n  formula: currently satisfied\n1 of 1 check satisfied\n"
    );
    assert_eq!(inc.status.code(), Some(0));
}

#[test]
fn stdin_trace_and_exit_zero() {
    // G(a -> F b) on {a}{b}: the request at 1 is answered at 2.
    let o = bolt(&["check", "G(a -> F b)", "-"], "[\"a\"]\n[\"b\"]\n");
    assert_eq!(
        stdout(&o),
        "<stdin>, trace 1: 2 steps\n  formula: currently satisfied\n1 of 1 check satisfied\n"
    );
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn watch_prints_every_step() {
    // G(a -> F b): {a} opens a request (violated until answered), {} keeps it open, a blank line
    // ends the trace; in trace 2, {b} alone leaves nothing pending.
    let o = bolt(
        &["check", "G(a -> F b)", "--watch"],
        "[\"a\"]\n[]\n\n[\"b\"]\n",
    );
    let want = "\
trace 1, step 1: formula=currently violated
trace 1, step 2: formula=currently violated
<stdin>, trace 1: 2 steps
  formula: currently violated
    shortest violating prefix: 2 steps
    path: q0 (step 0) → q1 (steps 1–2)
    step 2 decided by: b=false
    step 2 tested: b=false
trace 2, step 1: formula=currently satisfied
<stdin>, trace 2: 1 step
  formula: currently satisfied
1 of 2 checks satisfied
";
    assert_eq!(canonical(&stdout(&o)), canonical(want));
    assert_eq!(o.status.code(), Some(1));
    let json = bolt(
        &["check", "G(a -> F b)", "--watch", "--format", "json"],
        "[\"a\"]\n",
    );
    let first = stdout(&json).lines().next().unwrap().to_owned();
    assert_eq!(
        first,
        r#"{"event":"step","trace":1,"step":1,"verdicts":{"formula":"currently_violated"}}"#
    );
}

#[test]
fn trace_errors_are_located_and_exit_2() {
    let o = bolt(
        &[
            "check",
            "specs/cocktail.bolt",
            "tests/check_cli_data/unknown.jsonl",
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "tests/check_cli_data/unknown.jsonl:2:2: unknown fluent `deliver_wine_john` (trace 1)"
        ),
        "{}",
        stderr(&o)
    );
    // Ignoring it, the trace is coke to john only: mary is unserved, currently violated.
    let o = bolt(
        &[
            "check",
            "specs/cocktail.bolt",
            "tests/check_cli_data/unknown.jsonl",
            "--ignore-unknown",
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("serve_everyone: currently violated"));
}

#[test]
fn usage_and_spec_errors_exit_2() {
    let parse = bolt(&["check", "G (", "tests/check_cli_data/empty.jsonl"], "");
    assert_eq!(parse.status.code(), Some(2));
    assert!(
        stderr(&parse).contains("<formula>:1:4"),
        "{}",
        stderr(&parse)
    );
    let no_traces = bolt(&["check", "G a"], "");
    assert_eq!(no_traces.status.code(), Some(2));
    let watch_with_file = bolt(
        &[
            "check",
            "G a",
            "--watch",
            "tests/check_cli_data/empty.jsonl",
        ],
        "",
    );
    assert_eq!(watch_with_file.status.code(), Some(2));
    let missing = bolt(
        &["check", "G a", "tests/check_cli_data/no_such_file.jsonl"],
        "",
    );
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("no_such_file.jsonl"));
    let unknown_param = bolt(
        &[
            "check",
            "specs/cocktail.bolt",
            "tests/check_cli_data/empty.jsonl",
            "-D",
            "n=3",
        ],
        "",
    );
    assert_eq!(unknown_param.status.code(), Some(2));
}
