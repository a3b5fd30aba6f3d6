//! Learning curves as files: `curve.csv` (one row per episode) and `curve.png`.
//!
//! The CSV columns are `episode, kind (train|greedy), env_steps, wall_seconds, length, return,
//! score, goal (0|1), dfa_states` (the final DFA states joined by `-`). The PNG has two panels
//! against training environment steps: the moving average of the training return (window
//! [`AVERAGE_WINDOW`] episodes) on top, and the best greedy score so far below. It is drawn
//! without text, because the bitmap backend is built without fonts; the CSV has the numbers.
//! Both are written into any [`Write`] (a file, a buffer); the PNG is drawn in memory first
//! (3 bytes per pixel) and then encoded.

use std::io::{self, Write};

use plotters::prelude::*;

use super::CurveRow;

/// Episodes averaged by the plotted training return.
pub const AVERAGE_WINDOW: usize = 100;

/// Write the curve as CSV into `out`.
///
/// ```
/// let mut out = Vec::new();
/// bolt::agent::curve::write_csv(&[], &mut out).unwrap();
/// assert!(String::from_utf8(out).unwrap().starts_with("episode,kind,"));
/// ```
pub fn write_csv(rows: &[CurveRow], out: impl Write) -> io::Result<()> {
    let csv_err = io::Error::from;
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "episode",
        "kind",
        "env_steps",
        "wall_seconds",
        "length",
        "return",
        "score",
        "goal",
        "dfa_states",
    ])
    .map_err(csv_err)?;
    for r in rows {
        let states: Vec<String> = r.dfa_states.iter().map(u32::to_string).collect();
        w.write_record([
            r.episode.to_string(),
            if r.greedy { "greedy" } else { "train" }.to_string(),
            r.env_steps.to_string(),
            format!("{:.6}", r.seconds),
            r.length.to_string(),
            r.episode_return.to_string(),
            r.score.to_string(),
            u8::from(r.goal).to_string(),
            states.join("-"),
        ])
        .map_err(csv_err)?;
    }
    w.flush()
}

/// Points (x, y) of one plotted line.
pub type Series = Vec<(f64, f64)>;

/// The plotted series: (env steps, moving-average training return) and (env steps, best
/// greedy score so far).
pub fn series(rows: &[CurveRow]) -> (Series, Series) {
    let mut avg = Vec::new();
    let mut window = std::collections::VecDeque::new();
    let mut sum = 0.0;
    let mut best_line = Vec::new();
    let mut best: Option<u32> = None;
    for r in rows {
        if r.greedy {
            best = Some(best.map_or(r.score, |b| b.max(r.score)));
            best_line.push((r.env_steps as f64, f64::from(best.unwrap_or(0))));
        } else {
            window.push_back(r.episode_return);
            sum += r.episode_return;
            if window.len() > AVERAGE_WINDOW {
                sum -= window.pop_front().unwrap_or(0.0);
            }
            avg.push((r.env_steps as f64, sum / window.len() as f64));
        }
    }
    (avg, best_line)
}

/// Draw the curve as a PNG of `width` × `height` pixels into `out`.
pub fn write_png(rows: &[CurveRow], out: impl Write, width: u32, height: u32) -> io::Result<()> {
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    draw(rows, &mut pixels, width, height)?;
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&pixels)?;
    Ok(writer.finish()?)
}

fn draw(rows: &[CurveRow], pixels: &mut [u8], width: u32, height: u32) -> io::Result<()> {
    let plot_err =
        |e: &dyn std::fmt::Display| io::Error::other(format!("cannot draw the plot: {e}"));
    let (avg, best) = series(rows);
    let root = BitMapBackend::with_buffer(pixels, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(&e))?;
    let (top, bottom) = root.split_vertically(height / 2);
    let max_x = rows.iter().map(|r| r.env_steps as f64).fold(1.0, f64::max);
    for (area, data, colour) in [(&top, &avg, &BLUE), (&bottom, &best, &RED)] {
        let (lo, hi) = data
            .iter()
            .fold((0.0f64, 1.0f64), |(lo, hi), &(_, y)| (lo.min(y), hi.max(y)));
        let pad = (hi - lo) * 0.05;
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .build_cartesian_2d(0.0..max_x, (lo - pad)..(hi + pad))
            .map_err(|e| plot_err(&e))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .x_labels(0)
            .y_labels(0)
            .draw()
            .map_err(|e| plot_err(&e))?;
        chart
            .draw_series(LineSeries::new(data.iter().copied(), colour))
            .map_err(|e| plot_err(&e))?;
        let (y0, y1) = (lo - pad, hi + pad);
        let frame = [(0.0, y0), (max_x, y0), (max_x, y1), (0.0, y1), (0.0, y0)];
        chart
            .draw_series(LineSeries::new(frame, &BLACK))
            .map_err(|e| plot_err(&e))?;
    }
    root.present().map_err(|e| plot_err(&e))
}
