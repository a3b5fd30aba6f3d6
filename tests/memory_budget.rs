//! The memory budget (`--max-memory`): constructions that would exhaust memory end in exit 2
//! with the budget's error, quickly and leaving no output, instead of an allocator abort; a
//! budget that suffices changes nothing; bad values are usage errors.
//!
//! The blow-ups run under an address-space limit (`ulimit -v`, 3 GiB) so that a build whose
//! budget is not enforced fails fast with the allocator's abort (the node table alone reserves
//! 4 GiB at its second size) instead of growing for minutes.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BOLT: &str = env!("CARGO_BIN_EXE_bolt");

/// `bolt ARGS` under a 3 GiB address-space limit, killed after `limit`.
fn bolt_limited(dir: &Path, args: &[&str], limit: Duration) -> (Output, Duration) {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 3145728 && exec \"$0\" \"$@\"")
        .arg(BOLT)
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sh runs");
    let start = Instant::now();
    while child.try_wait().expect("waits").is_none() {
        if start.elapsed() > limit {
            child.kill().ok();
            let out = child.wait_with_output().expect("collects");
            panic!(
                "still running after {limit:?}; stderr: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let elapsed = start.elapsed();
    (child.wait_with_output().expect("collects"), elapsed)
}

fn bolt(args: &[&str]) -> Output {
    Command::new(BOLT).args(args).output().expect("bolt runs")
}

fn eventually_all(n: usize) -> String {
    (0..n)
        .map(|i| format!("F p{i}"))
        .collect::<Vec<_>>()
        .join(" & ")
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A construction past the budget: exit 2, the budget named with the hint, nothing written.
fn ends_with_the_budget_error(extra: &[&str], formula: &str) {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "translate",
        formula,
        "--max-memory",
        "200M",
        "-o",
        "out.dot",
    ];
    args.extend_from_slice(extra);
    let (out, elapsed) = bolt_limited(dir.path(), &args, Duration::from_secs(120));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{extra:?}: {stderr}");
    assert!(
        stderr.contains("memory budget of 200 MiB") && stderr.contains("raise --max-memory"),
        "{extra:?}: {stderr}"
    );
    assert!(
        files_in(dir.path()).is_empty(),
        "left {:?}",
        files_in(dir.path())
    );
    eprintln!("{extra:?}: budget error after {elapsed:?}");
}

#[test]
fn a_next_over_thirty_eventualities_stops_at_the_budget() {
    ends_with_the_budget_error(&[], &format!("X[!] ({})", eventually_all(30)));
}

#[test]
fn direct_translation_of_forty_eventualities_stops_at_the_budget() {
    ends_with_the_budget_error(&["--strategy", "direct"], &eventually_all(40));
}

/// The compositional strategy's products stop at the budget too (their pair tables and
/// diagrams), here with a budget too small for the last products of 20 eventualities.
#[test]
fn products_stop_at_the_budget() {
    let dir = tempfile::tempdir().unwrap();
    let formula = eventually_all(20);
    let args = [
        "translate",
        &formula,
        "--max-memory",
        "2M",
        "--format",
        "json",
    ];
    let (out, _) = bolt_limited(dir.path(), &args, Duration::from_secs(120));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("the product"), "{stderr}");
    assert!(out.stdout.is_empty());
}

/// A budget the construction fits gives the very automaton of the default budget, by both
/// strategies.
#[test]
fn a_sufficient_budget_changes_nothing() {
    let formula = "G(a -> F b) & F(c & X[!] X[!] d) & (e U f)";
    for strategy in ["direct", "compositional"] {
        let args = [
            "translate",
            formula,
            "--format",
            "json",
            "--strategy",
            strategy,
        ];
        let default = bolt(&args);
        assert!(default.status.success(), "{strategy}");
        for budget in ["64M", "2G"] {
            let mut args = args.to_vec();
            args.extend(["--max-memory", budget]);
            let out = bolt(&args);
            assert!(
                out.status.success(),
                "{strategy} {budget}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert_eq!(out.stdout, default.stdout, "{strategy} {budget}");
        }
    }
}

#[test]
fn bad_budgets_are_usage_errors() {
    for bad in ["12parsecs", "0", "1.5G", "-1", "M", "99999999999T"] {
        let out = bolt(&["translate", "F a", &format!("--max-memory={bad}")]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {stderr}");
        assert!(stderr.contains("--max-memory"), "{bad}: {stderr}");
        assert!(out.stdout.is_empty(), "{bad}");
    }
}

/// `check` translates, so it takes both limits; the error it gives names them.
#[test]
fn check_takes_the_limits_its_errors_name() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("t.jsonl"), "[\"p0\"]\n").unwrap();
    let formula = format!("X[!] ({})", eventually_all(30));
    let args = ["check", &formula, "t.jsonl", "--max-memory", "200M"];
    let (out, _) = bolt_limited(dir.path(), &args, Duration::from_secs(120));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("raise --max-memory"), "{stderr}");
    let args = [
        "check",
        "F p0 & F p1 & F p2",
        "t.jsonl",
        "--max-states",
        "3",
    ];
    let (out, _) = bolt_limited(dir.path(), &args, Duration::from_secs(60));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("raise --max-states"), "{stderr}");
}

/// `train` and `run` build bolts by translation: both take both limits.
#[test]
fn train_and_run_take_both_limits() {
    for command in ["train", "run"] {
        let help = bolt(&[command, "--help"]);
        let text = String::from_utf8_lossy(&help.stdout);
        assert!(
            text.contains("--max-memory") && text.contains("--max-states"),
            "{command}: {text}"
        );
    }
}
