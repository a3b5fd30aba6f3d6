//! `bolt translate`: formulas to minimal DFAs, exported as DOT, JSON, HOA, MONA or statistics.
//!
//! One formula gives one document in the chosen format. A spec document (each named formula
//! translated over all the fluents it declares) and `--batch` (one formula per line, named
//! `line N`) give one valid document for all of them: JSON one `bolt-dfa-set` keyed by name
//! (with the spec's rewards), HOA a stream of automata, DOT one graph with a cluster per
//! automaton, statistics one line per formula; MONA's format holds one automaton per file, so
//! several formulas need `-o DIR` and get `DIR/NAME.dfa` each.
//!
//! Every automaton is written as soon as it is translated, through a buffered writer. A formula
//! that fails is reported on stderr (exit code 2); standard output keeps the others, while
//! `-o FILE` goes through [`super::output::Sink`] and is left as it was: a regular file is
//! replaced only when everything was written, a FIFO or device is written into.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, bail};
use bolt::alphabet::Alphabet;
use bolt::automaton::Dfa;
use bolt::export::{self, DotSet, JsonSet};
use bolt::minimize::Algorithm;
use bolt::semantics::EmptyTrace;
use bolt::spec::fluent_order;
use bolt::syntax::{Arena, Formula, parse_formula};
use bolt::translate::{Strategy, TranslateConfig, Translator, VariableOrder};

use super::input::{OrderList, SourceOptions, StateLimit};
use super::interrupt::Interrupt;
use super::output::{Sink, Target};

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Graphviz DOT.
    Dot,
    /// bolt's JSON (loads back with `bolt::export::from_json` / `read_automata`).
    Json,
    /// Hanoi Omega-Automata, finite-word reading (see `bolt::export::hoa`).
    Hoa,
    /// MONA's `.dfa` text format (one automaton per file).
    Mona,
    /// One JSON object per formula: name, states, accepting, edges, diagram_nodes, fluents,
    /// seconds.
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
    /// Write to this file instead of standard output (a directory for MONA with several
    /// formulas).
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Read one formula per line from this file (`-` for standard input); `#` lines are skipped.
    #[arg(long)]
    pub batch: Option<PathBuf>,
    #[command(flatten)]
    pub limit: StateLimit,
}

/// One formula to translate.
struct Job<'a> {
    arena: &'a Arena,
    formula: Formula,
    name: String,
    reward: Option<f64>,
    fluents: Vec<String>,
}

