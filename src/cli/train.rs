//! `bolt train ENV`: train a tabular learner restrained by a bolt and write its curve and policy.
//!
//! The bolt is the spec document of `--spec` (every named formula with its reward) or the
//! environment's default spec. `-D name=value` sets spec parameters the document declares and
//! environment options (each takes the names it knows). Output in `--out DIR`: `curve.csv`,
//! `curve.png` and `policy.json` (replay it with `bolt run DIR/policy.json`); a summary on
//! stdout; a progress bar on stderr when it is a terminal.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use bolt::agent::policy::{BoltSource, Policy, PolicyMeta};
use bolt::agent::{Algorithm, Epsilon, LearnerConfig, RunConfig, StepSize, curve, train_with};
use bolt::bolt::{Bolt, BoltConfig, RewardMode, Rule};
use bolt::env::{EnvOptions, Environment, make_env, registry};
use bolt::export::read_automata;
use bolt::spec::{Spec, parse_define};
use bolt::translate::TranslateConfig;
use indicatif::{ProgressBar, ProgressStyle};

use super::diagnostic::render;

/// When the bolt pays, as a command-line value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RewardModeArg {
    /// When a DFA enters acceptance.
    OnEntry,
    /// Every step a DFA accepts.
    WhileAccepting,
    /// At the episode's end, for each accepting DFA.
    AtEnd,
}

/// Arguments of `bolt train`.
#[derive(clap::Args)]
#[command(
    after_help = "Environments: see `bolt train --list`. Defaults are the paper's: n-step \
SARSA, gamma 0.999, epsilon 0.2, n 100, step size 1/N."
)]
pub struct Args {
    /// The environment (`gridworld`, …).
    #[arg(required_unless_present = "list")]
    pub env: Option<String>,
    /// List the environments and exit.
    #[arg(long)]
    pub list: bool,
    /// A spec document (`*.bolt`), or a JSON automaton document written by `bolt translate
    /// --format json` (with the spec's rewards; reward 1 for an automaton without one);
    /// default: the environment's own spec.
    #[arg(long)]
    pub spec: Option<PathBuf>,
    /// The learner: q, sarsa, nsarsa, nq (n-step Q-learning), crm.
    #[arg(long, default_value = "nsarsa")]
    pub algo: String,
    /// Training episodes.
    #[arg(long, default_value_t = 1000)]
    pub episodes: u64,
    /// Stop after this many seconds.
    #[arg(long)]
    pub seconds: Option<f64>,
    /// The seed of every random choice.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A greedy evaluation episode after every E training episodes (0: none).
    #[arg(long, default_value_t = 100)]
    pub eval_every: u64,
    /// End training at the first greedy evaluation that reaches the goal.
    #[arg(long)]
    pub stop_on_goal: bool,
    /// Output directory.
    #[arg(long, default_value = "bolt-run")]
    pub out: PathBuf,
    /// Turn potential-based shaping off.
    #[arg(long)]
    pub no_shaping: bool,
    /// Discount γ.
    #[arg(long, default_value_t = 0.999)]
    pub gamma: f64,
    /// Exploration ε (constant; with --epsilon-half-visits, that of an unseen state).
    #[arg(long, default_value_t = 0.2)]
    pub epsilon: f64,
    /// Per-state ε: falls from --epsilon to --epsilon-end with the updates of each state,
    /// halfway after this many.
    #[arg(long)]
    pub epsilon_half_visits: Option<u64>,
    /// The limit of per-state ε.
    #[arg(long, default_value_t = 0.01, requires = "epsilon_half_visits")]
    pub epsilon_end: f64,
    /// Constant step size α (default: 1/N visits).
    #[arg(long)]
    pub alpha: Option<f64>,
    /// n of n-step SARSA.
    #[arg(long, default_value_t = 100)]
    pub nstep: usize,
    /// Initial Q value (optimistic when large).
    #[arg(long, default_value_t = 0.0)]
    pub q_init: f64,
    /// Episode step cap.
    #[arg(long, default_value_t = 1000)]
    pub max_steps: u64,
    /// When rewards are paid.
    #[arg(long, value_enum, default_value = "on-entry")]
    pub reward_mode: RewardModeArg,
    /// Spec parameters and environment options, `name=value`.
    #[arg(short = 'D', value_parser = parse_define)]
    pub define: Vec<(String, i64)>,
}

