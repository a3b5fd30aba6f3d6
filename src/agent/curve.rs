//! Learning curves as files: `curve.csv` (one row per episode) and `curve.png`.
//!
//! The CSV columns are `episode, kind (train|greedy), env_steps, wall_seconds, length, return,
//! score, goal (0|1), dfa_states` (the final DFA states joined by `-`). The PNG has a title and
//! two panels against training environment steps, each with labelled axes and a legend:
//! **return** (the moving average of the training return over [`AVERAGE_WINDOW`] episodes, and
//! the return of each greedy evaluation) and **DFA progress** (the bolt's progress score, the
//! number of DFA states entered on the way to acceptance: its moving average in training, each
//! greedy evaluation's, and the evaluations that reached the goal marked). Text is drawn in the
//! font bundled with bolt ([`crate::plot`]). Both are written into any [`Write`] (a file, a
//! buffer); the PNG is drawn in memory first (3 bytes per pixel) and then encoded.

use std::io::{self, Write};

use plotters::prelude::*;

use super::CurveRow;
use crate::plot::{
    self, Canvas, LegendEntry, Mark, PlotError, colour, draw_legend, legend_height, number,
};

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

/// The plotted series, each against training environment steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curves {
    /// Moving average of the training return over the last [`AVERAGE_WINDOW`] episodes.
    pub train_return: Series,
    /// Return of each greedy evaluation.
    pub greedy_return: Series,
    /// Moving average of the training episodes' progress score.
    pub train_score: Series,
    /// Progress score of each greedy evaluation.
    pub greedy_score: Series,
    /// The greedy evaluations that reached the goal, at their score.
    pub goals: Series,
}

/// A moving average over the last [`AVERAGE_WINDOW`] values.
struct Window {
    values: std::collections::VecDeque<f64>,
    sum: f64,
}

impl Window {
    fn push(&mut self, v: f64) -> f64 {
        self.values.push_back(v);
        self.sum += v;
        if self.values.len() > AVERAGE_WINDOW {
            self.sum -= self.values.pop_front().unwrap_or(0.0);
        }
        self.sum / self.values.len() as f64
    }
}

/// The series of [`write_png`].
///
/// ```
/// use bolt::agent::{CurveRow, curve::curves};
/// let row = |greedy, env_steps, ret: f64, score, goal| CurveRow {
///     episode: 1, greedy, env_steps, seconds: 0.0, length: 1, episode_return: ret,
///     score, goal, dfa_states: vec![],
/// };
/// let rows = [row(false, 10, 1.0, 1, false), row(false, 20, 3.0, 2, false),
///             row(true, 20, 5.0, 3, true)];
/// let c = curves(&rows);
/// assert_eq!(c.train_return, [(10.0, 1.0), (20.0, 2.0)]);
/// assert_eq!(c.greedy_score, [(20.0, 3.0)]);
/// assert_eq!(c.goals, [(20.0, 3.0)]);
/// ```
pub fn curves(rows: &[CurveRow]) -> Curves {
    let mut c = Curves::default();
    let new = || Window {
        values: std::collections::VecDeque::new(),
        sum: 0.0,
    };
    let (mut ret, mut score) = (new(), new());
    for r in rows {
        let x = r.env_steps as f64;
        let s = f64::from(r.score);
        if r.greedy {
            c.greedy_return.push((x, r.episode_return));
            c.greedy_score.push((x, s));
            if r.goal {
                c.goals.push((x, s));
            }
        } else {
            c.train_return.push((x, ret.push(r.episode_return)));
            c.train_score.push((x, score.push(s)));
        }
    }
    c
}

/// The y range of some series, padded by 5 % (and at least 0..1).
fn y_range<'a>(series: impl IntoIterator<Item = &'a Series>) -> std::ops::Range<f64> {
    let (lo, hi) = series
        .into_iter()
        .flatten()
        .fold((0.0f64, 1.0f64), |(lo, hi), &(_, y)| (lo.min(y), hi.max(y)));
    let pad = (hi - lo) * 0.05;
    (lo - pad)..(hi + pad)
}

/// Draw the curve as a PNG of `width` × `height` pixels, titled `title` (the environment and
/// learner, say), into `out`.
pub fn write_png(
    rows: &[CurveRow],
    out: impl Write,
    title: &str,
    width: u32,
    height: u32,
) -> io::Result<()> {
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    draw(rows, &mut pixels, title, (width, height))
        .map_err(|e| io::Error::other(format!("cannot draw the plot: {e}")))?;
    plot::encode_png(&pixels, width, height, out)
}

