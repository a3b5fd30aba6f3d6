//! Breakout with R × C bricks, the original experiments' geometry and frame-skip rule.
//!
//! Geometry (pixels, y grows downward; see `docs/environments.md`): window 80·C + 20 wide and
//! 480 high; brick (column i, row j) 60 × 12 at x = 80·i + 20, y = 70 + 20·j; paddle 80 × 10
//! at y = 460, centred at start, 10 px per frame, kept inside the window; ball of radius 10
//! from (width/2, 370) with velocity (+2, +5). The ball reflects on the side walls and the top;
//! on the paddle, |vx| becomes 2 (sign kept) within 20 px of its centre, −5 / +5 on its left /
//! right 20 px, and vy = −|vy|; on a brick (at most one per frame) the brick is removed and vy
//! reverses. With `fire`, a fourth action shoots a bullet from the paddle centre (one at a time,
//! −10 px per frame) that removes the first brick it touches.
//!
//! One agent action is repeated frame by frame until the agent's discretised state changes
//! (or the episode ends), as in the original: a step is a decision, not a frame. The ball moves
//! 5 px vertically per frame, so a step lasts at most 6 frames.
//!
//! Observation (the original's "normal" features): ball_x/20, ball_y/10, paddle_x/20 (the
//! paddle's centre) and a direction 0..9 (5 if moving down, plus 1, 2, 3, 4 for vx < −2.5,
//! vx < 0, vx > 2.5, vx > 0), the ball cells 3× coarser in the top third of the window and 2×
//! in the middle third (the cell index rounded down to a multiple of 3 or 2). Dense index
//! `bx + nx·(by + 49·(dir + 10·px))`, nx = width/20 + 1: 331,240 observations for 4 × 6.
//!
//! The bolt senses `brick_r_c` (rows 1..R from the top, columns 1..C from the left): brick
//! (r, c) has been removed. The environment pays 0 except −1 when the ball is lost; it ends the
//! episode when the ball falls below y = 470, after 30 paddle hits without a brick removed, or
//! when no brick is left, and truncates it after 500·C actions. No randomness (the
//! deterministic variant of the original). Steps allocate nothing.

use super::{
    ActionId, EnvError, EnvInfo, EnvOptions, Environment, Observation, StepResult, int_option,
};

/// Window height.
pub const HEIGHT: i32 = 480;
const PADDLE_Y: i32 = 460;
const PADDLE_HALF: i32 = 40;
const BALL_R: i32 = 10;
const BRICK_W: i32 = 60;
const BRICK_H: i32 = 12;
/// Frames one decision may last at most (the ball changes cell long before).
const MAX_FRAMES: u32 = 64;
/// Paddle hits without a removed brick that end the episode.
pub const MAX_IDLE_HITS: u32 = 30;
/// The bolt's spec (`specs/breakout.bolt`); [`Breakout::spec`] adds the per-column rewards.
pub const SPEC: &str = include_str!("../../specs/breakout.bolt");

/// The game.
#[derive(Clone, Debug)]
pub struct Breakout {
    rows: u32,
    cols: u32,
    fire: bool,
    width: i32,
    ball: (i32, i32),
    vel: (i32, i32),
    paddle: i32,
    bullet: Option<(i32, i32)>,
    /// Removed bricks, row-major (`r·cols + c`).
    removed: Vec<bool>,
    left: u32,
    idle_hits: u32,
    actions: u32,
    done: bool,
    info: EnvInfo,
}

/// What one frame did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Frame {
    Running,
    Lost,
    Ended,
}

impl Breakout {
    /// `rows` × `cols` bricks (at least 1 × 1), with or without the fire action.
    ///
    /// ```
    /// use bolt::env::{ActionId, Environment, breakout::Breakout};
    /// let mut b = Breakout::new(4, 5, true);
    /// assert_eq!(b.info().num_observations, 237_160);
    /// b.reset(0);
    /// b.step(ActionId(3)); // fire from x = 210: the bullet meets column 3 (x 180..240)
    /// while b.bullet().is_some() { b.step(ActionId(0)); }
    /// assert!(b.is_removed(4, 3) && b.bricks_left() == 19); // the lowest row is row 4
    /// ```
    pub fn new(rows: u32, cols: u32, fire: bool) -> Self {
        let (rows, cols) = (rows.max(1), cols.max(1));
        let width = 80 * cols as i32 + 20;
        let nx = (width / 20 + 1) as u64;
        let mut fluents = Vec::with_capacity((rows * cols) as usize);
        for r in 1..=rows {
            for c in 1..=cols {
                fluents.push(format!("brick_{r}_{c}"));
            }
        }
        let names: &[&str] = if fire {
            &["stay", "left", "right", "fire"]
        } else {
            &["stay", "left", "right"]
        };
        let mut b = Breakout {
            rows,
            cols,
            fire,
            width,
            ball: (0, 0),
            vel: (0, 0),
            paddle: 0,
            bullet: None,
            removed: vec![false; (rows * cols) as usize],
            left: rows * cols,
            idle_hits: 0,
            actions: 0,
            done: false,
            info: EnvInfo {
                name: "breakout".into(),
                num_actions: names.len(),
                action_names: names.iter().map(|s| s.to_string()).collect(),
                num_observations: nx * 49 * 10 * nx,
                fluents,
            },
        };
        b.reset(0);
        b
    }

