//! The shared corpus `tests/data/corpus.tsv` (formula, trace, mode, hand-worked verdict) run
//! against every engine: the reference evaluator, the unminimized DFA, the minimal DFA of both
//! strategies and the monitor.

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::monitor::{Monitor, MonitorConfig};
use bolt::semantics::{EmptyTrace, holds};
use bolt::syntax::{Arena, Atom, Dialect, parse_formula};
use bolt::translate::{Strategy, TranslateConfig, Translator};

struct Row {
    line: usize,
    formula: String,
    trace: Vec<Vec<String>>,
    mode: EmptyTrace,
    expected: bool,
}

fn rows() -> Vec<Row> {
    let text = include_str!("data/corpus.tsv");
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty())
        .map(|(i, l)| {
            let cols: Vec<&str> = l.split('\t').collect();
            assert!(cols.len() >= 4, "line {}: {l}", i + 1);
            let trace = match cols[1] {
                "-" => Vec::new(),
                t => t
                    .split(';')
                    .map(|letter| match letter {
                        "{}" => Vec::new(),
                        l => l.split(',').map(str::to_owned).collect(),
                    })
                    .collect(),
            };
            Row {
                line: i + 1,
                formula: cols[0].to_owned(),
                trace,
                mode: cols[2].parse().unwrap(),
                expected: cols[3].parse().unwrap(),
            }
        })
        .collect()
}

#[test]
fn every_engine_gives_the_hand_worked_verdict() {
    let rows = rows();
    assert!(rows.len() >= 55);
    for row in rows {
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, &row.formula, Dialect::Default).unwrap();
        let mut names: Vec<String> = arena
            .atoms(f)
            .into_iter()
            .map(|a| arena.atom_name(a).to_owned())
            .collect();
        for l in &row.trace {
            for n in l {
                if !names.contains(n) {
                    names.push(n.clone());
                }
            }
        }
        let atoms: Vec<Atom> = names.iter().map(|n| arena.atom(n)).collect();
        let alphabet = Arc::new(Alphabet::new(&names).unwrap());
        let atom_trace: Vec<Vec<Atom>> = row
            .trace
            .iter()
            .map(|l| {
                l.iter()
                    .map(|n| atoms[names.iter().position(|m| m == n).unwrap()])
                    .collect()
            })
            .collect();
        let letters: Vec<Vec<bool>> = row
            .trace
            .iter()
            .map(|l| names.iter().map(|n| l.contains(n)).collect())
            .collect();
        let at = format!(
            "corpus line {}: {} on {:?} ({:?})",
            row.line, row.formula, row.trace, row.mode
        );

        assert_eq!(
            holds(&arena, f, &atom_trace, row.mode),
            row.expected,
            "evaluator, {at}"
        );
        for strategy in [Strategy::Direct, Strategy::Compositional] {
            let config = TranslateConfig {
                strategy,
                empty_trace: row.mode,
                ..TranslateConfig::default()
            };
            let raw = Translator::new(config.clone())
                .alphabet(alphabet.clone())
                .minimize(false)
                .translate(&arena, f)
                .map(|t| t.dfa)
                .unwrap();
            assert_eq!(
                raw.accepts(&letters),
                row.expected,
                "unminimized {strategy:?}, {at}"
            );
            let dfa = Translator::new(config.clone())
                .alphabet(alphabet.clone())
                .translate(&arena, f)
                .map(|t| t.dfa)
                .unwrap();
            assert_eq!(
                dfa.accepts(&letters),
                row.expected,
                "minimal {strategy:?}, {at}"
            );
            let mut monitor = Monitor::new([&dfa], &MonitorConfig::default()).unwrap();
            for l in &letters {
                monitor.step(l);
            }
            assert_eq!(
                monitor.verdicts()[0].is_satisfied(),
                row.expected,
                "monitor, {at}"
            );
        }
    }
}