/// Run `bolt translate`.
pub fn run(args: &Args, interrupt: &Interrupt) -> anyhow::Result<ExitCode> {
    if args.batch.is_some() && !args.source.define.is_empty() {
        bail!("-D sets parameters of a spec document; --batch reads formulas, which have none");
    }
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
        max_memory: args.limit.memory(),
    };
    let mut failed = false;
    // Every formula's arena lives until the end, so the jobs can borrow them.
    let mut arenas: Vec<Arena> = Vec::new();
    let mut jobs: Vec<Job<'_>> = Vec::new();
    let several;
    if let Some(batch) = &args.batch {
        let text = if batch.as_os_str() == "-" {
            std::io::read_to_string(std::io::stdin()).context("reading standard input")?
        } else {
            std::fs::read_to_string(batch)
                .with_context(|| format!("reading {}", batch.display()))?
        };
        let mut parsed = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let mut arena = Arena::new();
            match parse_formula(&mut arena, line, args.source.dialect) {
                Ok(f) => {
                    arenas.push(arena);
                    parsed.push((f, i + 1));
                }
                Err(e) => {
                    eprintln!(
                        "{}:{}:{}: {}",
                        batch.display(),
                        i + 1,
                        e.span.start + 1,
                        e.message
                    );
                    failed = true;
                }
            }
        }
        for (arena, (formula, line)) in arenas.iter().zip(parsed) {
            jobs.push(Job {
                arena,
                formula,
                name: format!("line {line}"),
                reward: None,
                fluents: atoms_of(arena, formula),
            });
        }
        several = true;
    } else {
        let input = args.input.as_deref().unwrap_or_default();
        let Some(loaded) = args.source.load(input) else {
            return Ok(ExitCode::from(2));
        };
        several = loaded.is_spec;
        // One alphabet for all formulas of the input: the spec layer's rule (bolt::spec).
        let ids: Vec<Formula> = loaded.formulas.iter().map(|nf| nf.formula).collect();
        let fluents = fluent_order(&loaded.arena, &ids, &loaded.fluents, &config.order)?;
        arenas.push(loaded.arena);
        for nf in loaded.formulas {
            jobs.push(Job {
                arena: &arenas[0],
                formula: nf.formula,
                name: nf.name,
                reward: loaded.is_spec.then_some(nf.reward),
                fluents: fluents.clone(),
            });
        }
    }
    let several = several && !(args.format == Format::Mona && jobs.len() == 1);
    if args.format == Format::Mona && several {
        let Some(dir) = &args.output else {
            bail!(
                "MONA's format holds one automaton per file: give -o DIR for the {} formulas",
                jobs.len()
            );
        };
        failed |= mona_files(dir, &jobs, &config, interrupt)?;
    } else {
        let sink = Sink::new(args.output.as_deref())?;
        let written = sink.write(interrupt, |out| {
            failed |= write_document(out, &jobs, &config, args.format, several)?;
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

fn atoms_of(arena: &Arena, f: Formula) -> Vec<String> {
    arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect()
}

/// The minimal DFA of a job and the seconds it took, by a clone of `translator` (all jobs share
/// its kept BDD workspace).
fn translate(job: &Job<'_>, translator: &Translator) -> anyhow::Result<(Dfa, f64)> {
    let start = Instant::now();
    let alphabet = Arc::new(Alphabet::new(&job.fluents)?);
    let dfa = translator
        .clone()
        .alphabet(alphabet.clone())
        .translate(job.arena, job.formula)
        .map(|t| t.dfa)?;
    Ok((dfa, start.elapsed().as_secs_f64()))
}

/// Statistics of one formula, with its name first.
#[derive(serde::Serialize)]
struct NamedStats<'a> {
    name: &'a str,
    #[serde(flatten)]
    stats: export::Stats,
}
/// Write every job's automaton into one document of `format` (a set when `several`); returns
/// whether some formula failed. Errors are those of writing.
/// Writes one translated automaton (its job, the DFA, the seconds it took) into the document.
type Emit<'e> = dyn FnMut(&mut dyn Write, &Job<'_>, &Dfa, f64) -> anyhow::Result<()> + 'e;

fn write_document(
    w: &mut dyn Write,
    jobs: &[Job<'_>],
    config: &TranslateConfig,
    format: Format,
    several: bool,
) -> anyhow::Result<bool> {
    let mut failed = false;
    let translator = Translator::new(config.clone());
    let mut each = |w: &mut dyn Write, emit: &mut Emit<'_>| -> anyhow::Result<()> {
        for job in jobs {
            match translate(job, &translator) {
                Ok((dfa, seconds)) => emit(w, job, &dfa, seconds)?,
                Err(e) => {
                    eprintln!("error: {}: {e}", job.name);
                    failed = true;
                }
            }
        }
        Ok(())
    };
    match (format, several) {
        (Format::Stats, _) => each(w, &mut |w, job, dfa, seconds| {
            let line = NamedStats {
                name: &job.name,
                stats: export::stats(dfa, seconds),
            };
            let mut text = serde_json::to_string(&line)?;
            text.push('\n');
            w.write_all(text.as_bytes())?;
            Ok(())
        })?,
        (Format::Json, true) => {
            let mut set = JsonSet::new(w)?;
            each(&mut std::io::sink(), &mut |_, job, dfa, _| {
                Ok(set.add(&job.name, job.reward, dfa)?)
            })?;
            set.finish()?;
        }
        (Format::Dot, true) => {
            let mut set = DotSet::new(w)?;
            each(&mut std::io::sink(), &mut |_, job, dfa, _| {
                Ok(set.add(&job.name, dfa)?)
            })?;
            set.finish()?;
        }
        (Format::Hoa, true) => each(w, &mut |w, job, dfa, _| {
            Ok(export::write_hoa_named(w, dfa, Some(&job.name))?)
        })?,
        (Format::Json, false) => each(w, &mut |w, _, dfa, _| Ok(export::write_json(w, dfa)?))?,
        (Format::Dot, false) => each(w, &mut |w, _, dfa, _| Ok(export::write_dot(w, dfa)?))?,
        (Format::Hoa, false) => each(w, &mut |w, _, dfa, _| Ok(export::write_hoa(w, dfa)?))?,
        (Format::Mona, _) => each(w, &mut |w, _, dfa, _| Ok(export::write_mona(w, dfa)?))?,
    }
    Ok(failed)
}

/// MONA files `DIR/NAME.dfa`, one per job (names made file-safe), each written through
/// [`Target`]; returns whether some formula failed.
fn mona_files(
    dir: &Path,
    jobs: &[Job<'_>],
    config: &TranslateConfig,
    interrupt: &Interrupt,
) -> anyhow::Result<bool> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut failed = false;
    let translator = Translator::new(config.clone());
    for job in jobs {
        let dfa = match translate(job, &translator) {
            Ok((dfa, _)) => dfa,
            Err(e) => {
                eprintln!("error: {}: {e}", job.name);
                failed = true;
                continue;
            }
        };
        let file: String = job
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let path = dir.join(format!("{file}.dfa"));
        Target::new(&path)?.write(interrupt, |w| Ok(export::write_mona(w, &dfa)?))?;
    }
    Ok(failed)
}
