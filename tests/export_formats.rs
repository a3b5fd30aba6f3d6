//! Exports: golden DOT / HOA / MONA / JSON / stats text written by hand from the format
//! descriptions (edges in the order a low-first walk of each state's diagram meets them), JSON
//! round trips on random DFAs, the test-side readers of `common` on random DFAs, and the typed
//! errors of reading JSON (versions 1 and 2).

mod common;

use std::sync::Arc;

use bolt::alphabet::{Alphabet, FluentId};
use bolt::automaton::{Dfa, InvalidDfa, StateId};
use bolt::export::{ExportError, from_json, stats, to_dot, to_hoa, to_json, to_mona};
use bolt::product::equivalent;
use common::{read_hoa, read_mona};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// "Eventually a": 0 waits (`!a` loops, `a` moves on), 1 accepts forever.
fn eventually_a() -> Dfa {
    let ab = Arc::new(Alphabet::new(["a"]).unwrap());
    let a = ab.literal(ab.fluent("a").unwrap(), true);
    let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
    d.add_edge(StateId(0), a.not(), StateId(0));
    d.add_edge(StateId(0), a, StateId(1));
    d.add_edge(StateId(1), ab.tt(), StateId(1));
    d.set_accepting(StateId(1), true);
    d.build().unwrap()
}

/// Three named states over a, b: 0 goes to 2 on `a & b`, to 1 on `a & !b`, stays on `!a`;
/// 1 (accepting) goes to 2 on `!a | b` and stays on `a & !b`; 2 is a rejecting sink whose name
/// needs escaping.
fn three_states() -> Dfa {
    let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
    let a = ab.literal(ab.fluent("a").unwrap(), true);
    let b = ab.literal(ab.fluent("b").unwrap(), true);
    let mut d = Dfa::builder(ab.clone(), 3, StateId(0));
    d.add_edge(StateId(0), a.and(&b), StateId(2));
    d.add_edge(StateId(0), a.and_not(&b), StateId(1));
    d.add_edge(StateId(0), a.not(), StateId(0));
    d.add_edge(StateId(1), a.not().or(&b), StateId(2));
    d.add_edge(StateId(1), a.and_not(&b), StateId(1));
    d.add_edge(StateId(2), ab.tt(), StateId(2));
    d.set_accepting(StateId(1), true);
    d.set_state_names(vec!["p".into(), "q".into(), "say \"hi\"".into()]);
    d.build().unwrap()
}

