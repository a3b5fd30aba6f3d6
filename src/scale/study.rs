//! Scaling studies: translate members n = 1, 2, … of a family (or of a parameterised spec
//! document) and record the sizes and costs of their minimal DFAs.
//!
//! A *subject* is a [`Family`] or a spec document with one integer parameter ([`SpecSubject`]);
//! its member n is the family's n-th formula, or every formula of the document parsed with the
//! parameter set to n (one [`StudyRow`] per formula, so a document with three formulas gives
//! three lines in the CSV and the plot; sizes are not summed because the formulas are separate
//! automata).
//!
//! Each member is translated `repeat` times; sizes come from the first run (translation is
//! deterministic) and the times are medians. With a timeout, each run happens on a worker thread
//! and the caller stops waiting when one run takes longer than the timeout: the row says
//! `timeout`, and [`run_study_with`] tries no larger member of that subject (nor after an
//! error), then goes on with the next subject. [`run_study_with`] measures up to
//! [`StudyConfig::jobs`] members at once (see its module for what stays the same). A translation cannot be interrupted, so the abandoned worker keeps running until it
//! finishes or reaches [`TranslateConfig::max_states`]; its result is dropped. To get rid of it
//! (and to measure per-member memory), run each member in a child process, as `bolt scale` does
//! by default, with [`run_study_with`] and a measuring closure that spawns the child.
//!
//! Memory: [`peak_rss_kib`] is the process's high-water mark (`VmHWM` on Linux). In one process
//! it never decreases, so in-process rows show the largest footprint of every member so far,
//! not that member's own; a child process per member gives each member's own peak.

use std::sync::Arc;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};

use crate::alphabet::Alphabet;
use crate::spec::{Spec, fluent_order};
use crate::syntax::{Arena, Atom, Formula};
use crate::translate::{Strategy, TranslateConfig, Translation, Translator};

use super::Family;
use super::jobs::run_study_with;

/// Why a study could not be set up.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScaleError {
    /// A `--n` value that is not a list of sizes.
    #[error("`{text}`: {why} (expected sizes like 1..20, 2..12:2 or 1,2,4)")]
    BadSizes {
        /// The value.
        text: String,
        /// What is wrong.
        why: String,
    },
    /// A member larger than [`MAX_MEMBER`].
    #[error(
        "member {n} is larger than {max}, the largest a study builds (member n is a formula of about n operators or more)"
    )]
    MemberTooLarge {
        /// The member asked for.
        n: usize,
        /// [`MAX_MEMBER`].
        max: usize,
    },
}

/// The largest member a study builds: member n of a family is a formula of n to about 10 n
/// operators (2 MB of text for xn, 35 MB for breakout_ev_r2 at this bound), so larger ones
/// would only exhaust memory.
pub const MAX_MEMBER: usize = 100_000;

/// A spec document studied along one of its integer parameters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecSubject {
    /// The name in the CSV (usually the file name).
    pub name: String,
    /// The document's text.
    pub text: String,
    /// The parameter that member n sets to n.
    pub param: String,
}

/// What a study scales.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Subject {
    /// A built-in formula family.
    Family(Family),
    /// A spec document with a numeric parameter.
    Spec(SpecSubject),
}

impl Subject {
    /// The name in the CSV: the family's name or the document's.
    pub fn name(&self) -> &str {
        match self {
            Subject::Family(f) => f.name(),
            Subject::Spec(s) => &s.name,
        }
    }

