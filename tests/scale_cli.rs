//! `bolt scale`: the CSV's columns and units, the plot file, `--emit` in both dialects, spec
//! documents, timeouts in child processes, and argument errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bolt::scale::{CSV_COLUMNS, Family, emit};
use bolt::syntax::{Arena, Dialect, parse_formula};
use bolt::translate::{TranslateConfig, translate};

fn bolt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args(args)
        .output()
        .unwrap()
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bolt-scale-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The CSV as a header and rows of (column name → cell).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<(String, String)>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(str::to_owned))
                .collect()
        })
        .collect();
    (header, rows)
}

/// A PNG's width, height and RGB pixels.
fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Distinct shades of grey in a rectangle of an RGB image `w` pixels wide.
fn grey_levels(rgb: &[u8], w: u32, xs: std::ops::Range<u32>, ys: std::ops::Range<u32>) -> usize {
    let shades: std::collections::BTreeSet<u8> = ys
        .flat_map(|y| xs.clone().map(move |x| ((y * w + x) * 3) as usize))
        .filter(|&i| rgb[i] == rgb[i + 1] && rgb[i] == rgb[i + 2])
        .map(|i| rgb[i])
        .collect();
    shades.len()
}

fn cell<'a>(row: &'a [(String, String)], col: &str) -> &'a str {
    &row.iter().find(|(c, _)| c == col).unwrap().1
}