fn random_dfa(ab: &Arc<Alphabet>, rng: &mut Pcg64, max_states: usize) -> Dfa {
    let n = rng.random_range(1..=max_states);
    let mut d = Dfa::builder(ab.clone(), n, StateId(rng.random_range(0..n) as u32));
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
    d.build()
        .expect("the generator builds complete deterministic DFAs")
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

// State 0's diagram tests a (false: 0) and then b (false: 1, true: 2); state 1's tests a
// (false: 2) and then the same b node. Target 2 of state 1 is reached by two paths, `!a` and
// `a & b`; its label keeps `b` without `a` since `!a` already covers the other half.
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
  0 -> 0 [label="!a"];
  0 -> 1 [label="a & !b"];
  0 -> 2 [label="a & b"];
  1 -> 2 [label="!a | b"];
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
    let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
    d.add_edge(StateId(0), f.clone(), StateId(1));
    d.add_edge(StateId(0), f.not(), StateId(0));
    d.add_edge(StateId(1), ab.tt(), StateId(1));
    d.set_state_names(vec!["line\nbreak".into(), "tab\t".into()]);
    let dot = to_dot(&d.build().unwrap());
    // DOT double-quoted strings escape `"` and `\`; a newline becomes the escape `\n`.
    assert!(dot.contains(r#"0 -> 1 [label="x\"y\\z"];"#), "{dot}");
    assert!(dot.contains(r#"0 -> 0 [label="!x\"y\\z"];"#), "{dot}");
    assert!(dot.contains(r#"tooltip="line\nbreak""#), "{dot}");
}

#[test]
fn dot_reads_back_to_the_same_language() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(19);
    for _ in 0..40 {
        let d = random_dfa(&ab, &mut rng, 6);
        let back = common::read_dot(&to_dot(&d), &ab, None);
        assert_eq!(equivalent(&back, &d).unwrap(), None);
        assert_eq!(back.initial(), d.initial());
        for s in d.states() {
            assert_eq!(back.is_accepting(s), d.is_accepting(s));
            for l in common::letters(3) {
                assert_eq!(back.step(s, &l), d.step(s, &l));
            }
        }
    }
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

// Edge order and labels as in `dot_of_three_named_states`.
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
[!0] 0
[0&!1] 1
[0&1] 2
State: 1 "q" {0}
[!0 | 1] 2
[0&!1] 1
State: 2 "say \"hi\""
[t] 2
--END--
"#;
    assert_eq!(to_hoa(&three_states()), expected);
}

#[test]
fn hoa_reads_back_to_the_same_automaton() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(23);
    for _ in 0..40 {
        let d = random_dfa(&ab, &mut rng, 6);
        let back = read_hoa(&to_hoa(&d), &ab);
        assert_eq!(equivalent(&back, &d).unwrap(), None);
        assert_eq!(back.initial(), d.initial());
        for s in d.states() {
            assert_eq!(back.is_accepting(s), d.is_accepting(s));
            for l in common::letters(3) {
                assert_eq!(
                    back.step(s, &l),
                    d.step(s, &l),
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

#[test]
fn mona_output_runs_like_the_dfa() {
    let ab = Arc::new(Alphabet::new(["a", "b", "c"]).unwrap());
    let mut rng = Pcg64::seed_from_u64(29);
    for _ in 0..40 {
        let d = random_dfa(&ab, &mut rng, 6);
        let back = read_mona(&to_mona(&d).unwrap(), &ab);
        assert_eq!(equivalent(&back, &d).unwrap(), None);
        assert_eq!(back.initial(), d.initial());
        for s in d.states() {
            assert_eq!(back.is_accepting(s), d.is_accepting(s));
            for l in common::letters(3) {
                assert_eq!(back.step(s, &l), d.step(s, &l));
            }
        }
    }
}

#[test]
fn mona_rejects_names_it_cannot_write() {
    let ab = Arc::new(Alphabet::new(["a b"]).unwrap());
    let mut d = Dfa::builder(ab.clone(), 1, StateId(0));
    d.add_edge(StateId(0), ab.tt(), StateId(0));
    assert_eq!(
        to_mona(&d.build().unwrap()).unwrap_err(),
        ExportError::MonaName("a b".into())
    );
}

// ---------------------------------------------------------------------------------------------
// Stats

#[test]
fn stats_of_eventually_a() {
    // Three edges (0 → 0, 0 → 1, 1 → 1); the diagram is one test of a, in state 0.
    let d = eventually_a();
    let s = stats(&d, 0.25);
    assert_eq!(
        (s.states, s.accepting, s.edges, s.diagram_nodes, s.fluents),
        (2, 1, Some(3), 1, 1)
    );
    assert_eq!(
        s.to_string(),
        r#"{"states":2,"accepting":1,"edges":3,"diagram_nodes":1,"fluents":1,"seconds":0.25}"#
    );
    assert_eq!(d.guards_built(), 0, "statistics build no guard");
}

// ---------------------------------------------------------------------------------------------
// JSON

#[test]
fn json_of_eventually_a_has_the_documented_shape() {
    // State 0's root is node 0 (a: false to state 0, reference -1; true to state 1, -2);
    // state 1's root is state 1 itself (-2).
    let expected = r#"{
  "format": "bolt-dfa",
  "version": 2,
  "fluents": ["a"],
  "initial": 0,
  "accepting": [false, true],
  "roots": [0, -2],
  "nodes": [
    [0, -1, -2]
  ]
}
"#;
    assert_eq!(to_json(&eventually_a()), expected);
    let names = three_states();
    let text = to_json(&names);
    assert!(
        text.contains(r#""names": ["p", "q", "say \"hi\""],"#),
        "{text}"
    );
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
            assert_eq!(back, d);
            assert_eq!(back.diagram_nodes(), d.diagram_nodes());
            for s in d.states() {
                assert_eq!(back.state_name(s), d.state_name(s));
                assert_eq!(back.edges(s), d.edges(s), "same guards, same order");
            }
            assert_eq!(to_json(&back), text, "writing is deterministic");
        }
    }
    assert_eq!(
        from_json(&to_json(&three_states())).unwrap(),
        three_states()
    );
}

/// A version-2 document with these fields (as JSON texts).
fn doc2(fluents: &str, initial: &str, accepting: &str, roots: &str, nodes: &str) -> String {
    format!(
        r#"{{"format": "bolt-dfa", "version": 2, "fluents": {fluents}, "initial": {initial},
            "accepting": {accepting}, "roots": {roots}, "nodes": {nodes}}}"#
    )
}

#[test]
fn json_version_2_reduces_and_shares_what_it_reads() {
    // Node 1 repeats node 0 and node 2 tests a with equal children: reading gives the one
    // node of `eventually_a` (roots 0 and 1 both name it), and node 2 is dropped.
    let text = doc2(
        r#"["a"]"#,
        "0",
        "[false, true]",
        "[1, -2]",
        "[[0, -1, -2], [0, -1, -2], [0, -1, -1]]",
    );
    assert_eq!(from_json(&text).unwrap(), eventually_a());
    assert_eq!(from_json(&text).unwrap().diagram_nodes(), 1);
}

fn doc(fluents: &str, initial: &str, accepting: &str, states: &str) -> String {
    format!(
        r#"{{"format": "bolt-dfa", "version": 1, "fluents": {fluents}, "initial": {initial},
            "accepting": {accepting}, "states": {states}}}"#
    )
}

#[test]
fn json_version_1_is_still_read() {
    let text = doc(
        r#"["a"]"#,
        "0",
        "[1]",
        r#"[{"id": 0, "edges": [{"target": 0, "guard": [{"a": false}]}, {"target": 1, "guard": [{"a": true}]}]},
            {"id": 1, "edges": [{"target": 1, "guard": [{}]}]}]"#,
    );
    assert_eq!(from_json(&text).unwrap(), eventually_a());
}

#[test]
fn json_errors_are_typed() {
    let ok_states = r#"[{"id": 0, "edges": [{"target": 0, "guard": [{}]}]}]"#;
    assert!(from_json(&doc(r#"["a"]"#, "0", "[0]", ok_states)).is_ok());
    assert!(from_json(&doc2(r#"["a"]"#, "0", "[true]", "[-1]", "[]")).is_ok());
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
            r#"{"format": "bolt-dfa", "version": 3}"#.into(),
            ExportError::Version(3),
        ),
        (
            doc2(r#"["a"]"#, "0", "[]", "[]", "[]"),
            ExportError::Invalid(InvalidDfa::NoStates),
        ),
        (
            doc2(r#"["a"]"#, "2", "[true]", "[-1]", "[]"),
            ExportError::BadState(2),
        ),
        (
            doc2(r#"["a"]"#, "0", "[true]", "[-1, -1]", "[]"),
            ExportError::Length {
                field: "roots",
                found: 2,
                states: 1,
            },
        ),
        (
            doc2(r#"["a"]"#, "0", "[true]", "[-2]", "[]"),
            ExportError::BadRoot { state: 0, root: -2 },
        ),
        (
            doc2(r#"["a"]"#, "0", "[true]", "[1]", "[[0, -1, -1]]"),
            ExportError::BadRoot { state: 0, root: 1 },
        ),
        (
            doc2(r#"["a"]"#, "0", "[true]", "[0]", "[[1, -1, -1]]"),
            ExportError::BadNode {
                node: 0,
                problem: "tests a variable that is not a fluent",
            },
        ),
        (
            doc2(r#"["a"]"#, "0", "[true]", "[0]", "[[0, 0, -1]]"),
            ExportError::BadNode {
                node: 0,
                problem: "a child names neither an earlier node nor a state",
            },
        ),
        (
            doc2(r#"["a"]"#, "0", "[true]", "[0]", "[[0, -3, -1]]"),
            ExportError::BadNode {
                node: 0,
                problem: "a child names neither an earlier node nor a state",
            },
        ),
        (
            doc2(
                r#"["a", "b"]"#,
                "0",
                "[true, false]",
                "[1, -1]",
                "[[0, -1, -2], [1, 0, -1]]",
            ),
            ExportError::BadNode {
                node: 1,
                problem: "a child does not test a later fluent",
            },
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
        r#"{"format": "bolt-dfa", "version": 2}"#,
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
        &doc2(r#"["a"]"#, "0", "[1]", "[-1]", "[]"),
        &doc2(r#"["a"]"#, "0", "[true]", "[-1]", "[[0, -1]]"),
    ] {
        assert!(matches!(from_json(bad), Err(ExportError::Json(_))), "{bad}");
    }
}

proptest! {
    #[test]
    fn from_json_never_panics_on_arbitrary_text(text in "\\PC*") {
        let _ = from_json(&text);
        let _ = bolt::export::read_automata(&text);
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