    /// Member n as formulas, each with its name (`""` for a family's single formula), in one
    /// arena. Errors are the spec document's, as text.
    ///
    /// ```
    /// use bolt::scale::{Family, Subject};
    /// let (arena, fs) = Subject::Family(Family::ConjF).member(3, 0).unwrap();
    /// assert_eq!(fs.len(), 1);
    /// assert_eq!(bolt::syntax::print::to_string(&arena, fs[0].1, Default::default()),
    ///            "F p1 & F p2 & F p3");
    /// ```
    pub fn member(&self, n: usize, seed: u64) -> Result<(Arena, Vec<(String, Formula)>), String> {
        if n > MAX_MEMBER {
            return Err(ScaleError::MemberTooLarge { n, max: MAX_MEMBER }.to_string());
        }
        match self {
            Subject::Family(family) => {
                let mut arena = Arena::new();
                let f = family.build(&mut arena, n, seed);
                Ok((arena, vec![(String::new(), f)]))
            }
            Subject::Spec(s) => {
                let value = i64::try_from(n).map_err(|_| format!("{n} is too large"))?;
                let spec = Spec::parse(&s.text, &[(s.param.clone(), value)])
                    .map_err(|e| format!("{} = {n}: {e}", s.param))?;
                let formulas = spec
                    .formulas
                    .iter()
                    .map(|nf| (nf.name.clone(), nf.formula))
                    .collect();
                Ok((spec.arena, formulas))
            }
        }
    }

    /// The closed-form minimal size of member n, for families that have one.
    pub fn expected_states(&self, n: usize) -> Option<u64> {
        match self {
            Subject::Family(f) => f.expected_states(n),
            Subject::Spec(_) => None,
        }
    }
}

/// How to run a study.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyConfig {
    /// The translation's options (strategy, variable order, state limit, empty trace).
    pub translate: TranslateConfig,
    /// Runs per member; times are medians (at least one run happens).
    pub repeat: usize,
    /// Stop waiting for one run after this long (`None`: wait forever, on the calling thread).
    pub timeout: Option<Duration>,
    /// Seed of the random families.
    pub seed: u64,
    /// Members measured at the same time by [`run_study`] (at least one).
    pub jobs: usize,
}

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            translate: TranslateConfig::default(),
            repeat: 3,
            timeout: Some(Duration::from_secs(60)),
            seed: 0,
            jobs: 1,
        }
    }
}

/// How one member ended.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Status {
    /// Translated.
    Ok,
    /// Not finished within the timeout.
    Timeout,
    /// Failed (state limit, spec error, crashed child, …).
    Error(String),
}

impl std::fmt::Display for Status {
    /// `ok`, `timeout` or `error: <message>` (the CSV's `status` column).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Ok => f.write_str("ok"),
            Status::Timeout => f.write_str("timeout"),
            Status::Error(m) => write!(f, "error: {m}"),
        }
    }
}

/// Sizes and costs of one translated formula.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measurement {
    /// States of the minimal DFA (complete, sinks counted).
    pub states: usize,
    /// Its accepting states.
    pub accepting: usize,
    /// Its edges (one per pair of states with a non-false guard), counted on its diagram;
    /// `None` when that would cost more than [`crate::automaton::EDGE_COUNT_WORK`] visits.
    pub edges: Option<usize>,
    /// Inner nodes of its shared transition diagram.
    pub diagram_nodes: usize,
    /// States before minimization.
    pub raw_states: usize,
    /// BDD nodes created by progression (the largest part's, for the compositional strategy).
    pub peak_bdd_nodes: usize,
    /// Obligations tracked by the construction.
    pub obligations: usize,
    /// Median construction time, seconds.
    pub construct_seconds: f64,
    /// Median minimization time, seconds.
    pub minimize_seconds: f64,
    /// Median time of the whole translation (alphabet, construction, minimization), seconds:
    /// up to the minimal DFA with its shared transition diagram.
    pub total_seconds: f64,
}