    /// From `-D` options: `rows` (1..=8, default 4), `cols` (2..=12, default 6), `fire` (0/1,
    /// default 1: the paper's 4 × 6 game is MOVE+FIRE).
    pub fn from_options(options: &EnvOptions) -> Result<Self, EnvError> {
        Ok(Breakout::new(
            int_option(options, "rows", 4, 1..=8)? as u32,
            int_option(options, "cols", 6, 2..=12)? as u32,
            int_option(options, "fire", 1, 0..=1)? == 1,
        ))
    }

    /// The spec for this size: `specs/breakout.bolt` with its parameters set to this game's
    /// rows and columns, plus one formula per column k, "columns 1..k are cleared", paying the
    /// original's 1000·k/C (the order is the main formula's business: breaking it ends the
    /// episode in its sink).
    pub fn spec(&self) -> String {
        let mut text = String::with_capacity(SPEC.len() + 80 * self.cols as usize);
        for line in SPEC.lines() {
            let t = line.trim_start();
            if t.starts_with("param rows") {
                text.push_str(&format!("param rows = {};", self.rows));
            } else if t.starts_with("param cols") {
                text.push_str(&format!("param cols = {};", self.cols));
            } else {
                text.push_str(line);
            }
            text.push('\n');
        }
        text.push_str("\n# Added by the environment: the original's reward for the k-th column.\n");
        for k in 1..=self.cols {
            let reward = 1000.0 * f64::from(k) / f64::from(self.cols);
            text.push_str(&format!(
                "formula column_{k} reward {reward}: F (&&[c in 1..{k}] col_done(c));\n"
            ));
        }
        text
    }

    /// Bricks not yet removed.
    pub fn bricks_left(&self) -> u32 {
        self.left
    }

    /// Whether brick (row r, column c), 1-based, has been removed.
    pub fn is_removed(&self, r: u32, c: u32) -> bool {
        r >= 1
            && c >= 1
            && r <= self.rows
            && c <= self.cols
            && self.removed[((r - 1) * self.cols + c - 1) as usize]
    }

    /// The ball's centre and velocity, in pixels (per frame).
    pub fn ball(&self) -> ((i32, i32), (i32, i32)) {
        (self.ball, self.vel)
    }

    /// The paddle's centre x.
    pub fn paddle(&self) -> i32 {
        self.paddle
    }

    /// The bullet in flight, if any.
    pub fn bullet(&self) -> Option<(i32, i32)> {
        self.bullet
    }

    /// The window width, 80·C + 20.
    pub fn width(&self) -> i32 {
        self.width
    }

    /// The observation of the current state.
    pub fn observation(&self) -> Observation {
        let nx = (self.width / 20 + 1) as u64;
        let (x, y) = self.ball;
        let coarse = if y < HEIGHT / 3 {
            3
        } else if y < 2 * HEIGHT / 3 {
            2
        } else {
            1
        };
        let bx = (x.clamp(0, self.width) / 20 / coarse * coarse) as u64;
        let by = (y.clamp(0, HEIGHT) / 10 / coarse * coarse) as u64;
        let (vx, vy) = (f64::from(self.vel.0), self.vel.1);
        let dir = if vy > 0 { 5 } else { 0 }
            + if vx < -2.5 {
                1
            } else if vx < 0.0 {
                2
            } else if vx > 2.5 {
                3
            } else if vx > 0.0 {
                4
            } else {
                0
            };
        let px = (self.paddle / 20) as u64;
        Observation(bx + nx * (by + 49 * (dir + 10 * px)))
    }

    /// The first brick whose rectangle meets `[x0, x1] × [y0, y1]`, row-major.
    fn brick_at(&self, x0: i32, x1: i32, y0: i32, y1: i32) -> Option<usize> {
        (0..self.removed.len()).find(|&k| {
            let (i, j) = ((k as u32 % self.cols) as i32, (k as u32 / self.cols) as i32);
            let (bx, by) = (80 * i + 20, 70 + 20 * j);
            !self.removed[k] && x1 >= bx && x0 <= bx + BRICK_W && y1 >= by && y0 <= by + BRICK_H
        })
    }

    fn remove(&mut self, k: usize) {
        self.removed[k] = true;
        self.left -= 1;
        self.idle_hits = 0;
    }

