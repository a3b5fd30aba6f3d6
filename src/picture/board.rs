//! What each environment looks like: one function per environment turns its state into a
//! [`Scene`], and [`draw_scene`] draws a scene into a drawing area.
//!
//! The scene functions read the environments' public accessors and constants (cells, items,
//! workshops, the Breakout geometry of `env::breakout`'s documentation); an environment bolt
//! does not know is shown as the one-line text of [`Environment::render`]. Grid boards put
//! y = 0 at the bottom (every grid environment's y grows upward).

use std::any::Any;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::env::Environment;
use crate::env::breakout::{self, Breakout};
use crate::env::cocktail::{self, CocktailParty};
use crate::env::gridworld::{self, GridWorld};
use crate::env::minecraft::{self, Minecraft};
use crate::env::sapientino::{self, Agent, Sapientino};
use crate::plot::{FONT, PALETTE, PlotError};

/// A labelled cell of a grid board.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Column (x) and row (y, upward).
    pub at: (u32, u32),
    /// Fill colour.
    pub colour: RGBColor,
    /// Text in the cell.
    pub label: String,
}

/// A Breakout brick: its rectangle (top left, bottom right), its row (1-based) and whether it
/// has been removed.
pub type Brick = ((i32, i32), (i32, i32), u32, bool);

/// A picture of an environment's state.
#[derive(Clone, Debug, PartialEq)]
pub enum Scene {
    /// A grid with labelled cells and an agent.
    Grid {
        /// Columns and rows.
        size: (u32, u32),
        /// The labelled cells; the others are blank.
        cells: Vec<Cell>,
        /// The agent's cell.
        agent: (u32, u32),
        /// The agent's heading (0 east, 1 north, 2 west, 3 south), for robots that turn.
        heading: Option<u8>,
        /// A line about the state (what the agent holds, say).
        note: String,
    },
    /// Breakout's window.
    Breakout {
        /// Window width and height, pixels.
        size: (i32, i32),
        /// The bricks.
        bricks: Vec<Brick>,
        /// The ball's centre.
        ball: (i32, i32),
        /// The paddle's centre x.
        paddle: i32,
        /// The bullet, if one is in flight.
        bullet: Option<(i32, i32)>,
        /// Bricks left, as text.
        note: String,
    },
    /// An environment without a picture: its text.
    Text(String),
}

impl Scene {
    /// The line about the state shown beside the board.
    pub fn note(&self) -> &str {
        match self {
            Scene::Grid { note, .. } | Scene::Breakout { note, .. } => note,
            Scene::Text(_) => "",
        }
    }
}

/// The scene of `env`'s current state.
///
/// ```
/// use bolt::env::{Environment, gridworld::GridWorld};
/// use bolt::picture::{scene, Scene};
/// let mut world = GridWorld::new(3);
/// world.reset(0);
/// let Scene::Grid { size, agent, cells, .. } = scene(&world) else { panic!() };
/// assert_eq!((size, agent, cells.len()), ((3, 3), (0, 0), 3));
/// ```
pub fn scene(env: &dyn Environment) -> Scene {
    let any: &dyn Any = env;
    if let Some(b) = any.downcast_ref::<Breakout>() {
        breakout_scene(b)
    } else if let Some(s) = any.downcast_ref::<Sapientino>() {
        sapientino_scene(s)
    } else if let Some(c) = any.downcast_ref::<CocktailParty>() {
        cocktail_scene(c)
    } else if let Some(m) = any.downcast_ref::<Minecraft>() {
        minecraft_scene(m)
    } else if let Some(g) = any.downcast_ref::<GridWorld>() {
        gridworld_scene(g)
    } else {
        Scene::Text(env.render())
    }
}

/// A palette colour by name (`gray` is the palette's `grey`).
fn named(name: &str) -> RGBColor {
    let name = if name == "gray" { "grey" } else { name };
    let (r, g, b) = PALETTE
        .iter()
        .find(|(n, _)| *n == name)
        .map_or((200, 200, 200), |(_, c)| *c);
    RGBColor(r, g, b)
}

/// Soft fills for labelled cells that are not colours.
const ITEM: RGBColor = RGBColor(253, 222, 150);
const PERSON: RGBColor = RGBColor(170, 210, 240);
const WORKSHOP: RGBColor = RGBColor(200, 200, 230);

fn breakout_scene(b: &Breakout) -> Scene {
    // The geometry of `env::breakout`'s documentation: brick (column i, row j) is 60 × 12 at
    // x = 80·i + 20, y = 70 + 20·j; rows and columns count from 1 in the fluents.
    let cols = ((b.width() - 20) / 80).max(1) as u32;
    let rows = (b.info().fluents.len() as u32 / cols).max(1);
    let mut bricks = Vec::with_capacity((rows * cols) as usize);
    for r in 1..=rows {
        for c in 1..=cols {
            let (x, y) = (80 * (c as i32 - 1) + 20, 70 + 20 * (r as i32 - 1));
            bricks.push(((x, y), (x + 60, y + 12), r, b.is_removed(r, c)));
        }
    }
    Scene::Breakout {
        size: (b.width(), breakout::HEIGHT),
        bricks,
        ball: b.ball().0,
        paddle: b.paddle(),
        bullet: b.bullet(),
        note: format!("bricks left: {}", b.bricks_left()),
    }
}

