//! Measuring a study's members on several threads at once, with the rows a sequential run
//! would give.
//!
//! The members, subject by subject and in increasing n, are handed to `jobs` worker threads in
//! that order. A subject stops at its first member that is not [`Status::Ok`]: members of it
//! not started yet are skipped, and those already running at a larger n are told to give up
//! through their [`Cancel`] (a child process is killed; an in-process translation cannot be
//! interrupted and runs on, its result dropped). Rows are passed on and returned in the
//! sequential order, so the output is that of a sequential run except for the times and the
//! `jobs` count of each row: the most members that were being measured at the same time as it,
//! itself included (1 when `jobs` is 1). Members running together share the cores, memory
//! bandwidth and caches, so their times are not those of a quiet machine.
//!
//! Costs: one thread per job, one lock taken twice per member; a subject that stops wastes at
//! most `jobs − 1` members' work.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};

use super::study::{Status, StudyRow, Subject};

/// Stack of a worker thread: an in-process translation without a timeout runs on it, and the
/// construction recurses over the formula.
const WORKER_STACK: usize = 256 << 20;

/// Set when a member's result is no longer wanted (a smaller member of its subject stopped).
#[derive(Clone, Debug, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// Whether the member should give up.
    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    fn set(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// What the workers share.
struct Board {
    /// The next member to hand out.
    next: usize,
    /// Per subject, the smallest member known to have stopped it.
    stopped: Vec<Option<usize>>,
    /// Members being measured: (member index, cancel flag, most members running alongside).
    running: Vec<(usize, Cancel, usize)>,
}

/// Measure every member of `subjects` × `sizes` with `measure` on `jobs` threads (at least
/// one), stopping a subject at its first member that is not ok; `on_rows` sees each member's
/// rows, in the sequential order, as soon as every earlier member's rows are known.
///
/// ```
/// use bolt::scale::{measure, run_study_with, Family, StudyConfig, Subject};
/// let config = StudyConfig { repeat: 1, ..StudyConfig::default() };
/// let subjects = [Subject::Family(Family::Xn), Subject::Family(Family::ConjF)];
/// let rows = run_study_with(&subjects, &[1, 2, 3], 2, |s, n, _| measure(s, n, &config), |_| {});
/// let sizes: Vec<_> = rows.iter().map(|r| (r.subject.as_str(), r.n)).collect();
/// assert_eq!(sizes, [("xn", 1), ("xn", 2), ("xn", 3), ("conj_f", 1), ("conj_f", 2), ("conj_f", 3)]);
/// assert!(rows.iter().all(|r| (1..=2).contains(&r.jobs)));
/// ```
pub fn run_study_with(
    subjects: &[Subject],
    sizes: &[usize],
    jobs: usize,
    measure: impl Fn(&Subject, usize, &Cancel) -> Vec<StudyRow> + Sync,
    mut on_rows: impl FnMut(&[StudyRow]),
) -> Vec<StudyRow> {
    let members: Vec<(usize, usize)> = (0..subjects.len())
        .flat_map(|s| sizes.iter().map(move |&n| (s, n)))
        .collect();
    let board = Mutex::new(Board {
        next: 0,
        stopped: vec![None; subjects.len()],
        running: Vec::new(),
    });
    let (tx, rx) = mpsc::channel::<(usize, Vec<StudyRow>)>();
    let mut all = Vec::new();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, members.len().max(1)) {
            let (tx, board, members, measure) = (tx.clone(), &board, &members, &measure);
            let worker = move || {
                while let Some((i, cancel)) = claim(board, members) {
                    let (s, n) = members[i];
                    let mut rows = measure(&subjects[s], n, &cancel);
                    let together = finish(board, members, i, &rows);
                    for r in &mut rows {
                        r.jobs = together;
                    }
                    if tx.send((i, rows)).is_err() {
                        return;
                    }
                }
            };
            let spawned = std::thread::Builder::new()
                .name("bolt-scale-job".into())
                .stack_size(WORKER_STACK)
                .spawn_scoped(scope, worker);
            if spawned.is_err() {
                // No thread to be had: the members left run on the workers that started, or,
                // with none, on this thread below.
                break;
            }
        }
        drop(tx);
        // Pass rows on in the sequential order; a subject's members after its stop are dropped.
        let mut ready: BTreeMap<usize, Vec<StudyRow>> = BTreeMap::new();
        let mut done = vec![false; subjects.len()];
        let mut emit = 0;
        loop {
            while emit < members.len() {
                let s = members[emit].0;
                if done[s] {
                    ready.remove(&emit);
                    emit += 1;
                    continue;
                }
                let Some(rows) = ready.remove(&emit) else {
                    break;
                };
                on_rows(&rows);
                done[s] = rows.iter().any(|r| r.status != Status::Ok);
                all.extend(rows);
                emit += 1;
            }
            if emit == members.len() {
                break;
            }
            match rx.recv() {
                Ok((i, rows)) => {
                    ready.insert(i, rows);
                }
                Err(_) => {
                    // Every worker is gone (none could start): measure the rest here.
                    let cancel = Cancel::default();
                    let (s, n) = members[emit];
                    let mut rows = measure(&subjects[s], n, &cancel);
                    for r in &mut rows {
                        r.jobs = 1;
                    }
                    ready.insert(emit, rows);
                }
            }
        }
    });
    all
}

