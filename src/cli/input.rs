//! Reading what a command is about: a formula given as text, a file holding one formula, or a
//! spec document (`*.bolt`) with named formulas. Errors are rendered with their location.
//!
//! Which one an argument is follows one rule, the same in every command:
//! - an argument that names an existing file is that file (`*.bolt` a spec document, any other
//!   file one formula); one that names a directory is an error;
//! - an argument that names nothing is formula text, except a lone atom (`spec_v2`: one word that
//!   the grammar reads as an atom; the constants `tt`, `true`, `last`, … are formulas) and
//!   anything that looks like a path (no white space and a `/`, or a file extension such as
//!   `.bolt`): those are reported as missing files, since a mistyped file name would otherwise be
//!   translated as an atom. The formula of one atom is written `(a)`.
//!
//! `-D name=value` sets parameters of a spec document: a name given twice, or `-D` with a formula,
//! is an error (the spec layer rejects names the document does not declare).

use std::path::Path;

use anyhow::Context;
use bolt::budget::MemoryBudget;
use bolt::export::{NamedDfa, read_automata};
use bolt::spec::{Spec, parse_define};
use bolt::syntax::{Arena, Dialect, Formula, parse_formula};
use bolt::translate::TranslateConfig;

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

impl LoadError {
    fn plain(message: String) -> Self {
        LoadError(format!("error: {message}\n"))
    }
}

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
    /// Set a parameter of the spec document, e.g. `-D rows=4` (repeatable, each name once).
    #[arg(short = 'D', value_parser = parse_define)]
    pub define: Vec<(String, i64)>,
}

impl SourceOptions {
    /// Load `input` (formula text, formula file or `.bolt` spec document, by the rule of the
    /// module documentation); on failure the error is rendered on stderr, with its location,
    /// and `None` is returned (the caller exits with 2).
    pub fn load(&self, input: &str) -> Option<Input> {
        load_or_render(input, self.dialect, &self.define)
            .map_err(|e| eprint!("{}", e.0))
            .ok()
    }
}

/// The limits of every command that translates, as command-line options.
#[derive(clap::Args, Debug, Clone)]
pub struct StateLimit {
    /// Stop with an error past this many DFA states (before minimization).
    #[arg(
        long,
        default_value_t = TranslateConfig::default().max_states,
        value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..),
    )]
    pub max_states: usize,
    /// Stop with an error rather than let the construction's tables (BDD nodes, states,
    /// diagrams, product tables) pass this many bytes: a number with an optional unit K, M, G
    /// or T, powers of 1024 (512M, 2G) [default: half of the machine's memory, or of the
    /// cgroup's memory limit when lower]
    #[arg(long, value_name = "BYTES")]
    pub max_memory: Option<MemoryBudget>,
}

impl StateLimit {
    /// The memory budget given, or the machine's.
    pub fn memory(&self) -> MemoryBudget {
        self.max_memory.unwrap_or_default()
    }
}

/// An explicit variable order: fluent names separated by commas, spaces around them ignored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OrderList(pub Vec<String>);

impl OrderList {
    /// Parse `a, b,c`; an empty name or a name listed twice is an error.
    pub fn parse(text: &str) -> Result<OrderList, String> {
        let mut names: Vec<String> = Vec::new();
        for name in text.split(',').map(str::trim) {
            if name.is_empty() {
                return Err(format!(
                    "`{text}`: an empty fluent name (names are separated by single commas)"
                ));
            }
            if names.iter().any(|n| n == name) {
                return Err(format!("`{text}`: `{name}` is listed twice"));
            }
            names.push(name.to_owned());
        }
        Ok(OrderList(names))
    }
}

/// The `-D` definitions, checked to name each parameter once.
pub fn unique_defines<V: std::fmt::Display>(defines: &[(String, V)]) -> Result<(), String> {
    for (i, (name, value)) in defines.iter().enumerate() {
        if let Some((_, first)) = defines[..i].iter().find(|(n, _)| n == name) {
            return Err(format!(
                "-D {name} is given twice ({name}={first} and {name}={value}); give each once"
            ));
        }
    }
    Ok(())
}

/// What a formula argument names, by the rule of the module documentation.
#[derive(Debug, PartialEq, Eq)]
enum Source {
    File,
    Text,
}

