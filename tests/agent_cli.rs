//! `bolt train` and `bolt run` end to end: files written, same seed → same curve (wall-clock
//! column aside), a trained policy replays to the goal, and bad input exits with status 2.

use std::path::Path;
use std::process::Command;

fn bolt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
}

fn train(out: &Path, seed: &str) {
    let status = bolt()
        .args([
            "train",
            "gridworld",
            "--algo",
            "crm",
            "--episodes",
            "300",
            "--eval-every",
            "25",
            "--seed",
            seed,
            "--no-stop",
        ])
        .args(["-D", "size=4", "--out"])
        .arg(out)
        .status()
        .unwrap();
    assert!(status.success());
}

/// The curve without its wall-clock column (the 4th).
fn curve_without_time(dir: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("curve.csv")).unwrap();
    text.lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| *i != 3)
                .map(|(_, f)| f.to_owned())
                .collect()
        })
        .collect()
}

#[test]
fn train_writes_reproducible_curves_and_a_replayable_policy() {
    let tmp = std::env::temp_dir().join(format!("bolt-agent-cli-{}", std::process::id()));
    let (a, b) = (tmp.join("a"), tmp.join("b"));
    train(&a, "9");
    train(&b, "9");
    let (ca, cb) = (curve_without_time(&a), curve_without_time(&b));
    assert_eq!(
        ca[0],
        [
            "episode",
            "kind",
            "env_steps",
            "length",
            "return",
            "score",
            "goal",
            "dfa_states"
        ]
    );
    assert_eq!(
        ca.len(),
        1 + 300 + 12,
        "header, 300 training rows, one greedy row per 25 episodes"
    );
    assert_eq!(ca, cb);
    assert!(a.join("curve.png").is_file());
    let out = bolt()
        .arg("run")
        .arg(a.join("policy.json"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let last = text.lines().last().unwrap();
    // The 4 × 4 grid's shortest red → green → blue tour: 3 right, 3 up + 3 left, 3 right.
    assert_eq!(last, "12 steps, return 1, score 3, goal reached", "{text}");
    assert!(text.contains("{red}") && text.contains("{green}") && text.contains("{blue}"));
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn bad_input_exits_with_status_2() {
    let out = bolt().args(["train", "nowhere"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown environment"));
    let out = bolt()
        .args(["train", "gridworld", "--algo", "dqn"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bolt()
        .args(["run", "/nonexistent/policy.json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
