//! The test matrix: every row of the corpus (`tests/data/corpus.tsv`) and of the vendored
//! known-size table (`tests/data/known-sizes.tsv`) through every engine configuration, in the
//! manner of regex-automata's data-driven suite.
//!
//! A cell is (row, configuration). The configurations:
//! - `translate/STRATEGY/MINIMIZER` (both strategies × Moore, Hopcroft, Auto): a valid DFA,
//!   numbered from initial state 0, with the table's size when the row has one, the same size
//!   as and language-equal to the first configuration's DFA (`product::equivalent`), and
//!   accepting exactly the prefixes the reference evaluator (`semantics`) accepts on the row's
//!   sampled traces;
//! - `unminimized/STRATEGY`: the construction before minimization, language-equal and no
//!   smaller;
//! - `export/FORMAT`: JSON read back by `from_json` (an equal DFA), HOA, MONA and DOT (its edge
//!   labels parsed) read back by the readers of `tests/common`, each language-equal, and no
//!   guard (per-edge BDD) built from the DFA;
//! - `monitor/FORM` (the diagram, the dense table, the grouped product table of the DFA and its
//!   complement): the states of `Dfa::step` and, on every prefix, the verdict whose class is
//!   worked out here from the DFA's successors and whose acceptance is the evaluator's;
//! - `bolt`: the restraining bolt's states, reward on entering acceptance, goal and
//!   termination on every prefix;
//! - `cli/check`: `bolt check` on all the row's traces at once agreeing with the evaluator;
//! - `evaluator/hand`: the evaluator against the corpus's hand-worked verdict.
//!
//! The alphabet of a row is its formula's fluents in the translator's default order, so the
//! DFAs are those `translate` gives. The sampled traces are the hand-worked trace (corpus rows,
//! read on those fluents) and random traces drawn with a seed fixed per row, so runs are
//! identical. Cells that do not apply are in the skip list of `matrix/skips.rs`, each with its
//! reason; nothing else is skipped. A failing cell reports the row, the formula, the
//! configuration and a shortest witness word where one exists (the equivalence check's, or the
//! shortest disagreeing prefix over the sampled traces), and all failing cells are reported
//! together.
//!
//! Cost: rows run on all cores, each row's cells in turn. The time goes to the direct
//! translations of the larger rows, the test readers of the text exports and one `bolt check`
//! process per row; the skip list's cost entries keep the matrix within about 15 s of CPU.

#[path = "common/mod.rs"]
mod common;

#[path = "matrix/cli.rs"]
mod cli;
#[path = "matrix/skips.rs"]
mod skips;
#[path = "matrix/stepping.rs"]
mod stepping;
#[path = "matrix/subject.rs"]
mod subject;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicUsize, Ordering};

use bolt::automaton::{Dfa, StateId};
use bolt::bolt::{Bolt, BoltConfig, Rule};
use bolt::minimize::Algorithm;
use bolt::monitor::{CompileConfig, Monitor, MonitorConfig};
use bolt::product::equivalent;
use bolt::translate::{Strategy, TranslateConfig, Translator};

use common::rows::{self, Row};
use skips::{Facts, SKIPS, TABLE_ENTRIES};
use subject::{Sample, Subject};

/// A word: one letter per step, one bool per fluent of the row's alphabet.
type Word = Vec<Vec<bool>>;

// ---------------------------------------------------------------------------------------------
// Engine adapters: the matrix's only calls into the translator, the product, the exports, the
// monitor and the bolt, so that a renamed API is adapted here.

const STRATEGIES: [(Strategy, &str); 2] = [
    (Strategy::Compositional, "compositional"),
    (Strategy::Direct, "direct"),
];

const MINIMIZERS: [(Algorithm, &str); 3] = [
    (Algorithm::Auto, "auto"),
    (Algorithm::Moore, "moore"),
    (Algorithm::Hopcroft, "hopcroft"),
];

fn config(s: &Subject, strategy: Strategy, minimization: Algorithm) -> TranslateConfig {
    TranslateConfig {
        strategy,
        minimization,
        empty_trace: s.row.mode,
        ..TranslateConfig::default()
    }
}

