//! The shared corpus `tests/data/corpus.tsv` (formula, trace, mode, hand-worked verdict) run
//! against every engine: the reference evaluator, the unminimized DFA, the minimal DFA of both
//! strategies and the monitor.

mod common;

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::monitor::{Monitor, MonitorConfig};
use bolt::semantics::holds;
use bolt::syntax::{Arena, Atom, Dialect, parse_formula};
use bolt::translate::{Strategy, TranslateConfig, Translator};

#[test]
fn every_engine_gives_the_hand_worked_verdict() {
    let rows = common::rows::corpus();
    assert!(rows.len() >= 55);
    for row in rows {
        let (trace, expected) = row
            .hand
            .expect("every corpus row has its hand-worked verdict");
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, &row.formula, Dialect::Default).unwrap();
        let mut names: Vec<String> = arena
            .atoms(f)
            .into_iter()
            .map(|a| arena.atom_name(a).to_owned())
            .collect();
        for l in &trace {
            for n in l {
                if !names.contains(n) {
                    names.push(n.clone());
                }
            }
        }
        let atoms: Vec<Atom> = names.iter().map(|n| arena.atom(n)).collect();
        let alphabet = Arc::new(Alphabet::new(&names).unwrap());
        let atom_trace: Vec<Vec<Atom>> = trace
            .iter()
            .map(|l| {
                l.iter()
                    .map(|n| atoms[names.iter().position(|m| m == n).unwrap()])
                    .collect()
            })
            .collect();
        let letters: Vec<Vec<bool>> = trace
            .iter()
            .map(|l| names.iter().map(|n| l.contains(n)).collect())
            .collect();
        let at = format!(
            "{}: {} on {:?} ({:?})",
            row.id, row.formula, trace, row.mode
        );

        assert_eq!(
            holds(&arena, f, &atom_trace, row.mode),
            expected,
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
                expected,
                "unminimized {strategy:?}, {at}"
            );
            let dfa = Translator::new(config.clone())
                .alphabet(alphabet.clone())
                .translate(&arena, f)
                .map(|t| t.dfa)
                .unwrap();
            assert_eq!(
                dfa.accepts(&letters),
                expected,
                "minimal {strategy:?}, {at}"
            );
            let mut monitor = Monitor::new([&dfa], &MonitorConfig::default()).unwrap();
            for l in &letters {
                monitor.step(l);
            }
            assert_eq!(
                monitor.verdicts()[0].is_satisfied(),
                expected,
                "monitor, {at}"
            );
        }
    }
}
