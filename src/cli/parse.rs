//! `bolt parse`: read a formula or a spec document and show how bolt understood it.
//!
//! Output for a formula: the formula printed in the default dialect (explicit `X[!]` / `WX`,
//! enough parentheses for every dialect) alone on the first line, then `atoms: …` and `size: N`.
//! For a spec document, one block per named formula: `name (reward R): <formula>`, then its
//! `atoms:` and `size:` lines indented by two spaces. Errors are rendered with the offending line
//! and the expected tokens, and the exit code is 2.

use std::path::Path;
use std::process::ExitCode;

use bolt::spec::{Spec, parse_define};
use bolt::syntax::{Arena, Dialect, Formula, Span, parse_formula, print};

use super::diagnostic::render;

/// Arguments of `bolt parse`.
#[derive(clap::Args)]
#[command(after_help = "\
Output: a formula is printed in the default dialect (X[!] strong next, WX weak next) alone on \
the first line, followed by `atoms: a, b, …` and `size: N` (operators and leaves of the formula \
as a tree). A spec document prints, for each named formula, `name (reward R): <formula>` \
followed by indented `atoms:` and `size:` lines. Errors exit with code 2.")]
pub struct Args {
    /// A formula, or a file: `*.bolt` is a spec document, any other file holds one formula.
    pub input: String,
    /// Dialect of a formula (default, ltlf2dfa, flloat, lydia); a spec document declares its own.
    #[arg(long, default_value = "default")]
    pub dialect: Dialect,
    /// Override a spec parameter, e.g. `-D rows=4` (repeatable).
    #[arg(short = 'D', value_parser = parse_define)]
    pub define: Vec<(String, i64)>,
}

/// Run `bolt parse`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let path = Path::new(&args.input);
    let (name, text) = if path.is_file() {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        (path.display().to_string(), text)
    } else {
        ("<formula>".to_owned(), args.input.clone())
    };
    if path.is_file() && path.extension().is_some_and(|e| e == "bolt") {
        return Ok(spec(&name, &text, &args.define));
    }
    if !args.define.is_empty() {
        eprintln!("note: -D only applies to spec documents (*.bolt) and is ignored here");
    }
    let mut arena = Arena::new();
    match parse_formula(&mut arena, &text, args.dialect) {
        Ok(f) => {
            println!("{}", print::to_string(&arena, f, Dialect::Default));
            summary(&arena, f, "");
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => Ok(failure(&name, &text, e.span, &e.message, &e.expected)),
    }
}

fn spec(name: &str, text: &str, defines: &[(String, i64)]) -> ExitCode {
    match Spec::parse(text, defines) {
        Ok(spec) => {
            for nf in &spec.formulas {
                let shown = print::to_string(&spec.arena, nf.formula, Dialect::Default);
                println!("{} (reward {}): {shown}", nf.name, nf.reward);
                summary(&spec.arena, nf.formula, "  ");
            }
            ExitCode::SUCCESS
        }
        Err(e) => failure(name, text, e.span, &e.message, &e.expected),
    }
}

fn summary(arena: &Arena, f: Formula, indent: &str) {
    let atoms: Vec<&str> = arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a))
        .collect();
    println!("{indent}atoms: {}", atoms.join(", "));
    println!("{indent}size: {}", arena.size(f));
}

fn failure(name: &str, text: &str, span: Span, message: &str, expected: &[String]) -> ExitCode {
    let notes: Vec<String> = match expected {
        [] => Vec::new(),
        [one] => vec![format!("expected {one}")],
        many => vec![format!("expected one of {}", many.join(", "))],
    };
    eprint!("{}", render(name, text, span, message, &notes));
    ExitCode::from(2)
}
