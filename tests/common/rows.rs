//! The shared rows of the corpus tests and the matrix: every line of the hand-worked corpus (`tests/data/corpus.tsv`:
//! formula, trace, empty-trace mode, verdict) and of the vendored table of minimal sizes that
//! independent tools agree on (`tests/data/known-sizes.tsv`: family, n, states, tools, formula;
//! its rows reject the empty trace).
//!
//! A row's id names where it comes from (`corpus line 12`, `known nth_last 5`), so a failing
//! cell points at the line to read. Reading both files is O(their size).

use bolt::semantics::EmptyTrace;

/// One input of the matrix.
pub struct Row {
    /// Where the row comes from.
    pub id: String,
    /// The formula, in the default dialect.
    pub formula: String,
    /// How the empty trace is decided.
    pub mode: EmptyTrace,
    /// The corpus's hand-worked trace (letters of true fluent names) and its verdict.
    pub hand: Option<(Vec<Vec<String>>, bool)>,
    /// The known-size table's family and member.
    pub family: Option<(String, u32)>,
    /// The minimal DFA's size that independent tools agree on.
    pub states: Option<usize>,
}

fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty())
}

/// A corpus trace: `-` is the empty trace, letters are separated by `;`, `{}` is an empty
/// letter, otherwise the letter's true fluents separated by `,`.
fn parse_trace(text: &str) -> Vec<Vec<String>> {
    match text {
        "-" => Vec::new(),
        t => t
            .split(';')
            .map(|letter| match letter {
                "{}" => Vec::new(),
                l => l.split(',').map(str::to_owned).collect(),
            })
            .collect(),
    }
}

/// Every row of the corpus.
pub fn corpus() -> Vec<Row> {
    data_lines(include_str!("../data/corpus.tsv"))
        .map(|(line, l)| {
            let cols: Vec<&str> = l.split('\t').collect();
            assert!(cols.len() >= 4, "corpus line {line}: {l}");
            Row {
                id: format!("corpus line {line}"),
                formula: cols[0].to_owned(),
                mode: cols[2]
                    .parse()
                    .unwrap_or_else(|e| panic!("corpus line {line}: {e}")),
                hand: Some((
                    parse_trace(cols[1]),
                    cols[3]
                        .parse()
                        .unwrap_or_else(|e| panic!("corpus line {line}: {e}")),
                )),
                family: None,
                states: None,
            }
        })
        .collect()
}

/// Every row of the known-size table.
pub fn known_sizes() -> Vec<Row> {
    data_lines(include_str!("../data/known-sizes.tsv"))
        .map(|(line, l)| {
            let cols: Vec<&str> = l.split('\t').collect();
            assert_eq!(cols.len(), 5, "known-sizes line {line}: {l}");
            let n: u32 = cols[1].parse().unwrap();
            Row {
                id: format!("known {} {n}", cols[0]),
                formula: cols[4].to_owned(),
                mode: EmptyTrace::Exclude,
                hand: None,
                family: Some((cols[0].to_owned(), n)),
                states: Some(cols[2].parse().unwrap()),
            }
        })
        .collect()
}
