//! The learning-study harness shared by the environment examples: several learners × seeds,
//! each trained with [`bolt::agent::train`]; per run, the first greedy evaluation that reaches
//! the goal (every DFA accepting), with the training env steps and seconds to it; then, per
//! learner, the median and range over the seeds. Budgets come from the command line:
//! `--episodes N --seeds K --seconds S --eval-every E --learners nsarsa,crm`
//! (`--learners` picks among `nsarsa`, `nsarsa+shaping`, `nq`, `nq+shaping`, `crm`,
//! `crm+shaping`, and the tuned n-step SARSA variants `nsarsa-a0.1` (constant step size 0.1
//! instead of 1/N) and `nsarsa-a0.1-eps-state` (also per-state ε from 0.2 to 0.01, halfway at
//! 1000 updates of the state)). Each run stops at its first greedy success
//! ([`RunConfig::stop_on_goal`]).

use bolt::agent::{Algorithm, Epsilon, LearnerConfig, RunConfig, StepSize, train};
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

fn median_range(mut xs: Vec<f64>, digits: usize) -> String {
    if xs.is_empty() {
        return "-".into();
    }
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    let med = if n % 2 == 1 {
        xs[n / 2]
    } else {
        (xs[n / 2 - 1] + xs[n / 2]) / 2.0
    };
    format!(
        "{med:.digits$} [{:.digits$}, {:.digits$}]",
        xs[0],
        xs[n - 1]
    )
}

/// Run the study: `make` builds a fresh environment, `spec` is the bolt's document with
/// `defs` overrides, `gamma` the discount.
pub fn run(
    title: &str,
    make: &dyn Fn() -> Box<dyn Environment>,
    spec: &str,
    defs: &[(String, i64)],
    gamma: f64,
    budget: &Budget,
) -> Result<(), String> {
    let spec = Spec::parse(spec, defs).map_err(|e| format!("{e:?}"))?;
    println!(
        "# {title}: {} episodes max, {} seeds, seconds {:?}, greedy evaluation every {}",
        budget.episodes, budget.seeds, budget.seconds, budget.eval_every
    );
    println!("learner\tseed\tgoal\tbest_score\tepisodes\tenv_steps\tseconds");
    for name in &budget.learners {
        let (config, shaping) = learner(name, gamma)?;
        let (mut steps, mut secs, mut reached) = (Vec::new(), Vec::new(), 0);
        for seed in 0..budget.seeds {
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
            let result = train(&mut *env, &mut bolt, &config, &run).map_err(|e| e.to_string())?;
            let best = result.best_greedy_score().unwrap_or(0);
            match result.curve.iter().find(|r| r.greedy && r.goal) {
                Some(r) => {
                    reached += 1;
                    steps.push(r.env_steps as f64);
                    secs.push(r.seconds);
                    println!(
                        "{name}\t{seed}\tyes\t{best}\t{}\t{}\t{:.3}",
                        r.episode, r.env_steps, r.seconds
                    );
                }
                None => println!(
                    "{name}\t{seed}\tno\t{best}\t{}\t{}\t{:.3}",
                    result.episodes, result.env_steps, result.seconds
                ),
            }
        }
        println!(
            "## {name}: goal in {reached}/{} seeds; env steps to goal median [range] {}; seconds {}",
            budget.seeds,
            median_range(steps, 0),
            median_range(secs, 3)
        );
    }
    Ok(())
}
