//! `bolt translate`: formulas to minimal DFAs, exported as DOT, JSON, HOA, MONA or statistics.
//!
//! A spec document translates each named formula over all the fluents it declares; `--batch`
//! reads one formula per line and writes one result per line (`stats`) or one document per
//! formula separated by blank lines (other formats). `-o FILE` goes through
//! [`super::output::Sink`]: a regular file is replaced only when everything was written, a FIFO
//! or device is written into, and a failure leaves nothing half-written.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, bail};
use bolt::alphabet::Alphabet;
use bolt::export;
use bolt::minimize::Algorithm;
use bolt::semantics::EmptyTrace;
use bolt::spec::fluent_order;
use bolt::syntax::{Arena, Formula, parse_formula};
use bolt::translate::{Strategy, TranslateConfig, VariableOrder, translate_with_alphabet};

use super::input::{OrderList, SourceOptions, StateLimit};
use super::interrupt::Interrupt;
use super::output::Sink;

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Graphviz DOT.
    Dot,
    /// bolt's JSON (loads back with `bolt::export::from_json`).
    Json,
    /// Hanoi Omega-Automata, finite-word reading (see `bolt::export::hoa`).
    Hoa,
    /// MONA's `.dfa` text format.
    Mona,
    /// One JSON object per formula: name, states, accepting, edges, bdd_nodes, fluents, seconds.
    Stats,
}

/// Variable orders on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Order {
    /// Left to right in the formula (for a spec: declaration order of its fluents).
    First,
    /// Related fluents together (see `bolt::translate::VariableOrder::Clustered`).
    Clustered,
}

/// Arguments of `bolt translate`.
#[derive(clap::Args)]
pub struct Args {
    /// A formula, a file holding one formula, or a spec document (`*.bolt`); not with --batch.
    /// An argument that names no file is a formula, unless it is a single lowercase word or
    /// looks like a path (has a `/` or ends in a file extension): write `(a)` for the formula
    /// `a`.
    #[arg(required_unless_present = "batch", conflicts_with = "batch")]
    pub input: Option<String>,
    /// Translation strategy.
    #[arg(long, default_value = "compositional")]
    pub strategy: Strategy,
    /// How the empty trace is decided: exclude (standard LTLf) or include.
    #[arg(long, default_value = "exclude")]
    pub empty_trace: EmptyTrace,
    /// Minimization algorithm: auto (Moore's rounds while they split fast, then Hopcroft's
    /// worklist), moore or hopcroft.
    #[arg(long, default_value = "auto")]
    pub minimize: Algorithm,
    /// Variable order of the fluents.
    #[arg(long, value_enum, default_value = "first")]
    pub order: Order,
    /// Variable order given explicitly, comma-separated (must list every fluent).
    #[arg(long, value_parser = OrderList::parse, conflicts_with = "order")]
    pub order_list: Option<OrderList>,
    #[command(flatten)]
    pub source: SourceOptions,
    /// Output format.
    #[arg(long, value_enum, default_value = "stats")]
    pub format: Format,
    /// Write to this file instead of standard output.
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Read one formula per line from this file (`-` for standard input); `#` lines are skipped.
    #[arg(long)]
    pub batch: Option<PathBuf>,
    #[command(flatten)]
    pub limit: StateLimit,
}

