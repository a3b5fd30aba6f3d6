//! Sapientino: a 7 × 5 board with 21 coloured cells on which a robot "bips".
//!
//! The map, the start pose, the action sets and the failure rules are those of the original
//! experiments (RLgames' `Sapientino.py`, see `docs/environments.md`): x in 0..7, y in 0..5 with
//! y growing upward, start (3, 2) heading up, seven colours with three cells each. Two agents:
//! - OMNI: left, right, up, down, bip;
//! - DIFFERENTIAL: turn left (+90°), turn right (−90°), forward, backward, bip; four
//!   consecutive turns end the episode as a failure.
//!
//! Moving into the border leaves the robot where it is. A bip on a blank cell ends the episode
//! (reward −10, as in the original), so does the DIFFERENTIAL turn rule (−10); after 350 actions
//! the episode is truncated (−10, the original's timeout penalty). Every other step pays 0: the
//! bolt pays for the task.
//!
//! The agent observes its pose only: `x + 7·y` (OMNI, 35 observations) or
//! `4·(x + 7·y) + heading` (DIFFERENTIAL, 140). The bolt senses `bip` (a bip was just made) and
//! one fluent per coloured cell, `red_1 … purple_3` in the order of [`COLOURS`] and [`CELLS`]:
//! true while the robot stands on that cell, at most one at a time. No randomness: the reset
//! seed is unused. Every step is O(1) and allocation-free.

use super::{ActionId, EnvError, EnvInfo, EnvOptions, Environment, Observation, StepResult};

/// Board width (x in `0..WIDTH`).
pub const WIDTH: u32 = 7;
/// Board height (y in `0..HEIGHT`, growing upward).
pub const HEIGHT: u32 = 5;
/// The episode is truncated after this many actions.
pub const MAX_ACTIONS: u32 = 350;
/// The env's reward for a failure (blank bip, four turns, timeout).
pub const FAILURE_REWARD: f64 = -10.0;

/// The colours, in the order the specification visits them.
pub const COLOURS: [&str; 7] = ["red", "green", "blue", "pink", "brown", "gray", "purple"];

/// The three cells `(x, y)` of each colour, in [`COLOURS`] order; fluent `c_k` is cell k.
pub const CELLS: [[(u32, u32); 3]; 7] = [
    [(0, 0), (1, 1), (6, 3)],
    [(4, 0), (5, 2), (5, 4)],
    [(1, 3), (2, 4), (6, 0)],
    [(2, 1), (2, 3), (4, 2)],
    [(3, 0), (3, 4), (6, 1)],
    [(0, 2), (3, 1), (4, 3)],
    [(0, 4), (1, 0), (5, 1)],
];

/// The spec requiring two cells per colour (`specs/sapientino_s2.bolt`).
pub const SPEC_S2: &str = include_str!("../../specs/sapientino_s2.bolt");
/// The spec requiring all three cells per colour (`specs/sapientino_s3.bolt`).
pub const SPEC_S3: &str = include_str!("../../specs/sapientino_s3.bolt");

/// Which robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Agent {
    /// Moves in the four directions.
    Omni,
    /// Turns and moves forward or backward.
    Differential,
}

/// Headings, counter-clockwise: 0 east, 1 north, 2 west, 3 south.
const STEP: [(i32, i32); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];
const NORTH: u8 = 1;

/// The Sapientino board and robot.
#[derive(Clone, Debug)]
pub struct Sapientino {
    agent: Agent,
    level: u32,
    x: u32,
    y: u32,
    heading: u8,
    turns: u32,
    actions: u32,
    bipped: bool,
    done: bool,
    /// Fluent index (1-based, 0 = blank) of each cell, `x + WIDTH·y`.
    cell_fluent: [u8; (WIDTH * HEIGHT) as usize],
    info: EnvInfo,
}

