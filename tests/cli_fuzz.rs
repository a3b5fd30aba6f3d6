//! A fuzz-style property suite for the command line: random argument vectors over every
//! command, run in a fresh directory of input files (valid, truncated, mutated), asserting what a
//! script relies on:
//! - no panic or abort (every run ends with an exit code, and no `panicked at` on stderr);
//! - exit codes 0, 1 or 2 only: 1 only from `check` and `eval` (a verdict, printed on stdout),
//!   2 with an error message, 0 without one;
//! - no file or directory created, changed or removed outside the `-o`/`--out` targets, no
//!   temporary file left, and after an error (2) nothing changed at all;
//! - `check` and `eval` on the same formula and trace give the same verdict (the monitor's DFA
//!   against the reference semantics).
//!
//! Each case starts one or two processes; the number of cases keeps the suite to tens of
//! seconds.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::select;

const SPEC: &str = "\
param n = 2;
fluent p[1..n], q;
formula reach reward 10: &&[i in 1..n] F p[i];
formula safe reward 1: G (q -> X[!] p[1]);
";

const FORMULA_FILE: &str = "G(a -> F b)\n";

const JSONL: &str = "[\"a\"]\n{\"b\": true}\n[]\n\n[\"a\", \"b\"]\n{\"trace_end\": true}\n";

const CSV: &str = "trace,a,b\nr1,1,0\nr1,0,1\nr2,true,FALSE\n";

const FLLOAT: &str = "[[\"a\"], [], [\"a\", \"b\"]]";

const BATCH: &str = "# formulas\nF a\nG(a -> X[!] b)\n\na U\nY a\n";

/// A policy written by `bolt train` (made once per test run).
fn policy() -> &'static [u8] {
    static POLICY: OnceLock<Vec<u8>> = OnceLock::new();
    POLICY.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_bolt"))
            .current_dir(dir.path())
            .args(["train", "gridworld", "--episodes", "5", "--out", "p"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(dir.path().join("p/policy.json")).unwrap()
    })
}

/// The input files of every case, by name.
fn fixtures() -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("spec.bolt", SPEC.into()),
        ("f.ltl", FORMULA_FILE.into()),
        ("t.jsonl", JSONL.into()),
        ("t.csv", CSV.into()),
        ("t.json", FLLOAT.into()),
        ("batch.txt", BATCH.into()),
        ("policy.json", policy().to_vec()),
    ]
}

/// How one fixture is spoiled for a case.
#[derive(Clone, Debug)]
enum Spoil {
    None,
    /// Keep this fraction (per mille) of the bytes.
    Truncate(usize, u16),
    /// Replace the byte at each (position per mille, value).
    Flip(usize, Vec<(u16, u8)>),
}

fn spoil() -> impl Strategy<Value = Spoil> {
    prop_oneof![
        2 => Just(Spoil::None),
        1 => (0..7usize, 0..1000u16).prop_map(|(f, k)| Spoil::Truncate(f, k)),
        1 => (0..7usize, prop::collection::vec((0..1000u16, any::<u8>()), 1..4))
            .prop_map(|(f, flips)| Spoil::Flip(f, flips)),
    ]
}

