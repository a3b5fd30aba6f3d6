//! `bolt parse`: read a formula or a spec document and show how bolt understood it.
//!
//! Output for a formula: the formula printed in the default dialect (explicit `X[!]` / `WX`,
//! enough parentheses for every dialect) alone on the first line, then `atoms: …` and `size: N`.
//! For a spec document, one block per named formula: `name (reward R): <formula>`, then its
//! `atoms:` and `size:` lines indented by two spaces. Errors are rendered with the offending line
//! and the expected tokens, and the exit code is 2.

use std::process::ExitCode;

use bolt::syntax::{Arena, Dialect, Formula, print};

use super::input::SourceOptions;

/// Arguments of `bolt parse`.
#[derive(clap::Args)]
#[command(after_help = "\
Output: a formula is printed in the default dialect (X[!] strong next, WX weak next) alone on \
the first line, followed by `atoms: a, b, …` and `size: N` (operators and leaves of the formula \
as a tree). A spec document prints, for each named formula, `name (reward R): <formula>` \
followed by indented `atoms:` and `size:` lines. Errors exit with code 2.")]
pub struct Args {
    /// A formula, or a file: `*.bolt` is a spec document, any other file holds one formula. An
    /// argument that names no file is a formula, unless it is a single lowercase word or looks
    /// like a path (has a `/` or ends in a file extension): write `(a)` for the formula `a`.
    pub input: String,
    #[command(flatten)]
    pub source: SourceOptions,
}

/// Run `bolt parse`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let input = match args.source.load(&args.input) {
        Some(input) => input,
        None => return Ok(ExitCode::from(2)),
    };
    if input.is_spec {
        for nf in &input.formulas {
            let shown = print::to_string(&input.arena, nf.formula, Dialect::Default);
            outln!("{} (reward {}): {shown}", nf.name, nf.reward);
            summary(&input.arena, nf.formula, "  ")?;
        }
    } else {
        for nf in &input.formulas {
            outln!(
                "{}",
                print::to_string(&input.arena, nf.formula, Dialect::Default)
            );
            summary(&input.arena, nf.formula, "")?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn summary(arena: &Arena, f: Formula, indent: &str) -> std::io::Result<()> {
    let atoms: Vec<&str> = arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a))
        .collect();
    outln!("{indent}atoms: {}", atoms.join(", "));
    outln!("{indent}size: {}", arena.size(f));
    Ok(())
}
