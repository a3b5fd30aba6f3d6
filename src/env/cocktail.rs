//! CocktailParty: a 5 × 5 room where a robot fetches drinks and snacks for two guests.
//!
//! The map is the original's (RLgames' `CocktailParty.py`): start (0, 0); items coke (1, 1),
//! beer (2, 3), chips (3, 1), biscuits (0, 3); persons john (4, 2) and mary (1, 4). Actions:
//! left, right, up (y + 1), down (y − 1), get, deliver; moving into the border stays. `get` on
//! an item's cell with empty hands picks the item up (items never run out); `deliver` on a
//! person's cell while holding an item hands it over. Anything else does nothing.
//!
//! The agent observes its cell and what it holds: `(x + 5·y) + 25·held`, held 0 (nothing) or
//! 1..=4 ([`ITEMS`] order), 125 observations. It never sees who is who, nor who got what. The
//! bolt senses `deliver_ITEM_PERSON` (that delivery happened on this step) and `PERSON_minor`;
//! option `minors` (default 1) makes john a minor, so the spec's "no alcohol to minors" rule
//! bites; with `minors=0` nobody is, and the same spec has no minors rule in effect.
//!
//! The environment pays nothing and ends no episode except by truncation after
//! [`MAX_ACTIONS`]: the bolt decides success. No randomness; O(1) allocation-free steps.

use super::{
    ActionId, EnvError, EnvInfo, EnvOptions, Environment, Observation, StepResult, int_option,
};

/// Side of the room.
pub const SIZE: u32 = 5;
/// Truncation after this many actions (10 per cell, as Sapientino's cap).
pub const MAX_ACTIONS: u32 = 250;
/// The items, in fluent order.
pub const ITEMS: [&str; 4] = ["coke", "beer", "chips", "biscuits"];
/// Where each item is picked up.
pub const ITEM_CELLS: [(u32, u32); 4] = [(1, 1), (2, 3), (3, 1), (0, 3)];
/// The persons, in fluent order.
pub const PERSONS: [&str; 2] = ["john", "mary"];
/// Where each person stands.
pub const PERSON_CELLS: [(u32, u32); 2] = [(4, 2), (1, 4)];
/// The actions, by index.
pub const ACTIONS: [&str; 6] = ["left", "right", "up", "down", "get", "deliver"];
/// The bolt's spec (`specs/cocktail.bolt`).
pub const SPEC: &str = include_str!("../../specs/cocktail.bolt");

/// The room, the robot and the guests.
#[derive(Clone, Debug)]
pub struct CocktailParty {
    minors: bool,
    x: u32,
    y: u32,
    held: u8,
    /// The delivery of this step, as `(item, person)` indices.
    delivered: Option<(u8, u8)>,
    actions: u32,
    info: EnvInfo,
}

impl CocktailParty {
    /// The party; `minors` makes john a minor.
    ///
    /// ```
    /// use bolt::env::{ActionId, Environment, cocktail::CocktailParty};
    /// let mut p = CocktailParty::new(true);
    /// p.reset(0);
    /// for a in [1, 2, 4] { p.step(ActionId(a)); } // right, up, get: coke at (1, 1)
    /// assert_eq!(p.held(), Some("coke"));
    /// ```
    pub fn new(minors: bool) -> Self {
        let mut fluents = Vec::new();
        for p in PERSONS {
            for i in ITEMS {
                fluents.push(format!("deliver_{i}_{p}"));
            }
        }
        fluents.extend(PERSONS.iter().map(|p| format!("{p}_minor")));
        CocktailParty {
            minors,
            x: 0,
            y: 0,
            held: 0,
            delivered: None,
            actions: 0,
            info: EnvInfo {
                name: "cocktail".into(),
                num_actions: ACTIONS.len(),
                action_names: ACTIONS.iter().map(|s| s.to_string()).collect(),
                num_observations: u64::from(SIZE * SIZE) * 5,
                fluents,
            },
        }
    }

    /// From `-D` options: `minors` (0 or 1, default 1).
    pub fn from_options(options: &EnvOptions) -> Result<Self, EnvError> {
        Ok(CocktailParty::new(
            int_option(options, "minors", 1, 0..=1)? == 1,
        ))
    }

    /// The robot's cell.
    pub fn position(&self) -> (u32, u32) {
        (self.x, self.y)
    }

    /// The item held, if any.
    pub fn held(&self) -> Option<&'static str> {
        self.held.checked_sub(1).map(|i| ITEMS[usize::from(i)])
    }

    /// The state after `action` from cell `(x, y)` holding `held` (0 nothing, 1..=4 an item):
    /// the new cell, the new held item and the delivery made, as `(item, person)` indices.
    /// Pure: for search and tests.
    pub fn successor(
        x: u32,
        y: u32,
        held: u8,
        action: ActionId,
    ) -> (u32, u32, u8, Option<(u8, u8)>) {
        let m = SIZE - 1;
        match action.0 {
            0 => (x.saturating_sub(1), y, held, None),
            1 => ((x + 1).min(m), y, held, None),
            2 => (x, (y + 1).min(m), held, None),
            3 => (x, y.saturating_sub(1), held, None),
            4 if held == 0 => match ITEM_CELLS.iter().position(|&c| c == (x, y)) {
                Some(i) => (x, y, i as u8 + 1, None),
                None => (x, y, held, None),
            },
            5 if held > 0 => match PERSON_CELLS.iter().position(|&c| c == (x, y)) {
                Some(p) => (x, y, 0, Some((held - 1, p as u8))),
                None => (x, y, held, None),
            },
            _ => (x, y, held, None),
        }
    }

    fn observation(&self) -> Observation {
        Observation(u64::from(self.x + SIZE * self.y) + 25 * u64::from(self.held))
    }
}

impl Environment for CocktailParty {
    fn info(&self) -> &EnvInfo {
        &self.info
    }

    fn reset(&mut self, _seed: u64) -> Observation {
        (self.x, self.y, self.held) = (0, 0, 0);
        self.delivered = None;
        self.actions = 0;
        self.observation()
    }

    fn step(&mut self, action: ActionId) -> StepResult {
        let (x, y, held, delivered) = if self.actions >= MAX_ACTIONS {
            (self.x, self.y, self.held, None)
        } else {
            self.actions += 1;
            CocktailParty::successor(self.x, self.y, self.held, action)
        };
        (self.x, self.y, self.held, self.delivered) = (x, y, held, delivered);
        StepResult {
            observation: self.observation(),
            reward: 0.0,
            terminated: false,
            truncated: self.actions >= MAX_ACTIONS,
        }
    }

    fn sense(&self, fluents: &mut [bool]) {
        fluents.fill(false);
        if let Some((item, person)) = self.delivered
            && let Some(slot) = fluents.get_mut(usize::from(person) * 4 + usize::from(item))
        {
            *slot = true;
        }
        if let Some(slot) = fluents.get_mut(8) {
            *slot = self.minors;
        }
    }

    fn render(&self) -> String {
        let delivered = match self.delivered {
            Some((i, p)) => format!(
                " delivered {} to {}",
                ITEMS[usize::from(i)],
                PERSONS[usize::from(p)]
            ),
            None => String::new(),
        };
        format!(
            "({}, {}) holding {}{delivered}",
            self.x,
            self.y,
            self.held().unwrap_or("nothing")
        )
    }

    fn default_spec(&self) -> Option<String> {
        Some(SPEC.to_owned())
    }

    fn recipe(&self) -> crate::agent::Recipe {
        crate::agent::Recipe::crm(20_000, 20)
    }
}
