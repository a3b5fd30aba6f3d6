//! Exports: golden DOT / HOA / MONA / stats text written by hand from the format descriptions,
//! JSON round trips on random DFAs, and test-side readers for HOA and MONA that run the
//! exported automata and compare them with the DFA on every letter of tiny alphabets.

use std::sync::Arc;

use bolt::alphabet::{Alphabet, FluentId};
use bolt::automaton::{Dfa, InvalidDfa, StateId};
use bolt::export::{ExportError, from_json, stats, to_dot, to_hoa, to_json, to_mona};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// "Eventually a": 0 waits (`!a` loops, `a` moves on), 1 accepts forever.
fn eventually_a() -> Dfa {
    let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    let a = ab.literal(ab.fluent("a").unwrap(), true);
    let mut d = Dfa::new(ab.clone(), 2, StateId(0));
    d.add_edge(StateId(0), a.not(), StateId(0));
    d.add_edge(StateId(0), a, StateId(1));
    d.add_edge(StateId(1), ab.tt(), StateId(1));
    d.set_accepting(StateId(1), true);
    d
}

/// Three named states over a, b: 0 goes to 2 on `a & b`, to 1 on `a & !b`, stays on `!a`;
/// 1 (accepting) goes to 2 on `!a | b` and stays on `a & !b`; 2 is a rejecting sink whose name
/// needs escaping.
fn three_states() -> Dfa {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let a = ab.literal(ab.fluent("a").unwrap(), true);
    let b = ab.literal(ab.fluent("b").unwrap(), true);
    let mut d = Dfa::new(ab.clone(), 3, StateId(0));
    d.add_edge(StateId(0), a.and(&b), StateId(2));
    d.add_edge(StateId(0), a.and_not(&b), StateId(1));
    d.add_edge(StateId(0), a.not(), StateId(0));
    d.add_edge(StateId(1), a.not().or(&b), StateId(2));
    d.add_edge(StateId(1), a.and_not(&b), StateId(1));
    d.add_edge(StateId(2), ab.tt(), StateId(2));
    d.set_accepting(StateId(1), true);
    d.set_state_names(vec!["p".into(), "q".into(), "say \"hi\"".into()]);
    d.validate().unwrap();
    d
}

fn random_dfa(ab: &Arc<Alphabet>, rng: &mut Pcg64, max_states: usize) -> Dfa {
    let n = rng.random_range(1..=max_states);
    let mut d = Dfa::new(ab.clone(), n, StateId(rng.random_range(0..n) as u32));
    for s in 0..n {
        let mut parts = vec![ab.tt()];
        for _ in 0..rng.random_range(0..6) {
            let i = rng.random_range(0..parts.len());
            let mut cube = ab.literal(
                FluentId(rng.random_range(0..ab.len()) as u16),
                rng.random_bool(0.5),
            );
            if rng.random_bool(0.3) {
                cube = cube.and(&ab.literal(
                    FluentId(rng.random_range(0..ab.len()) as u16),
                    rng.random_bool(0.5),
                ));
            }
            let (inside, outside) = (parts[i].and(&cube), parts[i].and_not(&cube));
            if !inside.is_false() && !outside.is_false() {
                parts[i] = inside;
                parts.push(outside);
            }
        }
        for p in parts {
            d.add_edge(StateId(s as u32), p, StateId(rng.random_range(0..n) as u32));
        }
        d.set_accepting(StateId(s as u32), rng.random_bool(0.4));
    }
    if rng.random_bool(0.5) {
        d.set_state_names((0..n).map(|i| format!("q{i} \"x\" \\ y")).collect());
    }
    d.validate()
        .expect("the generator builds complete deterministic DFAs");
    d
}

fn letters(fluents: usize) -> Vec<Vec<bool>> {
    (0..1u32 << fluents)
        .map(|bits| (0..fluents).map(|i| bits >> i & 1 == 1).collect())
        .collect()
}

// ---------------------------------------------------------------------------------------------
// DOT

