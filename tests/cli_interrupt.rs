//! Ctrl-C (SIGINT) to `bolt train`, `bolt scale` and `bolt translate -o`: finished work is
//! written on the first, the second stops at once, no child process and no temporary file
//! outlive bolt.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn spawn_in(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run bolt")
}

fn interrupt(child: &Child) {
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
}

/// Ctrl-C, then a second one once bolt has said that it finishes its work (two signals sent
/// at once could reach it as one).
fn interrupt_twice(mut child: Child) -> Output {
    let stderr = child.stderr.take().expect("piped stderr");
    let (tx, rx) = mpsc::channel();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            let _ = tx.send(line.clone());
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    interrupt(&child);
    loop {
        let line = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("bolt says that it finishes its work");
        if line.contains("finishing") {
            break;
        }
    }
    interrupt(&child);
    let mut o = child.wait_with_output().unwrap();
    o.stderr = reader.join().unwrap().into_bytes();
    o
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Wait until `ready` holds (polling), at most a minute.
fn wait_for(mut ready: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < Duration::from_secs(60), "timed out");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Processes whose command line contains every one of `parts` (as whole arguments).
fn processes_with(parts: &[&str]) -> Vec<String> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(cmdline) = std::fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let args: Vec<String> = cmdline
            .split(|&b| b == 0)
            .map(|a| String::from_utf8_lossy(a).into_owned())
            .collect();
        if parts.iter().all(|p| args.iter().any(|a| a == p)) {
            found.push(args.join(" "));
        }
    }
    found
}

fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".bolt-tmp"))
        .collect()
}

/// Train until Ctrl-C; the files hold the episodes done, and the policy replays.
#[test]
fn train_writes_its_episodes_on_the_first_ctrl_c() {
    let dir = tempfile::tempdir().unwrap();
    // Training starts within milliseconds; a Ctrl-C that came before it (a very slow host)
    // stops at once, so such a try is repeated with a longer wait.
    for wait in [2, 4, 8] {
        let child = spawn_in(
            dir.path(),
            &[
                "train",
                "breakout",
                "--episodes",
                "100000000",
                "--no-stop",
                "--out",
                "run",
            ],
        );
        std::thread::sleep(Duration::from_secs(wait));
        interrupt(&child);
        let o: Output = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{}", text(&o.stderr));
        if text(&o.stderr).contains("interrupted: stopped") {
            continue;
        }
        assert!(
            text(&o.stderr).contains("interrupted after"),
            "{}",
            text(&o.stderr)
        );
        let curve = std::fs::read_to_string(dir.path().join("run/curve.csv")).unwrap();
        assert!(curve.lines().count() > 1, "the curve has the episodes done");
        let policy = dir.path().join("run/policy.json");
        let replay = Command::new(env!("CARGO_BIN_EXE_bolt"))
            .arg("run")
            .arg(&policy)
            .output()
            .unwrap();
        assert!(replay.status.success(), "{}", text(&replay.stderr));
        assert!(temp_files(&dir.path().join("run")).is_empty());
        return;
    }
    panic!("training never started before the Ctrl-C");
}

/// A study interrupted while a child measures a member: the member finishes, is written with
/// those before it, and no child is left running.
#[test]
fn scale_keeps_its_members_and_leaves_no_child() {
    let dir = tempfile::tempdir().unwrap();
    // The seed marks this test's children among the processes of the machine.
    let seed = format!("{}", 900_000 + std::process::id());
    let child = spawn_in(
        dir.path(),
        &[
            "scale", "nth_last", "--n", "6..30", "--repeat", "1", "--seed", &seed, "--out", "s",
        ],
    );
    // Wait for a member of some size to be measured by a child.
    wait_for(|| !processes_with(&["--single", "--seed", &seed]).is_empty());
    std::thread::sleep(Duration::from_millis(1500));
    interrupt(&child);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o.stderr));
    assert!(processes_with(&["--single", "--seed", &seed]).is_empty());
    let csv = std::fs::read_to_string(dir.path().join("s/scale.csv")).unwrap();
    let members = csv.lines().skip(1).count();
    assert!(members >= 1, "{csv}");
    // Each member printed on stdout is in the CSV, the one in progress included.
    assert_eq!(
        text(&o.stdout)
            .lines()
            .filter(|l| l.starts_with("nth_last"))
            .count(),
        members
    );
    assert!(members < 25, "the study stopped early");
}

/// The second Ctrl-C, while a child measures a member for seconds, stops at once: the child is
/// killed and nothing is written. (Training finishes an episode within milliseconds, so its
/// second Ctrl-C would race with the writing of the files.)
#[test]
fn a_second_ctrl_c_stops_at_once_and_kills_the_child() {
    let dir = tempfile::tempdir().unwrap();
    let seed = format!("{}", 800_000 + std::process::id());
    let child = spawn_in(
        dir.path(),
        &[
            "scale", "nth_last", "--n", "22", "--repeat", "1", "--seed", &seed,
        ],
    );
    wait_for(|| !processes_with(&["--single", "--seed", &seed]).is_empty());
    let started = Instant::now();
    let o = interrupt_twice(child);
    assert_eq!(o.status.code(), Some(130), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("interrupted: stopped"),
        "{}",
        text(&o.stderr)
    );
    assert!(started.elapsed() < Duration::from_secs(30));
    wait_for(|| processes_with(&["--single", "--seed", &seed]).is_empty());
    assert!(!dir.path().join("bolt-scale").exists());
}

/// Ctrl-C while `translate -o` writes its temporary file: the file goes, the target stays.
#[test]
fn an_interrupted_write_leaves_the_target_and_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.dot"), "kept").unwrap();
    // Enough formulas for the write to last seconds; it is stopped as soon as it begins.
    std::fs::write(dir.path().join("b.txt"), "G(a -> F b)\n".repeat(20_000)).unwrap();
    let child = spawn_in(
        dir.path(),
        &[
            "translate",
            "--batch",
            "b.txt",
            "--format",
            "dot",
            "-o",
            "r.dot",
        ],
    );
    wait_for(|| !temp_files(dir.path()).is_empty());
    interrupt(&child);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o.stderr));
    assert!(temp_files(dir.path()).is_empty());
    assert_eq!(
        std::fs::read_to_string(dir.path().join("r.dot")).unwrap(),
        "kept"
    );
}