fn sapientino_scene(s: &Sapientino) -> Scene {
    let mut cells = Vec::new();
    for (c, colour) in sapientino::COLOURS.iter().enumerate() {
        for (k, &at) in sapientino::CELLS[c].iter().enumerate() {
            cells.push(Cell {
                at,
                colour: named(colour),
                label: format!("{colour} {}", k + 1),
            });
        }
    }
    let heading = (s.agent() == Agent::Differential).then(|| s.heading());
    let note = match heading {
        Some(h) => format!(
            "heading {}, {} turn(s) in a row",
            ["east", "north", "west", "south"][usize::from(h % 4)],
            s.consecutive_turns()
        ),
        None => String::new(),
    };
    Scene::Grid {
        size: (sapientino::WIDTH, sapientino::HEIGHT),
        cells,
        agent: s.position(),
        heading,
        note,
    }
}

fn cocktail_scene(c: &CocktailParty) -> Scene {
    let items = cocktail::ITEMS.iter().zip(cocktail::ITEM_CELLS);
    let persons = cocktail::PERSONS.iter().zip(cocktail::PERSON_CELLS);
    let mut cells: Vec<Cell> = items
        .map(|(name, at)| Cell {
            at,
            colour: ITEM,
            label: (*name).to_owned(),
        })
        .collect();
    cells.extend(persons.map(|(name, at)| Cell {
        at,
        colour: PERSON,
        label: (*name).to_owned(),
    }));
    Scene::Grid {
        size: (cocktail::SIZE, cocktail::SIZE),
        cells,
        agent: c.position(),
        heading: None,
        note: format!("holding: {}", c.held().unwrap_or("nothing")),
    }
}

fn minecraft_scene(m: &Minecraft) -> Scene {
    let resources = ["wood", "grass", "iron", "gold", "gem"];
    let workshops = ["toolshed", "workbench", "factory"];
    let mut cells: Vec<Cell> = resources
        .iter()
        .zip(minecraft::RESOURCES)
        .map(|(name, at)| Cell {
            at,
            colour: ITEM,
            label: (*name).to_owned(),
        })
        .collect();
    cells.extend(
        workshops
            .iter()
            .zip(minecraft::WORKSHOPS)
            .map(|(name, at)| Cell {
                at,
                colour: WORKSHOP,
                label: (*name).to_owned(),
            }),
    );
    Scene::Grid {
        size: (minecraft::SIZE, minecraft::SIZE),
        cells,
        agent: m.position(),
        heading: None,
        note: String::new(),
    }
}

fn gridworld_scene(g: &GridWorld) -> Scene {
    let cells = gridworld::COLOURS
        .iter()
        .zip(g.colour_cells())
        .map(|(name, at)| Cell {
            at,
            colour: named(name),
            label: (*name).to_owned(),
        })
        .collect();
    Scene::Grid {
        size: (g.size(), g.size()),
        cells,
        agent: g.position(),
        heading: None,
        note: String::new(),
    }
}

/// Overlays of a grid board that come from the episode so far, not the state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    /// The agent's cells, in order (consecutive repeats dropped).
    pub trail: Vec<(u32, u32)>,
    /// The cells where some DFA changed state, in order.
    pub progress: Vec<(u32, u32)>,
}

