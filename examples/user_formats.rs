//! What a user receives, timed: parse → translate → each export written to a file, for the
//! scalable families and the response-until family `G(p_i -> (q_i U r_i))`.
//!
//! `cargo run --release --example user_formats` measures the built-in plan; `… -- FAMILY
//! N[,N…]` measures the members you name (every format; `resp_until` is the response-until
//! family). Each (member, format) runs in a fresh child process, as `bolt translate FORMULA
//! --format X -o FILE` would: the child parses the formula text, translates it (the *core*
//! time), writes the export through a buffered file writer, and reports its times, the bytes
//! written and its peak resident memory. The table states, for each, the target
//! `export ≤ core + bytes / (100 MB/s) + 50 ms` (that is, the whole command within
//! `2 × core + bytes / (100 MB/s) + 50 ms`) and whether it is met. Files go to the system's
//! temporary directory and are removed after measuring.

use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::Command;
use std::sync::Arc;
use std::time::Instant;

use bolt::alphabet::Alphabet;
use bolt::export;
use bolt::scale::Family;
use bolt::syntax::{Arena, Dialect, parse_formula, print};
use bolt::translate::{TranslateConfig, Translator};

const FORMATS: [&str; 5] = ["stats", "json", "mona", "hoa", "dot"];
/// Formats whose size follows the diagram, not the edges.
const DIAGRAM_FORMATS: [&str; 3] = ["stats", "json", "mona"];

/// The built-in plan: (family, n, formats).
fn plan() -> Vec<(String, usize, &'static [&'static str])> {
    let all: &'static [&'static str] = &FORMATS;
    let diagram: &'static [&'static str] = &DIAGRAM_FORMATS;
    let big: &'static [&'static str] = &["stats", "json", "mona", "hoa"];
    [
        ("conj_f", 12, all),
        ("conj_f", 14, big),
        ("gf_resp", 8, all),
        ("gf_resp", 12, diagram),
        ("resp_until", 6, all),
        ("resp_until", 12, diagram),
        ("nested_until", 20, all),
        ("xn", 20, all),
        ("nth_last", 10, all),
        ("breakout_r2", 10, all),
        ("breakout_r2", 128, all),
        ("breakout_r3", 10, all),
        ("breakout_r3", 128, all),
        ("breakout_ev_r2", 10, all),
        ("breakout_ev_r2", 64, all),
        ("sapientino", 10, all),
    ]
    .into_iter()
    .map(|(f, n, formats)| (f.to_owned(), n, formats))
    .collect()
}

/// The formula text of a member, in the default dialect.
fn formula_text(family: &str, n: usize) -> Result<String, String> {
    if family == "resp_until" {
        return Ok((1..=n)
            .map(|i| format!("G(p{i} -> (q{i} U r{i}))"))
            .collect::<Vec<_>>()
            .join(" & "));
    }
    let f = Family::from_name(family).ok_or_else(|| format!("unknown family `{family}`"))?;
    let mut arena = Arena::new();
    let formula = f.build(&mut arena, n, 0);
    Ok(print::to_string(&arena, formula, Dialect::Default))
}

/// The process's peak resident memory, KiB.
fn peak_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let line = s.lines().find(|l| l.starts_with("VmHWM:"))?.to_owned();
            line.split_whitespace().nth(1)?.parse().ok()
        })
        .unwrap_or(0)
}

/// The child: one member, one format, one file; prints `core export bytes peak states edges`.
fn child(family: &str, n: usize, format: &str, path: &Path) -> Result<(), String> {
    let text = formula_text(family, n)?;
    let start = Instant::now();
    let mut arena = Arena::new();
    let f = parse_formula(&mut arena, &text, Dialect::Default).map_err(|e| e.message)?;
    let names: Vec<String> = arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect();
    let ab = Arc::new(Alphabet::new(names).map_err(|e| e.to_string())?);
    let dfa = Translator::new(TranslateConfig::default())
        .alphabet(ab.clone())
        .translate(&arena, f)
        .map(|t| t.dfa)
        .map_err(|e| e.to_string())?;
    let core = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut w = BufWriter::with_capacity(1 << 16, file);
    let written = match format {
        "stats" => writeln!(w, "{}", export::stats(&dfa, core)).map_err(|e| e.to_string()),
        "json" => export::write_json(&mut w, &dfa).map_err(|e| e.to_string()),
        "hoa" => export::write_hoa(&mut w, &dfa).map_err(|e| e.to_string()),
        "dot" => export::write_dot(&mut w, &dfa).map_err(|e| e.to_string()),
        "mona" => export::write_mona(&mut w, &dfa).map_err(|e| e.to_string()),
        other => Err(format!("unknown format `{other}`")),
    };
    written?;
    w.flush().map_err(|e| e.to_string())?;
    drop(w);
    let export = start.elapsed().as_secs_f64();
    let bytes = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    // The edge count is not part of any export but stats; count it after timing.
    println!(
        "{core} {export} {bytes} {} {} {}",
        peak_kib(),
        dfa.num_states(),
        dfa.num_edges()
    );
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [flag, family, n, format, path] = args.as_slice()
        && flag == "--child"
    {
        let n: usize = n.parse().unwrap_or(0);
        if let Err(e) = child(family, n, format, Path::new(path)) {
            eprintln!("{e}");
            std::process::exit(2);
        }
        return;
    }
    let plan: Vec<(String, usize, &[&str])> = match args.as_slice() {
        [] => plan(),
        [family, sizes] => sizes
            .split(',')
            .filter_map(|n| n.parse().ok())
            .map(|n| (family.clone(), n, &FORMATS[..]))
            .collect(),
        _ => {
            eprintln!("usage: user_formats [FAMILY N[,N…]]");
            std::process::exit(2);
        }
    };
    let exe = std::env::current_exe().expect("the example's own path");
    let dir = std::env::temp_dir().join(format!("bolt-user-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    println!(
        "| member | states | edges | format | core s | export s | total s | MB | peak MB | target s | met |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut missed = 0;
    for (family, n, formats) in plan {
        for format in formats {
            let path = dir.join(format!("{family}_{n}.{format}"));
            let out = Command::new(&exe)
                .arg("--child")
                .arg(&family)
                .arg(n.to_string())
                .arg(format)
                .arg(&path)
                .output()
                .expect("the child runs");
            let _ = std::fs::remove_file(&path);
            let text = String::from_utf8_lossy(&out.stdout);
            let v: Vec<f64> = text
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            if !out.status.success() || v.len() != 6 {
                println!(
                    "| {family} {n} | | | {format} | failed: {} |",
                    String::from_utf8_lossy(&out.stderr).trim()
                );
                missed += 1;
                continue;
            }
            let (core, export, bytes, peak) = (v[0], v[1], v[2], v[3]);
            let target = core + bytes / 1e8 + 0.05;
            let met = export <= target;
            missed += usize::from(!met);
            println!(
                "| {family} {n} | {} | {} | {format} | {core:.4} | {export:.4} | {:.4} | {:.2} | {:.1} | {:.4} | {} |",
                v[4],
                v[5],
                core + export,
                bytes / 1e6,
                peak / 1024.0,
                core + target,
                if met { "yes" } else { "NO" }
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!(
        "\n`total s` is parse + translate + export; the target is 2 × core + bytes / (100 MB/s) + 50 ms. {missed} missed."
    );
}
