//! `bolt train ENV --seeds K`: K runs on seeds SEED..SEED+K, up to `--jobs` at once, and a
//! table of them.
//!
//! Each run builds its own environment and bolt and writes `DIR/seed-S/` (curve.csv, curve.png,
//! policy.json), exactly what a run of `bolt train ENV --seed S --out DIR/seed-S` writes: the
//! number of jobs changes nothing but wall-clock times. stdout gets one line per seed — goal
//! reached, best greedy score, and episodes, env steps and seconds to the goal (or spent) — then
//! the median [range] over the seeds that reached the goal; `DIR/seeds.csv` has the same rows
//! with a `jobs` column (runs trained at once, which the seconds depend on).

use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::Path;
use std::process::ExitCode;

use anyhow::anyhow;
use bolt::agent::{SeedOutcome, Spread, run_seeds};
use indicatif::{ProgressBar, ProgressStyle};

use super::interrupt::Interrupt;
use super::output::Target;
use super::train::Plan;

/// Train `count` seeds from `first` with `jobs` at once into `out`.
pub fn run(
    plan: &Plan,
    first: u64,
    count: u64,
    jobs: usize,
    out: &Path,
    interrupt: &Interrupt,
) -> anyhow::Result<ExitCode> {
    let seeds: Vec<u64> = (first..first.saturating_add(count)).collect();
    let jobs = jobs.clamp(1, seeds.len());
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(seeds.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} seeds [{elapsed_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let results = run_seeds(
        &seeds,
        jobs,
        |seed| -> anyhow::Result<SeedOutcome> {
            let mut setup = plan
                .setup()?
                .ok_or_else(|| anyhow!("the spec did not build"))?;
            let result = plan.train(&mut setup, seed, &mut |_| ControlFlow::Continue(()))?;
            plan.write(
                &setup,
                &result,
                seed,
                &out.join(format!("seed-{seed}")),
                interrupt,
            )?;
            Ok(SeedOutcome::of(seed, &result))
        },
        |_| bar.inc(1),
    );
    bar.finish_and_clear();
    let outcomes = results.into_iter().collect::<anyhow::Result<Vec<_>>>()?;
    print_table(&outcomes, jobs)?;
    Target::new(&out.join("seeds.csv"))?.write(interrupt, |w| write_csv(&outcomes, jobs, w))?;
    outln!(
        "wrote {0}/seeds.csv and {0}/seed-S/curve.csv, curve.png, policy.json",
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Episodes, env steps and seconds to the goal, or spent when it was not reached.
fn figures(o: &SeedOutcome) -> (u64, u64, f64) {
    match o.goal {
        Some(g) => (g.episode, g.env_steps, g.seconds),
        None => (o.episodes, o.env_steps, o.seconds),
    }
}

fn print_table(outcomes: &[SeedOutcome], jobs: usize) -> std::io::Result<()> {
    outln!(
        "{:>6} {:>5} {:>10} {:>10} {:>12} {:>9}",
        "seed",
        "goal",
        "best score",
        "episodes",
        "env steps",
        "seconds"
    );
    for o in outcomes {
        let (episodes, steps, seconds) = figures(o);
        outln!(
            "{:>6} {:>5} {:>10} {:>10} {:>12} {:>9.3}",
            o.seed,
            if o.goal.is_some() { "yes" } else { "no" },
            o.best_score.map_or("-".into(), |s| s.to_string()),
            episodes,
            steps,
            seconds
        );
    }
    let reached: Vec<_> = outcomes.iter().filter_map(|o| o.goal).collect();
    let show = |xs: Vec<f64>, digits| Spread::of(xs).map_or("-".into(), |s| s.show(digits));
    outln!(
        "goal reached on {} of {} seeds; to the goal, median [range]: {} episodes, {} env steps, \
         {} s ({jobs} job{} at once)",
        reached.len(),
        outcomes.len(),
        show(reached.iter().map(|g| g.episode as f64).collect(), 0),
        show(reached.iter().map(|g| g.env_steps as f64).collect(), 0),
        show(reached.iter().map(|g| g.seconds).collect(), 3),
        if jobs == 1 { "" } else { "s" }
    );
    Ok(())
}

fn write_csv(outcomes: &[SeedOutcome], jobs: usize, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "seed",
        "goal",
        "best_score",
        "episodes",
        "env_steps",
        "seconds",
        "jobs",
    ])?;
    for o in outcomes {
        let (episodes, steps, seconds) = figures(o);
        w.write_record([
            o.seed.to_string(),
            u8::from(o.goal.is_some()).to_string(),
            o.best_score.map_or(String::new(), |s| s.to_string()),
            episodes.to_string(),
            steps.to_string(),
            format!("{seconds:.6}"),
            jobs.to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}
