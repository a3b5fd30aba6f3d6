//! Studies over seeds: one training run per seed, several at once, and what they add up to.
//!
//! [`run_seeds`] hands the seeds to up to `jobs` threads (each takes the next seed when it
//! finishes one) and returns the results in seed order. Every run builds its own environment,
//! bolt and learner from its seed, so the results are those of a sequential run whatever the
//! number of jobs; only wall-clock times differ, since jobs share the machine's cores.
//! [`SeedOutcome`] is what a study reports per run (first greedy success, budget spent), and
//! [`Spread`] the median and range over runs. Costs: one thread per job, nothing shared
//! between runs but the queue of seeds.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::TrainResult;

/// Run `job(seed)` for every seed on up to `jobs` threads (at least one, at most one per
/// seed); the results come back in the order of `seeds`. `done(result)` is called as each run
/// ends (from its thread), for progress bars.
///
/// ```
/// use bolt::agent::run_seeds;
/// let squares = run_seeds(&[1, 2, 3, 4], 3, |s| s * s, |_| {});
/// assert_eq!(squares, [1, 4, 9, 16]);
/// ```
pub fn run_seeds<T, J, D>(seeds: &[u64], jobs: usize, job: J, done: D) -> Vec<T>
where
    T: Send,
    J: Fn(u64) -> T + Sync,
    D: Fn(&T) + Sync,
{
    let workers = jobs.clamp(1, seeds.len().max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<T>>> = Mutex::new((0..seeds.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&seed) = seeds.get(i) else { break };
                    let result = job(seed);
                    done(&result);
                    // A poisoned lock means another run panicked; the scope re-raises it.
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(result);
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
}

/// The number of jobs to run at once when the user gives none: every core.
pub fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The first greedy evaluation at the goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalReached {
    /// Training episodes before it.
    pub episode: u64,
    /// Training environment steps before it.
    pub env_steps: u64,
    /// Wall-clock seconds from the start of the run.
    pub seconds: f64,
}

/// What one run of a study reports.
#[derive(Clone, Debug, PartialEq)]
pub struct SeedOutcome {
    /// The run's seed.
    pub seed: u64,
    /// The first greedy success, if any.
    pub goal: Option<GoalReached>,
    /// The best greedy score (`None`: no evaluation ran).
    pub best_score: Option<u32>,
    /// Training episodes run.
    pub episodes: u64,
    /// Training environment steps run.
    pub env_steps: u64,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
}

impl SeedOutcome {
    /// The outcome of the run of `seed` that gave `result`.
    pub fn of(seed: u64, result: &TrainResult) -> Self {
        SeedOutcome {
            seed,
            goal: result
                .curve
                .iter()
                .find(|r| r.greedy && r.goal)
                .map(|r| GoalReached {
                    episode: r.episode,
                    env_steps: r.env_steps,
                    seconds: r.seconds,
                }),
            best_score: result.best_greedy_score(),
            episodes: result.episodes,
            env_steps: result.env_steps,
            seconds: result.seconds,
        }
    }
}

/// Median and range of a set of numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// The median (the mean of the middle two for an even count).
    pub median: f64,
    /// The smallest.
    pub min: f64,
    /// The largest.
    pub max: f64,
}

impl Spread {
    /// The spread of `xs`, `None` when empty.
    ///
    /// ```
    /// use bolt::agent::Spread;
    /// let s = Spread::of([4.0, 1.0, 3.0, 2.0]).unwrap();
    /// assert_eq!((s.median, s.min, s.max), (2.5, 1.0, 4.0));
    /// assert_eq!(s.show(1), "2.5 [1.0, 4.0]");
    /// assert!(Spread::of([]).is_none());
    /// ```
    pub fn of(xs: impl IntoIterator<Item = f64>) -> Option<Self> {
        let mut xs: Vec<f64> = xs.into_iter().collect();
        if xs.is_empty() {
            return None;
        }
        xs.sort_by(f64::total_cmp);
        let n = xs.len();
        let median = if n % 2 == 1 {
            xs[n / 2]
        } else {
            (xs[n / 2 - 1] + xs[n / 2]) / 2.0
        };
        Some(Spread {
            median,
            min: xs[0],
            max: xs[n - 1],
        })
    }

    /// `median [min, max]` with `digits` decimals.
    pub fn show(&self, digits: usize) -> String {
        format!(
            "{:.digits$} [{:.digits$}, {:.digits$}]",
            self.median, self.min, self.max
        )
    }
}