impl Sapientino {
    /// A board for `agent` whose default spec is S2 (`level` 2) or S3 (any other level).
    ///
    /// ```
    /// use bolt::env::{ActionId, Environment, sapientino::{Agent, Sapientino}};
    /// let mut s = Sapientino::new(Agent::Omni, 2);
    /// s.reset(0);
    /// s.step(ActionId(3)); // down: (3, 2) -> (3, 1), a gray cell
    /// s.step(ActionId(4)); // bip
    /// let mut f = vec![false; s.info().fluents.len()];
    /// s.sense(&mut f);
    /// assert!(f[0] && s.info().fluents.iter().zip(&f).any(|(n, &v)| v && n == "gray_2"));
    /// ```
    pub fn new(agent: Agent, level: u32) -> Self {
        let mut cell_fluent = [0u8; (WIDTH * HEIGHT) as usize];
        let mut fluents = vec!["bip".to_owned()];
        for (c, cells) in CELLS.iter().enumerate() {
            for (k, &(x, y)) in cells.iter().enumerate() {
                fluents.push(format!("{}_{}", COLOURS[c], k + 1));
                cell_fluent[(x + WIDTH * y) as usize] = (1 + 3 * c + k) as u8;
            }
        }
        let (names, obs): (&[&str], u64) = match agent {
            Agent::Omni => (&["left", "right", "up", "down", "bip"], 35),
            Agent::Differential => (
                &["turn_left", "turn_right", "forward", "backward", "bip"],
                140,
            ),
        };
        Sapientino {
            agent,
            level: if level == 2 { 2 } else { 3 },
            x: 3,
            y: 2,
            heading: NORTH,
            turns: 0,
            actions: 0,
            bipped: false,
            done: false,
            cell_fluent,
            info: EnvInfo {
                name: "sapientino".into(),
                num_actions: names.len(),
                action_names: names.iter().map(|s| s.to_string()).collect(),
                num_observations: obs,
                fluents,
            },
        }
    }

    /// From `-D` options: `agent` (0 or `omni`, 1 or `differential`; default omni) and
    /// `level` (2 or 3, the default spec S2 or S3; default 2).
    pub fn from_options(options: &EnvOptions) -> Result<Self, EnvError> {
        let agent = match options.get("agent").map(String::as_str) {
            None | Some("0") | Some("omni") => Agent::Omni,
            Some("1") | Some("differential") => Agent::Differential,
            Some(other) => {
                return Err(EnvError::BadOption {
                    key: "agent".into(),
                    message: format!("`{other}` is not 0 (omni) or 1 (differential)"),
                });
            }
        };
        let level = super::int_option(options, "level", 2, 2..=3)? as u32;
        Ok(Sapientino::new(agent, level))
    }

    /// The robot's agent.
    pub fn agent(&self) -> Agent {
        self.agent
    }

    /// The robot's cell.
    pub fn position(&self) -> (u32, u32) {
        (self.x, self.y)
    }

    /// The heading: 0 east, 1 north, 2 west, 3 south (meaningful for DIFFERENTIAL only).
    pub fn heading(&self) -> u8 {
        self.heading
    }

    /// How many turns in a row the robot has just made (DIFFERENTIAL; four end the episode).
    pub fn consecutive_turns(&self) -> u32 {
        self.turns
    }

    /// The fluent index (into [`EnvInfo::fluents`]) of the cell `(x, y)`, or `None` if blank.
    pub fn cell_fluent(&self, x: u32, y: u32) -> Option<usize> {
        match self.cell_fluent.get((x + WIDTH * y) as usize) {
            Some(&f) if f > 0 => Some(usize::from(f)),
            _ => None,
        }
    }

