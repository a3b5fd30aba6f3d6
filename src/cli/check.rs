//! `bolt check`: check trace files against a spec document, a formula, or exported automata.
//!
//! Every named formula is translated to its minimal DFA over the spec's fluents (a formula text
//! uses its own atoms); a JSON automaton document written by `bolt translate --format json`
//! (one DFA, or a spec's set) is used as it is. All DFAs go into one [`Monitor`], and every
//! trace of every file is streamed through it. Steps count letters: "step k" is the prefix of length k.
//!
//! Text output, per trace: a header `FILE, trace N: K steps`, then one line per formula
//! `  name: VERDICT` (with `, permanent at step P` when the verdict became permanent), and for a
//! violated formula indented lines: the shortest violating prefix, the DFA state path up to it
//! (runs of one state as `q3 (steps 2–5)`), then for its last letter the fluents that decided the
//! transition (flipping one alone would change it) and all the fluents it tested. A final line
//! counts the checks. JSON output (`--format json`) is JSON Lines: one object per trace
//! (`"event": "trace"`), and with `--watch` also one per step (`"event": "step"`, with an object
//! of formula name → verdict).
//!
//! Exit codes: 0 when every formula is satisfied at the end of every trace, 1 when some is not,
//! 2 for usage and input errors (spec errors are rendered at their place in the document; trace
//! errors name the file, trace, line and column).

use std::fs::File;
use std::io::{self, BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, anyhow, bail};
use bolt::alphabet::Alphabet;
use bolt::automaton::Dfa;
use bolt::monitor::{Explanation, Monitor, MonitorConfig, Verdict};
use bolt::semantics::EmptyTrace;
use bolt::spec::fluent_order;
use bolt::trace::{TraceEvent, TraceFormat, TraceReader, UnknownFluents};
use bolt::translate::{TranslateConfig, Translator};

use super::input::{SourceOptions, StateLimit};
use super::output;

/// Output format of `bolt check`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutputFormat {
    /// Human-readable text.
    Text,
    /// JSON Lines, one object per trace (and per step with `--watch`).
    Json,
}

/// Arguments of `bolt check`.
#[derive(clap::Args)]
#[command(after_help = "\
Verdicts (RV-LTL): permanently satisfied (every continuation is accepted), permanently violated \
(none is), currently satisfied, currently violated. Steps count letters read: step k is the \
prefix of length k. Exit codes: 0 every formula satisfied on every trace, 1 some formula not \
satisfied, 2 usage or input error.")]
pub struct Args {
    /// A spec document (`*.bolt`), a file holding one formula, a formula text, or a JSON
    /// automaton document written by `bolt translate --format json`. An argument that names no
    /// file is a formula, unless it is a single atom or looks like a path (has a `/` or ends in a
    /// file extension): write `(a)` for the formula `a`.
    pub spec: String,
    /// Trace files (`.jsonl`/`.ndjson`, `.csv`, `.json` flloat-style); `-` reads stdin (once).
    pub traces: Vec<PathBuf>,
    /// How the empty trace is decided: exclude (standard LTLf) or include.
    #[arg(long, default_value = "exclude")]
    pub empty_trace: EmptyTrace,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    /// Read a trace stream from stdin and print the verdicts after every step, flushed.
    #[arg(long)]
    pub watch: bool,
    /// Skip fluents the spec does not know instead of rejecting the trace.
    #[arg(long)]
    pub ignore_unknown: bool,
    /// Trace format (jsonl, csv, json) when the file extension does not tell, and for stdin
    /// (default jsonl there).
    #[arg(long)]
    pub trace_format: Option<TraceFormat>,
    #[command(flatten)]
    pub source: SourceOptions,
    #[command(flatten)]
    pub limit: StateLimit,
}

/// The result of one formula on one trace.
#[derive(serde::Serialize)]
struct FormulaReport<'a> {
    formula: &'a str,
    verdict: Verdict,
    permanent_at: Option<u64>,
    violating_prefix: Option<u64>,
    explanation: Option<Explanation>,
}

/// The results of every formula on one trace.
#[derive(serde::Serialize)]
struct TraceReport<'a> {
    event: &'static str,
    file: &'a str,
    trace: usize,
    steps: u64,
    results: Vec<FormulaReport<'a>>,
}

/// The verdicts after one step of `--watch`.
#[derive(serde::Serialize)]
struct StepReport<'a> {
    event: &'static str,
    trace: usize,
    step: u64,
    verdicts: NamedVerdicts<'a>,
}

