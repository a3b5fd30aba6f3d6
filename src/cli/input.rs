//! Reading what a command is about: a formula given as text, a file holding one formula, or a
//! spec document (`*.bolt`) with named formulas. Errors are rendered with their location.

use std::path::Path;

use anyhow::Context;
use bolt::export::{NamedDfa, read_automata};
use bolt::spec::{Spec, parse_define};
use bolt::syntax::{Arena, Dialect, Formula, parse_formula};

use super::diagnostic::render;

/// One formula to work on, with its name and reward (a spec's; `formula` and 0 otherwise).
pub struct Named {
    pub name: String,
    pub formula: Formula,
    pub reward: f64,
}

/// Formulas sharing one arena, and the fluents they are over (for a spec document every
/// declared fluent, in declaration order; otherwise the formula's atoms).
pub struct Input {
    pub arena: Arena,
    pub formulas: Vec<Named>,
    pub fluents: Vec<String>,
    /// Whether the input was a spec document (a formula is shown without name and reward).
    pub is_spec: bool,
}

/// Why loading failed, rendered for the terminal.
struct LoadError(String);

fn notes(expected: &[String]) -> Vec<String> {
    match expected {
        [] => Vec::new(),
        [one] => vec![format!("expected {one}")],
        many => vec![format!("expected one of {}", many.join(", "))],
    }
}

/// How formula inputs are read, shared by every command that takes one.
#[derive(clap::Args, Debug, Clone)]
pub struct SourceOptions {
    /// Dialect of formulas given as text or in files (default, ltlf2dfa, flloat, lydia); a spec
    /// document declares its own.
    #[arg(long, default_value = "default")]
    pub dialect: Dialect,
    /// Override a spec parameter, e.g. `-D rows=4` (repeatable).
    #[arg(short = 'D', value_parser = parse_define)]
    pub define: Vec<(String, i64)>,
}

impl SourceOptions {
    /// Load `input` (formula text, formula file or `.bolt` spec document); on failure the error
    /// is rendered on stderr, with its location, and `None` is returned (the caller exits
    /// with 2).
    pub fn load(&self, input: &str) -> Option<Input> {
        load_or_render(input, self.dialect, &self.define)
            .map_err(|e| eprint!("{}", e.0))
            .ok()
    }
}

/// True when `text` is a JSON document (as `bolt translate --format json` writes), not a
/// formula or spec: it opens with `{`, which neither can.
pub fn is_json_document(text: &str) -> bool {
    text.trim_start().starts_with('{')
}

/// The automata of `path` when it is a file holding a JSON automaton document (one DFA or a
/// set); `None` when it is something else (a formula, a spec document).
pub fn load_automata(path: &str) -> anyhow::Result<Option<Vec<NamedDfa>>> {
    let p = Path::new(path);
    if !p.is_file() || p.extension().is_some_and(|e| e == "bolt") {
        return Ok(None);
    }
    let text = std::fs::read_to_string(p).with_context(|| path.to_owned())?;
    if !is_json_document(&text) {
        return Ok(None);
    }
    Ok(Some(read_automata(&text).with_context(|| path.to_owned())?))
}

fn load_or_render(
    input: &str,
    dialect: Dialect,
    defines: &[(String, i64)],
) -> Result<Input, LoadError> {
    let path = Path::new(input);
    let (name, text) = if path.is_file() {
        let text = std::fs::read_to_string(path)
            .map_err(|e| LoadError(format!("error: {}: {e}\n", path.display())))?;
        (path.display().to_string(), text)
    } else {
        ("<formula>".to_owned(), input.to_owned())
    };
    if path.is_file() && path.extension().is_some_and(|e| e == "bolt") {
        let spec = Spec::parse(&text, defines).map_err(|e| {
            LoadError(render(
                &name,
                &text,
                e.span,
                &e.message,
                &notes(&e.expected),
            ))
        })?;
        let formulas = spec
            .formulas
            .iter()
            .map(|nf| Named {
                name: nf.name.clone(),
                formula: nf.formula,
                reward: nf.reward,
            })
            .collect();
        return Ok(Input {
            arena: spec.arena,
            formulas,
            fluents: spec.fluents,
            is_spec: true,
        });
    }
    let mut arena = Arena::new();
    let f = parse_formula(&mut arena, &text, dialect).map_err(|e| {
        LoadError(render(
            &name,
            &text,
            e.span,
            &e.message,
            &notes(&e.expected),
        ))
    })?;
    let fluents = arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect();
    Ok(Input {
        arena,
        formulas: vec![Named {
            name: "formula".into(),
            formula: f,
            reward: 0.0,
        }],
        fluents,
        is_spec: false,
    })
}
