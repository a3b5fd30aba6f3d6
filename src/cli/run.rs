//! `bolt run POLICY`: replay a saved greedy policy for one episode, printing every step.
//!
//! The environment and bolt are rebuilt from the policy's metadata (environment name and
//! options, the spec text and overrides, the bolt configuration). Each line shows the step,
//! the action, the environment's state, the fluents that hold, the DFA states, and the reward;
//! a state the training never wrote is marked `(unseen)` and gets action 0. A policy whose
//! embedded spec no longer gives the rules it was trained with (edited by hand) is refused. With
//! `--gif FILE` the episode is also drawn, frame by frame, as an animated GIF
//! (`bolt::picture`): the board and agent beside the bolt's DFA states and rewards.

use std::path::PathBuf;
use std::process::ExitCode;

use bolt::agent::policy::Policy;
use bolt::env::{AgentView, FluentView};
use bolt::picture::FilmConfig;
use bolt::translate::TranslateConfig;

use super::input::StateLimit;
use super::interrupt::Interrupt;
use super::output::Target;
use super::train::{Setup, setup};

/// Draw the episode into a temporary file, then write it to `path` through [`Target`], so that
/// a failure leaves nothing half-written and `path` may be any target `-o` takes.
fn write_gif(
    path: &std::path::Path,
    interrupt: &Interrupt,
    env: &mut dyn bolt::env::Environment,
    bolt: &mut bolt::bolt::Bolt,
    seed: u64,
    actions: &[bolt::env::ActionId],
    film: &FilmConfig,
) -> anyhow::Result<usize> {
    use std::os::unix::fs::PermissionsExt;
    let target = Target::new(path)?;
    let held = interrupt.temp_file(
        &std::env::temp_dir(),
        std::ffi::OsStr::new("bolt-run.gif"),
        std::fs::Permissions::from_mode(0o600),
    )?;
    let frames = bolt::picture::write_gif(held.path()?, env, bolt, seed, actions, film)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let bytes = std::fs::read(held.path()?)?;
    target.write(interrupt, |w| Ok(w.write_all(&bytes)?))?;
    Ok(frames)
}

/// Arguments of `bolt run`.
#[derive(clap::Args)]
pub struct Args {
    /// A `policy.json` written by `bolt train`.
    pub policy: PathBuf,
    /// The reset seed of the episode.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub limit: StateLimit,
    /// Also draw the episode as an animated GIF: the board, the agent, the DFA states and the
    /// rewards, one frame per step.
    #[arg(long, value_name = "FILE")]
    pub gif: Option<PathBuf>,
    /// Milliseconds each GIF frame is shown.
    #[arg(long, default_value_t = 250, requires = "gif")]
    pub frame_ms: u32,
    /// The most GIF frames; longer episodes keep every step where a DFA moved and every k-th.
    #[arg(long, default_value_t = 400, requires = "gif")]
    pub max_frames: usize,
}

/// Run `bolt run`.
pub fn run(args: &Args, interrupt: &Interrupt) -> anyhow::Result<ExitCode> {
    let policy = Policy::load(&args.policy)?;
    let m = &policy.meta;
    let src = &m.bolt_source;
    let spec = Some((src.path.clone(), src.text.clone()));
    // The environment's options and the spec's overrides, each name once (a policy may list a
    // spec parameter among its environment options too).
    let defines: std::collections::BTreeMap<String, String> = m
        .env_options
        .iter()
        .map(|(n, v)| (n.clone(), v.clone()))
        .chain(
            src.overrides
                .iter()
                .map(|(n, v)| (n.clone(), v.to_string())),
        )
        .collect();
    let defines: Vec<(String, String)> = defines.into_iter().collect();
    let translate = TranslateConfig {
        max_states: args.limit.max_states,
        max_memory: args.limit.memory(),
        ..TranslateConfig::default()
    };
    let Some(Setup {
        mut env, mut bolt, ..
    }) = setup(&m.env, spec, &defines, m.bolt.clone(), &translate)?
    else {
        return Ok(ExitCode::from(2));
    };
    let rebuilt: Vec<(String, usize)> = bolt
        .rules()
        .map(|r| (r.name.clone(), r.dfa.num_states()))
        .collect();
    if rebuilt != m.rules {
        let show = |rules: &[(String, usize)]| {
            rules
                .iter()
                .map(|(n, s)| format!("{n} ({s} states)"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        anyhow::bail!(
            "{}: the policy's spec gives the rules {}, but the policy was trained with {}; \
             the spec was changed after training",
            args.policy.display(),
            show(&rebuilt),
            show(&m.rules)
        );
    }
    if env.info().num_observations != policy.num_observations
        || env.info().num_actions != policy.num_actions
    {
        anyhow::bail!(
            "{}: the rebuilt environment does not match the policy's sizes",
            args.policy.display()
        );
    }
    let n_obs = env.info().num_observations;
    let names = env.info().fluents.clone();
    let actions = env.info().action_names.clone();
    let mut fluents = vec![false; names.len()];
    let obs = AgentView::new(env.as_mut()).reset(args.seed);
    bolt.reset();
    let mut s = bolt.encode(obs, n_obs);
    outln!(
        "start  {}  q={:?}",
        env.render(),
        bolt.states().iter().map(|q| q.0).collect::<Vec<_>>()
    );
    let mut total = 0.0;
    let mut step = 0u64;
    let mut taken = Vec::new();
    loop {
        let (a, seen) = match policy.action(s) {
            Some(a) => (a, ""),
            None => (bolt::env::ActionId(0), " (unseen)"),
        };
        taken.push(a);
        let r = AgentView::new(env.as_mut()).step(a);
        let b = bolt.step(&FluentView::new(env.as_ref()), &r);
        FluentView::new(env.as_ref()).sense(&mut fluents);
        let on: Vec<&str> = names
            .iter()
            .zip(&fluents)
            .filter(|(_, v)| **v)
            .map(|(n, _)| n.as_str())
            .collect();
        step += 1;
        total += r.reward + b.reward;
        outln!(
            "{step:>5}  {}{seen}  {}  {{{}}}  q={:?}  reward {}",
            actions.get(a.index()).map_or("?", String::as_str),
            env.render(),
            on.join(", "),
            bolt.states().iter().map(|q| q.0).collect::<Vec<_>>(),
            r.reward + b.reward,
        );
        if b.terminated || b.truncated {
            break;
        }
        s = bolt.encode(r.observation, n_obs);
    }
    let summary = bolt.summary();
    if let Some(path) = &args.gif {
        let film = FilmConfig {
            frame_ms: args.frame_ms,
            max_frames: args.max_frames,
        };
        let frames = write_gif(
            path,
            interrupt,
            env.as_mut(),
            &mut bolt,
            args.seed,
            &taken,
            &film,
        )?;
        outln!("wrote {} ({frames} frames)", path.display());
    }
    outln!(
        "{step} steps, return {total}, score {}, goal {}",
        summary.score,
        if summary.goal {
            "reached"
        } else {
            "not reached"
        }
    );
    Ok(ExitCode::SUCCESS)
}