/// Run `bolt translate`.
pub fn run(args: &Args, interrupt: &Interrupt) -> anyhow::Result<ExitCode> {
    if args.batch.is_some() && !args.source.define.is_empty() {
        bail!("-D sets parameters of a spec document; --batch reads formulas, which have none");
    }
    let sink = Sink::new(args.output.as_deref())?;
    let config = TranslateConfig {
        strategy: args.strategy,
        empty_trace: args.empty_trace,
        minimization: args.minimize,
        order: match (&args.order_list, args.order) {
            (Some(list), _) => VariableOrder::Given(list.0.clone()),
            (None, Order::First) => VariableOrder::FirstAppearance,
            (None, Order::Clustered) => VariableOrder::Clustered,
        },
        max_states: args.limit.max_states,
    };
    let mut failed = false;
    if let Some(batch) = &args.batch {
        let text = if batch.as_os_str() == "-" {
            std::io::read_to_string(std::io::stdin()).context("reading standard input")?
        } else {
            std::fs::read_to_string(batch)
                .with_context(|| format!("reading {}", batch.display()))?
        };
        let written = sink.write(interrupt, |out| {
            batch_lines(args, batch, &text, &config, out, &mut failed)?;
            refuse_incomplete(failed)
        });
        finish(written, failed, args.output.as_deref())?;
    } else {
        let input = args.input.as_deref().unwrap_or_default();
        let Some(loaded) = args.source.load(input) else {
            return Ok(ExitCode::from(2));
        };
        let is_spec = loaded.is_spec;
        // One alphabet for all formulas of the input: the spec layer's rule (bolt::spec).
        let ids: Vec<Formula> = loaded.formulas.iter().map(|nf| nf.formula).collect();
        let fluents = fluent_order(&loaded.arena, &ids, &loaded.fluents, &config.order)?;
        let written = sink.write(interrupt, |out| {
            for nf in &loaded.formulas {
                match one(
                    &loaded.arena,
                    nf.formula,
                    &nf.name,
                    &fluents,
                    &config,
                    args.format,
                ) {
                    Ok(s) => {
                        if is_spec && args.format != Format::Stats {
                            writeln!(out, "// {} (reward {})", nf.name, nf.reward)?;
                        }
                        push(out, &s, args.format)?;
                    }
                    Err(e) => {
                        eprintln!("error: {}: {e}", nf.name);
                        failed = true;
                    }
                }
            }
            refuse_incomplete(failed)
        });
        finish(written, failed, args.output.as_deref())?;
    }
    Ok(if failed {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}

/// Make the sink's write fail when a formula failed, so that `-o FILE` is left as it was
/// (standard output has shown the results that succeeded).
fn refuse_incomplete(failed: bool) -> anyhow::Result<()> {
    if failed {
        bail!("some formulas failed");
    }
    Ok(())
}

/// The outcome of writing: an error of its own is returned; one caused by failed formulas
/// (already reported) is only noted for a file.
fn finish(written: anyhow::Result<()>, failed: bool, output: Option<&Path>) -> anyhow::Result<()> {
    match written {
        Err(e) if !failed => Err(e),
        Err(_) => {
            if let Some(p) = output {
                eprintln!(
                    "error: {} was not written, since some formulas failed",
                    p.display()
                );
            }
            Ok(())
        }
        Ok(()) => Ok(()),
    }
}

/// Translate each formula line of a `--batch` file into `out`; bad lines are reported on
/// stderr and set `failed`.
fn batch_lines(
    args: &Args,
    batch: &Path,
    text: &str,
    config: &TranslateConfig,
    out: &mut dyn Write,
    failed: &mut bool,
) -> anyhow::Result<()> {
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut arena = Arena::new();
        match parse_formula(&mut arena, line, args.source.dialect) {
            Ok(f) => {
                let fluents = atoms_of(&arena, f);
                match one(
                    &arena,
                    f,
                    &format!("line {}", i + 1),
                    &fluents,
                    config,
                    args.format,
                ) {
                    Ok(s) => push(out, &s, args.format)?,
                    Err(e) => {
                        eprintln!("{}:{}: {e}", batch.display(), i + 1);
                        *failed = true;
                    }
                }
            }
            Err(e) => {
                eprintln!(
                    "{}:{}:{}: {}",
                    batch.display(),
                    i + 1,
                    e.span.start + 1,
                    e.message
                );
                *failed = true;
            }
        }
    }
    Ok(())
}

fn atoms_of(arena: &Arena, f: Formula) -> Vec<String> {
    arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect()
}

fn push(out: &mut dyn Write, s: &str, format: Format) -> std::io::Result<()> {
    out.write_all(s.as_bytes())?;
    if !s.ends_with('\n') {
        out.write_all(b"\n")?;
    }
    if format != Format::Stats {
        out.write_all(b"\n")?;
    }
    Ok(())
}

fn one(
    arena: &Arena,
    f: Formula,
    name: &str,
    fluents: &[String],
    config: &TranslateConfig,
    format: Format,
) -> anyhow::Result<String> {
    let start = Instant::now();
    let alphabet = Arc::new(Alphabet::new(fluents)?);
    let dfa = translate_with_alphabet(arena, f, &alphabet, config)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(match format {
        Format::Dot => export::to_dot(&dfa),
        Format::Json => export::to_json(&dfa),
        Format::Hoa => export::to_hoa(&dfa),
        Format::Mona => export::to_mona(&dfa)?,
        Format::Stats => {
            let mut v = serde_json::to_value(export::stats(&dfa, seconds))?;
            if let Some(obj) = v.as_object_mut() {
                obj.insert("name".into(), name.into());
            }
            v.to_string()
        }
    })
}
