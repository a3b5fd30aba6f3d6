//! Minecraft: a 10 × 10 world with resources and workshops, and ten crafting tasks.
//!
//! Locations are those of RLgames' `Minecraft.py` at its last revision: wood (1, 1),
//! grass (4, 3), iron (5, 5), gold (1, 6), gem (6, 1), toolshed (2, 4), workbench (0, 3),
//! factory (4, 6). Start (0, 0). Actions: left, right, up (y + 1), down (y − 1), get, use,
//! use_bridge, use_axe; moving into the border stays.
//!
//! Events, the bolt's fluents (each true only on the step its action is taken): `get_wood`,
//! `get_grass`, `get_iron` (get on that resource's cell), `use_toolshed`, `use_workbench`,
//! `use_factory` (use on that workshop's cell), `use_bridge`, `use_axe` (the action, anywhere).
//! The original allows use_bridge / use_axe only once the bridge / axe is made; here they are
//! always allowed and always sensed, because the only tasks that read them (`get_gold`,
//! `get_gem`) require, in their own formulas, the events that make the bridge / axe before
//! them — an early use is simply no progress. See `docs/environments.md`.
//!
//! The agent observes its cell, `x + 10·y` (100 observations). The environment pays nothing
//! but −1 at the timeout (truncation after [`MAX_ACTIONS`], as the original). No randomness;
//! O(1) allocation-free steps.

use super::{ActionId, EnvError, EnvInfo, EnvOptions, Environment, Observation, StepResult};

/// Side of the world.
pub const SIZE: u32 = 10;
/// Truncation after this many actions.
pub const MAX_ACTIONS: u32 = 1000;
/// The actions, by index.
pub const ACTIONS: [&str; 8] = [
    "left",
    "right",
    "up",
    "down",
    "get",
    "use",
    "use_bridge",
    "use_axe",
];
/// The fluents, in sensor order (the order of `specs/minecraft.bolt`).
pub const FLUENTS: [&str; 8] = [
    "get_wood",
    "get_grass",
    "get_iron",
    "use_toolshed",
    "use_workbench",
    "use_factory",
    "use_bridge",
    "use_axe",
];
/// Resource cells: wood, grass, iron (fluents 0..3), then gold and gem (no fluent).
pub const RESOURCES: [(u32, u32); 5] = [(1, 1), (4, 3), (5, 5), (1, 6), (6, 1)];
/// Workshop cells: toolshed, workbench, factory (fluents 3..6).
pub const WORKSHOPS: [(u32, u32); 3] = [(2, 4), (0, 3), (4, 6)];
/// The ten tasks' spec (`specs/minecraft.bolt`).
pub const SPEC: &str = include_str!("../../specs/minecraft.bolt");

/// The world and the agent.
#[derive(Clone, Debug)]
pub struct Minecraft {
    x: u32,
    y: u32,
    /// The fluent index of this step's event.
    event: Option<u8>,
    actions: u32,
    info: EnvInfo,
}

impl Default for Minecraft {
    fn default() -> Self {
        Minecraft::new()
    }
}

impl Minecraft {
    /// The world, agent at (0, 0).
    ///
    /// ```
    /// use bolt::env::{ActionId, Environment, minecraft::Minecraft};
    /// let mut m = Minecraft::new();
    /// m.reset(0);
    /// for a in [1, 2, 4] { m.step(ActionId(a)); } // right, up, get: wood at (1, 1)
    /// let mut f = [false; 8];
    /// m.sense(&mut f);
    /// assert_eq!(f, [true, false, false, false, false, false, false, false]);
    /// ```
    pub fn new() -> Self {
        Minecraft {
            x: 0,
            y: 0,
            event: None,
            actions: 0,
            info: EnvInfo {
                name: "minecraft".into(),
                num_actions: ACTIONS.len(),
                action_names: ACTIONS.iter().map(|s| s.to_string()).collect(),
                num_observations: u64::from(SIZE * SIZE),
                fluents: FLUENTS.iter().map(|s| s.to_string()).collect(),
            },
        }
    }

    /// From `-D` options (none are read).
    pub fn from_options(_options: &EnvOptions) -> Result<Self, EnvError> {
        Ok(Minecraft::new())
    }

    /// The agent's cell.
    pub fn position(&self) -> (u32, u32) {
        (self.x, self.y)
    }

    /// The cell after `action` from `(x, y)` and the event (a fluent index) it causes. Pure.
    pub fn successor(x: u32, y: u32, action: ActionId) -> (u32, u32, Option<u8>) {
        let m = SIZE - 1;
        let at = |cells: &[(u32, u32)]| cells.iter().position(|&c| c == (x, y));
        match action.0 {
            0 => (x.saturating_sub(1), y, None),
            1 => ((x + 1).min(m), y, None),
            2 => (x, (y + 1).min(m), None),
            3 => (x, y.saturating_sub(1), None),
            4 => (x, y, at(&RESOURCES[..3]).map(|i| i as u8)),
            5 => (x, y, at(&WORKSHOPS).map(|i| 3 + i as u8)),
            6 => (x, y, Some(6)),
            7 => (x, y, Some(7)),
            _ => (x, y, None),
        }
    }
}

impl Environment for Minecraft {
    fn info(&self) -> &EnvInfo {
        &self.info
    }

    fn reset(&mut self, _seed: u64) -> Observation {
        (self.x, self.y, self.event, self.actions) = (0, 0, None, 0);
        Observation(0)
    }

    fn step(&mut self, action: ActionId) -> StepResult {
        let was_over = self.actions >= MAX_ACTIONS;
        let (x, y, event) = if was_over {
            (self.x, self.y, None)
        } else {
            self.actions += 1;
            Minecraft::successor(self.x, self.y, action)
        };
        (self.x, self.y, self.event) = (x, y, event);
        let truncated = self.actions >= MAX_ACTIONS;
        StepResult {
            observation: Observation(u64::from(x + SIZE * y)),
            reward: if truncated && !was_over { -1.0 } else { 0.0 },
            terminated: false,
            truncated,
        }
    }

    fn sense(&self, fluents: &mut [bool]) {
        fluents.fill(false);
        if let Some(e) = self.event
            && let Some(slot) = fluents.get_mut(usize::from(e))
        {
            *slot = true;
        }
    }

    fn render(&self) -> String {
        let event = self.event.map_or("", |e| FLUENTS[usize::from(e)]);
        format!("({}, {}) {event}", self.x, self.y)
    }

    fn default_spec(&self) -> Option<String> {
        Some(SPEC.to_owned())
    }

    /// n-step SARSA without shaping: CRM cannot replay the 1,215,000 combinations of the ten
    /// tasks' DFA states, and the ten summed potentials lead n-step SARSA to partial progress.
    fn recipe(&self) -> crate::agent::Recipe {
        let mut recipe = crate::agent::Recipe {
            shaping: false,
            reason: "too many DFA-state combinations for counterfactual replay",
            ..crate::agent::Recipe::default()
        };
        recipe.run.episodes = 100_000;
        recipe.run.eval_every = 50;
        recipe
    }
}
