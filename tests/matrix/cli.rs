//! `bolt check` as one cell of the matrix: the row's formula and all its sampled traces in one
//! call of the binary, so that a process start is paid once per row.
//!
//! Each trace goes into its own file, written by [`bolt::trace::write_trace`] in the formats in
//! turn (JSON Lines, CSV, flloat JSON), over the fluents of the formula (the CLI's alphabet for
//! a formula argument, and the matrix's); the formula goes into a file, so that a lone atom is
//! not taken for a file name. The JSON Lines report gives one verdict per file. Cost: one
//! process, and O(steps × fluents) to write and read the traces.

use std::path::Path;
use std::process::Command;

use bolt::semantics::EmptyTrace;
use bolt::trace::{TraceFormat, write_trace};

/// The formats the traces are written in, in turn.
const FORMATS: [(TraceFormat, &str); 3] = [
    (TraceFormat::JsonLines, "jsonl"),
    (TraceFormat::Csv, "csv"),
    (TraceFormat::FlloatJson, "json"),
];

/// Whether `bolt check` finds `formula` satisfied at the end of each trace (letters over
/// `fluents`, the formula's).
pub fn check_verdicts(
    formula: &str,
    mode: EmptyTrace,
    fluents: &[String],
    traces: &[&[Vec<bool>]],
) -> Result<Vec<bool>, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let spec = dir.path().join("formula.ltlf");
    std::fs::write(&spec, formula).map_err(|e| e.to_string())?;
    let mut files = Vec::with_capacity(traces.len());
    for (i, trace) in traces.iter().enumerate() {
        let (mut format, mut ext) = FORMATS[i % FORMATS.len()];
        if format == TraceFormat::Csv && fluents.iter().any(|f| f == "trace") {
            (format, ext) = FORMATS[0];
        }
        let path = dir.path().join(format!("t{i}.{ext}"));
        let mut text = Vec::new();
        write_trace(&mut text, format, fluents, trace).map_err(|e| e.to_string())?;
        std::fs::write(&path, text).map_err(|e| e.to_string())?;
        files.push(path);
    }
    let mode = match mode {
        EmptyTrace::Exclude => "exclude",
        EmptyTrace::Include => "include",
    };
    let out = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .arg("check")
        .args(["--format", "json", "--empty-trace", mode])
        .arg(&spec)
        .args(&files)
        .output()
        .map_err(|e| e.to_string())?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let code = out.status.code();
    if !matches!(code, Some(0 | 1)) {
        return Err(format!(
            "bolt check exited with {code:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let mut verdicts = vec![None; files.len()];
    for line in stdout.lines() {
        let v: serde_json::Value =
            serde_json::from_str(line).map_err(|e| format!("{e} in output line {line}"))?;
        let file = v["file"].as_str().ok_or(format!("no file in {line}"))?;
        let i = files
            .iter()
            .position(|f| Path::new(file) == f)
            .ok_or(format!("unknown file in {line}"))?;
        let verdict = v["results"][0]["verdict"]
            .as_str()
            .ok_or(format!("no verdict in {line}"))?;
        if verdicts[i]
            .replace(verdict.ends_with("_satisfied"))
            .is_some()
        {
            return Err(format!("two reports for {file}"));
        }
    }
    let all: Option<Vec<bool>> = verdicts.iter().copied().collect();
    let all = all.ok_or("a trace file got no report")?;
    let expected_code = if all.iter().all(|&s| s) { 0 } else { 1 };
    if code != Some(expected_code) {
        return Err(format!(
            "exit code {code:?}, expected {expected_code} for these verdicts"
        ));
    }
    Ok(all)
}