/// One line of a study.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudyRow {
    /// The subject's name.
    pub subject: String,
    /// The formula's name in a spec document (`""` for a family).
    pub formula: String,
    /// The member.
    pub n: usize,
    /// How it ended; `measurement` is `Some` exactly when this is [`Status::Ok`].
    pub status: Status,
    /// What was measured.
    pub measurement: Option<Measurement>,
    /// The closed-form size, if known.
    pub expected_states: Option<u64>,
    /// Peak resident memory of the measuring process after this member, KiB (see the module
    /// documentation for what it means in-process).
    pub peak_rss_kib: Option<u64>,
    /// Runs whose times were combined.
    pub repeats: usize,
    /// The strategy used.
    pub strategy: Strategy,
    /// The most members measured at the same time as this one, itself included (1 in a
    /// sequential study): its times were taken sharing the machine with that many.
    #[serde(default = "one")]
    pub jobs: usize,
}

fn one() -> usize {
    1
}

/// The process's peak resident memory so far (`VmHWM`), KiB; `None` where `/proc` is missing.
pub fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The sizes and stats of one run of every formula of a member.
type RunResult = Result<Vec<(String, Measurement)>, String>;

fn translate_member(subject: &Subject, n: usize, config: &StudyConfig) -> RunResult {
    let (arena, formulas) = subject.member(n, config.seed)?;
    let mut out = Vec::with_capacity(formulas.len());
    // One alphabet for all formulas of a member, by the spec layer's rule: a document's
    // declared fluents (the arena's first atoms, in order), a family formula's own atoms.
    let start = Instant::now();
    let ids: Vec<Formula> = formulas.iter().map(|(_, f)| *f).collect();
    let declared: Vec<String> = match subject {
        Subject::Spec(_) => (0..arena.atom_count())
            .map(|i| arena.atom_name(Atom(i as u32)).to_owned())
            .collect(),
        Subject::Family(_) => {
            let mut seen = rustc_hash::FxHashSet::default();
            ids.iter()
                .flat_map(|&f| arena.atoms(f))
                .filter(|&a| seen.insert(a))
                .map(|a| arena.atom_name(a).to_owned())
                .collect()
        }
    };
    let names = fluent_order(&arena, &ids, &declared, &config.translate.order)
        .map_err(|e| e.to_string())?;
    let alphabet = Arc::new(Alphabet::new(names).map_err(|e| e.to_string())?);
    let alphabet_seconds = start.elapsed().as_secs_f64();
    for (name, f) in formulas {
        let start = Instant::now();
        let Translation { dfa, stats } = Translator::new(config.translate.clone())
            .alphabet(alphabet.clone())
            .translate(&arena, f)
            .map_err(|e| {
                if name.is_empty() {
                    e.to_string()
                } else {
                    format!("{name}: {e}")
                }
            })?;
        let total_seconds = start.elapsed().as_secs_f64() + alphabet_seconds;
        out.push((
            name,
            Measurement {
                states: dfa.num_states(),
                accepting: dfa.num_accepting(),
                edges: dfa.num_edges_within(crate::automaton::EDGE_COUNT_WORK),
                diagram_nodes: dfa.diagram_nodes(),
                raw_states: stats.raw_states,
                peak_bdd_nodes: stats.peak_bdd_nodes,
                obligations: stats.obligations,
                construct_seconds: stats.construct_seconds,
                minimize_seconds: stats.minimize_seconds,
                total_seconds,
            },
        ));
    }
    Ok(out)
}

/// Why a run gave no result.
enum Lost {
    Timeout,
    Crashed,
}

/// Stack of the worker thread: the construction recurses over the formula.
const WORKER_STACK: usize = 256 << 20;

fn run_once(subject: &Subject, n: usize, config: &StudyConfig) -> Result<RunResult, Lost> {
    let Some(timeout) = config.timeout else {
        return Ok(translate_member(subject, n, config));
    };
    let (tx, rx) = mpsc::channel();
    let (subject, config) = (subject.clone(), config.clone());
    let spawned = std::thread::Builder::new()
        .name(format!("bolt-scale-{n}"))
        .stack_size(WORKER_STACK)
        .spawn(move || {
            // The receiver is gone after a timeout; the result is then dropped on purpose.
            let _ = tx.send(translate_member(&subject, n, &config));
        });
    if spawned.is_err() {
        return Err(Lost::Crashed);
    }
    match rx.recv_timeout(timeout) {
        Ok(r) => Ok(r),
        Err(RecvTimeoutError::Timeout) => Err(Lost::Timeout),
        Err(RecvTimeoutError::Disconnected) => Err(Lost::Crashed),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        k if k % 2 == 1 => v[k / 2],
        k => (v[k / 2 - 1] + v[k / 2]) / 2.0,
    }
}

