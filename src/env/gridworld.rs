//! A small test world: an n × n grid with three coloured cells.
//!
//! The agent starts in the corner (0, 0) and moves up, down, left or right; moving into the
//! border leaves it where it is. Cells are coloured red (n−1, 0), green (0, n−1) and blue
//! (n−1, n−1); the bolt sensor reports the fluents `red`, `green`, `blue`: true while the agent
//! stands on a cell of that colour. The agent observes only its cell, `x + n·y`; it never
//! learns the colours. The world itself pays no reward and never ends an episode: the bolt
//! decides both. It has no randomness, so the reset seed is unused.
//!
//! Everything is O(1) per step and allocation-free.

use super::{
    ActionId, EnvError, EnvInfo, EnvOptions, Environment, Observation, StepResult, int_option,
};

/// The grid world. `GridWorld::default()` is 5 × 5.
#[derive(Clone, Debug)]
pub struct GridWorld {
    size: u32,
    x: u32,
    y: u32,
    info: EnvInfo,
}

impl Default for GridWorld {
    fn default() -> Self {
        GridWorld::new(5)
    }
}

/// The actions, by index.
pub const ACTIONS: [&str; 4] = ["up", "down", "left", "right"];

/// The colours, in fluent order.
pub const COLOURS: [&str; 3] = ["red", "green", "blue"];

impl GridWorld {
    /// An n × n grid; sizes below 2 are raised to 2, the smallest with three distinct
    /// coloured cells besides the start.
    ///
    /// ```
    /// use bolt::env::{Environment, gridworld::GridWorld};
    /// let w = GridWorld::new(4);
    /// assert_eq!(w.info().num_observations, 16);
    /// ```
    pub fn new(size: u32) -> Self {
        let size = size.max(2);
        GridWorld {
            size,
            x: 0,
            y: 0,
            info: EnvInfo {
                name: "gridworld".into(),
                num_actions: ACTIONS.len(),
                action_names: ACTIONS.iter().map(|s| s.to_string()).collect(),
                num_observations: u64::from(size) * u64::from(size),
                fluents: COLOURS.iter().map(|s| s.to_string()).collect(),
            },
        }
    }

    /// From `-D` options: `size` (2..=64, default 5).
    pub fn from_options(options: &EnvOptions) -> Result<Self, EnvError> {
        Ok(GridWorld::new(
            int_option(options, "size", 5, 2..=64)? as u32
        ))
    }

    /// The side length.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// The agent's cell.
    pub fn position(&self) -> (u32, u32) {
        (self.x, self.y)
    }

    /// The cell of each colour, in [`COLOURS`] order.
    pub fn colour_cells(&self) -> [(u32, u32); 3] {
        let m = self.size - 1;
        [(m, 0), (0, m), (m, m)]
    }

    /// The observation of a cell.
    pub fn observation_of(&self, x: u32, y: u32) -> Observation {
        Observation(u64::from(x) + u64::from(self.size) * u64::from(y))
    }

    /// The cell reached from (x, y) by an action (clamped at the border; unknown actions stay).
    pub fn successor(&self, x: u32, y: u32, action: ActionId) -> (u32, u32) {
        let m = self.size - 1;
        match action.0 {
            0 => (x, (y + 1).min(m)),
            1 => (x, y.saturating_sub(1)),
            2 => (x.saturating_sub(1), y),
            3 => ((x + 1).min(m), y),
            _ => (x, y),
        }
    }
}

impl Environment for GridWorld {
    fn info(&self) -> &EnvInfo {
        &self.info
    }

    fn reset(&mut self, _seed: u64) -> Observation {
        self.x = 0;
        self.y = 0;
        self.observation_of(0, 0)
    }

    fn step(&mut self, action: ActionId) -> StepResult {
        (self.x, self.y) = self.successor(self.x, self.y, action);
        StepResult {
            observation: self.observation_of(self.x, self.y),
            reward: 0.0,
            terminated: false,
            truncated: false,
        }
    }

    fn sense(&self, fluents: &mut [bool]) {
        let here = (self.x, self.y);
        for (slot, cell) in fluents.iter_mut().zip(self.colour_cells()) {
            *slot = here == cell;
        }
    }

    fn render(&self) -> String {
        format!("({}, {})", self.x, self.y)
    }

    fn default_spec(&self) -> Option<String> {
        Some(DEFAULT_SPEC.to_owned())
    }

    fn recipe(&self) -> crate::agent::Recipe {
        crate::agent::Recipe::crm(1000, 20)
    }
}

/// The grid world's default bolt: visit red, then green, then blue.
pub const DEFAULT_SPEC: &str = "\
# The grid world's default bolt: visit red, then green, then blue.
fluent red, green, blue;
formula rgb reward 1: F (red & F (green & F blue));
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_clamp_at_the_border_and_colours_are_sensed() {
        let mut w = GridWorld::new(3);
        assert_eq!(w.reset(0), Observation(0));
        assert_eq!(
            w.step(ActionId(1)).observation,
            Observation(0),
            "down from the bottom row stays"
        );
        assert_eq!(w.step(ActionId(3)).observation, Observation(1));
        assert_eq!(w.step(ActionId(3)).observation, Observation(2));
        let mut f = [false; 3];
        w.sense(&mut f);
        assert_eq!(f, [true, false, false], "(2, 0) is red on a 3 × 3 grid");
        w.step(ActionId(0));
        w.step(ActionId(0));
        w.sense(&mut f);
        assert_eq!(w.position(), (2, 2));
        assert_eq!(f, [false, false, true]);
    }

    #[test]
    fn bad_size_option_is_an_error() {
        let mut o = EnvOptions::new();
        o.insert("size".into(), "1".into());
        assert!(GridWorld::from_options(&o).is_err());
        o.insert("size".into(), "x".into());
        assert!(GridWorld::from_options(&o).is_err());
    }
}
