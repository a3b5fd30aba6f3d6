//! The `bolt` command: see `bolt --help`.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use cli::interrupt::Interrupt;

/// Blocks of 2 MiB or more on transparent huge pages (zeroed ones excepted), fewer page faults:
/// see `bolt::platform`. `BOLT_HUGE_PAGES=0` below makes the advice void.
#[global_allocator]
static ALLOC: bolt::platform::HugePageAlloc = bolt::platform::HugePageAlloc::new();

/// bolt: LTLf/LDLf/PLTLf to minimal symbolic DFAs, trace checking, restraining bolts.
///
/// Without a command, runs a short demonstration of the whole pipeline on built-in data.
///
/// Exit codes: 0 success (for `check` and `eval`: every formula satisfied), 1 some formula not
/// satisfied (`check`, `eval`), 2 usage or input error, 130 interrupted by Ctrl-C (`train` and
/// `scale` first write what they finished).
#[derive(Parser)]
#[command(name = "bolt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Parse a formula or a spec document and print it back with explicit operators.
    Parse(cli::parse::Args),
    /// Evaluate formulas on a trace file with the reference semantics (true/false per formula).
    Eval(cli::eval::Args),
    /// Translate formulas to minimal DFAs: dot, json, hoa, mona or stats.
    Translate(cli::translate::Args),
    /// Check traces against a spec or formula: RV-LTL verdicts, violating prefixes, explanations.
    Check(cli::check::Args),
    /// Train a tabular learner restrained by a bolt; write curve.csv, curve.png, policy.json.
    Train(cli::train::Args),
    /// Replay a policy written by `bolt train`, printing states, fluents and DFA states.
    Run(cli::run::Args),
    /// Scaling studies of formula families or spec documents: scale.csv, scale.png; --emit.
    Scale(cli::scale::Args),
    /// Is a formula satisfiable? A shortest satisfying trace, or "unsatisfiable".
    Sat(cli::verify::OneArgs),
    /// Is a formula valid? A shortest counterexample, or "valid".
    Valid(cli::verify::OneArgs),
    /// Are two formulas equivalent? A shortest trace on which exactly one holds, or "equivalent".
    Equiv(cli::verify::TwoArgs),
    /// Does the first formula imply the second? A shortest trace on which it does not.
    Implies(cli::verify::TwoArgs),
}

fn main() -> ExitCode {
    // Transparent huge pages are left to the system unless BOLT_HUGE_PAGES=0: on some virtual
    // machines their first touch is far slower than that of 4 KiB pages (see
    // `platform`). It changes speed only, so a system without the switch just goes on.
    if std::env::var_os("BOLT_HUGE_PAGES").is_some_and(|v| v == "0") {
        let _ = bolt::platform::disable_huge_pages();
    }
    let cli = Cli::parse();
    // Without the watcher, Ctrl-C still stops bolt, but may leave a temporary file or a child.
    let interrupt = Interrupt::install().unwrap_or_else(|e| {
        eprintln!("warning: cannot watch for Ctrl-C ({e})");
        Interrupt::default()
    });
    let outcome = match cli.command {
        None => cli::demo::run(),
        Some(Command::Parse(args)) => cli::parse::run(&args),
        Some(Command::Eval(args)) => cli::eval::run(&args),
        Some(Command::Translate(args)) => cli::translate::run(&args, &interrupt),
        Some(Command::Check(args)) => cli::check::run(&args),
        Some(Command::Train(args)) => cli::train::run(&args, &interrupt),
        Some(Command::Run(args)) => cli::run::run(&args, &interrupt),
        Some(Command::Scale(args)) => cli::scale::run(&args, &interrupt),
        Some(Command::Sat(args)) => cli::verify::sat(&args),
        Some(Command::Valid(args)) => cli::verify::valid(&args),
        Some(Command::Equiv(args)) => cli::verify::equiv(&args),
        Some(Command::Implies(args)) => cli::verify::implies(&args),
    };
    // Every command renders its own located errors; what reaches here is a usage or I/O error.
    // A closed stdout (`bolt translate … | head`) is the reader's choice: end quietly (`check`
    // and `eval` do not stop for it, so their verdict is kept).
    outcome.unwrap_or_else(|e| {
        if closed_pipe(&e) {
            return ExitCode::SUCCESS;
        }
        eprintln!("error: {}", message(&e));
        ExitCode::from(2)
    })
}

fn closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// The error and its causes joined by `: `, leaving out a cause whose text the message already
/// holds (errors that print their source themselves would otherwise show it twice).
fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}
