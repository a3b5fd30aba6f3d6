//! Minimal DFA sizes against figures that independent tools agree on
//! (`tests/data/known-sizes.tsv`, whose header names the tools: complete DFA, sinks counted,
//! empty trace rejected) under the default configuration, and the Breakout rule for every grid
//! from 1×1 to 10×10. `tests/matrix.rs` checks the table's sizes under every strategy and
//! minimizer, on all but its largest rows.

use std::path::Path;

use bolt::syntax::{Arena, Dialect, parse_formula};
use bolt::translate::{TranslateConfig, translate};

fn reference_file() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/known-sizes.tsv");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_row_of_the_reference_table_has_its_size() {
    let text = reference_file();
    let mut rows = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let cols: Vec<&str> = line.split('\t').collect();
        assert_eq!(cols.len(), 5, "malformed row: {line}");
        let (family, n, states, formula) = (cols[0], cols[1], cols[2], cols[4]);
        let expected: usize = states.parse().unwrap();
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, formula, Dialect::Default)
            .unwrap_or_else(|e| panic!("{family} {n}: {e}"));
        let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
        assert_eq!(dfa.num_states(), expected, "{family} n={n}");
        rows += 1;
    }
    assert_eq!(rows, 175);
}

/// Breakout's rule with "brick removed" fluents, as the `breakout_r2` rows of the table write it:
/// `G(any(c+1) -> all(c))` for consecutive columns and `F(all bricks)`. A letter shows every
/// removed brick at once, so the DFA needs no column counter: waiting, done (accepting sink) and
/// violated (rejecting sink) — 3 states for two or more columns; with one column the rule is
/// just `F(all)`, 2 states.
#[test]
fn breakout_rule_from_1x1_to_10x10() {
    for rows in 1..=10 {
        for cols in 1..=10 {
            let brick = |r: usize, c: usize| format!("b_{r}_{c}");
            let mut parts = Vec::new();
            for c in 1..cols {
                let any: Vec<String> = (1..=rows).map(|r| brick(r, c + 1)).collect();
                let all: Vec<String> = (1..=rows).map(|r| brick(r, c)).collect();
                parts.push(format!("G(({}) -> ({}))", any.join(" | "), all.join(" & ")));
            }
            let every: Vec<String> = (1..=cols)
                .flat_map(|c| (1..=rows).map(move |r| (r, c)))
                .map(|(r, c)| brick(r, c))
                .collect();
            parts.push(format!("F({})", every.join(" & ")));
            let mut arena = Arena::new();
            let f = parse_formula(&mut arena, &parts.join(" & "), Dialect::Default).unwrap();
            let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
            dfa.validate().unwrap();
            let expected = if cols == 1 { 2 } else { 3 };
            assert_eq!(dfa.num_states(), expected, "{rows}x{cols}");
            assert_eq!(dfa.alphabet().len(), rows * cols);
        }
    }
}
