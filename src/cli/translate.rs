//! `bolt translate`: formulas to minimal DFAs, exported as DOT, JSON, HOA, MONA or statistics.
//!
//! A spec document translates each named formula over all the fluents it declares; `--batch`
//! reads one formula per line and writes one result per line (`stats`) or one document per
//! formula separated by blank lines (other formats). `-o FILE` writes atomically: to a
//! temporary file beside FILE, renamed when everything succeeded, so a failure leaves nothing
//! half-written.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use bolt::alphabet::Alphabet;
use bolt::export;
use bolt::minimize::Algorithm;
use bolt::semantics::EmptyTrace;
use bolt::spec::fluent_order;
use bolt::syntax::{Arena, Formula, parse_formula};
use bolt::translate::{Strategy, TranslateConfig, VariableOrder, translate_with_alphabet};

use super::input::SourceOptions;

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
    /// A formula, a file holding one formula, or a spec document (`*.bolt`). Not used with --batch.
    #[arg(required_unless_present = "batch")]
    pub input: Option<String>,
    /// Translation strategy.
    #[arg(long, default_value = "compositional")]
    pub strategy: Strategy,
    /// How the empty trace is decided: exclude (standard LTLf) or include.
    #[arg(long, default_value = "exclude")]
    pub empty_trace: EmptyTrace,
    /// Minimization algorithm: hopcroft or moore.
    #[arg(long, default_value = "moore")]
    pub minimize: Algorithm,
    /// Variable order of the fluents.
    #[arg(long, value_enum, default_value = "first")]
    pub order: Order,
    /// Variable order given explicitly, comma-separated (must list every fluent the formulas
    /// use; the other fluents a spec document declares follow).
    #[arg(long, value_delimiter = ',', conflicts_with = "order")]
    pub order_list: Option<Vec<String>>,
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
    /// Stop with an error past this many states (before minimization).
    #[arg(long, default_value_t = 4_000_000)]
    pub max_states: usize,
}

/// Run `bolt translate`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let config = TranslateConfig {
        strategy: args.strategy,
        empty_trace: args.empty_trace,
        minimization: args.minimize,
        order: match (&args.order_list, args.order) {
            (Some(list), _) => VariableOrder::Given(list.clone()),
            (None, Order::First) => VariableOrder::FirstAppearance,
            (None, Order::Clustered) => VariableOrder::Clustered,
        },
        max_states: args.max_states,
    };
    let mut out = String::new();
    let mut failed = false;
    if let Some(batch) = &args.batch {
        let text = if batch.as_os_str() == "-" {
            std::io::read_to_string(std::io::stdin()).context("reading standard input")?
        } else {
            std::fs::read_to_string(batch)
                .with_context(|| format!("reading {}", batch.display()))?
        };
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
                        &config,
                        args.format,
                    ) {
                        Ok(s) => push(&mut out, &s, args.format),
                        Err(e) => {
                            eprintln!("{}:{}: {e}", batch.display(), i + 1);
                            failed = true;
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
                    failed = true;
                }
            }
        }
    } else {
        let input = args.input.as_deref().unwrap_or_default();
        let loaded = match args.source.load(input) {
            Some(input) => input,
            None => return Ok(ExitCode::from(2)),
        };
        let is_spec = loaded.is_spec;
        // One alphabet for all formulas of the input: the spec layer's rule (bolt::spec).
        let ids: Vec<Formula> = loaded.formulas.iter().map(|nf| nf.formula).collect();
        let fluents = fluent_order(&loaded.arena, &ids, &loaded.fluents, &config.order)?;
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
                        out.push_str(&format!("// {} (reward {})\n", nf.name, nf.reward));
                    }
                    push(&mut out, &s, args.format);
                }
                Err(e) => {
                    eprintln!("error: {}: {e}", nf.name);
                    failed = true;
                }
            }
        }
    }
    write_output(args.output.as_ref(), &out)?;
    Ok(if failed {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}

fn atoms_of(arena: &Arena, f: Formula) -> Vec<String> {
    arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect()
}

fn push(out: &mut String, s: &str, format: Format) {
    out.push_str(s);
    if !s.ends_with('\n') {
        out.push('\n');
    }
    if format != Format::Stats {
        out.push('\n');
    }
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

fn write_output(path: Option<&PathBuf>, text: &str) -> anyhow::Result<()> {
    match path {
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes())?;
            stdout.flush()?;
        }
        Some(p) => {
            let tmp = p.with_extension("bolt-tmp");
            std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
            std::fs::rename(&tmp, p).with_context(|| format!("writing {}", p.display()))?;
        }
    }
    Ok(())
}