fn apply(spoil: &Spoil, files: &mut [(&'static str, Vec<u8>)]) {
    match spoil {
        Spoil::None => {}
        Spoil::Truncate(f, k) => {
            let bytes = &mut files[*f].1;
            let keep = bytes.len() * usize::from(*k) / 1000;
            bytes.truncate(keep);
        }
        Spoil::Flip(f, flips) => {
            let bytes = &mut files[*f].1;
            for &(at, value) in flips {
                if !bytes.is_empty() {
                    let i = (bytes.len() - 1) * usize::from(at) / 1000;
                    bytes[i] = value;
                }
            }
        }
    }
}

fn owned(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| (*s).to_owned()).collect()
}

/// Formula arguments that read: texts and files.
const FORMULAS: &[&str] = &[
    "F a",
    "G(a -> F b)",
    "a U b",
    "X[!] a",
    "WX a",
    "!a & b",
    "G F a",
    "Y a",
    "H(a -> Y b)",
    "<a*>tt",
    "[true*](a -> <true*>b)",
    "(last)",
    "(a)",
    "\"q x\" R b",
    "f.ltl",
    "spec.bolt",
];

/// Formula arguments that do not: bad text, missing files, a directory, a trace.
const BAD_FORMULAS: &[&str] = &[
    "G (",
    "",
    "a &&",
    "spec_v2",
    "nosuch.bolt",
    "adir",
    "t.jsonl",
    "-",
    "G trace",
    "Y F a",
];

fn formula(clean: bool) -> BoxedStrategy<String> {
    if clean {
        select(owned(FORMULAS)).boxed()
    } else {
        select(owned(&[FORMULAS, BAD_FORMULAS].concat())).boxed()
    }
}

fn traces(clean: bool) -> BoxedStrategy<String> {
    let good = ["t.jsonl", "t.csv", "t.json"];
    if clean {
        select(owned(&good)).boxed()
    } else {
        let bad = ["-", "nosuch.jsonl", "adir", "spec.bolt", "batch.txt"];
        select(owned(&[&good[..], &bad[..]].concat())).boxed()
    }
}

/// Options with values (name, values; a value marked `!` is one the command refuses) and
/// flags, per command; a case draws a few.
fn options(command: &str, clean: bool) -> Vec<Vec<String>> {
    let pairs: &[(&str, &[&str])] = match command {
        "parse" => &[
            ("--dialect", &["default", "ltlf2dfa", "lydia", "!nope"]),
            ("-D", &["!n=x", "!m=1"]),
        ],
        "eval" => &[
            ("--empty-trace", &["exclude", "include", "!maybe"]),
            ("--trace-format", &["!jsonl", "!csv", "!json", "!xml"]),
            ("--dialect", &["flloat", "lydia"]),
            ("-D", &["!n=1"]),
        ],
        "translate" => &[
            ("--strategy", &["direct", "compositional", "!fast"]),
            ("--empty-trace", &["include"]),
            ("--minimize", &["hopcroft", "moore"]),
            ("--order", &["first", "clustered"]),
            ("--order-list", &["a,b", "b, a", "!,a", "!a,a", "p_1,p_2,q"]),
            ("--format", &["dot", "json", "hoa", "mona", "stats", "!svg"]),
            (
                "-o",
                &["out.dot", "!adir", "!missing/x.dot", "t.jsonl", "link"],
            ),
            ("--output", &["out.hoa"]),
            ("--batch", &["batch.txt", "!nosuch.txt", "-"]),
            ("--max-states", &["1", "3", "100", "!0"]),
            ("-D", &["n=1", "n=3", "!bogus=1"]),
        ],
        "check" => &[
            ("--format", &["text", "json"]),
            ("--trace-format", &["!jsonl", "!csv", "!json"]),
            ("--empty-trace", &["include"]),
            ("--max-states", &["2", "100"]),
            ("-D", &["!n=1", "!n=3"]),
        ],
        "train" => &[
            ("--spec", &["spec.bolt", "!nosuch.bolt", "!f.ltl"]),
            ("--algo", &["q", "sarsa", "nsarsa", "nq", "crm", "!dqn"]),
            ("--seconds", &["0.2", "!-1"]),
            ("--seed", &["0", "7"]),
            ("--eval-every", &["0", "1", "2"]),
            ("--out", &["run", "adir", "!t.jsonl"]),
            ("--gamma", &["0.9", "!2"]),
            ("--epsilon", &["0.1", "!-0.5"]),
            ("--alpha", &["0.5", "!0"]),
            ("--nstep", &["1", "!0", "5"]),
            ("--max-steps", &["1", "20"]),
            ("--reward-mode", &["on-entry", "at-end", "while-accepting"]),
            (
                "-D",
                &["size=3", "!size=1", "rows=2", "!row=2", "!bogus=1", "n=3"],
            ),
            ("--max-states", &["2", "100"]),
        ],
        "run" => &[("--seed", &["0", "3"]), ("--max-states", &["2", "100"])],
        "scale" => &[
            ("--param", &["n", "!rows"]),
            ("--strategy", &["direct", "compositional"]),
            ("--timeout", &["5", "0", "!-1"]),
            ("--repeat", &["1", "!0", "2"]),
            ("--out", &["st", "adir", "!t.csv"]),
            ("--dialect", &["ltlf2dfa", "lydia"]),
            ("--seed", &["0", "1"]),
            ("--max-states", &["5", "1000"]),
        ],
        _ => &[],
    };
    let flags: &[&str] = match command {
        "eval" => &["!--ignore-unknown"],
        "check" => &["!--ignore-unknown", "--watch"],
        "train" => &["--stop-on-goal", "--no-shaping", "--list"],
        "scale" => &["--emit", "--no-guards", "--in-process", "--list"],
        _ => &[],
    };
    let mut all: Vec<Vec<String>> = Vec::new();
    for (name, values) in pairs {
        for v in *values {
            match v.strip_prefix('!') {
                Some(bad) if !clean => all.push(owned(&[name, bad])),
                Some(_) => {}
                None => all.push(owned(&[name, v])),
            }
        }
    }
    for f in flags {
        match f.strip_prefix('!') {
            Some(bad) if !clean => all.push(owned(&[bad])),
            Some(_) => {}
            None => all.push(owned(&[f])),
        }
    }
    all
}

/// The positional arguments of a command.
fn positionals(command: &'static str, clean: bool) -> BoxedStrategy<Vec<String>> {
    let pick = |good: &[&str], bad: &[&str]| {
        if clean {
            select(owned(good))
        } else {
            select(owned(&[good, bad].concat()))
        }
    };
    match command {
        "parse" | "translate" => formula(clean).prop_map(|f| vec![f]).boxed(),
        "eval" => (formula(clean), traces(clean))
            .prop_map(|(f, t)| vec![f, t])
            .boxed(),
        "check" => (formula(clean), prop::collection::vec(traces(clean), 1..3))
            .prop_map(|(f, t)| std::iter::once(f).chain(t).collect())
            .boxed(),
        "train" => pick(
            &[
                "gridworld",
                "breakout",
                "cocktail",
                "minecraft",
                "sapientino",
            ],
            &["nowhere"],
        )
        .prop_map(|e| vec![e])
        .boxed(),
        "run" => pick(&["policy.json"], &["nosuch.json", "t.json"])
            .prop_map(|p| vec![p])
            .boxed(),
        "scale" => prop::collection::vec(
            pick(&["xn", "conj_f", "nth_last"], &["spec.bolt", "nope"]),
            1..3,
        )
        .boxed(),
        _ => Just(Vec::new()).boxed(),
    }
}

/// Options every run of a command gets: bounds that keep it short (a random option may repeat
/// them), and for a clean check or eval `--ignore-unknown`, as the fixtures' traces mention
/// fluents that most formulas do not.
fn bounds(command: &str, clean: bool) -> Vec<String> {
    match command {
        "train" => owned(&["--episodes", "3"]),
        "scale" => owned(&["--n", "1..3"]),
        "check" | "eval" if clean => owned(&["--ignore-unknown"]),
        _ => Vec::new(),
    }
}

/// A junk token, inserted at random.
fn junk() -> impl Strategy<Value = String> {
    select(owned(&[
        "--bogus", "-D", "x=1", "--", "-", "--format", "", "-o", "--n", "1..2", "ü",
    ]))
}

#[derive(Clone, Debug)]
struct Case {
    command: &'static str,
    argv: Vec<String>,
    spoil: Spoil,
}

/// A case: clean (arguments and files the command accepts, mostly) three times in five, else
/// with refused values, junk tokens and spoiled files.
fn case() -> impl Strategy<Value = Case> {
    let commands = [
        "parse",
        "eval",
        "translate",
        "check",
        "train",
        "run",
        "scale",
        "",
    ];
    (select(commands.to_vec()), prop::bool::weighted(0.6))
        .prop_flat_map(|(command, clean)| {
            let opts = options(command, clean);
            let picked = if opts.is_empty() {
                Just(Vec::new()).boxed()
            } else if clean {
                let most = opts.len().min(3);
                prop::sample::subsequence(opts, 0..=most).boxed()
            } else {
                prop::collection::vec(select(opts), 0..4).boxed()
            };
            let junk = if clean {
                Just(Vec::new()).boxed()
            } else {
                prop::collection::vec((any::<prop::sample::Index>(), junk()), 0..2).boxed()
            };
            let spoil = if clean {
                Just(Spoil::None).boxed()
            } else {
                spoil().boxed()
            };
            (
                Just((command, clean)),
                positionals(command, clean),
                picked,
                junk,
                spoil,
            )
        })
        .prop_map(|((command, clean), pos, opts, junk, spoil)| {
            let mut argv: Vec<String> = Vec::new();
            if !command.is_empty() {
                argv.push(command.to_owned());
            }
            argv.extend(pos);
            argv.extend(opts.into_iter().flatten());
            argv.extend(bounds(command, clean));
            for (at, token) in junk {
                let i = at.index(argv.len() + 1);
                argv.insert(i, token);
            }
            Case {
                command,
                argv,
                spoil,
            }
        })
}

/// Every entry under `dir`: relative path → what it is (file bytes, link target, or a dir).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, String> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, String>) {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let path = entry.path();
            let rel = path.strip_prefix(root).unwrap().to_owned();
            let kind = entry.file_type().unwrap();
            if kind.is_symlink() {
                let target = std::fs::read_link(&path).unwrap();
                out.insert(rel, format!("link {}", target.display()));
            } else if kind.is_dir() {
                out.insert(rel, "dir".to_owned());
                walk(root, &path, out);
            } else {
                let bytes = std::fs::read(&path).unwrap();
                out.insert(rel, format!("file {:x?}", md5ish(&bytes)));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// A cheap content fingerprint (FNV-1a), enough to see a change.
fn md5ish(bytes: &[u8]) -> (u64, usize) {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    (h, bytes.len())
}

/// The paths a run may write: `-o`/`--output` values (and the file a link names), and `--out`
/// directories (the command's default when none is given).
fn targets(case: &Case) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut has_out = false;
    for pair in case.argv.windows(2) {
        match pair[0].as_str() {
            "-o" | "--output" => out.push(PathBuf::from(&pair[1])),
            "--out" => {
                has_out = true;
                out.push(PathBuf::from(&pair[1]));
            }
            _ => {}
        }
    }
    if !has_out {
        match case.command {
            "train" => out.push(PathBuf::from("bolt-run")),
            "scale" => out.push(PathBuf::from("bolt-scale")),
            _ => {}
        }
    }
    if out.iter().any(|p| p == Path::new("link")) {
        out.push(PathBuf::from("linked.dot"));
    }
    out
}

fn run(dir: &Path, argv: &[String]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .current_dir(dir)
        .args(argv)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Drain the pipes on threads so that a large output cannot block the child.
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stdout, &mut v).map(|_| v)
    });
    let err = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stderr, &mut v).map(|_| v)
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("bolt {argv:?} ran for two minutes");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Output {
        status,
        stdout: out.join().unwrap().unwrap(),
        stderr: err.join().unwrap().unwrap(),
    }
}

