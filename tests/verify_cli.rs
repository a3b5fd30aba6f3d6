//! `bolt sat`, `valid`, `equiv`, `implies` against the reference evaluator (`semantics`) on
//! random formulas, under both empty-trace modes: the trace each prints has the property it
//! claims (sat's witness satisfies F, valid's counterexample falsifies F, equiv's trace
//! separates F and G, implies' satisfies F and falsifies G), no shorter trace has it (every trace
//! over the two atoms is tried), and when a command says the property holds, no trace up to a
//! bound breaks it. Each trace written with `-o` (JSON Lines, CSV, flloat JSON in turn) is fed
//! to `bolt check`, which must give the verdicts it stands for. Exit codes and input errors too.

use std::path::{Path, PathBuf};
use std::process::Command;

use bolt::semantics::{EmptyTrace, holds};
use bolt::syntax::random::{RandomConfig, random_formula};
use bolt::syntax::{Arena, Atom, Dialect, Formula, print};
use rand::SeedableRng;

fn bolt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bolt"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bolt-verify-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Question {
    Sat,
    Valid,
    Equiv,
    Implies,
}

impl Question {
    fn command(self) -> &'static str {
        match self {
            Question::Sat => "sat",
            Question::Valid => "valid",
            Question::Equiv => "equiv",
            Question::Implies => "implies",
        }
    }

    /// Is `trace` evidence that the property fails (for sat: that it holds)?
    fn evidence(
        self,
        arena: &Arena,
        f: Formula,
        g: Formula,
        t: &[Vec<Atom>],
        m: EmptyTrace,
    ) -> bool {
        let (x, y) = (holds(arena, f, t, m), holds(arena, g, t, m));
        match self {
            Question::Sat => x,
            Question::Valid => !x,
            Question::Equiv => x != y,
            Question::Implies => x && !y,
        }
    }
}

/// Every trace of exactly `len` letters over `atoms`.
fn traces_of_length(atoms: &[Atom], len: usize) -> Vec<Vec<Vec<Atom>>> {
    let letters: Vec<Vec<Atom>> = (0..1usize << atoms.len())
        .map(|bits| {
            atoms
                .iter()
                .enumerate()
                .filter(|(i, _)| bits >> i & 1 == 1)
                .map(|(_, &a)| a)
                .collect()
        })
        .collect();
    let mut out = vec![Vec::new()];
    for _ in 0..len {
        out = out
            .into_iter()
            .flat_map(|t: Vec<Vec<Atom>>| {
                letters.iter().map(move |l| {
                    let mut t = t.clone();
                    t.push(l.clone());
                    t
                })
            })
            .collect();
    }
    out
}

const FORMATS: [&str; 3] = ["jsonl", "csv", "json"];

/// Lengths a formula speaks of: from 1 in standard LTLf, from 0 with the empty trace included.
fn first_length(mode: EmptyTrace) -> usize {
    usize::from(mode == EmptyTrace::Exclude)
}

