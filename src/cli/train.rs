//! `bolt train ENV`: train a tabular learner restrained by a bolt and write its curve and policy.
//!
//! The learner, shaping, budget and evaluation are the environment's [`Recipe`] (one that
//! reaches the goal on seed 0 within a minute), each flag overriding its part; the line printed
//! first says what was chosen. A run stops at its first greedy evaluation at the goal unless
//! `--no-stop`. `--seconds` without `--episodes` trains until the goal or the time.
//!
//! The bolt is the spec document of `--spec` (every named formula with its reward) or the
//! environment's default spec. `-D name=value` sets environment options and spec parameters the
//! document declares (a name may be both, e.g. Breakout's `rows`; a name that is neither, or
//! given twice, is an error). Output in `--out DIR`: `curve.csv`, `curve.png` and `policy.json`
//! (replay it with `bolt run DIR/policy.json`), each written whole or not at all; a summary on
//! stdout; a progress bar on stderr when it is a terminal. With `--seeds K` the K runs go to
//! `DIR/seed-S/`, up to `--jobs` at once (see [`super::train_seeds`]). The first Ctrl-C ends
//! training after the current episode and writes the files of the episodes done (exit code 130).

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use bolt::agent::policy::{BoltSource, Policy, PolicyMeta};
use bolt::agent::{Epsilon, LearnerConfig, Recipe, RunConfig, StepSize, TrainResult, curve, train};
use bolt::bolt::{Bolt, BoltConfig, RewardMode, Rule};
use bolt::env::{EnvOptions, Environment, make_env, registry};
use bolt::export::read_automata;
use bolt::spec::{Document, Overrides, parse_define};
use bolt::translate::TranslateConfig;
use indicatif::{ProgressBar, ProgressStyle};

use super::diagnostic::render;
use super::input::{StateLimit, unique_defines};
use super::interrupt::{INTERRUPTED, Interrupt};
use super::output::Target;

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
    after_help = "Environments: see `bolt train --list`. Every environment has its own \
defaults (learner, shaping, episodes, evaluation), chosen to reach its goal on seed 0 within a \
minute; the first line printed says what they are, and every flag below overrides its part. \
The paper's learner is `--algo nsarsa --alpha 1/N --shaping` (gamma 0.999, epsilon 0.2, n 100)."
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
    /// The learner: q, sarsa, nsarsa, nq (n-step Q-learning), crm [default: the environment's].
    #[arg(long)]
    pub algo: Option<String>,
    /// Training episodes [default: the environment's; unlimited with --seconds].
    #[arg(long)]
    pub episodes: Option<u64>,
    /// Stop after this many seconds (alone: train until the goal or the time).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// The seed of every random choice (with --seeds, the first seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Train K runs, on seeds SEED..SEED+K, and print a table of them.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub seeds: u64,
    /// Runs trained at once with --seeds [default: every core].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub jobs: Option<u64>,
    /// A greedy evaluation episode after every E training episodes (0: none) [default: the
    /// environment's].
    #[arg(long)]
    pub eval_every: Option<u64>,
    /// Spend the whole budget instead of stopping at the first greedy evaluation at the goal.
    #[arg(long)]
    pub no_stop: bool,
    /// Stop at the first greedy evaluation at the goal (the default).
    #[arg(long, hide = true, conflicts_with = "no_stop")]
    pub stop_on_goal: bool,
    /// Output directory.
    #[arg(long, default_value = "bolt-run")]
    pub out: PathBuf,
    /// Turn potential-based shaping on.
    #[arg(long, conflicts_with = "no_shaping")]
    pub shaping: bool,
    /// Turn potential-based shaping off.
    #[arg(long)]
    pub no_shaping: bool,
    /// Discount γ [default: 0.999].
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Exploration ε (constant; with --epsilon-half-visits, that of an unseen state)
    /// [default: 0.2].
    #[arg(long)]
    pub epsilon: Option<f64>,
    /// Per-state ε: falls from --epsilon to --epsilon-end with the updates of each state,
    /// halfway after this many.
    #[arg(long)]
    pub epsilon_half_visits: Option<u64>,
    /// The limit of per-state ε.
    #[arg(long, default_value_t = 0.01, requires = "epsilon_half_visits")]
    pub epsilon_end: f64,
    /// Step size α: a constant in (0, 1], or `1/N` (N the updates of the pair so far).
    #[arg(long, value_parser = parse_step_size)]
    pub alpha: Option<StepSize>,
    /// n of the n-step learners [default: 100].
    #[arg(long)]
    pub nstep: Option<usize>,
    /// Initial Q value (optimistic when large) [default: 0].
    #[arg(long)]
    pub q_init: Option<f64>,
    /// Episode step cap.
    #[arg(long, default_value_t = 1000)]
    pub max_steps: u64,
    /// When rewards are paid.
    #[arg(long, value_enum, default_value = "on-entry")]
    pub reward_mode: RewardModeArg,
    /// Environment options and spec parameters, `name=value` (repeatable, each name once).
    #[arg(short = 'D', value_parser = parse_define)]
    pub define: Vec<(String, i64)>,
    #[command(flatten)]
    pub limit: StateLimit,
}