fn translate(s: &Subject, strategy: Strategy, minimization: Algorithm) -> Result<Dfa, String> {
    let config = config(s, strategy, minimization);
    Translator::new(config.clone())
        .alphabet(s.alphabet.clone())
        .translate(&s.arena, s.f)
        .map(|t| t.dfa)
        .map_err(|e| e.to_string())
}

fn translate_raw(s: &Subject, strategy: Strategy) -> Result<Dfa, String> {
    let config = config(s, strategy, Algorithm::default());
    Translator::new(config.clone())
        .alphabet(s.alphabet.clone())
        .minimize(false)
        .translate(&s.arena, s.f)
        .map(|t| t.dfa)
        .map_err(|e| e.to_string())
}

/// A shortest word one DFA accepts and the other does not, if any.
fn difference(a: &Dfa, b: &Dfa) -> Result<Option<Word>, String> {
    equivalent(a, b).map_err(|e| e.to_string())
}

/// The monitor's stepping forms.
const FORMS: [&str; 3] = ["diagram", "dense", "grouped"];

/// A monitor of `d` in one stepping form (with the grouped form, of `d` and its complement),
/// and whether the form was built.
fn monitor(form: &str, d: &Dfa, complement: &Dfa) -> Result<(Monitor, bool), String> {
    let single = MonitorConfig::default().group_max_entries(0);
    let m = match form {
        "diagram" => Monitor::new(
            [d],
            &single.compile(CompileConfig::default().table_max_fluents(0)),
        ),
        "dense" => Monitor::new([d], &single),
        "grouped" => Monitor::new(
            [d, complement],
            &MonitorConfig::default().group_max_entries(TABLE_ENTRIES),
        ),
        other => return Err(format!("no form {other}")),
    }
    .map_err(|e| e.to_string())?;
    let built = match form {
        "diagram" => !m.dfa(0).has_table(),
        "dense" => m.dfa(0).has_table(),
        _ => m.num_groups() == 1,
    };
    Ok((m, built))
}

/// A bolt with one rule (reward 1 on entering acceptance, no shaping) that ends an episode only
/// in a state that cannot reach acceptance.
fn bolt_of(d: &Dfa, fluents: &[String]) -> Result<Bolt, String> {
    let rule = Rule {
        name: "row".into(),
        dfa: d.clone(),
        reward: 1.0,
    };
    let config = BoltConfig {
        shaping: false,
        end_when_all_accept: false,
        end_on_rejecting_sink: true,
        end_with_env: false,
        max_episode_steps: None,
        ..BoltConfig::default()
    };
    Bolt::new(vec![rule], config, fluents).map_err(|e| e.to_string())
}

// ---------------------------------------------------------------------------------------------
// Cells.

/// Why a cell failed, with a witness word when there is one.
struct Fault {
    message: String,
    witness: Option<Word>,
}

impl From<String> for Fault {
    fn from(message: String) -> Self {
        Fault {
            message,
            witness: None,
        }
    }
}

fn fault(message: String, witness: &[Vec<bool>]) -> Fault {
    Fault {
        message,
        witness: Some(witness.to_vec()),
    }
}

/// How a cell ended when it ran.
enum Ran {
    Checked,
    /// A stepping form the monitor did not build for this DFA.
    NotBuilt,
}

/// What one worker found: failures (by row index), cells run, cells skipped per entry.
#[derive(Default)]
struct Tally {
    failures: Vec<(usize, String)>,
    cells: usize,
    skipped: Vec<usize>,
}

