//! `bolt sat`, `bolt valid`, `bolt equiv`, `bolt implies`: questions about every trace, answered
//! on the formulas' minimal DFAs, with a shortest trace as evidence.
//!
//! Each input is a formula text, a file holding one formula, or a spec document (`*.bolt`),
//! which stands for the conjunction of its named formulas. Two inputs are translated over the
//! union of their fluents (the first's, then the second's new ones). The answers:
//! - `sat F`: a shortest trace on which F holds (the DFA's shortest accepted word), or
//!   "unsatisfiable";
//! - `valid F`: a shortest trace on which F fails, or "valid"; under `--empty-trace exclude`
//!   (standard LTLf, where every formula rejects the empty trace) only non-empty traces count;
//! - `equiv F G`: a shortest trace on which exactly one holds (the xor product searched
//!   breadth-first), or "equivalent";
//! - `implies F G`: a shortest trace on which F holds and G fails (the shortest word of
//!   F ∧ ¬G), or "implies".
//!
//! Breadth-first search makes every trace shortest. Output: a verdict line and the trace, one
//! step per line (`--format text`), or one JSON object (`--format json`: `command`, `holds`,
//! `answer`, `fluents`, `steps`, `trace` as lists of true fluents — flloat's trace form — and
//! for two inputs `first_holds` / `second_holds` on the trace). `-o FILE` writes the trace in a
//! trace format (from the extension, or `--trace-format`), to be fed back to `bolt check`.
//! Exit codes: 0 when the property holds (satisfiable, valid, equivalent, implies), 1 when it
//! does not, 2 for input errors. Cost: the translations, then O(states × edges) of the DFAs
//! (or of the pairs reached, for two inputs).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, anyhow, bail};
use bolt::alphabet::Alphabet;
use bolt::automaton::{Dfa, StateId};
use bolt::product::{ProductConfig, equivalent, product};
use bolt::semantics::EmptyTrace;
use bolt::trace::{TraceFormat, write_trace};
use bolt::translate::{TranslateConfig, Translator};

use super::input::{Input, SourceOptions};

/// Output format of the verification commands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A verdict line, then the trace, one step per line.
    Text,
    /// One JSON object.
    Json,
}

/// Options shared by the four commands.
#[derive(clap::Args)]
pub struct Options {
    /// How the empty trace is decided: exclude (standard LTLf) or include.
    #[arg(long, default_value = "exclude")]
    pub empty_trace: EmptyTrace,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write the trace, when there is one, to FILE in a trace format (`bolt check` reads it).
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Trace format of -o (jsonl, csv, json) when the extension does not tell.
    #[arg(long, requires = "output")]
    pub trace_format: Option<TraceFormat>,
    #[command(flatten)]
    pub source: SourceOptions,
}

/// Arguments of `bolt sat` and `bolt valid`.
#[derive(clap::Args)]
#[command(
    after_help = "Exit codes: 0 the property holds, 1 it does not (a trace shows it), 2 \
input error. A spec document stands for the conjunction of its formulas."
)]
pub struct OneArgs {
    /// A formula, a file holding one formula, or a spec document (`*.bolt`).
    pub input: String,
    #[command(flatten)]
    pub options: Options,
}

/// Arguments of `bolt equiv` and `bolt implies`.
#[derive(clap::Args)]
#[command(
    after_help = "Exit codes: 0 the property holds, 1 it does not (a trace shows it), 2 \
input error. A spec document stands for the conjunction of its formulas; both inputs are read \
over the union of their fluents."
)]
pub struct TwoArgs {
    /// The first formula, formula file or spec document.
    pub first: String,
    /// The second.
    pub second: String,
    #[command(flatten)]
    pub options: Options,
}

/// Which question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Question {
    Sat,
    Valid,
    Equiv,
    Implies,
}

