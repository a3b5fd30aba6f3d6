//! The stepping forms built from a DFA's diagram agree with it: for every corpus formula, on
//! random words, `Dfa::step` (the diagram), the compiled DFA's diagram walk, its dense table,
//! the table stepped by index, and a monitor's grouped product table all reach the same state.

use bolt::automaton::{Dfa, StateId};
use bolt::monitor::{CompileConfig, CompiledDfa, Monitor, MonitorConfig};
use bolt::syntax::{Arena, Dialect, parse_formula};
use bolt::translate::{TranslateConfig, translate};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn corpus() -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for l in include_str!("data/corpus.tsv").lines() {
        if l.starts_with('#') || l.trim().is_empty() {
            continue;
        }
        let f = l.split('\t').next().unwrap().to_owned();
        if !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

#[test]
fn diagram_table_and_grouped_table_step_alike_on_every_corpus_formula() {
    let mut rng = Pcg64::seed_from_u64(41);
    let mut grouped = 0;
    for text in corpus() {
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, &text, Dialect::Default).unwrap();
        let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
        let table = CompiledDfa::new(&dfa, &CompileConfig::default()).unwrap();
        let walk = CompiledDfa::new(&dfa, &CompileConfig::default().table_max_fluents(0)).unwrap();
        assert!(table.has_table() && !walk.has_table(), "{text}");
        // A monitor of the formula and its complement: one product table steps both.
        let pair: [&Dfa; 2] = [&dfa, &dfa.complement()];
        let mut monitor = Monitor::new(pair, &MonitorConfig::default()).unwrap();
        grouped += monitor.num_groups();
        let n = dfa.alphabet().len();
        for _ in 0..50 {
            monitor.reset();
            let mut s = dfa.initial();
            let (mut t, mut w) = (s, s);
            for _ in 0..rng.random_range(0..25) {
                let letter: Vec<bool> = (0..n).map(|_| rng.random_bool(0.5)).collect();
                s = dfa.step(s, &letter);
                t = table.step(t, &letter);
                let index = table
                    .table_fluents()
                    .unwrap()
                    .iter()
                    .enumerate()
                    .map(|(j, f)| usize::from(letter[f.index()]) << j)
                    .sum();
                assert_eq!(table.step_table(w, index).0, walk.step_diagram(w, &letter));
                w = walk.step(w, &letter);
                monitor.step(&letter);
                assert_eq!((t, w), (s, s), "{text}");
                assert_eq!(monitor.states(), &[s, s], "{text}");
                assert_eq!(monitor.verdicts()[0], table.verdict_of(s), "{text}");
            }
        }
        assert_eq!(table.initial(), StateId(0));
    }
    assert!(
        grouped > 20,
        "only {grouped} formulas were stepped in groups"
    );
}
