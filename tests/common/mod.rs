//! Code shared by the test binaries (each includes it with `mod common;`).
//!
//! Test-side readers for the exported formats, written from the format descriptions alone:
//! HOA and MONA text and DOT edge labels back into [`Dfa`]s (through the checked builder, so
//! overlapping or incomplete labels fail), for comparison with the DFA that was written; every
//! export of a DFA read back ([`read_back`]); a spec document's DFAs as the library translates
//! them ([`spec_dfas`]); an environment playing back a trace ([`playback`]); and the rows of the
//! corpus and of the known-size table ([`rows`]).

#![allow(dead_code)]

use std::collections::HashMap;
use std::sync::Arc;

use biodivine_lib_bdd::Bdd;
use bolt::alphabet::{Alphabet, FluentId};
use bolt::automaton::{Dfa, StateId};
use bolt::export::{from_json, to_dot, to_hoa, to_json, to_mona};
use bolt::spec::Spec;
use bolt::translate::{TranslateConfig, Translator};

pub mod playback;
pub mod rows;

/// The export formats, each written and read back by [`read_back`].
pub const EXPORTS: [&str; 4] = ["json", "hoa", "mona", "dot"];

/// `d` written in `format` and read back: JSON by the library's reader, the text formats by the
/// readers of this module.
pub fn read_back(format: &str, d: &Dfa) -> Result<Dfa, String> {
    let ab = d.alphabet();
    match format {
        "json" => from_json(&to_json(d)).map_err(|e| e.to_string()),
        "hoa" => Ok(read_hoa(&to_hoa(d), ab)),
        "mona" => Ok(read_mona(&to_mona(d).map_err(|e| e.to_string())?, ab)),
        "dot" => Ok(read_dot(&to_dot(d), ab, None)),
        other => Err(format!("no export {other}")),
    }
}

/// The named formulas of a spec document as the library translates them, over the document's
/// fluents: (name, reward, DFA).
pub fn spec_dfas(text: &str) -> Vec<(String, f64, Dfa)> {
    let spec = Spec::parse(text, &[]).unwrap();
    let ab = Arc::new(Alphabet::new(&spec.fluents).unwrap());
    let translator = Translator::new(TranslateConfig::default()).alphabet(ab);
    spec.formulas
        .iter()
        .map(|nf| {
            let d = translator.translate(&spec.arena, nf.formula).unwrap().dfa;
            (nf.name.clone(), nf.reward, d)
        })
        .collect()
}

/// Every letter over `fluents` fluents.
pub fn letters(fluents: usize) -> Vec<Vec<bool>> {
    (0..1u32 << fluents)
        .map(|bits| (0..fluents).map(|i| bits >> i & 1 == 1).collect())
        .collect()
}

/// A label expression: `t`/`true`, `f`/`false`, atoms, `!`, `&`, `|`, parentheses; atoms are
/// AP numbers (HOA) or fluent names (DOT), resolved by `atom`.
struct LabelParser<'a> {
    chars: Vec<char>,
    pos: usize,
    ab: &'a Alphabet,
    atom: &'a dyn Fn(&str) -> FluentId,
}

impl LabelParser<'_> {
    fn peek(&mut self) -> Option<char> {
        while self.chars.get(self.pos) == Some(&' ') {
            self.pos += 1;
        }
        self.chars.get(self.pos).copied()
    }
    fn expr(&mut self) -> Bdd {
        let mut v = self.term();
        while self.peek() == Some('|') {
            self.pos += 1;
            v = v.or(&self.term());
        }
        v
    }
    fn term(&mut self) -> Bdd {
        let mut v = self.factor();
        while self.peek() == Some('&') {
            self.pos += 1;
            v = v.and(&self.factor());
        }
        v
    }
    fn factor(&mut self) -> Bdd {
        match self.peek() {
            Some('!') => {
                self.pos += 1;
                self.factor().not()
            }
            Some('(') => {
                self.pos += 1;
                let v = self.expr();
                assert_eq!(self.peek(), Some(')'));
                self.pos += 1;
                v
            }
            Some(c) if c.is_alphanumeric() || c == '_' => {
                let start = self.pos;
                while self
                    .chars
                    .get(self.pos)
                    .is_some_and(|c| c.is_alphanumeric() || *c == '_')
                {
                    self.pos += 1;
                }
                let word: String = self.chars[start..self.pos].iter().collect();
                match word.as_str() {
                    "t" | "true" => self.ab.tt(),
                    "f" | "false" => self.ab.ff(),
                    w => self.ab.literal((self.atom)(w), true),
                }
            }
            other => panic!("unexpected {other:?} in label"),
        }
    }
}