impl Question {
    fn command(self) -> &'static str {
        match self {
            Question::Sat => "sat",
            Question::Valid => "valid",
            Question::Equiv => "equiv",
            Question::Implies => "implies",
        }
    }

    /// The answer when the property holds, and when it does not.
    fn answers(self) -> (&'static str, &'static str) {
        match self {
            Question::Sat => ("satisfiable", "unsatisfiable"),
            Question::Valid => ("valid", "not valid"),
            Question::Equiv => ("equivalent", "not equivalent"),
            Question::Implies => ("implies", "does not imply"),
        }
    }

    /// What the trace is, when there is one.
    fn evidence(self) -> &'static str {
        match self {
            Question::Sat => "a shortest satisfying trace",
            Question::Valid => "a shortest counterexample",
            Question::Equiv => "a shortest distinguishing trace",
            Question::Implies => "a shortest trace where the first holds and the second fails",
        }
    }
}

/// `bolt sat F`.
pub fn sat(args: &OneArgs) -> anyhow::Result<ExitCode> {
    one(Question::Sat, args)
}

/// `bolt valid F`.
pub fn valid(args: &OneArgs) -> anyhow::Result<ExitCode> {
    one(Question::Valid, args)
}

/// `bolt equiv F G`.
pub fn equiv(args: &TwoArgs) -> anyhow::Result<ExitCode> {
    two(Question::Equiv, args)
}

/// `bolt implies F G`.
pub fn implies(args: &TwoArgs) -> anyhow::Result<ExitCode> {
    two(Question::Implies, args)
}

/// The translation options of the command line.
fn config(options: &Options) -> TranslateConfig {
    TranslateConfig {
        empty_trace: options.empty_trace,
        ..TranslateConfig::default()
    }
}

/// The DFA of an input (the conjunction of a spec's formulas) over `alphabet`.
fn dfa_of(
    mut input: Input,
    name: &str,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
) -> anyhow::Result<Dfa> {
    if input.formulas.is_empty() {
        bail!("{name}: the document has no `formula` statement");
    }
    let f = input.arena.and(input.formulas.iter().map(|nf| nf.formula));
    Translator::new(config.clone())
        .alphabet(alphabet.clone())
        .translate(&input.arena, f)
        .map(|t| t.dfa)
        .with_context(|| name.to_owned())
}

/// The traces a formula speaks of: every one, or (standard LTLf) every non-empty one.
fn every_trace(alphabet: &Arc<Alphabet>, mode: EmptyTrace) -> Dfa {
    let mut d = Dfa::builder(alphabet.clone(), 2, StateId(0));
    d.add_edge(StateId(0), alphabet.tt(), StateId(1))
        .add_edge(StateId(1), alphabet.tt(), StateId(1))
        .set_accepting(StateId(0), mode == EmptyTrace::Include)
        .set_accepting(StateId(1), true);
    // Complete and deterministic by construction: one `true` edge per state.
    d.build()
        .expect("two states with one `true` edge each form a DFA")
}

fn one(question: Question, args: &OneArgs) -> anyhow::Result<ExitCode> {
    let o = &args.options;
    let Some(input) = o.source.load(&args.input) else {
        return Ok(ExitCode::from(2));
    };
    let fluents = input.fluents.clone();
    let alphabet = Arc::new(Alphabet::new(&fluents).with_context(|| args.input.clone())?);
    let config = config(o);
    let f = dfa_of(input, &args.input, &alphabet, &config)?;
    let trace = match question {
        Question::Sat => f.shortest_accepted_word(),
        _ => {
            let all = every_trace(&alphabet, o.empty_trace);
            product([&all, &f.complement()], &ProductConfig::new())?.shortest_accepted_word()
        }
    };
    let holds = trace.is_some() == (question == Question::Sat);
    report(question, o, &fluents, holds, trace.as_deref(), None)
}