    fn frame(&mut self, action: ActionId) -> Frame {
        match action.0 {
            1 => self.paddle -= 10,
            2 => self.paddle += 10,
            3 if self.fire && self.bullet.is_none() => self.bullet = Some((self.paddle, PADDLE_Y)),
            _ => {}
        }
        self.paddle = self.paddle.clamp(PADDLE_HALF, self.width - PADDLE_HALF);
        let (mut x, mut y) = (self.ball.0 + self.vel.0, self.ball.1 + self.vel.1);
        if x - BALL_R < 0 {
            x = BALL_R;
            self.vel.0 = self.vel.0.abs();
        } else if x + BALL_R > self.width {
            x = self.width - BALL_R;
            self.vel.0 = -self.vel.0.abs();
        }
        if y - BALL_R < 0 {
            y = BALL_R;
            self.vel.1 = self.vel.1.abs();
        }
        let d = x - self.paddle;
        if self.vel.1 > 0
            && y + BALL_R >= PADDLE_Y
            && y - BALL_R <= PADDLE_Y + 10
            && d.abs() <= PADDLE_HALF
        {
            self.vel.0 = if d.abs() < 20 {
                if self.vel.0 < 0 { -2 } else { 2 }
            } else if d < 0 {
                -5
            } else {
                5
            };
            self.vel.1 = -self.vel.1.abs();
            self.idle_hits += 1;
        }
        self.ball = (x, y);
        if let Some(k) = self.brick_at(x - BALL_R, x + BALL_R, y - BALL_R, y + BALL_R) {
            self.remove(k);
            self.vel.1 = -self.vel.1;
        }
        if let Some((bx, by)) = self.bullet {
            let by2 = by - 10;
            match self.brick_at(bx, bx, by2, by) {
                Some(k) => {
                    self.remove(k);
                    self.bullet = None;
                }
                None => self.bullet = (by2 >= 0).then_some((bx, by2)),
            }
        }
        if y > 470 {
            Frame::Lost
        } else if self.left == 0 || self.idle_hits >= MAX_IDLE_HITS {
            Frame::Ended
        } else {
            Frame::Running
        }
    }
}

impl Environment for Breakout {
    fn info(&self) -> &EnvInfo {
        &self.info
    }

    fn reset(&mut self, _seed: u64) -> Observation {
        self.ball = (self.width / 2, 370);
        self.vel = (2, 5);
        self.paddle = self.width / 2;
        self.bullet = None;
        self.removed.fill(false);
        self.left = self.rows * self.cols;
        self.idle_hits = 0;
        self.actions = 0;
        self.done = false;
        self.observation()
    }

    fn step(&mut self, action: ActionId) -> StepResult {
        if self.done {
            return StepResult {
                observation: self.observation(),
                reward: 0.0,
                terminated: true,
                truncated: false,
            };
        }
        self.actions += 1;
        let before = self.observation();
        let mut outcome = Frame::Running;
        for _ in 0..MAX_FRAMES {
            outcome = self.frame(action);
            if outcome != Frame::Running || self.observation() != before {
                break;
            }
        }
        let terminated = outcome != Frame::Running;
        let truncated = !terminated && self.actions >= 500 * self.cols;
        self.done = terminated || truncated;
        StepResult {
            observation: self.observation(),
            reward: if outcome == Frame::Lost { -1.0 } else { 0.0 },
            terminated,
            truncated,
        }
    }

    fn sense(&self, fluents: &mut [bool]) {
        for (slot, &r) in fluents.iter_mut().zip(&self.removed) {
            *slot = r;
        }
    }

    fn render(&self) -> String {
        format!(
            "ball ({}, {}) v ({}, {}) paddle {} bricks left {}{}",
            self.ball.0,
            self.ball.1,
            self.vel.0,
            self.vel.1,
            self.paddle,
            self.left,
            if self.bullet.is_some() { " bullet" } else { "" }
        )
    }

    fn default_spec(&self) -> Option<String> {
        Some(self.spec())
    }

    /// n-step SARSA with a constant step size 0.1 and no shaping: α = 1/N averages in the
    /// returns of every old policy from the opening states every episode passes through, so
    /// better routes found late barely move them; shaping pays nothing here, since one letter
    /// can show every brick removed. CRM would replay 2^C · (C + 2) DFA-state combinations per
    /// step.
    fn recipe(&self) -> crate::agent::Recipe {
        let mut recipe = crate::agent::Recipe {
            shaping: false,
            reason: "a constant step size forgets the returns of old policies",
            ..crate::agent::Recipe::default()
        };
        recipe.learner.step_size = crate::agent::StepSize::Constant(0.1);
        recipe.run.episodes = 100_000;
        recipe.run.eval_every = 500;
        recipe
    }
}