#[test]
fn dot_of_eventually_a() {
    let expected = "\
digraph \"dfa\" {
  rankdir=LR;
  node [shape=circle];
  init [label=\"\", shape=point, style=invis];
  init -> 0;
  0 [label=\"0\"];
  1 [label=\"1\", shape=doublecircle];
  0 -> 0 [label=\"!a\"];
  0 -> 1 [label=\"a\"];
  1 -> 1 [label=\"true\"];
}
";
    assert_eq!(to_dot(&eventually_a()), expected);
}

// The guard `!a | b` is printed with its cubes in the order of biodivine's optimized DNF,
// `b | !a`: checked by hand to be a minimal cover of the guard, so either order is right.
#[test]
fn dot_of_three_named_states() {
    let expected = r#"digraph "dfa" {
  rankdir=LR;
  node [shape=circle];
  init [label="", shape=point, style=invis];
  init -> 0;
  0 [label="0", tooltip="p"];
  1 [label="1", shape=doublecircle, tooltip="q"];
  2 [label="2", tooltip="say \"hi\""];
  0 -> 2 [label="a & b"];
  0 -> 1 [label="a & !b"];
  0 -> 0 [label="!a"];
  1 -> 2 [label="b | !a"];
  1 -> 1 [label="a & !b"];
  2 -> 2 [label="true"];
}
"#;
    assert_eq!(to_dot(&three_states()), expected);
}

#[test]
fn dot_escapes_names() {
    let ab = Arc::new(Alphabet::new(["x\"y\\z"]).unwrap());
    let f = ab.literal(FluentId(0), true);
    let mut d = Dfa::new(ab.clone(), 2, StateId(0));
    d.add_edge(StateId(0), f.clone(), StateId(1));
    d.add_edge(StateId(0), f.not(), StateId(0));
    d.add_edge(StateId(1), ab.tt(), StateId(1));
    d.set_state_names(vec!["line\nbreak".into(), "tab\t".into()]);
    let dot = to_dot(&d);
    // DOT double-quoted strings escape `"` and `\`; a newline becomes the escape `\n`.
    assert!(dot.contains(r#"0 -> 1 [label="x\"y\\z"];"#), "{dot}");
    assert!(dot.contains(r#"0 -> 0 [label="!x\"y\\z"];"#), "{dot}");
    assert!(dot.contains(r#"tooltip="line\nbreak""#), "{dot}");
}

// ---------------------------------------------------------------------------------------------
// HOA

#[test]
fn hoa_of_eventually_a() {
    let expected = r#"HOA: v1
tool: "bolt"
name: "DFA over finite words: a word is accepted iff its run ends in a state of set 0"
States: 2
Start: 0
AP: 1 "a"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc deterministic complete
--BODY--
State: 0
[!0] 0
[0] 1
State: 1 {0}
[t] 1
--END--
"#;
    assert_eq!(to_hoa(&eventually_a()), expected);
}

// Cube order of `!a | b` as in `dot_of_three_named_states`.
#[test]
fn hoa_of_three_named_states() {
    let expected = r#"HOA: v1
tool: "bolt"
name: "DFA over finite words: a word is accepted iff its run ends in a state of set 0"
States: 3
Start: 0
AP: 2 "a" "b"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc deterministic complete
--BODY--
State: 0 "p"
[0&1] 2
[0&!1] 1
[!0] 0
State: 1 "q" {0}
[1 | !0] 2
[0&!1] 1
State: 2 "say \"hi\""
[t] 2
--END--
"#;
    assert_eq!(to_hoa(&three_states()), expected);
}

/// A label expression of HOA: `t`, `f`, AP numbers, `!`, `&`, `|`, parentheses.
struct LabelParser<'a> {
    chars: Vec<char>,
    pos: usize,
    letter: &'a [bool],
}

impl LabelParser<'_> {
    fn peek(&mut self) -> Option<char> {
        while self.chars.get(self.pos) == Some(&' ') {
            self.pos += 1;
        }
        self.chars.get(self.pos).copied()
    }
    fn expr(&mut self) -> bool {
        let mut v = self.term();
        while self.peek() == Some('|') {
            self.pos += 1;
            v |= self.term();
        }
        v
    }
    fn term(&mut self) -> bool {
        let mut v = self.factor();
        while self.peek() == Some('&') {
            self.pos += 1;
            v &= self.factor();
        }
        v
    }
    fn factor(&mut self) -> bool {
        match self.peek() {
            Some('!') => {
                self.pos += 1;
                !self.factor()
            }
            Some('(') => {
                self.pos += 1;
                let v = self.expr();
                assert_eq!(self.peek(), Some(')'));
                self.pos += 1;
                v
            }
            Some('t') => {
                self.pos += 1;
                true
            }
            Some('f') => {
                self.pos += 1;
                false
            }
            Some(c) if c.is_ascii_digit() => {
                let start = self.pos;
                while self.chars.get(self.pos).is_some_and(char::is_ascii_digit) {
                    self.pos += 1;
                }
                let n: usize = self.chars[start..self.pos]
                    .iter()
                    .collect::<String>()
                    .parse()
                    .unwrap();
                self.letter[n]
            }
            other => panic!("unexpected {other:?} in label"),
        }
    }
}

fn eval_label(label: &str, letter: &[bool]) -> bool {
    let mut p = LabelParser {
        chars: label.chars().collect(),
        pos: 0,
        letter,
    };
    let v = p.expr();
    assert_eq!(p.peek(), None, "trailing text in label {label}");
    v
}

/// A parsed HOA automaton: start, AP count, per state (accepting, [(label, target)]).
struct Hoa {
    start: usize,
    aps: usize,
    states: Vec<(bool, Vec<(String, usize)>)>,
}

fn read_hoa(text: &str) -> Hoa {
    let (header, body) = text.split_once("--BODY--\n").expect("a body");
    let body = body.strip_suffix("--END--\n").expect("an end");
    let field = |name: &str| {
        header
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .unwrap_or_else(|| panic!("no {name}"))
            .trim()
            .to_owned()
    };
    let n: usize = field("States:").parse().unwrap();
    let start: usize = field("Start:").parse().unwrap();
    let aps: usize = field("AP:").split(' ').next().unwrap().parse().unwrap();
    assert_eq!(field("Acceptance:"), "1 Inf(0)");
    let mut states: Vec<(bool, Vec<(String, usize)>)> = Vec::new();
    for line in body.lines() {
        if let Some(rest) = line.strip_prefix("State: ") {
            let id: usize = rest.split(' ').next().unwrap().parse().unwrap();
            assert_eq!(id, states.len(), "states in order");
            states.push((rest.ends_with("{0}"), Vec::new()));
        } else {
            let (label, target) = line.strip_prefix('[').unwrap().split_once("] ").unwrap();
            states
                .last_mut()
                .unwrap()
                .1
                .push((label.to_owned(), target.parse().unwrap()));
        }
    }
    assert_eq!(states.len(), n);
    Hoa { start, aps, states }
}

#[test]
fn hoa_reads_back_to_the_same_automaton() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(23);
    for _ in 0..40 {
        let d = random_dfa(&ab, &mut rng, 6);
        let hoa = read_hoa(&to_hoa(&d));
        assert_eq!(hoa.start, d.initial().index());
        assert_eq!(hoa.aps, 3);
        for s in d.states() {
            let (acc, edges) = &hoa.states[s.index()];
            assert_eq!(*acc, d.is_accepting(s));
            for l in letters(3) {
                let targets: Vec<usize> = edges
                    .iter()
                    .filter(|(g, _)| eval_label(g, &l))
                    .map(|&(_, t)| t)
                    .collect();
                assert_eq!(
                    targets,
                    vec![d.step(s, &l).index()],
                    "state {} letter {l:?}",
                    s.0
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// MONA

#[test]
fn mona_of_eventually_a() {
    // Dummy state 0 leads to bolt's state 0 = MONA state 1. Nodes in export order: the dummy's
    // leaf 1 (#0); state 1's test of a (#1) with true child leaf 2 (#2) and false child leaf 1;
    // state 2 is leaf 2.
    let expected = "\
MONA DFA
number of variables: 1
variables: a
orders: 2
states: 3
initial: 0
bdd nodes: 3
final: 0 -1 1
behaviour: 0 1 2
bdd:
 -1 1 0
 0 0 2
 -1 2 0
end
";
    assert_eq!(to_mona(&eventually_a()).unwrap(), expected);
}

#[test]
fn mona_of_three_states_shares_nodes() {
    // MONA states 1, 2, 3 are bolt's 0, 1, 2. State 1: a? (#1) → true: b? (#2) → true: leaf 3
    // (#3), false: leaf 2 (#4); false: leaf 1 (#0). State 2: a? (#5) → true: the same b? node
    // #2, false: leaf 3. State 3: leaf 3.
    let expected = "\
MONA DFA
number of variables: 2
variables: a b
orders: 2 2
states: 4
initial: 0
bdd nodes: 6
final: 0 -1 1 -1
behaviour: 0 1 5 3
bdd:
 -1 1 0
 0 0 2
 1 4 3
 -1 3 0
 -1 2 0
 0 3 2
end
";
    assert_eq!(to_mona(&three_states()).unwrap(), expected);
}

/// A MONA DFA read back: statuses, roots, nodes `(var, lo, hi)` with var -1 for leaves.
struct Mona {
    statuses: Vec<i32>,
    roots: Vec<usize>,
    nodes: Vec<(i64, usize, usize)>,
}

fn read_mona(text: &str) -> Mona {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("MONA DFA"));
    let mut field = |name: &str| {
        lines
            .next()
            .unwrap()
            .strip_prefix(name)
            .unwrap()
            .trim()
            .to_owned()
    };
    let nvars: usize = field("number of variables:").parse().unwrap();
    assert_eq!(field("variables:").split_whitespace().count(), nvars);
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
    let mut table = Vec::new();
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
    Mona {
        statuses,
        roots,
        nodes: table,
    }
}

impl Mona {
    fn step(&self, state: usize, letter: &[bool]) -> usize {
        let mut n = self.roots[state];
        let mut last_var = -1;
        loop {
            let (var, lo, hi) = self.nodes[n];
            if var == -1 {
                return lo;
            }
            assert!(var > last_var, "variables increase along paths");
            last_var = var;
            n = if letter[var as usize] { hi } else { lo };
        }
    }
}

#[test]
fn mona_output_runs_like_the_dfa() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(29);
    for _ in 0..40 {
        let d = random_dfa(&ab, &mut rng, 6);
        let m = read_mona(&to_mona(&d).unwrap());
        assert_eq!(m.statuses.len(), d.num_states() + 1);
        assert_eq!(m.statuses[0], 0);
        // Reduced and shared: no redundant test, no duplicate node.
        let mut seen = std::collections::HashSet::new();
        for &(var, lo, hi) in &m.nodes {
            assert!(var == -1 || lo != hi);
            assert!(seen.insert((var, lo, hi)), "duplicate node");
        }
        for l in letters(3) {
            // The dummy state ignores its letter and leads to bolt's initial state.
            assert_eq!(m.step(0, &l), d.initial().index() + 1);
            for s in d.states() {
                assert_eq!(m.step(s.index() + 1, &l), d.step(s, &l).index() + 1);
            }
        }
        for s in d.states() {
            assert_eq!(
                m.statuses[s.index() + 1],
                if d.is_accepting(s) { 1 } else { -1 }
            );
        }
    }
}

#[test]
fn mona_rejects_names_it_cannot_write() {
    let ab = Arc::new(Alphabet::new(["a b"]).unwrap());
    let mut d = Dfa::new(ab.clone(), 1, StateId(0));
    d.add_edge(StateId(0), ab.tt(), StateId(0));
    assert_eq!(
        to_mona(&d).unwrap_err(),
        ExportError::MonaName("a b".into())
    );
}

#[test]
fn mona_rejects_incomplete_states() {
    let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    let mut d = Dfa::new(ab.clone(), 1, StateId(0));
    d.add_edge(StateId(0), ab.literal(FluentId(0), true), StateId(0));
    assert_eq!(
        to_mona(&d).unwrap_err(),
        ExportError::Invalid(InvalidDfa::Incomplete(0))
    );
}

// ---------------------------------------------------------------------------------------------
// Stats

#[test]
fn stats_of_eventually_a() {
    // Guards !a and a have one decision node and two terminals each, true has two terminals.
    let s = stats(&eventually_a(), 0.25);
    assert_eq!(
        (s.states, s.accepting, s.edges, s.bdd_nodes, s.fluents),
        (2, 1, 3, 8, 1)
    );
    assert_eq!(
        s.to_string(),
        r#"{"states":2,"accepting":1,"edges":3,"bdd_nodes":8,"fluents":1,"seconds":0.25}"#
    );
}

// ---------------------------------------------------------------------------------------------
// JSON

fn assert_same_dfa(x: &Dfa, y: &Dfa) {
    assert_eq!(x.alphabet().names(), y.alphabet().names());
    assert_eq!(x.num_states(), y.num_states());
    assert_eq!(x.initial(), y.initial());
    for s in x.states() {
        assert_eq!(x.is_accepting(s), y.is_accepting(s));
        assert_eq!(x.state_name(s), y.state_name(s));
        let (ex, ey) = (x.edges(s), y.edges(s));
        assert_eq!(ex.len(), ey.len());
        for (a, b) in ex.iter().zip(ey) {
            assert_eq!(a.target, b.target);
            assert!(a.guard.iff(&b.guard).is_true(), "same function");
            assert_eq!(a.guard, b.guard, "same BDD");
        }
    }
}

#[test]
fn json_of_eventually_a_has_the_documented_shape() {
    let value: serde_json::Value = serde_json::from_str(&to_json(&eventually_a())).unwrap();
    let expected = serde_json::json!({
        "format": "bolt-dfa",
        "version": 1,
        "fluents": ["a"],
        "initial": 0,
        "accepting": [1],
        "states": [
            {"id": 0, "edges": [{"target": 0, "guard": [{"a": false}]}, {"target": 1, "guard": [{"a": true}]}]},
            {"id": 1, "edges": [{"target": 1, "guard": [{}]}]}
        ]
    });
    assert_eq!(value, expected);
}

#[test]
fn json_round_trips_random_dfas() {
    let mut rng = Pcg64::seed_from_u64(31);
    for fluents in [
        &["a"][..],
        &["a", "b", "c"],
        &["x y", "\"q\"", "é", "p0", "p1"],
    ] {
        let ab = Arc::new(Alphabet::new(fluents).unwrap());
        for _ in 0..30 {
            let d = random_dfa(&ab, &mut rng, 7);
            let text = to_json(&d);
            let back = from_json(&text).unwrap();
            assert_same_dfa(&d, &back);
            assert_eq!(to_json(&back), text, "writing is deterministic");
        }
    }
    assert_same_dfa(
        &three_states(),
        &from_json(&to_json(&three_states())).unwrap(),
    );
}

fn doc(fluents: &str, initial: &str, accepting: &str, states: &str) -> String {
    format!(
        r#"{{"format": "bolt-dfa", "version": 1, "fluents": {fluents}, "initial": {initial},
            "accepting": {accepting}, "states": {states}}}"#
    )
}

#[test]
fn json_errors_are_typed() {
    let ok_states = r#"[{"id": 0, "edges": [{"target": 0, "guard": [{}]}]}]"#;
    assert!(from_json(&doc(r#"["a"]"#, "0", "[0]", ok_states)).is_ok());
    let cases: Vec<(String, ExportError)> = vec![
        (
            doc(
                r#"["a"]"#,
                "0",
                "[]",
                r#"[{"id": 0, "edges": [{"target": 0, "guard": [{"b": true}]}]}]"#,
            ),
            ExportError::UnknownFluent {
                state: 0,
                fluent: "b".into(),
            },
        ),
        (
            doc(
                r#"["a"]"#,
                "0",
                "[]",
                r#"[{"id": 0, "edges": [{"target": 3, "guard": [{}]}]}]"#,
            ),
            ExportError::BadState(3),
        ),
        (
            doc(r#"["a"]"#, "1", "[]", ok_states),
            ExportError::BadState(1),
        ),
        (
            doc(r#"["a"]"#, "0", "[7]", ok_states),
            ExportError::BadState(7),
        ),
        (
            doc(
                r#"["a"]"#,
                "0",
                "[]",
                r#"[{"id": 5, "edges": [{"target": 0, "guard": [{}]}]}]"#,
            ),
            ExportError::BadState(5),
        ),
        (
            doc(r#"["a"]"#, "0", "[]", "[]"),
            ExportError::Invalid(InvalidDfa::NoStates),
        ),
        (
            doc(
                r#"["a", "b"]"#,
                "0",
                "[]",
                r#"[{"id": 0, "edges": [{"target": 0, "guard": [{"a": true}]}, {"target": 1, "guard": [{"b": true}, {"a": false}]}]},
                    {"id": 1, "edges": [{"target": 1, "guard": [{}]}]}]"#,
            ),
            ExportError::Invalid(InvalidDfa::Overlap(0, 0, 1)),
        ),
        (
            doc(
                r#"["a"]"#,
                "0",
                "[]",
                r#"[{"id": 0, "edges": [{"target": 0, "guard": [{"a": true}]}]}]"#,
            ),
            ExportError::Invalid(InvalidDfa::Incomplete(0)),
        ),
        (
            doc(
                r#"["a"]"#,
                "0",
                "[]",
                r#"[{"id": 0, "edges": [{"target": 0, "guard": []}]}]"#,
            ),
            ExportError::EmptyGuard(0),
        ),
        (
            doc(
                r#"["a"]"#,
                "0",
                "[]",
                r#"[{"id": 0, "name": "x", "edges": [{"target": 1, "guard": [{}]}]}, {"id": 1, "edges": [{"target": 1, "guard": [{}]}]}]"#,
            ),
            ExportError::PartialNames,
        ),
        (
            doc(r#"["a", "a"]"#, "0", "[]", ok_states),
            ExportError::Alphabet(bolt::alphabet::AlphabetError::Duplicate("a".into())),
        ),
        (
            r#"{"format": "hoa", "version": 1}"#.into(),
            ExportError::Format("hoa".into()),
        ),
        (
            r#"{"format": "bolt-dfa", "version": 2}"#.into(),
            ExportError::Version(2),
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(from_json(&text).unwrap_err(), expected, "{text}");
    }
    for bad in [
        "",
        "[]",
        "{",
        r#"{"version": 1}"#,
        r#"{"format": "bolt-dfa"}"#,
        r#"{"format": "bolt-dfa", "version": 1}"#,
        &doc(r#"["a"]"#, "-1", "[]", ok_states),
        &doc(
            r#"["a"]"#,
            "0",
            "[]",
            r#"[{"id": 0, "extra": 1, "edges": []}]"#,
        ),
        &doc(
            r#"["a"]"#,
            "0",
            "[]",
            r#"[{"id": 0, "edges": [{"target": 0, "guard": [{"a": 1}]}]}]"#,
        ),
    ] {
        assert!(matches!(from_json(bad), Err(ExportError::Json(_))), "{bad}");
    }
}

proptest! {
    #[test]
    fn from_json_never_panics_on_arbitrary_text(text in "\\PC*") {
        let _ = from_json(&text);
    }

    #[test]
    fn from_json_never_panics_on_damaged_documents(cut in 0usize..2000, pos in 0usize..2000, c in any::<char>()) {
        let text = to_json(&three_states());
        let mut chars: Vec<char> = text.chars().collect();
        let pos = pos % chars.len();
        chars[pos] = c;
        chars.truncate(chars.len() - cut % chars.len());
        let damaged: String = chars.into_iter().collect();
        if let Ok(d) = from_json(&damaged) {
            prop_assert!(d.validate().is_ok());
        }
    }
}