#[test]
fn csv_columns_units_and_plot() {
    let dir = out_dir("csv");
    let o = bolt(&[
        "scale",
        "conj_f",
        "xn",
        "--n",
        "1..4",
        "--repeat",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&dir.join("scale.csv"));
    assert_eq!(header, CSV_COLUMNS);
    // Units are in the names: seconds end in _s, memory in _kib.
    assert!(header.iter().filter(|c| c.ends_with("_s")).count() == 3);
    assert_eq!(rows.len(), 8);
    for row in &rows {
        assert_eq!(cell(row, "status"), "ok");
        assert_eq!(cell(row, "formula"), "");
        assert_eq!(cell(row, "repeats"), "2");
        assert_eq!(cell(row, "strategy"), "compositional");
        let n: u64 = cell(row, "n").parse().unwrap();
        let states: u64 = cell(row, "states").parse().unwrap();
        // Hand-worked sizes: F p1 & … & F pn remembers which pi were seen (2^n); X[!]^n p counts
        // n letters, then p or not, with an accepting and a rejecting sink (n + 3).
        let by_hand = match cell(row, "subject") {
            "conj_f" => 1 << n,
            "xn" => n + 3,
            other => panic!("unexpected subject {other}"),
        };
        assert_eq!(states, by_hand);
        assert_eq!(cell(row, "expected_states"), by_hand.to_string());
        let secs = |c: &str| cell(row, c).parse::<f64>().unwrap();
        // Seconds, not milliseconds: these members take far less than a second each.
        for c in ["construct_s", "minimize_s", "total_s"] {
            assert!((0.0..1.0).contains(&secs(c)), "{c} = {}", secs(c));
        }
        // KiB: a running bolt needs more than 100 KiB and (here) less than 4 GiB.
        let kib: u64 = cell(row, "peak_rss_kib").parse().unwrap();
        assert!((100..4 << 20).contains(&kib), "{kib}");
        let raw: u64 = cell(row, "raw_states").parse().unwrap();
        assert!(raw >= states);
    }
    let (w, h, rgb) = read_png(&dir.join("scale.png"));
    assert_eq!((w, h), (1800, 660));
    // Text, told from lines by its anti-aliased edges (many shades of grey): the title in the
    // top band, the legend in the bottom band.
    assert!(grey_levels(&rgb, w, 600..1200, 0..36) > 20, "no title");
    assert!(grey_levels(&rgb, w, 0..400, h - 30..h) > 20, "no legend");
    // One colour per subject in the legend: conj_f blue, then xn orange.
    let has = |c: [u8; 3]| rgb.chunks(3).skip(((h - 30) * w) as usize).any(|p| p == c);
    assert!(has([31, 119, 180]) && has([255, 127, 14]));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("scale.png"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn emit_parses_back_to_the_same_automaton_in_both_dialects() {
    for family in Family::ALL {
        for dialect in [Dialect::Default, Dialect::Ltlf2dfa] {
            let o = bolt(&[
                "scale",
                "--emit",
                family.name(),
                "--n",
                "1..4",
                "--dialect",
                dialect.name(),
            ]);
            assert!(o.status.success());
            let text = String::from_utf8(o.stdout).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines.len(), 4, "{}", family.name());
            for (i, line) in lines.iter().enumerate() {
                let n = i + 1;
                let mut arena = Arena::new();
                let built = family.build(&mut arena, n, 0);
                let parsed = parse_formula(&mut arena, line, dialect).unwrap();
                // Hash-consing: the text denotes exactly the family's formula.
                assert_eq!(parsed, built, "{} n = {n} {dialect}: {line}", family.name());
                let config = TranslateConfig::default();
                let a = translate(&arena, parsed, &config).unwrap();
                let mut fresh = Arena::new();
                let again = parse_formula(&mut fresh, line, dialect).unwrap();
                let b = translate(&fresh, again, &config).unwrap();
                assert_eq!(a.num_states(), b.num_states());
                if let Some(e) = family.expected_states(n) {
                    assert_eq!(b.num_states() as u64, e);
                }
            }
        }
    }
}

#[test]
fn ltlf2dfa_dialect_uses_plain_strong_next() {
    let mut arena = Arena::new();
    let f = Family::NthLast.build(&mut arena, 2, 0);
    assert_eq!(emit(&arena, f, Dialect::Ltlf2dfa), "F (p & X X last)");
    // Read in the default dialect, plain X would be weak next: another formula.
    let weak = parse_formula(&mut arena, "F (p & X X last)", Dialect::Default).unwrap();
    assert_ne!(weak, f);
}

#[test]
fn a_spec_document_scales_along_its_parameter() {
    let dir = out_dir("spec");
    let spec = dir.join("cols.bolt");
    std::fs::create_dir_all(&dir).unwrap();
    // Columns are cleared left to right: the DFA counts the cleared columns 0 … cols, the last
    // count accepting, plus a rejecting sink (a later column touched first): cols + 2 states.
    // The second formula, F done_1, has 2 states at every size (waiting, done).
    std::fs::write(
        &spec,
        "param cols = 3;\nfluent b[1..cols];\n\
         formula order reward 1: (&&[c in 1..cols-1] (!b[c+1] U b[c])) & F b[cols];\n\
         formula early reward 1: F b[1];\n",
    )
    .unwrap();
    let o = bolt(&[
        "scale",
        spec.to_str().unwrap(),
        "--param",
        "cols",
        "--n",
        "2..4",
        "--repeat",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, rows) = read_csv(&dir.join("scale.csv"));
    let got: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| {
            (
                cell(r, "formula").to_owned(),
                cell(r, "n").to_owned(),
                cell(r, "states").to_owned(),
            )
        })
        .collect();
    let want: Vec<(String, String, String)> = [2, 3, 4]
        .into_iter()
        .flat_map(|n: u32| {
            [
                ("order".to_owned(), n.to_string(), (n + 2).to_string()),
                ("early".to_owned(), n.to_string(), "2".to_owned()),
            ]
        })
        .collect();
    assert_eq!(got, want);
    assert!(rows.iter().all(|r| cell(r, "subject") == "cols.bolt"));

    // A parameter the document does not declare, or a document that does not parse, is an
    // input error before any member runs: exit 2, the reason, nothing written.
    let broken = dir.join("broken.bolt");
    std::fs::write(&broken, "param cols = 3;\nformula f reward 1: F (;\n").unwrap();
    let fresh = dir.join("refused");
    for (subject, param, says) in [
        (&spec, "rows", "no parameter `rows` (it declares cols)"),
        (&broken, "cols", "broken.bolt:2:"),
    ] {
        let o = bolt(&[
            "scale",
            subject.to_str().unwrap(),
            "--param",
            param,
            "--n",
            "1..2",
            "--out",
            fresh.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(says), "{err}");
        assert!(!fresh.exists(), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_timeout_kills_the_child_and_ends_the_family() {
    let dir = out_dir("timeout");
    // counter 17 has 262,145 states: seconds of construction, far over the half-second limit.
    let o = bolt(&[
        "scale",
        "counter",
        "xn",
        "--n",
        "1,17,18",
        "--timeout",
        "0.5",
        "--repeat",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, rows) = read_csv(&dir.join("scale.csv"));
    let got: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| (cell(r, "subject"), cell(r, "n"), cell(r, "status")))
        .collect();
    assert_eq!(got[0], ("counter", "1", "ok"));
    assert_eq!(got[1], ("counter", "17", "timeout"));
    assert_eq!(cell(&rows[1], "states"), "");
    // 18 is not tried; xn goes on (its members are tiny).
    assert_eq!(
        &got[2..],
        [("xn", "1", "ok"), ("xn", "17", "ok"), ("xn", "18", "ok")]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn argument_errors_exit_with_2() {
    for args in [
        &["scale", "no_such_family"][..],
        &["scale", "conj_f", "--n", "3..1"],
        &["scale", "conj_f", "--n", "0"],
        &["scale", "Cargo.toml"],
        &["scale", "conj_f", "--timeout", "-1"],
        &["scale", "conj_f", "--strategy", "magic"],
        &["scale", "conj_f", "--jobs", "0"],
        // A member this large would only exhaust memory: refused before anything is built.
        &["scale", "--emit", "xn", "--n", "4294967296"],
        &["scale", "xn", "--n", "100001"],
    ] {
        let o = bolt(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty());
    }
}

#[test]
fn a_timeout_bounds_one_run_not_all_repeats() {
    let dir = out_dir("timeout-repeat");
    // nth_last 22 takes many seconds a run: the child is killed one second into its first
    // run, not after twenty (one per repeat).
    let start = std::time::Instant::now();
    let o = bolt(&[
        "scale",
        "nth_last",
        "--n",
        "22",
        "--timeout",
        "1",
        "--repeat",
        "20",
        "--no-guards",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let seconds = start.elapsed().as_secs_f64();
    let (_, rows) = read_csv(&dir.join("scale.csv"));
    assert_eq!(cell(&rows[0], "status"), "timeout");
    assert!(seconds < 10.0, "{seconds} s for a 1 s timeout");
    // Every member failed: the files are written, and the exit status says so.
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn exit_status_is_1_when_no_member_was_measured() {
    let dir = out_dir("all-failed");
    let args = |subjects: &[&str]| {
        let mut a = vec!["scale"];
        a.extend_from_slice(subjects);
        a.extend_from_slice(&["--n", "12", "--max-states", "100"]);
        a.extend_from_slice(&["--out", dir.to_str().unwrap()]);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    // conj_f 12 needs 4,096 states: over the limit, an error row.
    let a = args(&["conj_f"]);
    let o = bolt(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (_, rows) = read_csv(&dir.join("scale.csv"));
    assert!(cell(&rows[0], "status").starts_with("error"), "{rows:?}");
    // One member measured is enough for success.
    let a = args(&["conj_f", "xn"]);
    let o = bolt(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn parallel_jobs_give_the_rows_of_a_sequential_run() {
    let run = |jobs: &str| {
        let dir = out_dir(&format!("jobs{jobs}"));
        let o = bolt(&[
            "scale",
            "conj_f",
            "xn",
            "gf_resp",
            "--n",
            "1..10",
            "--repeat",
            "1",
            "--jobs",
            jobs,
            "--timeout",
            "0",
            "--max-states",
            "200",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (_, rows) = read_csv(&dir.join("scale.csv"));
        let _ = std::fs::remove_dir_all(&dir);
        rows
    };
    // Everything but times, memory and the jobs count itself.
    let varies = |c: &str| c.ends_with("_s") || c == "peak_rss_kib" || c == "jobs";
    let fixed = |rows: &[Vec<(String, String)>]| -> Vec<Vec<(String, String)>> {
        rows.iter()
            .map(|r| r.iter().filter(|(c, _)| !varies(c)).cloned().collect())
            .collect()
    };
    let one = run("1");
    let three = run("3");
    // conj_f and gf_resp pass 200 states at n = 8: an error ends each, and nothing after it
    // appears, in both runs.
    assert_eq!(one.len(), 8 + 10 + 8);
    assert_eq!(fixed(&one), fixed(&three));
    assert!(one.iter().all(|r| cell(r, "jobs") == "1"));
    let jobs: Vec<usize> = three
        .iter()
        .map(|r| cell(r, "jobs").parse().unwrap())
        .collect();
    assert!(jobs.iter().all(|j| (1..=3).contains(j)), "{jobs:?}");
}
