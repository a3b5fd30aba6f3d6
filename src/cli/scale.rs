//! `bolt scale SUBJECT… --n SIZES`: scaling studies, written to `DIR/scale.csv` and
//! `DIR/scale.png`; `--emit` prints the members as formulas instead.
//!
//! A subject is a family name (`bolt scale --list`) or a spec document, whose parameter
//! `--param NAME` member n sets to n. By default each member runs in a child process (this
//! binary with the hidden `--single` flag, printing its rows as JSON lines): the parent kills it
//! at the timeout, and `peak_rss_kib` is that member's own peak. `--in-process` measures on
//! worker threads instead (peak memory is then the process's running maximum, and a timed-out
//! worker keeps a core busy until the study ends). `--jobs N` measures N members at once (all
//! cores by default), with the rows of a sequential run; each row's `jobs` cell says how many
//! ran alongside it. The child reports each finished run on its standard error, so that the
//! timeout bounds one run. The CSV columns are documented in `docs/scaling.md` and
//! `bolt::scale::CSV_COLUMNS`. The first Ctrl-C lets the members in progress finish, measures no
//! further one and writes the members done (exit code 130); a second one kills the children and
//! stops.

use std::io::{BufRead, IsTerminal};
use std::path::PathBuf;
use std::process::{Command, ExitCode, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use bolt::scale::{
    Cancel, Family, SpecSubject, Status, StudyConfig, StudyRow, Subject, emit, measure,
    measure_with, parse_sizes, run_study_with, write_csv, write_png,
};
use bolt::spec::Document;
use bolt::syntax::Dialect;
use bolt::translate::{Strategy, TranslateConfig};
use indicatif::{ProgressBar, ProgressStyle};

use super::diagnostic::render;
use super::interrupt::{INTERRUPTED, Interrupt};
use super::output::Target;

/// Arguments of `bolt scale`.
#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  bolt scale conj_f gf_resp --n 1..12 --out study\n  bolt scale \
specs/breakout.bolt --param cols --n 2..12\n  bolt scale --emit nth_last --n 1..8 --dialect ltlf2dfa\n\n\
Exit status: 0 when at least one member was measured; 1 when every member failed or timed out \
(the CSV and the plot are written all the same, with the reasons); 2 on bad arguments or \
files that cannot be written."
)]
pub struct Args {
    /// Family names or spec documents.
    #[arg(required_unless_present = "list")]
    pub subjects: Vec<String>,
    /// List the families (with their closed-form sizes) and exit.
    #[arg(long)]
    pub list: bool,
    /// The members: `a..b`, `a..b:step`, or a comma-separated list of those and numbers.
    #[arg(long, default_value = "1..10")]
    pub n: String,
    /// For a spec document: the integer parameter that member n sets to n.
    #[arg(long)]
    pub param: Option<String>,
    /// Translation strategy: direct or compositional.
    #[arg(long, default_value = "compositional")]
    pub strategy: Strategy,
    /// Seconds one run of a member may take (0: no limit); a run that takes longer ends the
    /// subject: its member is recorded as `timeout` and no larger member is tried.
    #[arg(long, default_value_t = 60.0)]
    pub timeout: f64,
    /// Members measured at the same time (default: one per core). The rows are those of a
    /// sequential run; the `jobs` column says how many members shared the machine.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Runs per member; times are medians.
    #[arg(long, default_value_t = 3,
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub repeat: usize,
    /// Output directory.
    #[arg(long, default_value = "bolt-scale")]
    pub out: PathBuf,
    /// Print each member as one formula per line instead of measuring.
    #[arg(long)]
    pub emit: bool,
    /// The dialect of `--emit`: default, ltlf2dfa (plain X is strong next) or lydia.
    #[arg(long, default_value = "default")]
    pub dialect: Dialect,
    /// Seed of the random families.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Stop a member with an error past this many states (before minimization).
    #[arg(long, default_value_t = 4_000_000)]
    pub max_states: usize,
    /// Accepted for scripts and has no effect: a study builds no per-edge guard (`edges` and
    /// `diagram_nodes` are counted on the shared transition diagram).
    #[arg(long, hide = true)]
    pub no_guards: bool,
    /// Measure in this process (worker threads) instead of one child process per member.
    #[arg(long)]
    pub in_process: bool,
    /// Internal: measure one member (`--n` a single size) without a timeout, print JSON rows.
    #[arg(long, hide = true)]
    pub single: bool,
}

