//! Transparent huge pages are off where bolt says so: in this process after
//! `disable_huge_pages`, in the processes it starts, and in the `bolt` command with
//! `BOLT_HUGE_PAGES=0` (otherwise the command keeps what it inherited). The kernel's own view
//! (`THP_enabled` in /proc/PID/status) is the independent witness.
#![cfg(target_os = "linux")]

use std::process::{Command, Stdio};

/// The kernel's `THP_enabled` flag of process `pid`, if it reports one.
fn thp_enabled(pid: &str) -> Option<bool> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("THP_enabled:"))?;
    Some(line.split_whitespace().nth(1)? == "1")
}

/// The `bolt` command's flag, read while it waits for a trace on stdin.
fn bolt_thp(huge_pages: Option<&str>) -> Option<bool> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_bolt"));
    cmd.args(["check", "--watch", "G p"])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    if let Some(v) = huge_pages {
        cmd.env("BOLT_HUGE_PAGES", v);
    }
    let mut child = cmd.spawn().unwrap();
    let pid = child.id().to_string();
    // Poll until the command has set itself up (the flag is set before argument parsing, but
    // the exec may not have happened yet when spawn returns).
    let mut seen = None;
    for _ in 0..200 {
        let exe = std::fs::read_link(format!("/proc/{pid}/exe")).ok();
        if exe.is_some_and(|e| e.ends_with("bolt")) {
            std::thread::sleep(std::time::Duration::from_millis(50));
            seen = thp_enabled(&pid);
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    drop(child.stdin.take());
    child.wait().unwrap();
    seen
}

/// One test, in this order: the switch is the whole process's, so the command's cases that
/// keep what they inherit must run before this process turns huge pages off.
#[test]
fn huge_pages_are_off_where_bolt_says_so() {
    let Some(inherited) = thp_enabled("self") else {
        eprintln!("this kernel does not report THP_enabled: nothing to check");
        return;
    };
    assert_eq!(bolt_thp(Some("1")), Some(inherited));
    assert_eq!(bolt_thp(None), Some(inherited));
    assert_eq!(bolt_thp(Some("0")), Some(false));

    assert!(bolt::platform::disable_huge_pages().unwrap());
    assert!(bolt::platform::huge_pages_disabled());
    assert_eq!(thp_enabled("self"), Some(false));
    let child = Command::new("sh")
        .args(["-c", "grep THP_enabled /proc/self/status"])
        .output()
        .unwrap();
    let text = String::from_utf8(child.stdout).unwrap();
    assert_eq!(text.split_whitespace().nth(1), Some("0"), "{text}");
}