/// An environment and its bolt, built from names and a spec.
pub struct Setup {
    /// The environment.
    pub env: Box<dyn Environment>,
    /// The bolt.
    pub bolt: Bolt,
    /// Where the bolt came from.
    pub source: BoltSource,
}

/// Build the environment `name` with `options` and the bolt of `spec_path` (or the
/// environment's default spec), keeping only the overrides the spec declares. Spec errors are
/// rendered at their place and reported as `Ok(None)`.
pub fn setup(
    name: &str,
    options: &EnvOptions,
    spec: Option<(String, String)>,
    defines: &[(String, i64)],
    config: BoltConfig,
) -> anyhow::Result<Option<Setup>> {
    let env = make_env(name, options)?;
    if let Some((path, text)) = &spec
        && super::input::is_json_document(text)
    {
        let automata = read_automata(text).with_context(|| path.clone())?;
        if automata.is_empty() {
            bail!("{path}: the document has no automaton");
        }
        let rules = automata
            .into_iter()
            .map(|a| Rule {
                name: a.name,
                dfa: a.dfa,
                reward: a.reward.unwrap_or(1.0),
            })
            .collect();
        let bolt = Bolt::new(rules, config, &env.info().fluents).with_context(|| path.clone())?;
        return Ok(Some(Setup {
            env,
            bolt,
            source: BoltSource {
                path: path.clone(),
                text: text.clone(),
                overrides: Vec::new(),
            },
        }));
    }
    let (path, text) = match spec {
        Some(s) => s,
        None => match env.default_spec() {
            Some(t) => ("<env default>".to_owned(), t),
            None => bail!("environment `{name}` has no default spec: give one with --spec"),
        },
    };
    let declared = match Spec::parse(&text, &[]) {
        Ok(s) => s.params.into_iter().map(|(n, _)| n).collect::<Vec<_>>(),
        Err(e) => {
            eprint!("{}", render(&path, &text, e.span, &e.message, &e.expected));
            return Ok(None);
        }
    };
    let overrides: Vec<(String, i64)> = defines
        .iter()
        .filter(|(n, _)| declared.contains(n))
        .cloned()
        .collect();
    let spec = match Spec::parse(&text, &overrides) {
        Ok(s) => s,
        Err(e) => {
            eprint!("{}", render(&path, &text, e.span, &e.message, &e.expected));
            return Ok(None);
        }
    };
    if spec.formulas.is_empty() {
        bail!("{path}: the document has no `formula` statement");
    }
    let bolt = Bolt::from_spec(
        &spec,
        &TranslateConfig::default(),
        config,
        &env.info().fluents,
    )
    .with_context(|| path.clone())?;
    Ok(Some(Setup {
        env,
        bolt,
        source: BoltSource {
            path,
            text,
            overrides,
        },
    }))
}

/// Environment options from `-D` definitions (every one; environments ignore unknown names).
pub fn env_options(defines: &[(String, i64)]) -> EnvOptions {
    defines
        .iter()
        .map(|(n, v)| (n.clone(), v.to_string()))
        .collect()
}