/// Draw `scene` into `area`, filling it.
pub fn draw_scene<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    history: &History,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let e = PlotError::draw;
    match scene {
        Scene::Grid {
            size: (cols, rows),
            cells,
            agent,
            heading,
            ..
        } => {
            let (cols, rows) = ((*cols).max(1) as i32, (*rows).max(1) as i32);
            let side = ((w - 20) / cols).min((h - 20) / rows).max(4);
            let (x0, y0) = ((w - side * cols) / 2, (h - side * rows) / 2);
            // The top left corner of cell (x, y), y upward.
            let corner =
                |(x, y): (u32, u32)| (x0 + x as i32 * side, y0 + (rows - 1 - y as i32) * side);
            let centre = |c: (u32, u32)| {
                let (x, y) = corner(c);
                (x + side / 2, y + side / 2)
            };
            let label_size = (side / 6).clamp(9, 16);
            for c in cells {
                let (x, y) = corner(c.at);
                area.draw(&Rectangle::new(
                    [(x, y), (x + side, y + side)],
                    c.colour.mix(0.45).filled(),
                ))
                .map_err(e)?;
                area.draw(&Text::new(
                    c.label.clone(),
                    (x + 4, y + 3),
                    (FONT, label_size).into_font().color(&BLACK),
                ))
                .map_err(e)?;
            }
            for i in 0..=cols {
                let x = x0 + i * side;
                area.draw(&PathElement::new(
                    [(x, y0), (x, y0 + rows * side)],
                    BLACK.mix(0.3),
                ))
                .map_err(e)?;
            }
            for j in 0..=rows {
                let y = y0 + j * side;
                area.draw(&PathElement::new(
                    [(x0, y), (x0 + cols * side, y)],
                    BLACK.mix(0.3),
                ))
                .map_err(e)?;
            }
            let trail: Vec<(i32, i32)> = history.trail.iter().map(|&c| centre(c)).collect();
            area.draw(&PathElement::new(
                trail,
                RGBColor(90, 90, 90).stroke_width(2),
            ))
            .map_err(e)?;
            for (k, &c) in history.progress.iter().enumerate() {
                let (x, y) = corner(c);
                let at = (x + side - side / 6, y + side - side / 6);
                area.draw(&Circle::new(
                    at,
                    (side / 8).max(5) as u32,
                    RGBColor(44, 160, 44).filled(),
                ))
                .map_err(e)?;
                area.draw(&Text::new(
                    (k + 1).to_string(),
                    at,
                    (FONT, label_size)
                        .into_font()
                        .color(&WHITE)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(e)?;
            }
            let (cx, cy) = centre(*agent);
            let r = side / 4;
            area.draw(&Circle::new(
                (cx, cy),
                r as u32,
                RGBColor(30, 30, 30).filled(),
            ))
            .map_err(e)?;
            if let Some(hd) = heading {
                let (dx, dy) = [(1, 0), (0, -1), (-1, 0), (0, 1)][usize::from(hd % 4)];
                let tip = (cx + dx * (r + r / 2 + 2), cy + dy * (r + r / 2 + 2));
                let (px, py) = (-dy, dx);
                let base = |s: i32| (cx + dx * r + px * s * r / 2, cy + dy * r + py * s * r / 2);
                area.draw(&Polygon::new(
                    vec![tip, base(1), base(-1)],
                    RGBColor(30, 30, 30).filled(),
                ))
                .map_err(e)?;
            }
        }
        Scene::Breakout {
            size: (bw, bh),
            bricks,
            ball,
            paddle,
            bullet,
            ..
        } => {
            let scale = f64::from(w - 20).min(f64::from(h - 20)) / f64::from((*bw).max(*bh));
            let scale = scale.min(f64::from(w - 20) / f64::from(*bw));
            let (ox, oy) = (
                (f64::from(w) - f64::from(*bw) * scale) / 2.0,
                (f64::from(h) - f64::from(*bh) * scale) / 2.0,
            );
            let at = |(x, y): (i32, i32)| {
                (
                    (ox + f64::from(x) * scale).round() as i32,
                    (oy + f64::from(y) * scale).round() as i32,
                )
            };
            area.draw(&Rectangle::new(
                [at((0, 0)), at((*bw, *bh))],
                RGBColor(20, 24, 40).filled(),
            ))
            .map_err(e)?;
            for &(a, b, row, removed) in bricks {
                let c = crate::plot::colour(row as usize - 1);
                let style = if removed {
                    c.mix(0.35).stroke_width(1)
                } else {
                    c.filled()
                };
                area.draw(&Rectangle::new([at(a), at(b)], style))
                    .map_err(e)?;
            }
            let paddle_top = at((paddle - 40, 460));
            let paddle_bottom = at((paddle + 40, 470));
            area.draw(&Rectangle::new([paddle_top, paddle_bottom], WHITE.filled()))
                .map_err(e)?;
            let r = (10.0 * scale).round().max(2.0) as u32;
            area.draw(&Circle::new(at(*ball), r, RGBColor(255, 220, 80).filled()))
                .map_err(e)?;
            if let Some((x, y)) = bullet {
                area.draw(&Rectangle::new(
                    [at((x - 2, y - 6)), at((x + 2, y + 6))],
                    RGBColor(255, 90, 90).filled(),
                ))
                .map_err(e)?;
            }
        }
        Scene::Text(text) => {
            // The environment's one-line description, wrapped to the board's width.
            let mut lines = vec![String::new()];
            for word in text.split_whitespace() {
                let last = lines.last_mut().map_or(0, |l| l.chars().count());
                if last + word.len() > 48 {
                    lines.push(String::new());
                }
                if let Some(l) = lines.last_mut() {
                    if !l.is_empty() {
                        l.push(' ');
                    }
                    l.push_str(word);
                }
            }
            for (i, l) in lines.into_iter().enumerate() {
                area.draw(&Text::new(
                    l,
                    (16, h / 3 + 24 * i as i32),
                    (FONT, 16).into_font().color(&BLACK),
                ))
                .map_err(e)?;
            }
        }
    }
    Ok(())
}