/// The guard of a label.
pub fn parse_label(ab: &Alphabet, label: &str, atom: &dyn Fn(&str) -> FluentId) -> Bdd {
    let mut p = LabelParser {
        chars: label.chars().collect(),
        pos: 0,
        ab,
        atom,
    };
    let v = p.expr();
    assert_eq!(p.peek(), None, "trailing text in label {label}");
    v
}

/// A HOA automaton read back over `ab` (whose fluents must be the `AP:` list, in order).
pub fn read_hoa(text: &str, ab: &Arc<Alphabet>) -> Dfa {
    let (header, body) = text.split_once("--BODY--\n").expect("a body");
    let body = body.strip_suffix("--END--\n").expect("an end");
    assert!(!body.contains("--END--"), "one automaton");
    let field = |name: &str| {
        header
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .unwrap_or_else(|| panic!("no {name}"))
            .trim()
            .to_owned()
    };
    assert_eq!(field("HOA:"), "v1");
    let n: usize = field("States:").parse().unwrap();
    let start: u32 = field("Start:").parse().unwrap();
    let aps: usize = field("AP:").split(' ').next().unwrap().parse().unwrap();
    assert_eq!(aps, ab.len());
    assert_eq!(field("Acceptance:"), "1 Inf(0)");
    let mut b = Dfa::builder(ab.clone(), n, StateId(start));
    let mut state: Option<u32> = None;
    let mut count = 0;
    for line in body.lines() {
        if let Some(rest) = line.strip_prefix("State: ") {
            let id: u32 = rest.split(' ').next().unwrap().parse().unwrap();
            assert_eq!(id, count, "states in order");
            count += 1;
            state = Some(id);
            b.set_accepting(StateId(id), rest.ends_with("{0}"));
        } else {
            let (label, target) = line.strip_prefix('[').unwrap().split_once("] ").unwrap();
            let atom = |w: &str| FluentId(w.parse().expect("an AP number"));
            let guard = parse_label(ab, label, &atom);
            b.add_edge(
                StateId(state.unwrap()),
                guard,
                StateId(target.parse().unwrap()),
            );
        }
    }
    assert_eq!(count as usize, n);
    b.build()
        .expect("the labels of each state are disjoint and complete")
}

/// A MONA `.dfa` file read back over `ab` (fluent `i` is MONA variable `i`), checking the
/// dummy initial state and the shape of the shared BDD.
pub fn read_mona(text: &str, ab: &Arc<Alphabet>) -> Dfa {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("MONA DFA"));
    let mut field = |name: &str| {
        lines
            .next()
            .unwrap()
            .strip_prefix(name)
            .unwrap_or_else(|| panic!("expected {name}"))
            .trim()
            .to_owned()
    };
    let nvars: usize = field("number of variables:").parse().unwrap();
    assert_eq!(nvars, ab.len());
    let names = field("variables:");
    assert_eq!(names.split_whitespace().collect::<Vec<_>>(), ab.names());
    assert!(field("orders:").split_whitespace().all(|o| o == "2"));
    let ns: usize = field("states:").parse().unwrap();
    assert_eq!(field("initial:"), "0");
    let nodes: usize = field("bdd nodes:").parse().unwrap();
    let statuses: Vec<i32> = field("final:")
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let roots: Vec<usize> = field("behaviour:")
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(lines.next(), Some("bdd:"));
    let mut table: Vec<(i64, usize, usize)> = Vec::new();
    for _ in 0..nodes {
        let line = lines.next().unwrap();
        assert!(line.starts_with(' '), "MONA node lines start with a space");
        let v: Vec<i64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        table.push((v[0], v[1] as usize, v[2] as usize));
    }
    assert_eq!(lines.next(), Some("end"));
    assert_eq!(lines.next(), None);
    assert_eq!((statuses.len(), roots.len()), (ns, ns));
    assert_eq!(statuses[0], 0, "the dummy state is don't-care");
    // Reduced and shared: no redundant test, no duplicate node.
    let mut seen = std::collections::HashSet::new();
    for &(var, lo, hi) in &table {
        assert!(var == -1 || lo != hi);
        assert!(seen.insert((var, lo, hi)), "duplicate node");
    }
    // The dummy state goes to bolt's initial state on every letter.
    let (var, first, _) = table[roots[0]];
    assert_eq!(var, -1, "the dummy state's root is a leaf");
    let mut b = Dfa::builder(ab.clone(), ns - 1, StateId(first as u32 - 1));
    let mut memo: HashMap<usize, Vec<(usize, Bdd)>> = HashMap::new();
    for s in 1..ns {
        assert!(statuses[s] == 1 || statuses[s] == -1);
        b.set_accepting(StateId(s as u32 - 1), statuses[s] == 1);
        for (t, g) in guards(&table, roots[s], ab, &mut memo, -1) {
            b.add_edge(StateId(s as u32 - 1), g, StateId(t as u32 - 1));
        }
    }
    b.build().expect("the MONA BDD is a complete function")
}