fn two(question: Question, args: &TwoArgs) -> anyhow::Result<ExitCode> {
    let o = &args.options;
    let (Some(first), Some(second)) = (o.source.load(&args.first), o.source.load(&args.second))
    else {
        return Ok(ExitCode::from(2));
    };
    let mut fluents = first.fluents.clone();
    for f in &second.fluents {
        if !fluents.contains(f) {
            fluents.push(f.clone());
        }
    }
    let alphabet = Arc::new(Alphabet::new(&fluents).context("the fluents of both inputs")?);
    let config = config(o);
    let a = dfa_of(first, &args.first, &alphabet, &config)?;
    let b = dfa_of(second, &args.second, &alphabet, &config)?;
    let trace = match question {
        Question::Equiv => equivalent(&a, &b)?,
        _ => product([&a, &b.complement()], &ProductConfig::new())?.shortest_accepted_word(),
    };
    let verdicts = trace.as_ref().map(|t| (a.accepts(t), b.accepts(t)));
    report(
        question,
        o,
        &fluents,
        trace.is_none(),
        trace.as_deref(),
        verdicts,
    )
}

/// The JSON answer.
#[derive(serde::Serialize)]
struct Answer<'a> {
    command: &'static str,
    holds: bool,
    answer: &'static str,
    fluents: &'a [String],
    steps: Option<usize>,
    trace: Option<Vec<Vec<&'a str>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    first_holds: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    second_holds: Option<bool>,
}

/// Print the answer, write the trace if asked, and return the exit code.
fn report(
    question: Question,
    o: &Options,
    fluents: &[String],
    holds: bool,
    trace: Option<&[Vec<bool>]>,
    verdicts: Option<(bool, bool)>,
) -> anyhow::Result<ExitCode> {
    let (yes, no) = question.answers();
    let answer = if holds { yes } else { no };
    let named: Option<Vec<Vec<&str>>> = trace.map(|t| {
        t.iter()
            .map(|step| {
                fluents
                    .iter()
                    .zip(step)
                    .filter(|(_, v)| **v)
                    .map(|(f, _)| f.as_str())
                    .collect()
            })
            .collect()
    });
    let target = match &o.output {
        Some(path) => {
            let format = o
                .trace_format
                .or_else(|| TraceFormat::from_path(path))
                .ok_or_else(|| {
                    anyhow!("{}: cannot tell the trace format from the extension; give --trace-format jsonl|csv|json", path.display())
                })?;
            Some((path, format))
        }
        None => None,
    };
    if let (Some((path, format)), Some(t)) = (target, trace) {
        let shown = path.display().to_string();
        let mut text = Vec::new();
        write_trace(&mut text, format, fluents, t).with_context(|| shown.clone())?;
        // Beside the target, then renamed: a failure leaves nothing half-written.
        let tmp = path.with_extension("bolt-tmp");
        std::fs::write(&tmp, &text).with_context(|| tmp.display().to_string())?;
        std::fs::rename(&tmp, path).with_context(|| shown.clone())?;
    }
    match o.format {
        Format::Json => {
            let out = Answer {
                command: question.command(),
                holds,
                answer,
                fluents,
                steps: trace.map(<[_]>::len),
                trace: named,
                first_holds: verdicts.map(|v| v.0),
                second_holds: verdicts.map(|v| v.1),
            };
            outln!("{}", serde_json::to_string(&out)?);
        }
        Format::Text => match (trace, named) {
            (Some(t), Some(named)) => {
                let n = t.len();
                outln!(
                    "{answer}: {} has {n} step{}",
                    question.evidence(),
                    if n == 1 { "" } else { "s" }
                );
                if let Some((x, y)) = verdicts {
                    let says = |b: bool| if b { "holds" } else { "fails" };
                    outln!("  on it the first {}, the second {}", says(x), says(y));
                }
                if named.is_empty() {
                    outln!("  (the empty trace)");
                }
                for (i, step) in named.iter().enumerate() {
                    outln!("  step {}: {{{}}}", i + 1, step.join(", "));
                }
                if let Some(p) = &o.output {
                    outln!("wrote {}", p.display());
                }
            }
            _ => outln!("{answer}"),
        },
    }
    Ok(if holds {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