/// Run `bolt train`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    if args.list {
        for e in registry() {
            outln!("{:<12} {}", e.name, e.about);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let Some(name) = &args.env else {
        bail!("give an environment (see --list)")
    };
    let algorithm: Algorithm = args.algo.parse()?;
    let learner = LearnerConfig {
        algorithm,
        gamma: args.gamma,
        epsilon: match args.epsilon_half_visits {
            Some(half_visits) => Epsilon::PerState {
                start: args.epsilon,
                end: args.epsilon_end,
                half_visits,
            },
            None => Epsilon::Constant(args.epsilon),
        },
        step_size: args
            .alpha
            .map_or(StepSize::InverseVisits, StepSize::Constant),
        n: args.nstep,
        q_init: args.q_init,
        ..LearnerConfig::default()
    };
    let bolt_config = BoltConfig {
        reward_mode: match args.reward_mode {
            RewardModeArg::OnEntry => RewardMode::OnEntry,
            RewardModeArg::WhileAccepting => RewardMode::WhileAccepting,
            RewardModeArg::AtEnd => RewardMode::AtEnd,
        },
        shaping: !args.no_shaping,
        gamma: args.gamma,
        max_episode_steps: Some(args.max_steps),
        ..BoltConfig::default()
    };
    let spec = match &args.spec {
        Some(p) => Some((
            p.display().to_string(),
            std::fs::read_to_string(p).with_context(|| p.display().to_string())?,
        )),
        None => None,
    };
    let options = env_options(&args.define);
    let Some(Setup {
        mut env,
        mut bolt,
        source,
    }) = setup(name, &options, spec, &args.define, bolt_config)?
    else {
        return Ok(ExitCode::from(2));
    };
    let run = RunConfig {
        episodes: args.episodes,
        max_seconds: args.seconds,
        seed: args.seed,
        eval_every: args.eval_every,
        stop_on_goal: args.stop_on_goal,
        ..RunConfig::default()
    };
    std::fs::create_dir_all(&args.out).with_context(|| args.out.display().to_string())?;
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(args.episodes);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} episodes {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let mut best: Option<u32> = None;
    let result = train_with(env.as_mut(), &mut bolt, &learner, &run, &mut |row| {
        if row.greedy {
            best = Some(best.map_or(row.score, |b| b.max(row.score)));
            bar.set_message(format!("best greedy score {}", best.unwrap_or(0)));
        } else {
            bar.set_position(row.episode);
        }
    })?;
    bar.finish_and_clear();
    let out = |f: &str| args.out.join(f);
    curve::write_csv(&result.curve, &out("curve.csv"))?;
    curve::write_png(&result.curve, &out("curve.png"), 960, 720)?;
    let meta = PolicyMeta {
        env: name.clone(),
        env_options: options,
        bolt_source: source,
        bolt: bolt.config().clone(),
        learner,
        run,
        rules: bolt
            .rules()
            .map(|r| (r.name.clone(), r.dfa.num_states()))
            .collect(),
        trained: (result.episodes, result.env_steps),
    };
    let n_obs = env.info().num_observations;
    Policy::from_learner(&result.learner, meta, n_obs).save(&out("policy.json"))?;
    print_summary(&result, &args.out)?;
    Ok(ExitCode::SUCCESS)
}

fn print_summary(r: &bolt::agent::TrainResult, out: &Path) -> std::io::Result<()> {
    let first_goal = r.curve.iter().find(|row| row.greedy && row.goal);
    outln!(
        "{} episodes, {} env steps, {:.2} s ({:.0} steps/s), {} updates; Q-table {} ({} bytes)",
        r.episodes,
        r.env_steps,
        r.seconds,
        r.env_steps as f64 / r.seconds.max(1e-9),
        r.updates,
        if r.learner.table().is_hashed() {
            "hashed"
        } else {
            "dense"
        },
        r.learner.table().memory_bytes(),
    );
    match (r.best_greedy_score(), first_goal) {
        (_, Some(g)) => outln!(
            "greedy goal first reached after {} episodes, {} env steps, {:.2} s",
            g.episode,
            g.env_steps,
            g.seconds
        ),
        (Some(s), None) => outln!("greedy goal never reached; best greedy score {s}"),
        (None, None) => outln!("no greedy evaluation ran"),
    }
    outln!("wrote {}/curve.csv, curve.png, policy.json", out.display());
    Ok(())
}