    /// The pose `(x, y, heading)` after `action` from a pose, and whether the action is a turn
    /// (the bip leaves the pose unchanged). Pure: for search and tests.
    pub fn successor(&self, x: u32, y: u32, heading: u8, action: ActionId) -> (u32, u32, u8, bool) {
        let shift = |dir: u8| {
            let (dx, dy) = STEP[usize::from(dir % 4)];
            let nx = (x as i32 + dx).clamp(0, WIDTH as i32 - 1) as u32;
            let ny = (y as i32 + dy).clamp(0, HEIGHT as i32 - 1) as u32;
            (nx, ny)
        };
        match (self.agent, action.0) {
            (Agent::Omni, a @ 0..=3) => {
                let (nx, ny) = shift([2, 0, 1, 3][a as usize]);
                (nx, ny, heading, false)
            }
            (Agent::Differential, 0) => (x, y, (heading + 1) % 4, true),
            (Agent::Differential, 1) => (x, y, (heading + 3) % 4, true),
            (Agent::Differential, 2) => {
                let (nx, ny) = shift(heading);
                (nx, ny, heading, false)
            }
            (Agent::Differential, 3) => {
                let (nx, ny) = shift(heading + 2);
                (nx, ny, heading, false)
            }
            _ => (x, y, heading, false),
        }
    }

    fn observation(&self) -> Observation {
        let cell = u64::from(self.x + WIDTH * self.y);
        Observation(match self.agent {
            Agent::Omni => cell,
            Agent::Differential => 4 * cell + u64::from(self.heading),
        })
    }
}

/// The index of the bip action.
pub const BIP: ActionId = ActionId(4);

impl Environment for Sapientino {
    fn info(&self) -> &EnvInfo {
        &self.info
    }

    fn reset(&mut self, _seed: u64) -> Observation {
        (self.x, self.y, self.heading) = (3, 2, NORTH);
        self.turns = 0;
        self.actions = 0;
        self.bipped = false;
        self.done = false;
        self.observation()
    }

    fn step(&mut self, action: ActionId) -> StepResult {
        if self.done {
            self.bipped = false;
            return StepResult {
                observation: self.observation(),
                reward: 0.0,
                terminated: true,
                truncated: false,
            };
        }
        self.actions += 1;
        self.bipped = action == BIP;
        let (x, y, h, turn) = self.successor(self.x, self.y, self.heading, action);
        (self.x, self.y, self.heading) = (x, y, h);
        self.turns = if turn { self.turns + 1 } else { 0 };
        let blank_bip = self.bipped && self.cell_fluent(x, y).is_none();
        let terminated = blank_bip || self.turns >= 4;
        let truncated = !terminated && self.actions >= MAX_ACTIONS;
        self.done = terminated || truncated;
        StepResult {
            observation: self.observation(),
            reward: if self.done { FAILURE_REWARD } else { 0.0 },
            terminated,
            truncated,
        }
    }

    fn sense(&self, fluents: &mut [bool]) {
        fluents.fill(false);
        if let Some(slot) = fluents.first_mut() {
            *slot = self.bipped;
        }
        if let Some(f) = self.cell_fluent(self.x, self.y)
            && let Some(slot) = fluents.get_mut(f)
        {
            *slot = true;
        }
    }

    fn render(&self) -> String {
        let cell = match self.cell_fluent(self.x, self.y) {
            Some(f) => self.info.fluents[f].clone(),
            None => "blank".into(),
        };
        format!(
            "({}, {}) heading {} on {cell}{}",
            self.x,
            self.y,
            ["east", "north", "west", "south"][usize::from(self.heading)],
            if self.bipped { " bip" } else { "" }
        )
    }

    fn default_spec(&self) -> Option<String> {
        Some(if self.level == 2 { SPEC_S2 } else { SPEC_S3 }.to_owned())
    }

    /// CRM with shaping: n-step SARSA with ε = 0.2 ends nearly every episode at a wrong bip,
    /// and without shaping S3's only reward is the goal's, 21 bips away.
    fn recipe(&self) -> crate::agent::Recipe {
        crate::agent::Recipe::crm(50_000, 20)
    }
}
