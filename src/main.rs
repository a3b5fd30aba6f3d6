//! The `bolt` command: see `bolt --help`.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// bolt: LTLf/LDLf/PLTLf to minimal symbolic DFAs, trace checking, restraining bolts.
///
/// Without a command, runs a short demonstration of the whole pipeline on built-in data.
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
}

fn main() -> ExitCode {
    // Transparent huge pages are left to the system unless BOLT_HUGE_PAGES=0: on some virtual
    // machines their first touch is far slower than that of 4 KiB pages (see
    // `platform`). It changes speed only, so a system without the switch just goes on.
    if std::env::var_os("BOLT_HUGE_PAGES").is_some_and(|v| v == "0") {
        let _ = bolt::platform::disable_huge_pages();
    }
    let cli = Cli::parse();
    let outcome = match cli.command {
        None => cli::demo::run(),
        Some(Command::Parse(args)) => cli::parse::run(&args),
        Some(Command::Eval(args)) => cli::eval::run(&args),
        Some(Command::Translate(args)) => cli::translate::run(&args),
        Some(Command::Check(args)) => cli::check::run(&args),
        Some(Command::Train(args)) => cli::train::run(&args),
        Some(Command::Run(args)) => cli::run::run(&args),
        Some(Command::Scale(args)) => cli::scale::run(&args),
    };
    // Every command renders its own located errors; what reaches here is a usage or I/O error.
    // A closed stdout (`bolt … | head`) is the reader's choice, not a failure: end quietly.
    outcome.unwrap_or_else(|e| {
        if closed_pipe(&e) {
            return ExitCode::SUCCESS;
        }
        eprintln!("error: {e:#}");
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