fn subjects(args: &Args) -> anyhow::Result<Vec<Subject>> {
    args.subjects
        .iter()
        .map(|s| {
            if let Some(f) = Family::from_name(s) {
                return Ok(Subject::Family(f));
            }
            let path = PathBuf::from(s);
            if !path.is_file() {
                bail!("`{s}` is neither a family (see `bolt scale --list`) nor a file");
            }
            let text =
                std::fs::read_to_string(&path).with_context(|| format!("cannot read {s}"))?;
            let Some(param) = args.param.clone() else {
                bail!("{s}: a spec document needs --param NAME (the parameter to scale)");
            };
            // Refused before any member runs: a document that does not parse, or does not
            // declare the parameter, would fail every member alike.
            let document = Document::parse(&text).map_err(|e| {
                let shown = render(s, &text, e.span, &e.message, &e.expected);
                let shown = shown.trim_end();
                anyhow::anyhow!("{}", shown.strip_prefix("error: ").unwrap_or(shown))
            })?;
            let params = document.params();
            if !params.contains(&param.as_str()) {
                let declared = if params.is_empty() {
                    "it declares none".to_owned()
                } else {
                    format!("it declares {}", params.join(", "))
                };
                bail!("{s}: --param {param}: the document has no parameter `{param}` ({declared})");
            }
            let name = path
                .file_name()
                .map_or_else(|| s.clone(), |n| n.to_string_lossy().into_owned());
            Ok(Subject::Spec(SpecSubject { name, text, param }))
        })
        .collect()
}

fn config(args: &Args) -> anyhow::Result<StudyConfig> {
    if !(args.timeout.is_finite() && args.timeout >= 0.0) {
        bail!("--timeout must be a non-negative number of seconds");
    }
    Ok(StudyConfig {
        translate: TranslateConfig {
            strategy: args.strategy,
            max_states: args.max_states,
            ..TranslateConfig::default()
        },
        repeat: args.repeat,
        timeout: (args.timeout > 0.0).then(|| Duration::from_secs_f64(args.timeout)),
        seed: args.seed,
        jobs: match args.jobs {
            Some(0) => bail!("--jobs must be at least 1"),
            Some(j) => j,
            None => std::thread::available_parallelism().map_or(1, usize::from),
        },
    })
}