/// The name of an environment's own spec in messages and policies.
const DEFAULT_SPEC: &str = "<env default>";

/// `--alpha`: a number or `1/N`.
fn parse_step_size(text: &str) -> Result<StepSize, String> {
    if text.eq_ignore_ascii_case("1/n") {
        return Ok(StepSize::InverseVisits);
    }
    text.parse::<f64>()
        .map(StepSize::Constant)
        .map_err(|_| format!("`{text}` is neither a number nor 1/N"))
}

/// An environment and its bolt, built from names and a spec.
pub struct Setup {
    /// The environment.
    pub env: Box<dyn Environment>,
    /// The bolt.
    pub bolt: Bolt,
    /// Where the bolt came from.
    pub source: BoltSource,
    /// The environment's options among the definitions.
    pub env_options: EnvOptions,
}

/// Build the environment `name` and the bolt of `spec` (path and text; default: the
/// environment's own). Each of `defines` must be an option of the environment or a parameter
/// the spec declares, and goes to each that has it (the rule of `bolt::spec::Overrides`). Spec
/// errors, an unknown name among them, are rendered at their place and reported as `Ok(None)`.
pub fn setup(
    name: &str,
    spec: Option<(String, String)>,
    defines: &[(String, String)],
    config: BoltConfig,
    translate: &TranslateConfig,
) -> anyhow::Result<Option<Setup>> {
    unique_defines(defines).map_err(anyhow::Error::msg)?;
    let known = known_options(name);
    let env_options = env_options(name, defines);
    let env = make_env(name, &env_options)?;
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
            env_options,
        }));
    }
    let (path, text) = match spec {
        Some(s) => s,
        None => match env.default_spec() {
            Some(t) => (DEFAULT_SPEC.to_owned(), t),
            None => bail!("environment `{name}` has no default spec: give one with --spec"),
        },
    };
    // `-D` names the spec declares set its parameters; the others must be the environment's.
    let values = defines
        .iter()
        .map(|(n, v)| match v.parse::<i64>() {
            Ok(v) => Ok((n.clone(), v)),
            Err(_) => Err(anyhow::anyhow!("-D {n}={v}: the value must be an integer")),
        })
        .collect::<anyhow::Result<Vec<(String, i64)>>>()?;
    let overrides =
        Overrides::new(&values).shared_with(format!("environment `{name}`"), known.iter().copied());
    let spec = match Document::parse(&text).and_then(|d| d.expand(&overrides)) {
        Ok(s) => s,
        Err(e) => {
            eprint!("{}", render(&path, &text, e.span, &e.message, &e.expected));
            return Ok(None);
        }
    };
    if spec.formulas.is_empty() {
        bail!("{path}: the document has no `formula` statement");
    }
    let bolt = Bolt::from_spec(&spec, translate, config, &env.info().fluents)
        .with_context(|| path.clone())?;
    Ok(Some(Setup {
        env,
        bolt,
        source: BoltSource {
            path,
            text,
            overrides: spec.overrides.clone(),
        },
        env_options,
    }))
}

/// The option names of environment `name` (none for an unknown name).
fn known_options(name: &str) -> &'static [&'static str] {
    registry()
        .iter()
        .find(|e| e.name == name)
        .map_or(&[], |e| e.options)
}

/// The environment's options among `defines`.
fn env_options(name: &str, defines: &[(String, String)]) -> EnvOptions {
    let known = known_options(name);
    defines
        .iter()
        .filter(|(n, _)| known.contains(&n.as_str()))
        .cloned()
        .collect()
}