/// The `eval` twin of a `check` case with one trace file, if it has one: same formula, trace
/// and reading options.
fn eval_twin(argv: &[String]) -> Option<Vec<String>> {
    let mut twin = vec!["eval".to_owned()];
    let mut positional = Vec::new();
    let mut i = 1;
    while i < argv.len() {
        let a = argv[i].as_str();
        match a {
            "--empty-trace" | "--trace-format" | "--dialect" | "-D" => {
                twin.extend(argv.get(i..i + 2)?.iter().cloned());
                i += 2;
            }
            "--ignore-unknown" => {
                twin.push(a.to_owned());
                i += 1;
            }
            "--format" | "--max-states" => i += 2,
            _ if a.starts_with('-') && a != "-" => return None,
            _ => {
                positional.push(argv[i].clone());
                i += 1;
            }
        }
    }
    (positional.len() == 2 && positional[1] != "-").then(|| {
        twin.extend(positional);
        twin
    })
}

fn check_case(case: &Case) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut files = fixtures();
    apply(&case.spoil, &mut files);
    for (name, bytes) in &files {
        std::fs::write(d.join(name), bytes).unwrap();
    }
    std::fs::create_dir(d.join("adir")).unwrap();
    std::os::unix::fs::symlink("linked.dot", d.join("link")).unwrap();
    let before = snapshot(d);
    let o = run(d, &case.argv);
    let after = snapshot(d);
    let err = String::from_utf8_lossy(&o.stderr);
    let shown = format!("bolt {:?}\nstderr: {err}", case.argv);
    let code = o.status.code();
    prop_assert!(code.is_some(), "killed by a signal: {shown}");
    prop_assert!(!err.contains("panicked at"), "panic: {shown}");
    let code = code.unwrap_or_default();
    prop_assert!(matches!(code, 0..=2), "exit code {code}: {shown}");
    let verdicts = matches!(case.command, "check" | "eval");
    match code {
        1 => prop_assert!(verdicts, "1 from {}: {shown}", case.command),
        2 => prop_assert!(err.contains("error"), "2 without a message: {shown}"),
        _ => prop_assert!(!err.contains("error"), "0 with an error: {shown}"),
    }
    if verdicts && code != 2 {
        prop_assert!(!o.stdout.is_empty(), "a verdict without output: {shown}");
    }
    // Files: only the targets change, nothing is left half-written.
    let allowed = targets(case);
    let may_change = |p: &Path| allowed.iter().any(|t| p.starts_with(t));
    let paths: std::collections::BTreeSet<&PathBuf> = before.keys().chain(after.keys()).collect();
    for p in paths {
        let changed = before.get(p) != after.get(p);
        prop_assert!(
            !p.to_string_lossy().ends_with(".bolt-tmp"),
            "temporary file {} left: {shown}",
            p.display()
        );
        if changed {
            prop_assert!(
                code != 2,
                "{} changed by a failed run: {shown}",
                p.display()
            );
            prop_assert!(
                may_change(p),
                "{} changed, not a target: {shown}",
                p.display()
            );
        }
    }
    let link = std::fs::symlink_metadata(d.join("link"));
    prop_assert!(
        link.is_ok_and(|m| m.file_type().is_symlink()),
        "the link given to -o is no longer a link: {shown}"
    );
    // The monitor and the reference semantics agree on the verdict.
    if case.command == "check"
        && code != 2
        && let Some(twin) = eval_twin(&case.argv)
    {
        let e = run(d, &twin);
        prop_assert_eq!(
            e.status.code(),
            Some(code),
            "check and eval disagree: {}\neval {:?}: {}",
            shown,
            twin,
            String::from_utf8_lossy(&e.stderr)
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 300,
        max_shrink_iters: 64,
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_command_keeps_its_promises(case in case()) {
        check_case(&case)?;
    }
}
