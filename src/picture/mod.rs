//! Pictures of what an agent does: an episode drawn frame by frame as an animated GIF.
//!
//! Each frame shows the board on the left ([`board`]: the grid with its coloured cells, items
//! or workshops and the agent, or Breakout's bricks, ball and paddle), with the agent's trail
//! and numbered green marks where a DFA of the bolt changed state; and on the right the step,
//! the action, the reward and the return so far, the fluents that hold, and every DFA of the
//! bolt as a row of its states — the current one filled orange, those entered this episode
//! grey, accepting ones ringed green. The last frame says whether the goal was reached and is
//! held for a second.
//!
//! [`write_gif`] replays a recorded action sequence from a reset, so the pictures are those of
//! the episode that produced the actions (environments are deterministic given the seed and
//! the actions). Costs: drawing a frame takes about a millisecond; encoding it (colour
//! quantisation of the whole frame) takes tens of milliseconds, so long episodes are
//! thinned to at most `max_frames` frames, keeping every step where a DFA moved.

pub mod board;

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::automaton::StateId;
use crate::bolt::Bolt;
use crate::env::{ActionId, AgentView, Environment, FluentView};
use crate::plot::{Canvas, FONT, PlotError};

pub use board::{Cell, History, Scene, draw_scene, scene};

/// Frame size, pixels.
pub const FRAME: (u32, u32) = (960, 540);
/// Width of the board part of a frame.
const BOARD_W: u32 = 560;
/// DFAs with more states than this show their state as text only.
const MAX_DRAWN_STATES: usize = 60;

/// How to film an episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FilmConfig {
    /// Milliseconds a frame is shown.
    pub frame_ms: u32,
    /// The most frames drawn (the last one's hold excluded); longer episodes are thinned.
    pub max_frames: usize,
}

impl Default for FilmConfig {
    fn default() -> Self {
        FilmConfig {
            frame_ms: 250,
            max_frames: 400,
        }
    }
}

/// What the panel beside the board says about one step.
struct Moment<'a> {
    step: u64,
    action: Option<&'a str>,
    reward: f64,
    total: f64,
    end: Option<bool>,
}

/// The episode so far, as the frames draw it.
struct Film {
    history: History,
    /// Per DFA, the states entered this episode.
    visited: Vec<Vec<bool>>,
    fluents: Vec<bool>,
}

impl Film {
    fn new(env: &dyn Environment, bolt: &Bolt) -> Self {
        Film {
            history: History::default(),
            visited: bolt
                .rules()
                .map(|r| vec![false; r.dfa.num_states()])
                .collect(),
            fluents: vec![false; env.info().fluents.len()],
        }
    }

    /// Record the state after a step; `moved` says whether some DFA changed state.
    fn record(&mut self, env: &dyn Environment, bolt: &Bolt, moved: bool) {
        for (v, q) in self.visited.iter_mut().zip(bolt.states()) {
            if let Some(slot) = v.get_mut(q.index()) {
                *slot = true;
            }
        }
        if let Scene::Grid { agent, .. } = scene(env) {
            if self.history.trail.last() != Some(&agent) {
                self.history.trail.push(agent);
            }
            if moved {
                self.history.progress.push(agent);
            }
        }
    }