/// Formula name → verdict, as a JSON object in formula order.
struct NamedVerdicts<'a> {
    names: &'a [String],
    verdicts: &'a [Verdict],
}

impl serde::Serialize for NamedVerdicts<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.names.len()))?;
        for (name, verdict) in self.names.iter().zip(self.verdicts) {
            map.serialize_entry(name, verdict)?;
        }
        map.end()
    }
}

/// Run `bolt check`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    if args.watch && !args.traces.is_empty() {
        bail!("--watch reads stdin; give no trace files with it");
    }
    if !args.watch && args.traces.is_empty() {
        bail!("no trace files (give `-` to read stdin, or use --watch)");
    }
    if args.traces.iter().filter(|t| *t == Path::new("-")).count() > 1 {
        bail!("`-` (standard input) is given more than once; it can be read only once");
    }
    let Some((names, dfas)) = load(args)? else {
        return Ok(ExitCode::from(2));
    };
    let mut monitor = Monitor::new(&dfas, &MonitorConfig::default().explain(true))?;
    let fluents = monitor.alphabet().names().to_vec();
    let unknown = if args.ignore_unknown {
        UnknownFluents::Ignore
    } else {
        UnknownFluents::Error
    };
    let mut checker = Checker {
        args,
        names: &names,
        out: output::stdout_to_the_end(),
        satisfied: 0,
        failed: 0,
    };

    if args.watch {
        let format = args.trace_format.unwrap_or(TraceFormat::JsonLines);
        let reader = TraceReader::new(io::stdin().lock(), "<stdin>", format, &fluents, unknown);
        checker.stream(reader, "<stdin>", &mut monitor)?;
    } else {
        for path in &args.traces {
            let shown = path.display().to_string();
            if path == Path::new("-") {
                let format = args.trace_format.unwrap_or(TraceFormat::JsonLines);
                let reader =
                    TraceReader::new(io::stdin().lock(), "<stdin>", format, &fluents, unknown);
                checker.stream(reader, "<stdin>", &mut monitor)?;
                continue;
            }
            let format = args.trace_format.or_else(|| TraceFormat::from_path(path)).ok_or_else(|| {
                anyhow!("{shown}: cannot tell the trace format from the extension; give --trace-format jsonl|csv|json")
            })?;
            let file = File::open(path).with_context(|| shown.clone())?;
            let reader = TraceReader::new(BufReader::new(file), &shown, format, &fluents, unknown);
            checker.stream(reader, &shown, &mut monitor)?;
        }
    }
    checker.finish()
}

/// The formula names and their DFAs, all over one alphabet; `None` after a spec or formula
/// error has been rendered on stderr.
fn load(args: &Args) -> anyhow::Result<Option<(Vec<String>, Vec<Dfa>)>> {
    if let Some(automata) = super::input::load_automata(&args.spec)? {
        if automata.is_empty() {
            bail!("{}: the document has no automaton to check", args.spec);
        }
        return Ok(Some(automata.into_iter().map(|a| (a.name, a.dfa)).unzip()));
    }
    let config = TranslateConfig {
        empty_trace: args.empty_trace,
        max_states: args.limit.max_states,
        max_memory: args.limit.memory(),
        ..TranslateConfig::default()
    };
    let input = match args.source.load(&args.spec) {
        Some(input) => input,
        None => return Ok(None),
    };
    if input.formulas.is_empty() {
        bail!(
            "{}: the document has no `formula` statement to check",
            args.spec
        );
    }
    // One alphabet for all formulas: the spec layer's rule (bolt::spec).
    let ids: Vec<_> = input.formulas.iter().map(|nf| nf.formula).collect();
    let fluents = fluent_order(&input.arena, &ids, &input.fluents, &config.order)
        .with_context(|| args.spec.clone())?;
    let alphabet = Arc::new(Alphabet::new(fluents).with_context(|| args.spec.clone())?);
    let mut names = Vec::with_capacity(input.formulas.len());
    let mut dfas = Vec::with_capacity(input.formulas.len());
    let translator = Translator::new(config.clone()).alphabet(alphabet);
    for nf in &input.formulas {
        let dfa = translator
            .translate(&input.arena, nf.formula)
            .map(|t| t.dfa)
            .with_context(|| format!("{}: formula `{}`", args.spec, nf.name))?;
        names.push(nf.name.clone());
        dfas.push(dfa);
    }
    Ok(Some((names, dfas)))
}

