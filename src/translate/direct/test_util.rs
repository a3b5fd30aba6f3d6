//! Formulas and set-ups shared by the tests of the direct translation.

use rustc_hash::FxHashMap;
use std::sync::Arc;

use super::implications::Kind;
use super::past::memory_of;
use super::progression::Progress;
use super::workspace::Workspace;
use super::{Construction, translate_direct};
use crate::alphabet::Alphabet;
use crate::automaton::diagram::SharedDfa;
use crate::syntax::{Arena, Atom, Formula, Node};
use crate::translate::{TranslateConfig, TranslateError};

/// `F(p ∧ X^n last)` with its alphabet: 2^(n+1) states, about 5 · 2^n progression nodes.
pub(super) fn nth_last(n: usize) -> (Arena, Formula, Arc<Alphabet>) {
    let mut arena = Arena::new();
    let p = arena.atom_formula("p");
    let mut x = arena.intern(Node::Last);
    for _ in 0..n {
        x = arena.next(x);
    }
    let body = arena.and2(p, x);
    let f = arena.eventually(body);
    let alphabet = Arc::new(Alphabet::new(["p"]).unwrap());
    (arena, f, alphabet)
}

/// A formula's arena, root, alphabet (its atoms in order of appearance) and atom names.
pub(super) fn parsed(text: &str) -> (Arena, Formula, Arc<Alphabet>, Vec<String>) {
    let mut arena = Arena::new();
    let f =
        crate::syntax::parse_formula(&mut arena, text, crate::syntax::Dialect::Default).unwrap();
    let names: Vec<String> = arena
        .atoms(f)
        .into_iter()
        .map(|a| arena.atom_name(a).to_owned())
        .collect();
    let alphabet = Arc::new(Alphabet::new(names.iter().map(String::as_str)).unwrap());
    (arena, f, alphabet, names)
}

/// A direct translation in a workspace of its own (the result before minimization).
pub(super) fn fresh(
    arena: &mut Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
) -> (SharedDfa, Construction) {
    translate_direct(
        &mut Workspace::new(alphabet, config.max_memory),
        arena,
        f,
        alphabet,
        config,
        false,
    )
    .unwrap()
}

pub(super) fn run(ws: &mut Workspace, n: usize) -> Result<SharedDfa, TranslateError> {
    let (mut arena, f, alphabet) = nth_last(n);
    let config = TranslateConfig::default();
    translate_direct(ws, &mut arena, f, &alphabet, &config, false).map(|(d, _)| d)
}

/// A progression set up for `f` as a run sets it up: obligations registered from the root
/// and discovered, variables laid out.
pub(super) fn with_progress<T>(
    text: &str,
    body: impl FnOnce(&mut Progress<'_>, Formula) -> T,
) -> T {
    let (mut arena, f, alphabet, _) = parsed(text);
    with_progress_of(&mut arena, f, &alphabet, body)
}

pub(super) fn with_progress_of<T>(
    arena: &mut Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    body: impl FnOnce(&mut Progress<'_>, Formula) -> T,
) -> T {
    let fluent_var: FxHashMap<Atom, usize> = arena
        .atoms(f)
        .into_iter()
        .map(|a| (a, alphabet.fluent(arena.atom_name(a)).unwrap().index()))
        .collect();
    let memory = memory_of(arena, f).unwrap();
    let has_past = arena.has_past(f);
    let mut ws = Workspace::new(alphabet, crate::budget::MemoryBudget::UNLIMITED);
    let Ok((mut p, _)) = Progress::new(arena, &mut ws, &fluent_var, &memory, has_past) else {
        panic!("a fresh manager holds the set-up");
    };
    let kind = if p.at_end(f) {
        Kind::Weak
    } else {
        Kind::Strong
    };
    assert!(p.register(f, kind).is_ok());
    assert!(p.discover(f).is_ok());
    assert!(p.seal().is_ok());
    body(&mut p, f)
}