fn classify(arg: &str) -> Result<Source, String> {
    match std::fs::metadata(arg) {
        Ok(m) if m.is_dir() => {
            return Err(format!(
                "`{arg}` is a directory; give a formula, a formula file or a spec document (*.bolt)"
            ));
        }
        Ok(_) => return Ok(Source::File),
        Err(_) => {}
    }
    if looks_like_path(arg) {
        return Err(format!("no such file `{arg}`"));
    }
    if is_lone_atom(arg) {
        return Err(format!(
            "no such file `{arg}` (a lone atom is taken for a file name; to mean the formula, \
             write `({arg})`)"
        ));
    }
    Ok(Source::Text)
}

/// One word of letters, digits and `_` that the grammar reads as an atom (not a constant).
fn is_lone_atom(arg: &str) -> bool {
    let mut chars = arg.chars();
    let word = matches!(chars.next(), Some(c) if c.is_ascii_lowercase() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    let mut arena = Arena::new();
    word && parse_formula(&mut arena, arg, Dialect::Default)
        .is_ok_and(|f| matches!(arena.node(f), bolt::syntax::Node::Atom(_)))
}

/// No white space nor quotes, and a `/` (not a `//` comment) or a file extension.
fn looks_like_path(arg: &str) -> bool {
    if arg.is_empty() || arg.contains(char::is_whitespace) || arg.contains('"') {
        return false;
    }
    let extension = arg.rsplit_once('.').is_some_and(|(stem, ext)| {
        !stem.ends_with('.') && !ext.is_empty() && ext.chars().all(|c| c.is_ascii_alphanumeric())
    });
    (arg.contains('/') && !arg.contains("//")) || extension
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
    unique_defines(defines).map_err(LoadError::plain)?;
    let source = classify(input).map_err(LoadError::plain)?;
    let path = Path::new(input);
    let (name, text) = match source {
        Source::File => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| LoadError::plain(format!("{}: {e}", path.display())))?;
            (path.display().to_string(), text)
        }
        Source::Text => ("<formula>".to_owned(), input.to_owned()),
    };
    let is_spec = source == Source::File && path.extension().is_some_and(|e| e == "bolt");
    if !is_spec && !defines.is_empty() {
        return Err(LoadError::plain(format!(
            "-D sets parameters of a spec document (*.bolt); {} is a formula, which has none",
            if source == Source::File {
                name.as_str()
            } else {
                "the argument"
            }
        )));
    }
    if is_spec {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formulas_words_and_paths() {
        for text in [
            "F a",
            "(a)",
            "G(a -> F b)",
            "a & b",
            "\"x.y\"",
            "F a // a.b/c",
            "(tt)",
            "tt",
            "last",
        ] {
            assert_eq!(classify(text), Ok(Source::Text), "{text}");
        }
        for missing in ["spec_v2", "a", "nosuch.bolt", "dir/x", "./f", "t.jsonl"] {
            let e = classify(missing).unwrap_err();
            assert!(e.contains("no such file"), "{missing}: {e}");
        }
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().to_str().unwrap();
        assert!(classify(d).unwrap_err().contains("is a directory"));
        let f = dir.path().join("a");
        std::fs::write(&f, "F a").unwrap();
        assert_eq!(classify(f.to_str().unwrap()), Ok(Source::File));
    }

    #[test]
    fn order_lists_are_trimmed_and_checked() {
        assert_eq!(
            OrderList::parse("a, b ,c").unwrap().0,
            ["a", "b", "c"].map(String::from)
        );
        assert!(OrderList::parse(",a,b").is_err());
        assert!(OrderList::parse("a,,b").is_err());
        assert!(OrderList::parse("a,b,").is_err());
        assert!(OrderList::parse("a,b,a").is_err());
    }

    #[test]
    fn a_define_given_twice_is_an_error() {
        let d = |n: &str, v: i64| (n.to_owned(), v);
        assert!(unique_defines(&[d("rows", 2), d("cols", 3)]).is_ok());
        let e = unique_defines(&[d("rows", 2), d("rows", 3)]).unwrap_err();
        assert!(e.contains("rows=2") && e.contains("rows=3"), "{e}");
    }
}
