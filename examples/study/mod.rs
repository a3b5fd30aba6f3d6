//! The learning-study harness shared by the environment examples: several learners × seeds,
//! each trained with [`bolt::agent::train`]; per run, the first greedy evaluation that reaches
//! the goal (every DFA accepting), with the training env steps and seconds to it; then, per
//! learner, the median and range over the seeds. Budgets come from the command line:
//! `--episodes N --seeds K --seconds S --eval-every E --jobs J --learners nsarsa,crm`
//! (`--learners` picks among `nsarsa`, `nsarsa+shaping`, `nq`, `nq+shaping`, `crm`,
//! `crm+shaping`, and the tuned n-step SARSA variants `nsarsa-a0.1` (constant step size 0.1
//! instead of 1/N) and `nsarsa-a0.1-eps-state` (also per-state ε from 0.2 to 0.01, halfway at
//! 1000 updates of the state)). Each run stops at its first greedy success
//! ([`RunConfig::stop_on_goal`]). The seeds of a learner run `--jobs` at a time (default: every
//! core; [`run_seeds`]): the results are those of one run after another, the seconds are
//! measured with that many runs sharing the machine, and the header says how many.

use bolt::agent::{
    Algorithm, Epsilon, LearnerConfig, RunConfig, SeedOutcome, Spread, StepSize, all_cores,
    run_seeds, train,
};
use bolt::bolt::{Bolt, BoltConfig};
use bolt::env::Environment;
use bolt::spec::Spec;
use bolt::translate::TranslateConfig;

/// Budgets of a study.
pub struct Budget {
    pub episodes: u64,
    pub seeds: u64,
    pub seconds: Option<f64>,
    pub eval_every: u64,
    pub jobs: usize,
    pub learners: Vec<String>,
}

impl Budget {
    /// The defaults overridden by the command line; `Err` on a malformed argument.
    // Each example compiles its own copy of this module and calls one of the two constructors.
    #[allow(dead_code)]
    pub fn from_args(episodes: u64, seeds: u64, eval_every: u64) -> Result<Budget, String> {
        Budget::from_args_with(
            episodes,
            seeds,
            eval_every,
            &["nsarsa", "nsarsa+shaping", "crm", "crm+shaping"],
        )
    }

    /// [`Budget::from_args`] with another default learner list.
    pub fn from_args_with(
        episodes: u64,
        seeds: u64,
        eval_every: u64,
        learners: &[&str],
    ) -> Result<Budget, String> {
        let mut b = Budget {
            episodes,
            seeds,
            seconds: None,
            eval_every,
            jobs: all_cores(),
            learners: learners.iter().map(|s| s.to_string()).collect(),
        };
        let args: Vec<String> = std::env::args().skip(1).collect();
        let mut it = args.iter();
        while let Some(flag) = it.next() {
            let value = it.next().ok_or(format!("{flag} needs a value"))?;
            let bad = || format!("{flag}: `{value}` is not a number");
            match flag.as_str() {
                "--episodes" => b.episodes = value.parse().map_err(|_| bad())?,
                "--seeds" => b.seeds = value.parse().map_err(|_| bad())?,
                "--seconds" => b.seconds = Some(value.parse().map_err(|_| bad())?),
                "--eval-every" => b.eval_every = value.parse().map_err(|_| bad())?,
                "--jobs" => b.jobs = value.parse().map_err(|_| bad())?,
                "--learners" => b.learners = value.split(',').map(String::from).collect(),
                _ => return Err(format!("unknown argument {flag}")),
            }
        }
        Ok(b)
    }
}

/// One learner's configuration by name.
fn learner(name: &str, gamma: f64) -> Result<(LearnerConfig, bool), String> {
    let (algo, shaping) = match name {
        "nsarsa" => (Algorithm::NStepSarsa, false),
        "nsarsa+shaping" => (Algorithm::NStepSarsa, true),
        "nq" => (Algorithm::NStepQ, false),
        "nq+shaping" => (Algorithm::NStepQ, true),
        "crm" => (Algorithm::Crm, false),
        "crm+shaping" => (Algorithm::Crm, true),
        "nsarsa-a0.1" | "nsarsa-a0.1-eps-state" => (Algorithm::NStepSarsa, false),
        _ => return Err(format!("unknown learner `{name}`")),
    };
    let mut config = LearnerConfig::with_algorithm(algo);
    config.gamma = gamma;
    if name.starts_with("nsarsa-a0.1") {
        config.step_size = StepSize::Constant(0.1);
    }
    if name.ends_with("-eps-state") {
        config.epsilon = Epsilon::PerState {
            start: 0.2,
            end: 0.01,
            half_visits: 1000,
        };
    }
    Ok((config, shaping))
}

/// Run the study: `make` builds a fresh environment, `spec` is the bolt's document with
/// `defs` overrides, `gamma` the discount.
pub fn run(
    title: &str,
    make: &(dyn Fn() -> Box<dyn Environment> + Sync),
    spec: &str,
    defs: &[(String, i64)],
    gamma: f64,
    budget: &Budget,
) -> Result<(), String> {
    let spec = Spec::parse(spec, defs).map_err(|e| format!("{e:?}"))?;
    let seeds: Vec<u64> = (0..budget.seeds).collect();
    let jobs = budget.jobs.clamp(1, seeds.len().max(1));
    println!(
        "# {title}: {} episodes max, {} seeds, seconds {:?}, greedy evaluation every {}, \
         {jobs} job(s) at once",
        budget.episodes, budget.seeds, budget.seconds, budget.eval_every
    );
    println!("learner\tseed\tgoal\tbest_score\tepisodes\tenv_steps\tseconds");
    for name in &budget.learners {
        let (config, shaping) = learner(name, gamma)?;
        let one = |seed: u64| -> Result<SeedOutcome, String> {
            let mut env = make();
            let bolt_config = BoltConfig {
                shaping,
                ..BoltConfig::default()
            };
            let mut bolt = Bolt::from_spec(
                &spec,
                &TranslateConfig::default(),
                bolt_config,
                &env.info().fluents,
            )
            .map_err(|e| e.to_string())?;
            let run = RunConfig {
                episodes: budget.episodes,
                max_seconds: budget.seconds,
                seed,
                eval_every: budget.eval_every,
                eval_episodes: 1,
                stop_on_goal: true,
                ..RunConfig::default()
            };
            let result =
                train(&mut *env, &mut bolt, &config, &run, None).map_err(|e| e.to_string())?;
            Ok(SeedOutcome::of(seed, &result))
        };
        let outcomes = run_seeds(&seeds, jobs, one, |_| {})
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        for o in &outcomes {
            let best = o.best_score.unwrap_or(0);
            let (goal, episodes, steps, seconds) = match o.goal {
                Some(g) => ("yes", g.episode, g.env_steps, g.seconds),
                None => ("no", o.episodes, o.env_steps, o.seconds),
            };
            println!(
                "{name}\t{}\t{goal}\t{best}\t{episodes}\t{steps}\t{seconds:.3}",
                o.seed
            );
        }
        let reached: Vec<_> = outcomes.iter().filter_map(|o| o.goal).collect();
        let show = |xs: Vec<f64>, digits| Spread::of(xs).map_or("-".into(), |s| s.show(digits));
        println!(
            "## {name}: goal in {}/{} seeds; env steps to goal median [range] {}; seconds {}",
            reached.len(),
            budget.seeds,
            show(reached.iter().map(|g| g.env_steps as f64).collect(), 0),
            show(reached.iter().map(|g| g.seconds).collect(), 3)
        );
    }
    Ok(())
}
