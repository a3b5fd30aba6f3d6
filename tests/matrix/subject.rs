//! A row made ready for its cells: the parsed formula, its alphabet (the formula's fluents in
//! the translator's default order) and the sampled traces with the reference evaluator's verdict
//! on every prefix. Cost: O(|formula| × length²) per sampled trace, for the prefix verdicts.

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::semantics::holds;
use bolt::syntax::random::random_trace;
use bolt::syntax::{Arena, Atom, Dialect, Formula, parse_formula};
use bolt::translate::VariableOrder;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use super::Word;
use super::common::rows::Row;

/// Random traces per row, besides the hand-worked one.
const SAMPLES: usize = 24;

/// A sampled trace and the evaluator's verdict on each of its prefixes (`verdicts[k]` for the
/// first `k` letters).
pub struct Sample {
    pub word: Word,
    pub verdicts: Vec<bool>,
}

pub struct Subject<'r> {
    pub row: &'r Row,
    pub arena: Arena,
    pub f: Formula,
    /// The alphabet's atoms: the formula's, in the translator's default order (so that the
    /// DFAs are those of `translate`; a hand-worked trace is read on these fluents only).
    pub atoms: Vec<Atom>,
    pub names: Vec<String>,
    pub alphabet: Arc<Alphabet>,
    pub samples: Vec<Sample>,
}

/// A seed fixed by the row's id (FNV-1a), so that adding a row changes no other row's traces.
fn seed(id: &str) -> u64 {
    id.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl<'r> Subject<'r> {
    pub fn new(row: &'r Row) -> Result<Self, String> {
        let mut arena = Arena::new();
        let f =
            parse_formula(&mut arena, &row.formula, Dialect::Default).map_err(|e| e.to_string())?;
        let names = VariableOrder::default()
            .arrange(&arena, f)
            .map_err(|e| e.to_string())?;
        let atoms: Vec<Atom> = names.iter().map(|n| arena.atom(n)).collect();
        let alphabet = Arc::new(Alphabet::new(&names).map_err(|e| e.to_string())?);
        let mut s = Subject {
            row,
            arena,
            f,
            atoms,
            names,
            alphabet,
            samples: Vec::new(),
        };
        let mut words: Vec<Word> = Vec::new();
        if let Some((trace, _)) = &row.hand {
            words.push(
                trace
                    .iter()
                    .map(|l| s.names.iter().map(|n| l.contains(n)).collect())
                    .collect(),
            );
        }
        // Long enough to walk through a row's states, short enough for a prefix-by-prefix
        // evaluation.
        let max_len = row.states.map_or(25, |n| (n + 2).clamp(12, 40));
        let mut rng = Pcg64::seed_from_u64(seed(&row.id));
        for _ in 0..SAMPLES {
            let len = rng.random_range(0..=max_len);
            let trace = random_trace(&mut rng, &s.atoms, len);
            words.push(s.word_of(&trace));
        }
        s.samples = words
            .into_iter()
            .map(|word| {
                let verdicts = (0..=word.len()).map(|k| s.holds(&word[..k])).collect();
                Sample { word, verdicts }
            })
            .collect();
        Ok(s)
    }

    fn word_of(&self, trace: &[Vec<Atom>]) -> Word {
        trace
            .iter()
            .map(|l| self.atoms.iter().map(|a| l.contains(a)).collect())
            .collect()
    }

    /// The reference evaluator's verdict on a word.
    pub fn holds(&self, word: &[Vec<bool>]) -> bool {
        let trace: Vec<Vec<Atom>> = word
            .iter()
            .map(|l| {
                self.atoms
                    .iter()
                    .zip(l)
                    .filter(|(_, v)| **v)
                    .map(|(a, _)| *a)
                    .collect()
            })
            .collect();
        holds(&self.arena, self.f, &trace, self.row.mode)
    }

    /// A word as `{a,b};{};{c}` (`ε` when empty).
    pub fn show(&self, word: &[Vec<bool>]) -> String {
        if word.is_empty() {
            return "ε".into();
        }
        let letters: Vec<String> = word
            .iter()
            .map(|l| {
                let on: Vec<&str> = self
                    .names
                    .iter()
                    .zip(l)
                    .filter(|(_, v)| **v)
                    .map(|(n, _)| n.as_str())
                    .collect();
                format!("{{{}}}", on.join(","))
            })
            .collect();
        letters.join(";")
    }
}