#[test]
fn answers_agree_with_the_reference_evaluator_and_round_trip_through_check() {
    let dir = scratch("random");
    let mut rng = rand_pcg::Pcg64::seed_from_u64(19);
    // LTLf, LDLf and pure-past formulas (past operators over future ones do not translate).
    let family = |future, past, ldlf| RandomConfig {
        atoms: 2,
        max_depth: 3,
        future,
        past,
        ldlf,
    };
    let families = [
        family(true, false, false),
        family(false, false, true),
        family(false, true, false),
    ];
    let mut seen = [[0usize; 2]; 4];
    for case in 0..240 {
        let question = [
            Question::Sat,
            Question::Valid,
            Question::Equiv,
            Question::Implies,
        ][case % 4];
        let (mode, mode_name) = if case % 8 < 4 {
            (EmptyTrace::Exclude, "exclude")
        } else {
            (EmptyTrace::Include, "include")
        };
        let mut arena = Arena::new();
        let f = random_formula(&mut arena, &mut rng, &families[case % 3]);
        let g = random_formula(&mut arena, &mut rng, &families[case / 3 % 3]);
        // Parenthesised: a lone atom on the command line is read as a file name.
        let (ft, gt) = (
            format!("({})", print::to_string(&arena, f, Dialect::Default)),
            format!("({})", print::to_string(&arena, g, Dialect::Default)),
        );
        let file = dir.join(format!("w{case}.{}", FORMATS[case % 3]));
        let mut cmd = bolt();
        cmd.current_dir(&dir).arg(question.command()).arg(&ft);
        if matches!(question, Question::Equiv | Question::Implies) {
            cmd.arg(&gt);
        }
        let out = cmd
            .args(["--format", "json", "--empty-trace", mode_name, "-o"])
            .arg(&file)
            .output()
            .unwrap();
        let what = format!(
            "case {case}: {} `{ft}` `{gt}` ({mode_name})",
            question.command()
        );
        let answer: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{what}: {e}: {}", String::from_utf8_lossy(&out.stderr)));
        let holds_claimed = answer["holds"].as_bool().unwrap();
        assert_eq!(
            out.status.code(),
            Some(if holds_claimed { 0 } else { 1 }),
            "{what}"
        );
        let fluents: Vec<String> = answer["fluents"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_owned())
            .collect();
        let atoms: Vec<Atom> = fluents
            .iter()
            .map(|n| arena.find_atom(n).unwrap())
            .collect();
        let evidence = |t: &[Vec<Atom>]| question.evidence(&arena, f, g, t, mode);
        match answer["trace"].as_array() {
            Some(steps) => {
                seen[case % 4][1] += 1;
                assert_eq!(
                    holds_claimed,
                    question == Question::Sat,
                    "{what}: a trace is evidence against the property, except for sat"
                );
                let trace: Vec<Vec<Atom>> = steps
                    .iter()
                    .map(|s| {
                        s.as_array()
                            .unwrap()
                            .iter()
                            .map(|n| arena.find_atom(n.as_str().unwrap()).unwrap())
                            .collect()
                    })
                    .collect();
                assert!(
                    evidence(&trace),
                    "{what}: the trace {trace:?} is no evidence"
                );
                assert!(trace.len() >= first_length(mode), "{what}: empty trace");
                for len in first_length(mode)..trace.len() {
                    if let Some(t) = traces_of_length(&atoms, len)
                        .into_iter()
                        .find(|t| evidence(t))
                    {
                        panic!("{what}: {t:?} is shorter than {trace:?}");
                    }
                }
                round_trip(question, &ft, &gt, &file, mode_name, &answer, &what);
            }
            None => {
                seen[case % 4][0] += 1;
                assert_eq!(holds_claimed, question != Question::Sat, "{what}");
                assert!(!file.exists(), "{what}: no trace, no file");
                for len in first_length(mode)..=5 {
                    if let Some(t) = traces_of_length(&atoms, len)
                        .into_iter()
                        .find(|t| evidence(t))
                    {
                        panic!("{what}: {t:?} was missed");
                    }
                }
            }
        }
    }
    // Both answers of every question were exercised.
    assert!(seen.iter().all(|s| s[0] > 0 && s[1] > 0), "{seen:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `bolt check` on the written trace gives the verdicts the trace stands for.
fn round_trip(
    question: Question,
    ft: &str,
    gt: &str,
    file: &Path,
    mode: &str,
    answer: &serde_json::Value,
    what: &str,
) {
    let check = |formula: &str| {
        let out = bolt()
            .args(["check", formula])
            .arg(file)
            .args(["--empty-trace", mode, "--ignore-unknown"])
            .output()
            .unwrap();
        match out.status.code() {
            Some(0) => true,
            Some(1) => false,
            other => panic!(
                "{what}: check `{formula}` exited {other:?}: {}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            ),
        }
    };
    match question {
        Question::Sat => assert!(check(ft), "{what}"),
        Question::Valid => assert!(!check(ft), "{what}"),
        Question::Equiv | Question::Implies => {
            let first = answer["first_holds"].as_bool().unwrap();
            let second = answer["second_holds"].as_bool().unwrap();
            assert_ne!(first, second, "{what}");
            if question == Question::Implies {
                assert!(first, "{what}");
            }
            assert_eq!((check(ft), check(gt)), (first, second), "{what}");
        }
    }
}

#[test]
fn spec_documents_stand_for_the_conjunction_of_their_formulas() {
    let dir = scratch("spec");
    let spec = dir.join("two.bolt");
    std::fs::write(
        &spec,
        "fluent a, b;\nformula some_a reward 1: F a;\nformula never_b reward 1: G !b;\n",
    )
    .unwrap();
    let run = |args: &[&str]| {
        let out = bolt().current_dir(&dir).args(args).output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let (code, text) = run(&["sat", "two.bolt", "-o", "w.jsonl"]);
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(
        std::fs::read_to_string(dir.join("w.jsonl")).unwrap(),
        "[\"a\"]\n",
        "one step, a true and b false"
    );
    assert_eq!(run(&["check", "two.bolt", "w.jsonl"]).0, Some(0));
    assert_eq!(run(&["equiv", "two.bolt", "F a & G !b"]).0, Some(0));
    assert_eq!(run(&["implies", "two.bolt", "F a"]).0, Some(0));
    let (code, text) = run(&["implies", "F a", "two.bolt"]);
    assert_eq!(code, Some(1), "{text}");
    assert!(
        text.starts_with("does not imply: a shortest trace"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn input_errors_exit_with_status_2_and_write_nothing() {
    let dir = scratch("errors");
    for args in [
        &["sat", "a &"][..],
        &["valid", "G a", "-o", "w.txt"],
        &["equiv", "a", "("],
        &["implies", "missing.bolt", "a"],
    ] {
        let out = bolt().current_dir(&dir).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty(), "{args:?}: says why");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).ok();
}