/// Translate member `n` of `subject` `config.repeat` times in this process and describe it:
/// one row per formula, or one row with the status if a run timed out or failed.
///
/// ```
/// use bolt::scale::{measure, Family, Status, StudyConfig, Subject};
/// let rows = measure(&Subject::Family(Family::ConjF), 3, &StudyConfig::default());
/// assert_eq!(rows[0].status, Status::Ok);
/// assert_eq!(rows[0].measurement.as_ref().map(|m| m.states), Some(8));
/// ```
pub fn measure(subject: &Subject, n: usize, config: &StudyConfig) -> Vec<StudyRow> {
    measure_with(subject, n, config, |_| {})
}

/// [`measure`], calling `after_run(k)` when run k (from 1) has finished: a caller that kills
/// the measuring process at a timeout restarts its clock there, so that the timeout bounds
/// one run, not all `repeat` of them.
pub fn measure_with(
    subject: &Subject,
    n: usize,
    config: &StudyConfig,
    mut after_run: impl FnMut(usize),
) -> Vec<StudyRow> {
    let row = |formula: String, status, measurement, repeats| StudyRow {
        subject: subject.name().to_owned(),
        formula,
        n,
        status,
        measurement,
        expected_states: subject.expected_states(n),
        peak_rss_kib: peak_rss_kib(),
        repeats,
        strategy: config.translate.strategy,
        jobs: 1,
    };
    let mut runs: Vec<Vec<(String, Measurement)>> = Vec::new();
    for _ in 0..config.repeat.max(1) {
        let status = match run_once(subject, n, config) {
            Ok(Ok(r)) => {
                runs.push(r);
                after_run(runs.len());
                continue;
            }
            Ok(Err(message)) => Status::Error(message),
            Err(Lost::Timeout) => Status::Timeout,
            Err(Lost::Crashed) => Status::Error("the translation crashed".to_owned()),
        };
        return vec![row(String::new(), status, None, runs.len())];
    }
    let repeats = runs.len();
    let Some(first) = runs.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(i, (name, m))| {
            let times = |pick: fn(&Measurement) -> f64| {
                median(runs.iter().map(|r| pick(&r[i].1)).collect())
            };
            let m = Measurement {
                construct_seconds: times(|m| m.construct_seconds),
                minimize_seconds: times(|m| m.minimize_seconds),
                total_seconds: times(|m| m.total_seconds),
                ..m.clone()
            };
            row(name.clone(), Status::Ok, Some(m), repeats)
        })
        .collect()
}

/// [`run_study_with`] measuring in this process with [`measure`], [`StudyConfig::jobs`]
/// members at a time.
///
/// ```
/// use bolt::scale::{run_study, Family, StudyConfig, Subject};
/// let config = StudyConfig { repeat: 1, ..StudyConfig::default() };
/// let rows = run_study(&[Subject::Family(Family::Xn)], &[1, 2, 3], &config);
/// let states: Vec<_> = rows.iter().map(|r| r.measurement.as_ref().unwrap().states).collect();
/// assert_eq!(states, [4, 5, 6]);
/// ```
pub fn run_study(subjects: &[Subject], sizes: &[usize], config: &StudyConfig) -> Vec<StudyRow> {
    run_study_with(
        subjects,
        sizes,
        config.jobs,
        |s, n, _| measure(s, n, config),
        |_| {},
    )
}