fn draw(
    rows: &[CurveRow],
    pixels: &mut [u8],
    title: &str,
    size: (u32, u32),
) -> Result<(), PlotError> {
    let font = plot::FONT;
    let c = curves(rows);
    let root = Canvas::new(BitMapBackend::with_buffer(pixels, size))?.into_drawing_area();
    root.fill(&WHITE).map_err(PlotError::draw)?;
    let root = root.titled(title, (font, 22)).map_err(PlotError::draw)?;
    let max_x = rows.iter().map(|r| r.env_steps as f64).fold(1.0, f64::max);
    let (train, greedy, goal) = (colour(0), colour(1), colour(2));
    let window = format!("training: mean of the last {AVERAGE_WINDOW} episodes");
    let panels = [
        (
            "Return per episode",
            "return (environment + bolt rewards)",
            [&c.train_return, &c.greedy_return],
            vec![
                LegendEntry::line(&window, train),
                LegendEntry::line("greedy evaluation", greedy),
            ],
        ),
        (
            "DFA progress",
            "progress score (DFA states entered)",
            [&c.train_score, &c.greedy_score],
            [
                vec![
                    LegendEntry::line(&window, train),
                    LegendEntry::line("greedy evaluation", greedy),
                ],
                if c.goals.is_empty() {
                    vec![]
                } else {
                    vec![LegendEntry {
                        label: "greedy evaluation reaching the goal".to_owned(),
                        colour: goal,
                        mark: Mark::Triangle,
                    }]
                },
            ]
            .concat(),
        ),
    ];
    let h = root.dim_in_pixel().1;
    let halves = root.split_evenly((2, 1));
    for (area, (caption, y_desc, [mean, evals], legend)) in halves.iter().zip(panels) {
        let legend_h = legend_height(area, &legend, 14)?;
        let (chart_area, legend_area) = area.split_vertically(h / 2 - legend_h - 4);
        let y = y_range([mean, evals]);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(caption, (font, 18))
            .margin(10)
            .margin_right(24)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..max_x, y)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .x_desc("training environment steps")
            .y_desc(y_desc)
            .label_style((font, 13))
            .axis_desc_style((font, 14))
            .x_label_formatter(&|v| number(*v))
            .y_label_formatter(&|v| number(*v))
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(PlotError::draw)?;
        chart
            .draw_series(LineSeries::new(mean.iter().copied(), train.stroke_width(2)))
            .map_err(PlotError::draw)?;
        chart
            .draw_series(LineSeries::new(
                evals.iter().copied(),
                greedy.stroke_width(1),
            ))
            .map_err(PlotError::draw)?;
        chart
            .draw_series(evals.iter().map(|&p| Circle::new(p, 3, greedy.filled())))
            .map_err(PlotError::draw)?;
        if legend.iter().any(|e| e.mark == Mark::Triangle) {
            chart
                .draw_series(
                    c.goals
                        .iter()
                        .map(|&p| TriangleMarker::new(p, 6, goal.filled())),
                )
                .map_err(PlotError::draw)?;
        }
        draw_legend(&legend_area, &legend, 14)?;
    }
    root.present().map_err(PlotError::draw)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(greedy: bool, env_steps: u64, ret: f64, score: u32, goal: bool) -> CurveRow {
        CurveRow {
            episode: env_steps / 10,
            greedy,
            env_steps,
            seconds: 0.0,
            length: 10,
            episode_return: ret,
            score,
            goal,
            dfa_states: vec![0],
        }
    }

    #[test]
    fn the_moving_average_is_the_mean_of_the_last_window_of_episodes() {
        let rows: Vec<CurveRow> = (1..=250u64)
            .map(|i| row(false, i * 10, i as f64, (i % 7) as u32, false))
            .collect();
        let c = curves(&rows);
        for (k, &(x, y)) in c.train_return.iter().enumerate() {
            let first = (k + 1).saturating_sub(AVERAGE_WINDOW) + 1;
            let direct: f64 =
                (first..=k + 1).map(|i| i as f64).sum::<f64>() / (k + 2 - first) as f64;
            assert_eq!(x, rows[k].env_steps as f64);
            assert!(
                (y - direct).abs() < 1e-9,
                "episode {}: {y} vs {direct}",
                k + 1
            );
        }
        assert!(c.greedy_return.is_empty() && c.goals.is_empty());
    }

    #[test]
    fn the_png_has_text() {
        let rows = [
            row(false, 10, 1.0, 1, false),
            row(true, 10, 0.0, 0, false),
            row(false, 20, 5.0, 2, true),
            row(true, 20, 5.0, 2, true),
        ];
        let mut png_bytes = Vec::new();
        write_png(&rows, &mut png_bytes, "a title", 640, 480).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (640, 480));
        // Anti-aliased letters leave many shades of grey in the title band; lines leave few.
        let shades: std::collections::BTreeSet<u8> = buf[..640 * 3 * 34]
            .chunks(3)
            .filter(|p| p[0] == p[1] && p[1] == p[2])
            .map(|p| p[0])
            .collect();
        assert!(shades.len() > 20, "{} shades", shades.len());
    }
}
