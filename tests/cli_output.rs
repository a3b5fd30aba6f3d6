//! Where `bolt` writes: `-o` onto FIFOs, links, devices and directories, concurrent runs, failed
//! runs, and exit codes that survive a closed standard output.

use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bolt_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run bolt")
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_fifo_given_to_o_is_written_into_and_stays_a_fifo() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("f");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    // The reader waits on its own thread; a bolt that never opens the FIFO fails the test
    // after a while instead of hanging it.
    let (tx, rx) = std::sync::mpsc::channel();
    {
        let fifo = fifo.clone();
        std::thread::spawn(move || tx.send(std::fs::read_to_string(fifo).unwrap()));
    }
    let o = bolt_in(
        dir.path(),
        &["translate", "G a", "--format", "dot", "-o", "f"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let read = rx.recv_timeout(std::time::Duration::from_secs(60));
    assert!(
        read.expect("the DOT reached the FIFO")
            .starts_with("digraph")
    );
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(names(dir.path()), ["f"]);
}

#[test]
fn a_symlink_given_to_o_stays_a_link_and_its_target_is_replaced() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("target.dot"), "old").unwrap();
    std::os::unix::fs::symlink("target.dot", dir.path().join("l")).unwrap();
    let o = bolt_in(
        dir.path(),
        &["translate", "G a", "--format", "dot", "-o", "l"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let link = std::fs::symlink_metadata(dir.path().join("l")).unwrap();
    assert!(link.file_type().is_symlink());
    let text = std::fs::read_to_string(dir.path().join("target.dot")).unwrap();
    assert!(text.starts_with("digraph"), "{text}");
    assert_eq!(names(dir.path()), ["l", "target.dot"]);
}

#[test]
fn a_device_given_to_o_stays_a_device() {
    let dir = tempfile::tempdir().unwrap();
    // A null device of our own (root only), so that a regression cannot replace /dev/null.
    let made = Command::new("mknod")
        .args(["nul", "c", "1", "3"])
        .current_dir(dir.path())
        .stderr(Stdio::null())
        .status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mknod needs root");
        return;
    }
    let o = bolt_in(
        dir.path(),
        &["translate", "G a", "--format", "hoa", "-o", "nul"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let m = std::fs::symlink_metadata(dir.path().join("nul")).unwrap();
    assert!(m.file_type().is_char_device());
    assert_eq!(names(dir.path()), ["nul"]);
}

#[test]
fn a_directory_given_to_o_fails_before_any_work_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("somedir")).unwrap();
    let o = bolt_in(dir.path(), &["translate", "G a", "-o", "somedir"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    assert_eq!(names(dir.path()), ["somedir"]);
    assert!(names(&dir.path().join("somedir")).is_empty());
    let o = bolt_in(dir.path(), &["translate", "G a", "-o", "missing/x.dot"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(names(dir.path()), ["somedir"]);
}

#[test]
fn a_failed_formula_leaves_the_o_file_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.dot"), "kept").unwrap();
    let spec = "fluent a, b;\nformula ok reward 1: F a;\nformula big reward 1: F a & F b;\n";
    std::fs::write(dir.path().join("s.bolt"), spec).unwrap();
    // `F a & F b` needs 4 states; the limit stops it, `F a` alone passes.
    let o = bolt_in(
        dir.path(),
        &[
            "translate",
            "s.bolt",
            "--format",
            "dot",
            "--max-states",
            "3",
            "-o",
            "r.dot",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not written"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("r.dot")).unwrap(),
        "kept"
    );
    assert_eq!(names(dir.path()), ["r.dot", "s.bolt"]);
}

#[test]
fn concurrent_runs_writing_different_files_never_collide() {
    let dir = tempfile::tempdir().unwrap();
    for _ in 0..10 {
        let spawn = |format: &str, file: &str| {
            Command::new(env!("CARGO_BIN_EXE_bolt"))
                .current_dir(dir.path())
                .args(["translate", "G(a -> F b)", "--format", format, "-o", file])
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let runs = [
            spawn("dot", "r.dot"),
            spawn("hoa", "r.hoa"),
            spawn("dot", "r.dot"),
            spawn("hoa", "r.hoa"),
        ];
        for run in runs {
            let o = run.wait_with_output().unwrap();
            assert!(o.status.success(), "{}", stderr(&o));
        }
        assert_eq!(names(dir.path()), ["r.dot", "r.hoa"]);
        let dot = std::fs::read_to_string(dir.path().join("r.dot")).unwrap();
        let hoa = std::fs::read_to_string(dir.path().join("r.hoa")).unwrap();
        assert!(dot.starts_with("digraph") && dot.trim_end().ends_with('}'));
        assert!(hoa.starts_with("HOA: v1") && hoa.trim_end().ends_with("--END--"));
        std::fs::remove_file(dir.path().join("r.dot")).unwrap();
        std::fs::remove_file(dir.path().join("r.hoa")).unwrap();
    }
}

/// Files beside the target, named as temporary files might be, belong to the user.
#[test]
fn files_beside_the_target_are_never_touched() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["r.bolt-tmp", ".r.dot.bolt-tmp", "r"] {
        std::fs::write(dir.path().join(name), "mine").unwrap();
    }
    let o = bolt_in(
        dir.path(),
        &["translate", "G a", "--format", "dot", "-o", "r.dot"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for name in ["r.bolt-tmp", ".r.dot.bolt-tmp", "r"] {
        assert_eq!(
            std::fs::read_to_string(dir.path().join(name)).unwrap(),
            "mine",
            "{name}"
        );
    }
    assert_eq!(
        names(dir.path()),
        [".r.dot.bolt-tmp", "r", "r.bolt-tmp", "r.dot"]
    );
}

#[test]
fn a_replaced_file_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.json");
    std::fs::write(&p, "old").unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o604)).unwrap();
    let o = bolt_in(
        dir.path(),
        &["translate", "F a", "--format", "json", "-o", "r.json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o604);
}

/// Many traces, each violating `G(a -> F b)`: more output than a pipe holds.
fn violated_traces(dir: &Path) -> PathBuf {
    let p = dir.join("q.jsonl");
    std::fs::write(&p, "[\"a\"]\n[]\n\n".repeat(20_000)).unwrap();
    p
}

/// Run bolt with its standard output a pipe whose reader is closed before bolt writes.
fn with_closed_stdout(dir: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        e.read_to_string(&mut err).unwrap();
    }
    let status = child.wait().unwrap();
    Output {
        status,
        stdout: Vec::new(),
        stderr: err.into_bytes(),
    }
}

#[test]
fn the_verdict_survives_a_closed_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let traces = violated_traces(dir.path());
    let traces = traces.to_str().unwrap();
    let o = with_closed_stdout(dir.path(), &["check", "G(a -> F b)", traces]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = with_closed_stdout(
        dir.path(),
        &["check", "G(a -> F b)", traces, "--format", "json"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    // A satisfied check stays 0, an input error 2.
    let o = with_closed_stdout(dir.path(), &["check", "F a", traces]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = with_closed_stdout(dir.path(), &["eval", "G(a -> F b)", traces]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    std::fs::write(dir.path().join("b.txt"), "F a\nG (\n".repeat(2000)).unwrap();
    let o = with_closed_stdout(dir.path(), &["translate", "--batch", "b.txt"]);
    assert_eq!(o.status.code(), Some(2));
}

/// `-o /dev/stdout` with standard output appended to a file (`>> log`) keeps the file's lines.
#[test]
fn o_dev_stdout_appends_to_what_stdout_is() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log");
    std::fs::write(&log, "first\n").unwrap();
    let append = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args(["translate", "F a", "-o", "/dev/stdout"])
        .stdout(append)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.starts_with("first\n{"), "{text}");
    assert_eq!(names(dir.path()), ["log"]);
}

/// Commands without a verdict stop at a closed pipe, quietly: `--emit` of 50,000 members
/// ends at the first line.
#[test]
fn other_commands_stop_quietly_at_a_closed_pipe() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args(["scale", "--emit", "xn", "--n", "1..50000"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            panic!("bolt went on writing into a closed pipe");
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    assert_eq!(status.code(), Some(0));
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(err.is_empty(), "{err}");
}