/// Run `bolt scale`.
pub fn run(args: &Args, interrupt: &Interrupt) -> anyhow::Result<ExitCode> {
    if args.list {
        for f in Family::ALL {
            let sizes: Vec<String> = (1..=5)
                .map(|n| {
                    f.expected_states(n)
                        .map_or("?".to_owned(), |s| s.to_string())
                })
                .collect();
            outln!("{:<16} states for n = 1..5: {}", f.name(), sizes.join(", "));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let sizes = parse_sizes(&args.n)?;
    let subjects = subjects(args)?;
    let config = config(args)?;
    if args.emit {
        for s in &subjects {
            for &n in &sizes {
                let (arena, formulas) = s.member(n, config.seed).map_err(anyhow::Error::msg)?;
                for (_, f) in formulas {
                    outln!("{}", emit(&arena, f, args.dialect));
                }
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    if args.single {
        let (Some(subject), [n]) = (subjects.first(), sizes.as_slice()) else {
            bail!("--single measures one subject at one size");
        };
        let config = StudyConfig {
            timeout: None,
            ..config
        };
        let repeat = config.repeat;
        let rows = measure_with(subject, *n, &config, |k| {
            // The parent restarts its timeout clock on this line.
            eprintln!("{RUN_DONE} {k} of {repeat}");
        });
        for row in rows {
            outln!("{}", serde_json::to_string(&row)?);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new((subjects.len() * sizes.len()) as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} members {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    if args.out.exists() && !args.out.is_dir() {
        bail!("--out {}: not a directory", args.out.display());
    }
    let exe = std::env::current_exe().context("cannot find the bolt executable")?;
    let child = ChildRun {
        exe: &exe,
        args,
        config: &config,
        interrupt,
    };
    interrupt.finish_work_on_first();
    let mut done = 0u64;
    // A closed stdout does not stop the study: the files are its result.
    let mut print_error = None;
    let rows = run_study_with(
        &subjects,
        &sizes,
        config.jobs,
        |s, n, cancel| {
            if interrupt.requested() {
                return Vec::new();
            }
            bar.set_message(format!("{} n={n}", s.name()));
            if args.in_process {
                measure(s, n, &config)
            } else {
                // Subjects are in the order of the arguments they were read from.
                let arg = subjects
                    .iter()
                    .position(|x| x == s)
                    .and_then(|i| args.subjects.get(i))
                    .map_or("", String::as_str);
                child.measure(arg, s, n, cancel)
            }
        },
        |rows| {
            done += 1;
            bar.set_position(done);
            for r in rows {
                if print_error.is_none() {
                    print_error = print_row(r).err();
                }
            }
        },
    );
    bar.finish_and_clear();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let csv = args.out.join("scale.csv");
    let png = args.out.join("scale.png");
    Target::new(&csv)?.write(interrupt, |w| Ok(write_csv(&rows, w)?))?;
    Target::new(&png)?.write(interrupt, |w| Ok(write_png(&rows, w, 1800, 660)?))?;
    if let Some(e) = print_error {
        return Err(e.into());
    }
    outln!("wrote {} and {}", csv.display(), png.display());
    if interrupt.requested() {
        eprintln!("interrupted: the files hold the members measured before Ctrl-C");
        return Ok(ExitCode::from(INTERRUPTED));
    }
    if rows.iter().all(|r| r.status != Status::Ok) {
        eprintln!("bolt scale: no member was measured (every member failed or timed out)");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn print_row(r: &StudyRow) -> std::io::Result<()> {
    let name = if r.formula.is_empty() {
        r.subject.clone()
    } else {
        format!("{}/{}", r.subject, r.formula)
    };
    match &r.measurement {
        Some(m) => {
            let check = match r.expected_states {
                Some(e) if e != m.states as u64 => format!("  (expected {e}!)"),
                _ => String::new(),
            };
            outln!(
                "{name:<20} n={:<4} states {:<9} raw {:<9} peak nodes {:<9} {:.4} s{check}",
                r.n,
                m.states,
                m.raw_states,
                m.peak_bdd_nodes,
                m.total_seconds
            );
        }
        None => outln!("{name:<20} n={:<4} {}", r.n, r.status),
    }
    Ok(())
}

/// One row saying why member `n` has no measurement.
fn failed(subject: &Subject, n: usize, config: &StudyConfig, status: Status) -> Vec<StudyRow> {
    vec![StudyRow {
        subject: subject.name().to_owned(),
        formula: String::new(),
        n,
        status,
        measurement: None,
        expected_states: subject.expected_states(n),
        peak_rss_kib: None,
        repeats: 0,
        strategy: config.translate.strategy,
        jobs: 1,
    }]
}

/// How often the parent looks at a running child.
const POLL: Duration = Duration::from_millis(5);

/// The start of the line a child writes on its standard error after each run.
const RUN_DONE: &str = "bolt-scale: finished run";

/// What every child process of one study shares: the executable, the study's arguments and
/// settings, and the interrupt handler that kills children on Ctrl-C.
struct ChildRun<'a> {
    exe: &'a std::path::Path,
    args: &'a Args,
    config: &'a StudyConfig,
    interrupt: &'a Interrupt,
}

impl ChildRun<'_> {
    /// Measure member `n` in a child process, killed when one of its runs takes longer than the
    /// timeout (the clock restarts at each line [`RUN_DONE`] from the child), or when `cancel`
    /// says the result is no longer wanted. `arg` is the command-line argument the subject was
    /// read from.
    fn measure(&self, arg: &str, subject: &Subject, n: usize, cancel: &Cancel) -> Vec<StudyRow> {
        let ChildRun {
            exe,
            args,
            config,
            interrupt,
        } = *self;
        let fail = |m: String| failed(subject, n, config, Status::Error(m));
        let mut cmd = Command::new(exe);
        cmd.arg("scale")
            .arg("--single")
            .arg("--n")
            .arg(n.to_string());
        cmd.arg("--repeat").arg(config.repeat.to_string());
        cmd.arg("--seed").arg(config.seed.to_string());
        cmd.arg("--max-states")
            .arg(config.translate.max_states.to_string());
        cmd.arg("--strategy").arg(match args.strategy {
            Strategy::Direct => "direct",
            Strategy::Compositional => "compositional",
        });
        match subject {
            Subject::Family(f) => {
                cmd.arg(f.name());
            }
            Subject::Spec(s) => {
                cmd.arg(arg).arg("--param").arg(&s.param);
            }
        }
        let mut child = match interrupt.spawn(
            cmd.stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped()),
        ) {
            Ok(c) => c,
            Err(e) => return fail(format!("cannot start a child process: {e}")),
        };
        // Drain both pipes while waiting so that a large output cannot block the child.
        let stdout = child.stdout.take();
        let reader = std::thread::spawn(move || {
            let mut lines = Vec::new();
            if let Some(out) = stdout {
                lines.extend(std::io::BufReader::new(out).lines().map_while(Result::ok));
            }
            lines
        });
        let stderr = child.stderr.take();
        let (run_done, runs) = mpsc::channel();
        let err_reader = std::thread::spawn(move || {
            let mut err = String::new();
            if let Some(e) = stderr {
                // A read error leaves what was read so far, which is all the message there is.
                for line in std::io::BufReader::new(e).lines().map_while(Result::ok) {
                    if line.starts_with(RUN_DONE) {
                        // The parent may have stopped listening (timeout): nothing to tell then.
                        let _ = run_done.send(());
                    } else {
                        err.push_str(&line);
                        err.push('\n');
                    }
                }
            }
            err
        });
        let mut run_start = Instant::now();
        let status = loop {
            match child.try_wait() {
                Ok(Some(status)) => break status,
                Ok(None) => {}
                Err(e) => return fail(format!("cannot wait for the child process: {e}")),
            }
            while runs.try_recv().is_ok() {
                run_start = Instant::now();
            }
            let late = config.timeout.is_some_and(|t| run_start.elapsed() >= t);
            if late || cancel.is_set() {
                // Killing an already exited child fails harmlessly; it is reaped either way.
                let _ = child.kill();
                return failed(subject, n, config, Status::Timeout);
            }
            std::thread::sleep(POLL);
        };
        let lines = reader.join().unwrap_or_default();
        let err = err_reader.join().unwrap_or_default();
        if !status.success() {
            let last = err.lines().last().unwrap_or("no message").trim().to_owned();
            return fail(format!("child process failed ({status}): {last}"));
        }
        let rows: Result<Vec<StudyRow>, _> =
            lines.iter().map(|l| serde_json::from_str(l)).collect();
        match rows {
            Ok(rows) if !rows.is_empty() => rows,
            Ok(_) => fail("the child process printed no rows".to_owned()),
            Err(e) => fail(format!("unreadable child output: {e}")),
        }
    }
}
