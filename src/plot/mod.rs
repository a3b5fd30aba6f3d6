//! What every picture bolt draws shares: the bundled font, the line colours, number formats for
//! tick labels, and a legend drawn beside the panels.
//!
//! Text is drawn by [`Canvas`] with Noto Sans Regular (`assets/fonts/NotoSans-Regular.ttf`, SIL
//! Open Font License 1.1, `assets/fonts/OFL.txt`), compiled into the binary: pictures look the
//! same on every machine and need no system font. Draw on a `Canvas` wrapping the bitmap
//! backend, with text styles of the family [`FONT`].
//!
//! Costs: drawing is proportional to the pixels touched; a 1800 × 600 PNG takes a few
//! milliseconds to draw and tens to compress.

mod canvas;

pub use canvas::Canvas;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The family name of text styles (any name draws in the bundled font: [`Canvas`] has one).
pub const FONT: &str = "sans-serif";

/// Why a picture could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The bundled font file is not a font (the build embedded a broken file).
    #[error("the bundled font cannot be read")]
    Font,
    /// The drawing backend failed (a file that cannot be written, an encoder error).
    #[error("{0}")]
    Draw(String),
}

impl PlotError {
    /// A backend error as a [`PlotError::Draw`].
    pub fn draw(e: impl std::fmt::Display) -> Self {
        PlotError::Draw(e.to_string())
    }
}

/// Encode `width` × `height` RGB pixels (3 bytes each, row by row) as a PNG into `out`.
pub fn encode_png(
    pixels: &[u8],
    width: u32,
    height: u32,
    out: impl std::io::Write,
) -> std::io::Result<()> {
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(pixels)?;
    Ok(writer.finish()?)
}

/// Line colours, by name, in the order lines get them (then repeating): colour-blind-safe
/// enough to tell ten lines apart.
pub const PALETTE: [(&str, (u8, u8, u8)); 10] = [
    ("blue", (31, 119, 180)),
    ("orange", (255, 127, 14)),
    ("green", (44, 160, 44)),
    ("red", (214, 39, 40)),
    ("purple", (148, 103, 189)),
    ("brown", (140, 86, 75)),
    ("pink", (227, 119, 194)),
    ("grey", (127, 127, 127)),
    ("olive", (188, 189, 34)),
    ("cyan", (23, 190, 207)),
];

/// The `i`-th colour of [`PALETTE`] (repeating).
pub fn colour(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()].1;
    RGBColor(r, g, b)
}

/// A tick label: at most three significant digits, plain between 0.001 and 99,999, in
/// exponent form outside.
///
/// ```
/// use bolt::plot::number;
/// assert_eq!(number(0.0), "0");
/// assert_eq!(number(12.0), "12");
/// assert_eq!(number(0.25), "0.25");
/// assert_eq!(number(1e-4), "1e-4");
/// assert_eq!(number(2_500_000.0), "2.5e6");
/// assert_eq!(number(0.30000000000000004), "0.3");
/// assert_eq!(number(-1500.0), "-1500");
/// ```
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_nan() {
            "NaN".into()
        } else {
            format!("{v}")
        };
    }
    // Round to three significant digits, then print the shortest text for that value.
    let rounded: f64 = format!("{v:.2e}").parse().unwrap_or(v);
    let a = rounded.abs();
    if (1e-3..1e5).contains(&a) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

/// How a legend entry shows its series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A line with dots.
    Line,
    /// A triangle marker alone.
    Triangle,
}

/// One legend entry: a label, the colour of its series and how it is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// The text.
    pub label: String,
    /// The series' colour.
    pub colour: RGBColor,
    /// Line or marker.
    pub mark: Mark,
}

impl LegendEntry {
    /// An entry for a line.
    pub fn line(label: impl Into<String>, colour: RGBColor) -> Self {
        LegendEntry {
            label: label.into(),
            colour,
            mark: Mark::Line,
        }
    }
}

/// Height in pixels of a legend of `entries` laid out in rows across `width` pixels, with
/// text of `size` pixels.
pub fn legend_height<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    size: u32,
) -> Result<u32, PlotError> {
    Ok(legend_rows(area, entries, size)?.len() as u32 * line_height(size))
}

fn line_height(size: u32) -> u32 {
    size * 3 / 2 + 4
}

/// Sample line in front of a legend label, pixels.
const SAMPLE: i32 = 28;

/// The entries' indices by row, and each entry's width.
fn legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    size: u32,
) -> Result<Vec<Vec<(usize, i32)>>, PlotError> {
    let style = TextStyle::from((FONT, size).into_font());
    let width = area.dim_in_pixel().0 as i32;
    let mut rows: Vec<Vec<(usize, i32)>> = Vec::new();
    let mut x = width;
    for (i, e) in entries.iter().enumerate() {
        let (w, _) = area
            .estimate_text_size(&e.label, &style)
            .map_err(PlotError::draw)?;
        let w = SAMPLE + 8 + w as i32 + 24;
        if x + w > width || rows.is_empty() {
            rows.push(Vec::new());
            x = 16;
        }
        if let Some(r) = rows.last_mut() {
            r.push((i, w));
        }
        x += w;
    }
    Ok(rows)
}

/// Draw a legend into `area`: rows of a coloured line sample with a dot, then the label.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    size: u32,
) -> Result<(), PlotError> {
    let style = TextStyle::from((FONT, size).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let h = line_height(size) as i32;
    for (row, items) in legend_rows(area, entries, size)?.iter().enumerate() {
        let y = row as i32 * h + h / 2;
        let mut x = 16;
        for &(i, w) in items {
            let e = &entries[i];
            let (c, centre) = (e.colour, (x + SAMPLE / 2, y));
            match e.mark {
                Mark::Line => {
                    area.draw(&PathElement::new(
                        [(x, y), (x + SAMPLE, y)],
                        c.stroke_width(3),
                    ))
                    .map_err(PlotError::draw)?;
                    area.draw(&Circle::new(centre, 4, c.filled()))
                        .map_err(PlotError::draw)?;
                }
                Mark::Triangle => area
                    .draw(&TriangleMarker::new(centre, 7, c.filled()))
                    .map_err(PlotError::draw)?,
            }
            area.draw(&Text::new(
                e.label.clone(),
                (x + SAMPLE + 8, y),
                style.clone(),
            ))
            .map_err(PlotError::draw)?;
            x += w;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_three_significant_digits_and_their_order_of_magnitude() {
        for &(v, text) in &[
            (1.0, "1"),
            (10.0, "10"),
            (99_999.0, "1e5"),
            (12_345.0, "12300"),
            (100_000.0, "1e5"),
            (0.001, "0.001"),
            (0.000_999_9, "0.001"),
            (0.000_25, "2.5e-4"),
            (123_456_789.0, "1.23e8"),
        ] {
            assert_eq!(number(v), text, "{v}");
            // The label reads back to the value within 0.5 % (three significant digits).
            let back: f64 = number(v).parse().unwrap();
            assert!((back - v).abs() <= 0.005 * v.abs(), "{v} -> {back}");
        }
    }
}