impl Tally {
    fn cell(
        &mut self,
        s: &Subject,
        index: usize,
        config: &str,
        shape: Option<(usize, usize, usize)>,
        body: impl FnOnce() -> Result<Ran, Fault>,
    ) {
        let facts = Facts {
            family: s.row.family.as_ref().map(|(f, n)| (f.as_str(), *n)),
            known_states: s.row.states,
            shape,
        };
        let skip = skips::find(config, &facts);
        if let Some(k) = skip.filter(|&k| !SKIPS[k].is_form()) {
            self.skipped[k] += 1;
            return;
        }
        self.cells += 1;
        let outcome = catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|panic| {
            let text = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(format!("panicked: {text}").into())
        });
        let fault = match (outcome, skip) {
            (Ok(Ran::Checked), None) => return,
            (Ok(Ran::NotBuilt), Some(k)) => {
                self.skipped[k] += 1;
                return;
            }
            (Ok(Ran::Checked), Some(k)) => Fault::from(format!(
                "the form was built, but skip entry {k} says it is not: narrow the entry"
            )),
            (Ok(Ran::NotBuilt), None) => {
                Fault::from("the form was not built and no skip entry covers it".to_owned())
            }
            (Err(f), _) => f,
        };
        let mut formula: String = s.row.formula.chars().take(120).collect();
        if formula.len() < s.row.formula.len() {
            formula.push('…');
        }
        let mut line = format!(
            "{}: `{formula}` ({:?}) under {config}: {}",
            s.row.id, s.row.mode, fault.message
        );
        if let Some(w) = &fault.witness {
            line += &format!("; witness {} (evaluator: {})", s.show(w), s.holds(w));
        }
        self.failures.push((index, line));
    }
}

/// The first prefix of a sample on which `accepts` disagrees with the evaluator.
fn first_disagreement(sample: &Sample, mut accepts: impl FnMut(usize) -> bool) -> Option<usize> {
    (0..=sample.word.len()).find(|&k| accepts(k) != sample.verdicts[k])
}

/// Every sample run on `d`, prefix by prefix, against the evaluator; the witness is the
/// shortest disagreeing prefix over all samples.
fn agrees_with_evaluator(s: &Subject, d: &Dfa) -> Result<(), Fault> {
    let mut shortest: Option<&[Vec<bool>]> = None;
    for sample in &s.samples {
        let mut states = vec![d.initial()];
        for l in &sample.word {
            states.push(d.step(*states.last().unwrap(), l));
        }
        if let Some(k) = first_disagreement(sample, |k| d.is_accepting(states[k]))
            && shortest.is_none_or(|w| k < w.len())
        {
            shortest = Some(&sample.word[..k]);
        }
    }
    match shortest {
        None => Ok(()),
        Some(w) => Err(fault(format!("the DFA says {}", d.accepts(w)), w)),
    }
}

fn same_language(what: &str, d: &Dfa, reference: &Dfa) -> Result<(), Fault> {
    match difference(d, reference)? {
        None => Ok(()),
        Some(w) => Err(fault(
            format!(
                "{what} accepts another language ({} on the witness)",
                d.accepts(&w)
            ),
            &w,
        )),
    }
}

