//! Every export of random formulas, read back and checked language-equal to the translated DFA
//! with the product's equivalence check: HOA, MONA and DOT by the readers of `common` (written
//! from the format descriptions), JSON by `from_json` (which must give an equal DFA); the corpus
//! formulas and the known-size rows go through the same round trips in `tests/matrix.rs`.
//! Documents of several automata (a spec's formulas) likewise. And what the exports and
//! statistics must not do: build a per-edge guard.

mod common;

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::automaton::Dfa;
use bolt::export::{
    DotSet, JsonSet, read_automata, stats, to_json, write_hoa_named, write_json, write_mona,
};
use bolt::product::equivalent;
use bolt::scale::Family;
use bolt::syntax::random::{RandomConfig, random_formula};
use bolt::syntax::{Arena, Formula};
use bolt::translate::{TranslateConfig, TranslateError, Translator, translate};
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// Each export of `dfa` read back is the same language (JSON: the same DFA).
fn check_exports(dfa: &Dfa, what: &str) {
    for format in common::EXPORTS {
        let back = common::read_back(format, dfa).unwrap();
        if format == "json" {
            assert_eq!(&back, dfa, "JSON of {what} reads back to an equal DFA");
        }
        assert_eq!(
            equivalent(&back, dfa).unwrap(),
            None,
            "{format} of {what} read back accepts another language"
        );
    }
}

#[test]
fn random_formulas_export_and_read_back() {
    let mut rng = Pcg64::seed_from_u64(71);
    let config = RandomConfig {
        atoms: 4,
        max_depth: 5,
        ..RandomConfig::default()
    };
    let mut checked = 0;
    for _ in 0..150 {
        let mut arena = Arena::new();
        let f = random_formula(&mut arena, &mut rng, &config);
        let names: Vec<String> = (0..config.atoms).map(|k| format!("p{k}")).collect();
        let ab = Arc::new(Alphabet::new(&names).unwrap());
        let dfa = match Translator::new(TranslateConfig::default())
            .alphabet(ab.clone())
            .translate(&arena, f)
            .map(|t| t.dfa)
        {
            Ok(d) => d,
            Err(TranslateError::FutureUnderPast) => continue,
            Err(e) => panic!("{e}"),
        };
        check_exports(&dfa, &format!("random formula #{}", f.index()));
        checked += 1;
    }
    assert!(checked > 60, "only {checked} formulas translated");
}

#[test]
fn documents_of_several_automata_read_back() {
    let automata = common::spec_dfas(include_str!("../specs/minecraft.bolt"));
    assert!(automata.len() >= 3);
    // JSON: one set document, names, rewards and DFAs in order.
    let mut out = Vec::new();
    let mut set = JsonSet::new(&mut out).unwrap();
    for (name, reward, d) in &automata {
        set.add(name, Some(*reward), d).unwrap();
    }
    set.finish().unwrap();
    let text = String::from_utf8(out).unwrap();
    serde_json::from_str::<serde_json::Value>(&text).expect("one valid JSON document");
    let back = read_automata(&text).unwrap();
    assert_eq!(back.len(), automata.len());
    for (b, (name, reward, d)) in back.iter().zip(&automata) {
        assert_eq!((&b.name, b.reward), (name, Some(*reward)));
        assert_eq!(&b.dfa, d);
    }
    // HOA: a stream of automata, each named.
    let mut out = Vec::new();
    for (name, _, d) in &automata {
        write_hoa_named(&mut out, d, Some(name)).unwrap();
    }
    let text = String::from_utf8(out).unwrap();
    let parts: Vec<&str> = text.split_inclusive("--END--\n").collect();
    assert_eq!(parts.len(), automata.len());
    for (part, (name, _, d)) in parts.iter().zip(&automata) {
        assert!(part.contains(&format!("name: \"{name}: DFA over finite words")));
        let back = common::read_hoa(part, d.alphabet());
        assert_eq!(equivalent(&back, d).unwrap(), None);
    }
    // DOT: one graph, a cluster per automaton.
    let mut out = Vec::new();
    let mut set = DotSet::new(&mut out).unwrap();
    for (name, _, d) in &automata {
        set.add(name, d).unwrap();
    }
    set.finish().unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text.matches("digraph").count(), 1);
    for (k, (name, _, d)) in automata.iter().enumerate() {
        assert!(text.contains(&format!("label=\"{name}\";")));
        let back = common::read_dot(&text, d.alphabet(), Some(k));
        assert_eq!(equivalent(&back, d).unwrap(), None, "cluster {k}");
    }
    // A single-DFA document reads as one automaton named `formula`.
    let single = read_automata(&to_json(&automata[0].2)).unwrap();
    assert_eq!((single.len(), single[0].name.as_str()), (1, "formula"));
}

/// gf_resp n = 12: G(p_i → F q_i) for i = 1..12.
fn gf_resp_12() -> Dfa {
    let mut arena = Arena::new();
    let f: Formula = Family::GfResp.build(&mut arena, 12, 0);
    translate(&arena, f, &TranslateConfig::default()).unwrap()
}

#[test]
fn statistics_json_and_mona_of_gf_resp_12_build_no_guard() {
    let dfa = gf_resp_12();
    let s = stats(&dfa, 0.0);
    // The states are the sets of pending requests, plus the initial state (the empty trace is
    // rejected, unlike the empty pending set); from every state each request i can end up
    // pending (p_i & !q_i, or !q_i when pending) or not, independently: 2^12 targets each.
    assert_eq!(s.states, 4097);
    assert_eq!(s.edges, Some(4097 * 4096));
    assert_eq!(s.diagram_nodes, dfa.diagram_nodes());
    write_json(&mut std::io::sink(), &dfa).unwrap();
    write_mona(&mut std::io::sink(), &dfa).unwrap();
    assert_eq!(dfa.guards_built(), 0, "no guard was built");
}