/// Everything one run needs but its seed: what to build and how to train.
pub struct Plan {
    /// The environment's registry name.
    pub name: String,
    /// The spec document given (path and text), if any.
    pub spec: Option<(String, String)>,
    /// The `-D` definitions (environment options and spec parameters).
    pub defines: Vec<(String, String)>,
    /// The bolt's configuration.
    pub bolt: BoltConfig,
    /// The translation of the bolt's formulas.
    pub translate: TranslateConfig,
    /// The learner's configuration.
    pub learner: LearnerConfig,
    /// Budget and evaluation (its seed is replaced by each run's).
    pub run: RunConfig,
}

impl Plan {
    /// Build the environment and bolt (rendering spec errors: `Ok(None)`).
    pub fn setup(&self) -> anyhow::Result<Option<Setup>> {
        setup(
            &self.name,
            self.spec.clone(),
            &self.defines,
            self.bolt.clone(),
            &self.translate,
        )
    }

    /// Train `setup` with `seed`, calling `on_row` after every episode (a
    /// [`ControlFlow::Break`] ends the run after that episode).
    pub fn train(
        &self,
        setup: &mut Setup,
        seed: u64,
        on_row: &mut dyn FnMut(&bolt::agent::CurveRow) -> ControlFlow<()>,
    ) -> anyhow::Result<TrainResult> {
        let run = RunConfig {
            seed,
            ..self.run.clone()
        };
        Ok(train(
            setup.env.as_mut(),
            &mut setup.bolt,
            &self.learner,
            &run,
            Some(on_row),
        )?)
    }

    /// Write `curve.csv`, `curve.png` and `policy.json` of a run into `dir`, each whole or not
    /// at all.
    pub fn write(
        &self,
        setup: &Setup,
        result: &TrainResult,
        seed: u64,
        dir: &Path,
        interrupt: &Interrupt,
    ) -> anyhow::Result<()> {
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
        let write = |file: &str, body: &dyn Fn(&mut dyn std::io::Write) -> anyhow::Result<()>| {
            Target::new(&dir.join(file))?.write(interrupt, body)
        };
        write("curve.csv", &|w| Ok(curve::write_csv(&result.curve, w)?))?;
        let algo = serde_json::to_value(self.learner.algorithm)?;
        let title = format!(
            "bolt train {}: {} learner, seed {seed}",
            self.name,
            algo.as_str().unwrap_or_default()
        );
        write("curve.png", &|w| {
            Ok(curve::write_png(&result.curve, w, &title, 960, 720)?)
        })?;
        let meta = PolicyMeta {
            env: self.name.clone(),
            env_options: setup.env_options.clone(),
            bolt_source: setup.source.clone(),
            bolt: setup.bolt.config().clone(),
            learner: self.learner.clone(),
            run: RunConfig {
                seed,
                ..self.run.clone()
            },
            rules: setup
                .bolt
                .rules()
                .map(|r| (r.name.clone(), r.dfa.num_states()))
                .collect(),
            trained: (result.episodes, result.env_steps),
        };
        let n_obs = setup.env.info().num_observations;
        let policy = Policy::from_learner(&result.learner, meta, n_obs);
        write("policy.json", &|w| {
            Ok(serde_json::to_writer_pretty(w, &policy)?)
        })
    }
}

/// The environment's recipe with every flag the user gave in its place.
fn chosen(args: &Args, recipe: &Recipe) -> anyhow::Result<Recipe> {
    let mut r = recipe.clone();
    let l = &mut r.learner;
    if let Some(a) = &args.algo {
        l.algorithm = a.parse()?;
    }
    if let Some(g) = args.gamma {
        l.gamma = g;
    }
    let start = args.epsilon.unwrap_or(match l.epsilon {
        Epsilon::Constant(e) => e,
        Epsilon::Linear { start, .. } | Epsilon::PerState { start, .. } => start,
    });
    if let Some(half_visits) = args.epsilon_half_visits {
        l.epsilon = Epsilon::PerState {
            start,
            end: args.epsilon_end,
            half_visits,
        };
    } else if let Some(e) = args.epsilon {
        l.epsilon = Epsilon::Constant(e);
    }
    if let Some(a) = args.alpha {
        l.step_size = a;
    }
    if let Some(n) = args.nstep {
        l.n = n;
    }
    if let Some(q) = args.q_init {
        l.q_init = q;
    }
    if args.shaping || args.no_shaping {
        r.shaping = args.shaping;
    }
    r.run.episodes = match (args.episodes, args.seconds) {
        (Some(e), _) => e,
        (None, Some(_)) => u64::MAX,
        (None, None) => recipe.run.episodes,
    };
    r.run.max_seconds = args.seconds;
    if let Some(e) = args.eval_every {
        r.run.eval_every = e;
    }
    r.run.stop_on_goal = !args.no_stop;
    Ok(r)
}