struct Checker<'a, W> {
    args: &'a Args,
    names: &'a [String],
    out: W,
    satisfied: usize,
    failed: usize,
}

impl<W: Write> Checker<'_, W> {
    /// Check every trace of one input, reporting each when it ends.
    fn stream<R: BufRead>(
        &mut self,
        mut reader: TraceReader<R>,
        file: &str,
        monitor: &mut Monitor,
    ) -> anyhow::Result<()> {
        monitor.reset();
        loop {
            let event = reader.next_event()?;
            match event {
                Some(TraceEvent::Step(letter)) => {
                    monitor.step(letter);
                    if self.args.watch {
                        let trace = reader.trace_index();
                        self.step_line(trace, monitor)?;
                    }
                }
                Some(TraceEvent::EndOfTrace) => {
                    let trace = reader.trace_index();
                    self.trace_report(file, trace, monitor)?;
                    monitor.reset();
                }
                None => return Ok(()),
            }
        }
    }

    fn step_line(&mut self, trace: usize, monitor: &Monitor) -> anyhow::Result<()> {
        match self.args.format {
            OutputFormat::Json => {
                let report = StepReport {
                    event: "step",
                    trace,
                    step: monitor.steps(),
                    verdicts: NamedVerdicts {
                        names: self.names,
                        verdicts: monitor.verdicts(),
                    },
                };
                serde_json::to_writer(&mut self.out, &report)?;
                writeln!(self.out)?;
            }
            OutputFormat::Text => {
                write!(self.out, "trace {trace}, step {}:", monitor.steps())?;
                for (i, (name, v)) in self.names.iter().zip(monitor.verdicts()).enumerate() {
                    let sep = if i == 0 { " " } else { ", " };
                    write!(self.out, "{sep}{name}={v}")?;
                }
                writeln!(self.out)?;
            }
        }
        self.out.flush()?;
        Ok(())
    }

    fn trace_report(&mut self, file: &str, trace: usize, monitor: &Monitor) -> anyhow::Result<()> {
        let results: Vec<FormulaReport<'_>> = (0..monitor.len())
            .map(|i| FormulaReport {
                formula: &self.names[i],
                verdict: monitor.verdicts()[i],
                permanent_at: monitor.permanent_at()[i],
                violating_prefix: monitor.violating_prefix(i),
                explanation: monitor.explain(i),
            })
            .collect();
        for r in &results {
            if r.verdict.is_satisfied() {
                self.satisfied += 1;
            } else {
                self.failed += 1;
            }
        }
        let steps = monitor.steps();
        match self.args.format {
            OutputFormat::Json => {
                serde_json::to_writer(
                    &mut self.out,
                    &TraceReport {
                        event: "trace",
                        file,
                        trace,
                        steps,
                        results,
                    },
                )?;
                writeln!(self.out)?;
            }
            OutputFormat::Text => {
                writeln!(
                    self.out,
                    "{file}, trace {trace}: {steps} step{}",
                    plural(steps)
                )?;
                for r in &results {
                    write!(self.out, "  {}: {}", r.formula, r.verdict)?;
                    if let Some(p) = r.permanent_at {
                        write!(self.out, ", permanent at step {p}")?;
                    }
                    writeln!(self.out)?;
                    if let Some(e) = &r.explanation {
                        write_explanation(&mut self.out, e)?;
                    }
                }
            }
        }
        self.out.flush()?;
        Ok(())
    }

    fn finish(mut self) -> anyhow::Result<ExitCode> {
        if self.args.format == OutputFormat::Text {
            let total = self.satisfied + self.failed;
            writeln!(
                self.out,
                "{} of {total} check{} satisfied",
                self.satisfied,
                plural(total as u64)
            )?;
            self.out.flush()?;
        }
        Ok(if self.failed == 0 {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        })
    }
}

fn write_explanation(out: &mut impl Write, e: &Explanation) -> io::Result<()> {
    let k = e.violating_prefix;
    writeln!(out, "    shortest violating prefix: {k} step{}", plural(k))?;
    writeln!(out, "    path: {}", e.path_to_string())?;
    if k > 0 {
        writeln!(out, "    step {k} decided by: {}", e.decisive_to_string())?;
        writeln!(out, "    step {k} tested: {}", e.tested_to_string())?;
    }
    Ok(())
}

fn plural(n: u64) -> &'static str {
    if n == 1 { "" } else { "s" }
}
