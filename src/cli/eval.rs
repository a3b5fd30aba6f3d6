//! `bolt eval`: the reference semantics on a trace file — the oracle, from the command line.
//!
//! Prints `true` or `false` per formula (for a spec document `name: true`), evaluating
//! `docs/semantics.md` directly (no automaton). Exit code 0 when every formula holds on every trace,
//! 1 when one does not, 2 on a usage or input error.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use bolt::semantics::{EmptyTrace, holds};
use bolt::syntax::Atom;
use bolt::trace::{TraceFormat, UnknownFluents, read_all};

use super::input::SourceOptions;

/// Arguments of `bolt eval`.
#[derive(clap::Args)]
pub struct Args {
    /// A formula, a file holding one formula, or a spec document (`*.bolt`). An argument that
    /// names no file is a formula, unless it is a single lowercase word or looks like a path (has
    /// a `/` or ends in a file extension): write `(a)` for the formula `a`.
    pub input: String,
    /// The trace file: JSON Lines (`.jsonl`), CSV (`.csv`) or flloat JSON (`.json`); `-` reads
    /// standard input (JSON Lines unless --trace-format says otherwise).
    pub trace: PathBuf,
    /// How the empty trace is decided.
    #[arg(long, default_value = "exclude")]
    pub empty_trace: EmptyTrace,
    /// Ignore fluents of the trace that the formula does not know.
    #[arg(long)]
    pub ignore_unknown: bool,
    /// Trace format, when the extension does not say.
    #[arg(long)]
    pub trace_format: Option<TraceFormat>,
    #[command(flatten)]
    pub source: SourceOptions,
}

/// Run `bolt eval`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let input = match args.source.load(&args.input) {
        Some(input) => input,
        None => return Ok(ExitCode::from(2)),
    };
    let stdin = args.trace == Path::new("-");
    let format = match args.trace_format {
        Some(f) => f,
        None if stdin => TraceFormat::JsonLines,
        None => TraceFormat::from_path(&args.trace).with_context(|| {
            format!(
                "{}: cannot tell the trace format from the extension; give --trace-format \
                 jsonl|csv|json",
                args.trace.display()
            )
        })?,
    };
    let (name, reader): (String, Box<dyn BufRead>) = if stdin {
        ("<stdin>".to_owned(), Box::new(std::io::stdin().lock()))
    } else {
        let file = std::fs::File::open(&args.trace)
            .with_context(|| format!("opening {}", args.trace.display()))?;
        (
            args.trace.display().to_string(),
            Box::new(BufReader::new(file)),
        )
    };
    let unknown = if args.ignore_unknown {
        UnknownFluents::Ignore
    } else {
        UnknownFluents::Error
    };
    let traces = match read_all(reader, &name, format, &input.fluents, unknown) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    let atoms: Vec<Option<Atom>> = input
        .fluents
        .iter()
        .map(|n| input.arena.find_atom(n))
        .collect();
    let mut all = true;
    // The exit code is the verdict: a reader that left does not stop the evaluation.
    let mut out = super::output::stdout_to_the_end();
    for (t, trace) in traces.iter().enumerate() {
        let letters: Vec<Vec<Atom>> = trace
            .iter()
            .map(|step| {
                step.iter()
                    .zip(&atoms)
                    .filter(|(v, _)| **v)
                    .filter_map(|(_, a)| *a)
                    .collect()
            })
            .collect();
        for nf in &input.formulas {
            let value = holds(&input.arena, nf.formula, &letters, args.empty_trace);
            all &= value;
            let prefix = if traces.len() > 1 {
                format!("trace {}: ", t + 1)
            } else {
                String::new()
            };
            if !input.is_spec {
                writeln!(out, "{prefix}{value}")?;
            } else {
                writeln!(out, "{prefix}{}: {value}", nf.name)?;
            }
        }
    }
    Ok(if all {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