/// Run `bolt train`.
pub fn run(args: &Args, interrupt: &Interrupt) -> anyhow::Result<ExitCode> {
    if args.list {
        for e in registry() {
            outln!("{:<12} {}", e.name, e.about);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let Some(name) = &args.env else {
        bail!("give an environment (see --list)")
    };
    if args.out.exists() && !args.out.is_dir() {
        bail!("--out {}: not a directory", args.out.display());
    }
    let defines: Vec<(String, String)> = args
        .define
        .iter()
        .map(|(n, v)| (n.clone(), v.to_string()))
        .collect();
    let recipe = make_env(name, &env_options(name, &defines))?.recipe();
    let choice = chosen(args, &recipe)?;
    let bolt = BoltConfig {
        reward_mode: match args.reward_mode {
            RewardModeArg::OnEntry => RewardMode::OnEntry,
            RewardModeArg::WhileAccepting => RewardMode::WhileAccepting,
            RewardModeArg::AtEnd => RewardMode::AtEnd,
        },
        shaping: choice.shaping,
        gamma: choice.learner.gamma,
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
    let plan = Plan {
        name: name.clone(),
        spec,
        defines,
        bolt,
        translate: TranslateConfig {
            max_states: args.limit.max_states,
            max_memory: args.limit.memory(),
            ..TranslateConfig::default()
        },
        learner: choice.learner.clone(),
        run: choice.run.clone(),
    };
    let Some(mut setup) = plan.setup()? else {
        return Ok(ExitCode::from(2));
    };
    outln!("{name}: {}", choice.describe());
    if choice == recipe {
        outln!(
            "  the defaults of {name} ({}); flags override each part",
            recipe.reason
        );
    } else {
        outln!("  the defaults of {name} with your flags");
    }
    if args.seeds > 1 {
        let jobs = args
            .jobs
            .map_or_else(bolt::agent::all_cores, |j| j as usize);
        return super::train_seeds::run(&plan, args.seed, args.seeds, jobs, &args.out, interrupt);
    }
    let bar = progress_bar(&plan.run);
    let mut best: Option<u32> = None;
    interrupt.finish_work_on_first();
    let result = plan.train(&mut setup, args.seed, &mut |row| {
        if row.greedy {
            // Only here, so that training episodes cost no formatting.
            best = Some(best.map_or(row.score, |b| b.max(row.score)));
            bar.set_message(format!(
                "best greedy score {} after {} episodes",
                best.unwrap_or(0),
                row.episode
            ));
        } else if plan.run.episodes == u64::MAX {
            bar.set_position((row.seconds * 1000.0) as u64);
        } else {
            bar.set_position(row.episode);
        }
        if interrupt.requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })?;
    bar.finish_and_clear();
    plan.write(&setup, &result, args.seed, &args.out, interrupt)?;
    print_summary(&result, &args.out)?;
    if interrupt.requested() {
        eprintln!(
            "interrupted after {} episodes; the files hold those episodes",
            result.episodes
        );
        return Ok(ExitCode::from(INTERRUPTED));
    }
    Ok(ExitCode::SUCCESS)
}

/// A bar over the episode budget, or over the seconds when episodes are unlimited; hidden
/// when stderr is not a terminal.
fn progress_bar(run: &RunConfig) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let by_time = run.episodes == u64::MAX;
    let len = match run.max_seconds {
        Some(s) if by_time => (s * 1000.0) as u64,
        _ => run.episodes,
    };
    let template = if by_time {
        "{bar:40} {percent:>3}% of the time, {msg} [{elapsed_precise}]"
    } else {
        "{bar:40} {pos}/{len} episodes, {msg} [{elapsed_precise}]"
    };
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message("no greedy evaluation yet");
    bar
}

fn print_summary(r: &TrainResult, out: &Path) -> std::io::Result<()> {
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