/// The guards (target, letters) below MONA node `n`; variables must increase along paths.
fn guards(
    table: &[(i64, usize, usize)],
    n: usize,
    ab: &Alphabet,
    memo: &mut HashMap<usize, Vec<(usize, Bdd)>>,
    above: i64,
) -> Vec<(usize, Bdd)> {
    let (var, lo, hi) = table[n];
    if var == -1 {
        return vec![(lo, ab.tt())];
    }
    assert!(var > above, "variables increase along paths");
    if let Some(g) = memo.get(&n) {
        return g.clone();
    }
    let x = ab.literal(FluentId(var as u16), true);
    let mut out: Vec<(usize, Bdd)> = Vec::new();
    for (side, literal) in [(lo, x.not()), (hi, x)] {
        for (t, g) in guards(table, side, ab, memo, var) {
            let g = g.and(&literal);
            match out.iter_mut().find(|(u, _)| *u == t) {
                Some((_, h)) => *h = h.or(&g),
                None => out.push((t, g)),
            }
        }
    }
    memo.insert(n, out.clone());
    out
}

/// The edges `(from, to, label)` of a DOT graph (one automaton, or one cluster's `"K.s"` ids).
pub fn dot_edges(text: &str) -> Vec<(String, String, String)> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim();
            let (ends, rest) = l.split_once(" [label=\"")?;
            let (from, to) = ends.split_once(" -> ")?;
            let label = rest.strip_suffix("\"];")?;
            Some((from.to_owned(), to.to_owned(), label.to_owned()))
        })
        .filter(|(from, _, _)| !from.ends_with("init") && !from.ends_with("init\""))
        .collect()
}

/// A DOT graph (or the cluster with id prefix `cluster`, as in `"0."`) read back: states from
/// the node lines, edges from the edge labels over fluent names.
pub fn read_dot(text: &str, ab: &Arc<Alphabet>, cluster: Option<usize>) -> Dfa {
    let id = |raw: &str| -> Option<u32> {
        match cluster {
            None => raw.parse().ok(),
            Some(k) => raw
                .strip_prefix(&format!("\"{k}."))?
                .strip_suffix('"')?
                .parse()
                .ok(),
        }
    };
    let mut states = Vec::new();
    let mut initial = None;
    for l in text.lines().map(str::trim) {
        if let Some((from, to)) = l.strip_suffix(';').and_then(|l| l.split_once(" -> ")) {
            if from.trim_matches('"').ends_with("init") && id(from).is_none() {
                let right_cluster = cluster.is_none_or(|k| from == format!("\"{k}.init\""));
                if right_cluster {
                    initial = id(to);
                }
            }
            continue;
        }
        if let Some((node, attrs)) = l.split_once(" [label=\"")
            && let Some(s) = id(node)
        {
            states.push((s, attrs.contains("doublecircle")));
        }
    }
    let mut b = Dfa::builder(
        ab.clone(),
        states.len(),
        StateId(initial.expect("an init arrow")),
    );
    for (i, &(s, accepting)) in states.iter().enumerate() {
        assert_eq!(s as usize, i, "states in order");
        b.set_accepting(StateId(s), accepting);
    }
    let atom = |w: &str| ab.fluent(w).unwrap_or_else(|| panic!("unknown fluent {w}"));
    for (from, to, label) in dot_edges(text) {
        let (Some(from), Some(to)) = (id(&from), id(&to)) else {
            continue;
        };
        b.add_edge(StateId(from), parse_label(ab, &label, &atom), StateId(to));
    }
    b.build()
        .expect("the labels of each state are disjoint and complete")
}
