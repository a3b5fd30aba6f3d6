//! The `bolt` command: see `bolt --help`.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// bolt: LTLf/LDLf/PLTLf to minimal symbolic DFAs, trace checking, restraining bolts.
#[derive(Parser)]
#[command(name = "bolt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        None => ExitCode::SUCCESS,
    }
}