/// Every cell of one row.
fn run_row(tally: &mut Tally, index: usize, row: &Row) {
    let subject = match Subject::new(row) {
        Ok(s) => s,
        Err(e) => {
            tally
                .failures
                .push((index, format!("{}: `{}`: {e}", row.id, row.formula)));
            return;
        }
    };
    let s = &subject;
    if let Some((_, expected)) = &row.hand {
        tally.cell(s, index, "evaluator/hand", None, || {
            let got = s.samples[0].verdicts.last().copied();
            if got == Some(*expected) {
                Ok(Ran::Checked)
            } else {
                Err(fault(
                    format!("the hand-worked verdict is {expected}"),
                    &s.samples[0].word,
                ))
            }
        });
    }
    // The first configuration's DFA is the reference of the others and of every later cell.
    let mut reference: Option<Dfa> = None;
    for (strategy, sname) in STRATEGIES {
        for (algorithm, aname) in MINIMIZERS {
            let name = format!("translate/{sname}/{aname}");
            tally.cell(s, index, &name, None, || {
                let d = translate(s, strategy, algorithm)?;
                d.validate().map_err(|e| e.to_string())?;
                if d.initial() != StateId(0) {
                    return Err(format!("initial state {:?}, not 0", d.initial()).into());
                }
                if let Some(n) = row.states.filter(|&n| n != d.num_states()) {
                    return Err(format!("{} states, the tools agree on {n}", d.num_states()).into());
                }
                // Against the reference first: its witness is a shortest one.
                match &reference {
                    None => {
                        agrees_with_evaluator(s, &d)?;
                        reference = Some(d);
                    }
                    Some(r) => {
                        if r.num_states() != d.num_states() {
                            return Err(format!(
                                "{} states, the first configuration {}",
                                d.num_states(),
                                r.num_states()
                            )
                            .into());
                        }
                        same_language("the DFA", &d, r)?;
                        agrees_with_evaluator(s, &d)?;
                    }
                }
                Ok(Ran::Checked)
            });
        }
    }
    let Some(d) = reference else {
        return;
    };
    for (strategy, sname) in STRATEGIES {
        tally.cell(s, index, &format!("unminimized/{sname}"), None, || {
            let raw = translate_raw(s, strategy)?;
            raw.validate().map_err(|e| e.to_string())?;
            if raw.num_states() < d.num_states() {
                return Err(format!("{} states, fewer than minimal", raw.num_states()).into());
            }
            same_language("the unminimized DFA", &raw, &d)?;
            Ok(Ran::Checked)
        });
    }
    let support = monitor("diagram", &d, &d).map_or(usize::MAX, |(m, _)| m.dfa(0).support().len());
    let shape = Some((d.num_states(), support, d.num_edges()));
    for format in common::EXPORTS {
        tally.cell(s, index, &format!("export/{format}"), shape, || {
            let back = common::read_back(format, &d)?;
            if d.guards_built() != 0 {
                return Err("a guard was built (by this export or before it)"
                    .to_owned()
                    .into());
            }
            back.validate().map_err(|e| e.to_string())?;
            if format == "json" && back != d {
                return Err("JSON read back is not the DFA written".to_owned().into());
            }
            same_language("the DFA read back", &back, &d)?;
            Ok(Ran::Checked)
        });
    }
    let classes = stepping::verdict_classes(&d);
    for form in FORMS {
        tally.cell(s, index, &format!("monitor/{form}"), shape, || {
            stepping::run_form(s, &d, &classes, form)
        });
    }
    tally.cell(s, index, "bolt", None, || {
        stepping::run_bolt(s, &d, &classes)
    });
    tally.cell(s, index, "cli/check", None, || {
        let traces: Vec<&[Vec<bool>]> = s.samples.iter().map(|x| x.word.as_slice()).collect();
        let got = cli::check_verdicts(&row.formula, row.mode, &s.names, &traces)?;
        for (sample, got) in s.samples.iter().zip(got) {
            if got != *sample.verdicts.last().unwrap() {
                return Err(fault(format!("bolt check says {got}"), &sample.word));
            }
        }
        Ok(Ran::Checked)
    });
}

#[test]
fn every_row_under_every_configuration() {
    let corpus = rows::corpus();
    let known = rows::known_sizes();
    assert!(corpus.len() >= 55, "{} corpus rows", corpus.len());
    assert_eq!(known.len(), 175, "known-size rows");
    let all: Vec<Row> = corpus.into_iter().chain(known).collect();
    let next = AtomicUsize::new(0);
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get().min(4));
    let tallies: Vec<Tally> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut tally = Tally {
                        skipped: vec![0; SKIPS.len()],
                        ..Tally::default()
                    };
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(row) = all.get(i) else { break };
                        run_row(&mut tally, i, row);
                    }
                    tally
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut failures: Vec<(usize, String)> = Vec::new();
    let mut skipped = vec![0; SKIPS.len()];
    let mut cells = 0;
    for t in tallies {
        failures.extend(t.failures);
        cells += t.cells;
        for (k, n) in t.skipped.into_iter().enumerate() {
            skipped[k] += n;
        }
    }
    failures.sort();
    let mut report: Vec<String> = failures.into_iter().map(|(_, f)| f).collect();
    for (k, skip) in SKIPS.iter().enumerate() {
        eprintln!(
            "skip entry {k} ({}): {} cells: {}",
            skip.configs.join(", "),
            skipped[k],
            skip.reason
        );
        if skipped[k] == 0 {
            report.push(format!("skip entry {k} skips nothing: remove it"));
        }
    }
    eprintln!("{cells} cells run over {} rows", all.len());
    assert!(
        report.is_empty(),
        "{} failing cells:\n{}",
        report.len(),
        report.join("\n")
    );
}