    fn draw<DB: DrawingBackend>(
        &mut self,
        root: &DrawingArea<DB, Shift>,
        env: &dyn Environment,
        bolt: &Bolt,
        m: &Moment,
    ) -> Result<(), PlotError> {
        let e = PlotError::draw;
        root.fill(&WHITE).map_err(e)?;
        let (board, panel) = root.split_horizontally(BOARD_W);
        let s = scene(env);
        draw_scene(&board, &s, &self.history)?;
        let text = |size: u32| (FONT, size).into_font().color(&BLACK);
        let mut y = 14;
        let line = |t: String, size: u32, y: &mut i32| -> Result<(), PlotError> {
            panel.draw(&Text::new(t, (10, *y), text(size))).map_err(e)?;
            *y += size as i32 * 3 / 2;
            Ok(())
        };
        line(format!("bolt run: {}", env.info().name), 20, &mut y)?;
        let action = m
            .action
            .map_or("start".to_owned(), |a| format!("action {a}"));
        line(format!("step {}   {action}", m.step), 16, &mut y)?;
        line(
            format!("reward {}   return {}", signed(m.reward), signed(m.total)),
            16,
            &mut y,
        )?;
        if !s.note().is_empty() {
            line(s.note().to_owned(), 15, &mut y)?;
        }
        env.sense(&mut self.fluents);
        let on: Vec<&str> = env
            .info()
            .fluents
            .iter()
            .zip(&self.fluents)
            .filter(|(_, v)| **v)
            .map(|(n, _)| n.as_str())
            .collect();
        let on = if on.is_empty() {
            "none".to_owned()
        } else {
            on.join(", ")
        };
        line(format!("fluents: {}", clip(&on, 44)), 14, &mut y)?;
        y += 6;
        line("DFAs (state of states)".to_owned(), 15, &mut y)?;
        let (pw, ph) = panel.dim_in_pixel();
        let rules: Vec<_> = bolt.rules().collect();
        for (i, (rule, &q)) in rules.iter().zip(bolt.states()).enumerate() {
            if y > ph as i32 - 70 {
                line(format!("… and {} more", rules.len() - i), 13, &mut y)?;
                break;
            }
            let dfa = &rule.dfa;
            let accepting = dfa.is_accepting(q);
            let status = if accepting { ", accepting" } else { "" };
            let name = clip(&rule.name, 22);
            let n = dfa.num_states();
            let label = format!("{name}: q{} of {n}{status}", q.0);
            // Small DFAs draw their states on the same line, right of a 230-pixel column.
            let inline = 230 + 13 * n as i32 <= pw as i32 - 8;
            let at = y;
            line(label, 13, &mut y)?;
            if inline {
                draw_states(&panel, (236, at + 2), 13, dfa, q, &self.visited[i])?;
                y += 4;
            } else if n <= MAX_DRAWN_STATES {
                let spacing = ((pw as i32 - 32) / n.max(1) as i32).min(13);
                draw_states(&panel, (16, y + 2), spacing, dfa, q, &self.visited[i])?;
                y += 18;
            }
        }
        if let Some(goal) = m.end {
            let (t, c) = if goal {
                ("goal reached", RGBColor(44, 160, 44))
            } else {
                ("goal not reached", RGBColor(214, 39, 40))
            };
            panel
                .draw(&Text::new(
                    t,
                    (pw as i32 / 2, ph as i32 - 30),
                    (FONT, 24)
                        .into_font()
                        .color(&c)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(e)?;
        }
        root.present().map_err(e)
    }
}

/// A DFA's states as a row of circles from `at`, `spacing` pixels apart.
fn draw_states<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    spacing: i32,
    dfa: &crate::automaton::Dfa,
    current: StateId,
    visited: &[bool],
) -> Result<(), PlotError> {
    let e = PlotError::draw;
    let r = (spacing * 2 / 5).max(2) as u32;
    for s in dfa.states() {
        let centre = (at.0 + spacing * s.0 as i32, at.1 + 6);
        let fill = if s == current {
            RGBColor(255, 127, 14)
        } else if visited.get(s.index()).copied().unwrap_or(false) {
            RGBColor(170, 170, 170)
        } else {
            WHITE
        };
        area.draw(&Circle::new(centre, r, fill.filled()))
            .map_err(e)?;
        area.draw(&Circle::new(centre, r, BLACK.mix(0.6)))
            .map_err(e)?;
        if dfa.is_accepting(s) {
            area.draw(&Circle::new(
                centre,
                r + 2,
                RGBColor(44, 160, 44).stroke_width(2),
            ))
            .map_err(e)?;
        }
    }
    Ok(())
}

/// A number with its sign (`+100`, `-10`, `0`).
fn signed(v: f64) -> String {
    if v > 0.0 {
        format!("+{v}")
    } else {
        format!("{v}")
    }
}

/// At most `n` characters of `s`, with an ellipsis if cut.
fn clip(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_owned()
    } else {
        let mut t: String = s.chars().take(n.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// Replay `actions` from `env.reset(seed)` under `bolt` (reset too) and write the episode to
/// `path` as an animated GIF of [`FRAME`] pixels; returns the number of frames drawn.
///
/// ```no_run
/// use bolt::bolt::{builtin_rules, Bolt, BoltConfig};
/// use bolt::env::{ActionId, Environment, gridworld::GridWorld};
/// use bolt::picture::{write_gif, FilmConfig};
/// let mut world = GridWorld::new(3);
/// let mut bolt = Bolt::new(builtin_rules("rgb").unwrap(), BoltConfig::default(),
///                          &world.info().fluents).unwrap();
/// let right_then_up = [ActionId(3), ActionId(3), ActionId(0), ActionId(0)];
/// let path = std::path::Path::new("episode.gif");
/// write_gif(path, &mut world, &mut bolt, 0, &right_then_up, &FilmConfig::default()).unwrap();
/// ```
pub fn write_gif(
    path: &Path,
    env: &mut dyn Environment,
    bolt: &mut Bolt,
    seed: u64,
    actions: &[ActionId],
    config: &FilmConfig,
) -> Result<usize, PlotError> {
    let backend =
        BitMapBackend::gif(path, FRAME, config.frame_ms.max(10)).map_err(PlotError::draw)?;
    let root = Canvas::new(backend)?.into_drawing_area();
    film(&root, env, bolt, seed, actions, config)
}

/// Draw the frames of an episode on `root`, one `present` each.
fn film<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    env: &mut dyn Environment,
    bolt: &mut Bolt,
    seed: u64,
    actions: &[ActionId],
    config: &FilmConfig,
) -> Result<usize, PlotError> {
    let stride = actions.len().div_ceil(config.max_frames.max(1)).max(1);
    let names = env.info().action_names.clone();
    AgentView::new(&mut *env).reset(seed);
    bolt.reset();
    let mut film = Film::new(&*env, bolt);
    film.record(&*env, bolt, false);
    let mut frames = 0;
    let start = Moment {
        step: 0,
        action: None,
        reward: 0.0,
        total: 0.0,
        end: actions.is_empty().then(|| bolt.summary().goal),
    };
    film.draw(root, &*env, bolt, &start)?;
    frames += 1;
    let mut total = 0.0;
    for (i, &a) in actions.iter().enumerate() {
        let before: Vec<StateId> = bolt.states().to_vec();
        let r = AgentView::new(&mut *env).step(a);
        let b = bolt.step(&FluentView::new(&*env), &r);
        total += r.reward + b.reward;
        let moved = bolt.states() != before.as_slice();
        film.record(&*env, bolt, moved);
        let last = i + 1 == actions.len() || b.terminated || b.truncated;
        if moved || last || (i + 1) % stride == 0 {
            let m = Moment {
                step: i as u64 + 1,
                action: names.get(a.index()).map(String::as_str),
                reward: r.reward + b.reward,
                total,
                end: last.then(|| bolt.summary().goal),
            };
            // The last frame is held for about a second.
            let copies = if last {
                (1000 / config.frame_ms.max(10)).max(1)
            } else {
                1
            };
            for _ in 0..copies {
                film.draw(root, &*env, bolt, &m)?;
            }
            frames += 1;
        }
        if last {
            break;
        }
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bolt::{BoltConfig, builtin_rules};
    use crate::env::gridworld::GridWorld;
    use crate::env::{EnvOptions, registry};

    #[test]
    fn every_registered_environment_has_a_board() {
        for entry in registry() {
            let mut env = (entry.make)(&EnvOptions::new()).unwrap();
            env.reset(0);
            let s = scene(env.as_ref());
            assert!(
                !matches!(s, Scene::Text(_)),
                "{} has no picture",
                entry.name
            );
            // And it draws.
            let mut buf = vec![255u8; (FRAME.0 * FRAME.1 * 3) as usize];
            let canvas = Canvas::new(BitMapBackend::with_buffer(&mut buf, FRAME)).unwrap();
            draw_scene(&canvas.into_drawing_area(), &s, &History::default()).unwrap();
        }
    }

    /// Pixels of `buf` (RGB, `FRAME` wide) in the board part that are the agent's colour.
    fn agent_pixels(buf: &[u8]) -> Vec<(u32, u32)> {
        buf.chunks(3)
            .enumerate()
            .filter(|(_, p)| *p == [30, 30, 30])
            .map(|(i, _)| (i as u32 % FRAME.0, i as u32 / FRAME.0))
            .filter(|&(x, _)| x < BOARD_W)
            .collect()
    }

    #[test]
    fn frames_follow_the_episode() {
        let mut world = GridWorld::new(3);
        let rules = builtin_rules("rgb").unwrap();
        let mut bolt = Bolt::new(rules, BoltConfig::default(), &world.info().fluents).unwrap();
        // right, right: the agent walks along the bottom row to red, in the bottom right.
        let actions = [ActionId(3), ActionId(3)];
        let mut buf = vec![255u8; (FRAME.0 * FRAME.1 * 3) as usize];
        let mut centres = Vec::new();
        for steps in 0..=actions.len() {
            let canvas = Canvas::new(BitMapBackend::with_buffer(&mut buf, FRAME)).unwrap();
            let root = canvas.into_drawing_area();
            let config = FilmConfig::default();
            let frames = film(&root, &mut world, &mut bolt, 0, &actions[..steps], &config);
            assert_eq!(frames.unwrap(), steps + 1);
            drop(root);
            // The last frame drawn shows the agent where the actions took it.
            let px = agent_pixels(&buf);
            let n = px.len() as u32;
            assert!(n > 100, "no agent drawn after {steps} steps");
            centres.push((
                px.iter().map(|p| p.0).sum::<u32>() / n,
                px.iter().map(|p| p.1).sum::<u32>() / n,
            ));
        }
        // It moves right by one cell per step and stays on its row.
        let dx = centres[1].0 - centres[0].0;
        assert!(dx > 50, "{centres:?}");
        assert_eq!(centres[2].0 - centres[1].0, dx);
        assert!(
            centres.iter().all(|c| c.1.abs_diff(centres[0].1) <= 1),
            "{centres:?}"
        );
        // On red the rgb bolt has moved: its first DFA left its initial state.
        assert_ne!(bolt.states()[0], bolt.rules().next().unwrap().dfa.initial());
    }

    #[test]
    fn long_episodes_are_thinned_but_keep_every_dfa_move() {
        let mut world = GridWorld::new(3);
        let rules = builtin_rules("rgb").unwrap();
        let mut bolt = Bolt::new(rules, BoltConfig::default(), &world.info().fluents).unwrap();
        // 30 steps bumping into the left wall, right twice onto red (a DFA move at step 32,
        // not a multiple of the stride), then 10 bumps into the right wall, staying on red.
        let mut actions = vec![ActionId(2); 30];
        actions.extend([ActionId(3); 12]);
        let mut buf = vec![255u8; (FRAME.0 * FRAME.1 * 3) as usize];
        let canvas = Canvas::new(BitMapBackend::with_buffer(&mut buf, FRAME)).unwrap();
        let config = FilmConfig {
            max_frames: 7,
            ..FilmConfig::default()
        };
        let frames = film(
            &canvas.into_drawing_area(),
            &mut world,
            &mut bolt,
            0,
            &actions,
            &config,
        );
        // 42 steps in at most 7 frames: the start, every 6th step (the last among them), and
        // the DFA move.
        assert_eq!(frames.unwrap(), 1 + 7 + 1);
    }
}
