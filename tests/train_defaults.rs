//! `bolt train` as a newcomer runs it: `bolt train ENV` with no other flag reaches the goal on
//! every registered environment, and the policy it writes replays to the goal in `bolt run` (a
//! second implementation of the greedy episode: the saved table, not the learner). Budgets:
//! `--seconds` alone lifts the episode limit, `--no-stop` spends the budget. Studies over seeds
//! (`--seeds K --jobs N`) write exactly what K single runs write, whatever N.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bolt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bolt-train-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn the_default_command_reaches_the_goal_on_every_environment() {
    for entry in bolt::env::registry() {
        let dir = scratch(entry.name);
        // Exactly the command of the README: no flag, output in ./bolt-run.
        let out = bolt()
            .args(["train", entry.name])
            .current_dir(&dir)
            .output()
            .unwrap();
        let text = stdout(&out);
        assert!(
            text.starts_with(&format!("{}: ", entry.name)) && text.contains("stop at the goal"),
            "the first line states the choice:\n{text}"
        );
        assert!(
            text.contains("greedy goal first reached"),
            "{}:\n{text}",
            entry.name
        );
        let replay = bolt()
            .arg("run")
            .arg(dir.join("bolt-run/policy.json"))
            .output()
            .unwrap();
        let replay = stdout(&replay);
        assert!(
            replay.trim_end().ends_with("goal reached"),
            "{}: the saved policy replays to the goal:\n{replay}",
            entry.name
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// The first number before `word` in the summary line `N episodes, …`.
fn count_before(text: &str, word: &str) -> u64 {
    text.lines()
        .find_map(|l| {
            let mut it = l.split_whitespace();
            let n = it.next()?.parse().ok()?;
            (it.next()? == word).then_some(n)
        })
        .unwrap_or_else(|| panic!("no `N {word}` line in\n{text}"))
}

#[test]
fn seconds_alone_lift_the_episode_limit_and_no_stop_spends_the_budget() {
    let dir = scratch("budget");
    let run = |extra: &[&str]| {
        let out = bolt()
            .args(["train", "gridworld", "--out"])
            .arg(&dir)
            .args(extra)
            .output()
            .unwrap();
        count_before(&stdout(&out), "episodes,")
    };
    // gridworld's own budget is 1000 episodes; its goal comes after 20.
    assert_eq!(run(&[]), 20);
    assert_eq!(run(&["--no-stop"]), 1000);
    assert_eq!(run(&["--no-stop", "--episodes", "70"]), 70);
    assert!(run(&["--no-stop", "--seconds", "1"]) > 1000);
    std::fs::remove_dir_all(&dir).ok();
}

/// A file's lines with the wall-clock column of curve.csv (the 4th) removed.
fn without_time(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            [&fields[..3], &fields[4..]].concat().join(",")
        })
        .collect()
}

#[test]
fn seeds_in_parallel_write_what_single_runs_write() {
    let dir = scratch("seeds");
    let common = ["--no-stop", "--episodes", "400", "--eval-every", "20"];
    let study = |jobs: &str, out: &str| {
        let out = bolt()
            .args([
                "train",
                "sapientino",
                "--seeds",
                "4",
                "--seed",
                "3",
                "--jobs",
                jobs,
            ])
            .args(common)
            .arg("--out")
            .arg(dir.join(out))
            .output()
            .unwrap();
        stdout(&out)
    };
    let sequential = study("1", "one");
    let parallel = study("3", "three");
    assert!(sequential.contains("(1 job at once)"), "{sequential}");
    assert!(parallel.contains("(3 jobs at once)"), "{parallel}");
    for seed in 3..7 {
        let single = dir.join(format!("single-{seed}"));
        stdout(
            &bolt()
                .args(["train", "sapientino", "--seed", &seed.to_string()])
                .args(common)
                .arg("--out")
                .arg(&single)
                .output()
                .unwrap(),
        );
        let one = dir.join(format!("one/seed-{seed}"));
        let three = dir.join(format!("three/seed-{seed}"));
        let curve = without_time(&single.join("curve.csv"));
        assert!(curve.len() > 400, "seed {seed}: every episode has a row");
        assert_eq!(curve, without_time(&one.join("curve.csv")), "seed {seed}");
        assert_eq!(curve, without_time(&three.join("curve.csv")), "seed {seed}");
        let policy = std::fs::read_to_string(single.join("policy.json")).unwrap();
        assert_eq!(
            policy,
            std::fs::read_to_string(one.join("policy.json")).unwrap()
        );
        assert_eq!(
            policy,
            std::fs::read_to_string(three.join("policy.json")).unwrap()
        );
    }
    // The tables agree but for seconds and jobs (the last two columns).
    let rows = |out: &str| -> Vec<String> {
        std::fs::read_to_string(dir.join(out).join("seeds.csv"))
            .unwrap()
            .lines()
            .map(|l| l.rsplitn(3, ',').nth(2).unwrap_or_default().to_owned())
            .collect()
    };
    assert_eq!(rows("one").len(), 5, "header and four seeds");
    assert_eq!(rows("one"), rows("three"));
    std::fs::remove_dir_all(&dir).ok();
}
