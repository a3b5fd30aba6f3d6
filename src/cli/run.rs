//! `bolt run POLICY`: replay a saved greedy policy for one episode, printing every step.
//!
//! The environment and bolt are rebuilt from the policy's metadata (environment name and
//! options, the spec text and overrides, the bolt configuration). Each line shows the step,
//! the action, the environment's state, the fluents that hold, the DFA states, and the reward;
//! a state the training never wrote is marked `(unseen)` and gets action 0. With `--gif FILE`
//! the episode is also drawn, frame by frame, as an animated GIF (`bolt::picture`): the board
//! and agent beside the bolt's DFA states and rewards.

use std::path::PathBuf;
use std::process::ExitCode;

use bolt::agent::policy::Policy;
use bolt::env::{AgentView, FluentView};
use bolt::picture::FilmConfig;

use super::train::{Setup, setup};

/// Draw the episode to a temporary file beside `path`, renamed over it when complete, so that
/// a failure leaves no half-written GIF.
fn write_gif(
    path: &std::path::Path,
    env: &mut dyn bolt::env::Environment,
    bolt: &mut bolt::bolt::Bolt,
    seed: u64,
    actions: &[bolt::env::ActionId],
    film: &FilmConfig,
) -> anyhow::Result<usize> {
    let name = path.file_name().map_or_else(
        || "episode.gif".into(),
        |n| n.to_string_lossy().into_owned(),
    );
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let written = bolt::picture::write_gif(&tmp, env, bolt, seed, actions, film)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
        .and_then(|frames| {
            std::fs::rename(&tmp, path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            Ok(frames)
        });
    if written.is_err() {
        // Nothing of ours may stay behind; a missing temporary file is no error.
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Arguments of `bolt run`.
#[derive(clap::Args)]
pub struct Args {
    /// A `policy.json` written by `bolt train`.
    pub policy: PathBuf,
    /// The reset seed of the episode.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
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
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let policy = Policy::load(&args.policy)?;
    let m = &policy.meta;
    let src = &m.bolt_source;
    let spec = Some((src.path.clone(), src.text.clone()));
    let Some(Setup {
        mut env, mut bolt, ..
    }) = setup(&m.env, &m.env_options, spec, &src.overrides, m.bolt.clone())?
    else {
        return Ok(ExitCode::from(2));
    };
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
        let frames = write_gif(path, env.as_mut(), &mut bolt, args.seed, &taken, &film)?;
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
