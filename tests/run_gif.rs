//! `bolt run POLICY --gif FILE`: the replay drawn as an animated GIF, one frame per step of a
//! short episode, and a GIF that cannot be written leaves nothing behind.

use std::process::Command;

fn bolt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
}

#[test]
fn a_replay_becomes_an_animated_gif() {
    let dir = std::env::temp_dir().join(format!("bolt-run-gif-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let trained = bolt()
        .args(["train", "gridworld", "--algo", "crm", "--episodes", "300"])
        .args(["--eval-every", "25", "-D", "size=4", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        trained.status.success(),
        "{}",
        String::from_utf8_lossy(&trained.stderr)
    );
    let gif = dir.join("episode.gif");
    let out = bolt()
        .arg("run")
        .arg(dir.join("policy.json"))
        .arg("--gif")
        .arg(&gif)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // One line per step between the start line and the summary; one frame each, and the start.
    let steps = text
        .lines()
        .filter(|l| l.trim_start().starts_with(char::is_numeric))
        .count();
    let steps = steps - 1; // the summary line starts with the step count too
    assert!(steps > 0, "{text}");
    assert!(text.contains(&format!("({} frames)", steps + 1)), "{text}");
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    // Frames are images of 960 × 540 (the logical screen size, little-endian).
    assert_eq!(&bytes[6..10], &[0xc0, 0x03, 0x1c, 0x02]);
    // Nothing but the GIF was added beside it.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");

    // A GIF in a directory that does not exist: an error, exit 2, nothing written.
    let missing = dir.join("no/such/dir/x.gif");
    let out = bolt()
        .arg("run")
        .arg(dir.join("policy.json"))
        .arg("--gif")
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!missing.exists() && !dir.join("no").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