/// Hand out the next member whose subject has not stopped below it.
fn claim(board: &Mutex<Board>, members: &[(usize, usize)]) -> Option<(usize, Cancel)> {
    let mut b = board.lock().unwrap_or_else(|e| e.into_inner());
    while b.next < members.len() {
        let i = b.next;
        b.next += 1;
        let (s, n) = members[i];
        if b.stopped[s].is_some_and(|stop| stop < n) {
            continue;
        }
        let cancel = Cancel::default();
        b.running.push((i, cancel.clone(), 0));
        let now = b.running.len();
        for r in &mut b.running {
            r.2 = r.2.max(now);
        }
        return Some((i, cancel));
    }
    None
}

/// Record that member `i` ended with `rows`; return how many members ran alongside it at most.
fn finish(board: &Mutex<Board>, members: &[(usize, usize)], i: usize, rows: &[StudyRow]) -> usize {
    let mut b = board.lock().unwrap_or_else(|e| e.into_inner());
    let together = match b.running.iter().position(|r| r.0 == i) {
        Some(k) => b.running.swap_remove(k).2,
        None => 1,
    };
    let (s, n) = members[i];
    if rows.iter().any(|r| r.status != Status::Ok) && b.stopped[s].is_none_or(|stop| n < stop) {
        b.stopped[s] = Some(n);
        for (j, cancel, _) in &b.running {
            let (s2, n2) = members[*j];
            if s2 == s && n2 > n {
                cancel.set();
            }
        }
    }
    together
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scale::Family;
    use crate::translate::Strategy;

    /// A made-up measurement: member n of subject s fails at the sizes in `fails[s]`, after
    /// sleeping a little longer for smaller n (so that parallel runs finish out of order).
    fn fake(subject: &Subject, n: usize, fails: &[usize]) -> Vec<StudyRow> {
        std::thread::sleep(std::time::Duration::from_millis((12 - n as u64 % 12) * 2));
        let status = if fails.contains(&n) {
            Status::Timeout
        } else {
            Status::Ok
        };
        vec![StudyRow {
            subject: subject.name().to_owned(),
            formula: String::new(),
            n,
            status,
            measurement: None,
            expected_states: None,
            peak_rss_kib: None,
            repeats: 1,
            strategy: Strategy::Compositional,
            jobs: 0,
        }]
    }

    #[test]
    fn rows_are_those_of_a_sequential_run_whatever_the_number_of_jobs() {
        let subjects = [
            Subject::Family(Family::Xn),
            Subject::Family(Family::ConjF),
            Subject::Family(Family::GfResp),
        ];
        let sizes: Vec<usize> = (1..=12).collect();
        // xn stops at 5 (and would again at 9), conj_f never, gf_resp at its first member.
        let fails = |s: &Subject| match s.name() {
            "xn" => vec![5, 9],
            "gf_resp" => vec![1],
            _ => vec![],
        };
        let key = |rows: &[StudyRow]| -> Vec<(String, usize, Status)> {
            rows.iter()
                .map(|r| (r.subject.clone(), r.n, r.status.clone()))
                .collect()
        };
        let run = |jobs| {
            let mut seen = Vec::new();
            let rows = run_study_with(
                &subjects,
                &sizes,
                jobs,
                |s, n, _| fake(s, n, &fails(s)),
                |r| seen.extend_from_slice(r),
            );
            assert_eq!(key(&seen), key(&rows), "on_rows sees the rows in order");
            rows
        };
        let one = run(1);
        assert_eq!(one.len(), 5 + 12 + 1);
        assert!(one.iter().all(|r| r.jobs == 1));
        for jobs in [2, 3, 8] {
            let many = run(jobs);
            assert_eq!(key(&many), key(&one), "{jobs} jobs");
            assert!(many.iter().all(|r| (1..=jobs).contains(&r.jobs)));
            assert!(
                many.iter().any(|r| r.jobs > 1),
                "{jobs} jobs never overlapped"
            );
        }
    }

    #[test]
    fn members_above_a_stop_are_cancelled() {
        let subjects = [Subject::Family(Family::Xn)];
        let sizes: Vec<usize> = (1..=6).collect();
        let cancelled = Mutex::new(Vec::new());
        let rows = run_study_with(
            &subjects,
            &sizes,
            4,
            |s, n, cancel| {
                if n == 1 {
                    // Fails once the larger members are running.
                    std::thread::sleep(std::time::Duration::from_millis(50));
                    return fake(s, n, &[1]);
                }
                for _ in 0..400 {
                    if cancel.is_set() {
                        cancelled.lock().unwrap().push(n);
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(5));
                }
                fake(s, n, &[])
            },
            |_| {},
        );
        assert_eq!(rows.len(), 1);
        let mut c = cancelled.into_inner().unwrap();
        c.sort_unstable();
        assert_eq!(c, [2, 3, 4]);
    }
}
