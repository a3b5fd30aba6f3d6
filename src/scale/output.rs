//! A study as files: `scale.csv` (one row per member and formula) and `scale.png`.
//!
//! CSV columns, in order ([`CSV_COLUMNS`]); sizes are counts, times seconds, memory KiB; cells
//! of rows that did not finish are empty except `subject, formula, n, status, expected_states,
//! peak_rss_kib, repeats, strategy, jobs`:
//!
//! | column | meaning |
//! |---|---|
//! | `subject` | family name or spec document name |
//! | `formula` | the formula's name in a spec document, empty for a family |
//! | `n` | the member |
//! | `status` | `ok`, `timeout` or `error: <message>` |
//! | `states`, `accepting`, `edges`, `diagram_nodes` | the minimal DFA (complete, sinks counted); `diagram_nodes` counts the inner nodes of its shared transition diagram; both counted on the diagram, without building per-edge guards; `edges` is empty when counting would cost more than about half a second (conj_f past n = 16: 3^n edges) |
//! | `expected_states` | closed-form size, empty when unknown |
//! | `raw_states` | states before minimization |
//! | `peak_bdd_nodes` | BDD nodes created by progression (the largest temporal part's) |
//! | `obligations` | temporal subformulas tracked by the construction |
//! | `construct_s`, `minimize_s`, `total_s` | median wall times, seconds |
//! | `peak_rss_kib` | peak resident memory of the measuring process, KiB |
//! | `repeats` | runs combined into the medians |
//! | `strategy` | `direct` or `compositional` |
//! | `jobs` | the most members measured at the same time as this one, itself included (1 with `--jobs 1`): its times were taken sharing the machine with that many |
//!
//! The PNG has a title, three panels side by side against n, each with a logarithmic y axis,
//! tick values and axis labels with units — minimal DFA states, peak BDD nodes of the
//! construction, total seconds — and a legend below them: one colour per subject (and formula),
//! in the order of [`crate::plot::PALETTE`] by first appearance in the CSV, with the member at
//! which a subject stopped (timeout or error) when it did. Text is drawn in the font bundled
//! with bolt ([`crate::plot`]).
//!
//! Both are written into any [`Write`] (a file, a buffer); the PNG is drawn in memory first
//! (3 bytes per pixel) and then encoded.

use std::io::{self, Write};

use plotters::prelude::*;

use super::study::{Measurement, Status, StudyRow};
use crate::plot::{
    self, Canvas, LegendEntry, PlotError, colour, draw_legend, legend_height, number,
};

/// The CSV header.
pub const CSV_COLUMNS: [&str; 19] = [
    "subject",
    "formula",
    "n",
    "status",
    "states",
    "expected_states",
    "accepting",
    "edges",
    "diagram_nodes",
    "raw_states",
    "peak_bdd_nodes",
    "obligations",
    "construct_s",
    "minimize_s",
    "total_s",
    "peak_rss_kib",
    "repeats",
    "strategy",
    "jobs",
];

/// Write the rows as CSV into `out`.
pub fn write_csv(rows: &[StudyRow], out: impl Write) -> io::Result<()> {
    let csv_err = io::Error::from;
    let mut w = csv::Writer::from_writer(out);
    w.write_record(CSV_COLUMNS).map_err(csv_err)?;
    let opt = |v: Option<String>| v.unwrap_or_default();
    for r in rows {
        let m = r.measurement.as_ref();
        let count = |pick: fn(&Measurement) -> usize| opt(m.map(|m| pick(m).to_string()));
        let secs = |pick: fn(&Measurement) -> f64| opt(m.map(|m| format!("{:.6}", pick(m))));
        w.write_record([
            r.subject.clone(),
            r.formula.clone(),
            r.n.to_string(),
            r.status.to_string(),
            count(|m| m.states),
            opt(r.expected_states.map(|e| e.to_string())),
            count(|m| m.accepting),
            opt(m.and_then(|m| m.edges).map(|e| e.to_string())),
            count(|m| m.diagram_nodes),
            count(|m| m.raw_states),
            count(|m| m.peak_bdd_nodes),
            count(|m| m.obligations),
            secs(|m| m.construct_seconds),
            secs(|m| m.minimize_seconds),
            secs(|m| m.total_seconds),
            opt(r.peak_rss_kib.map(|k| k.to_string())),
            r.repeats.to_string(),
            match r.strategy {
                crate::translate::Strategy::Direct => "direct",
                crate::translate::Strategy::Compositional => "compositional",
            }
            .to_owned(),
            r.jobs.to_string(),
        ])
        .map_err(csv_err)?;
    }
    w.flush()
}

/// The plotted lines' labels (`subject` or `subject/formula`) in order of first appearance.
/// A member that failed has one row without a formula name; it adds a line only for a subject
/// that has none yet (one that failed at its first member).
fn labels(rows: &[StudyRow]) -> Vec<(String, &str)> {
    let mut out: Vec<(String, &str)> = Vec::new();
    for r in rows {
        let l = label(r);
        let new_subject = !out.iter().any(|(_, s)| *s == r.subject);
        if (r.measurement.is_some() || new_subject) && !out.iter().any(|(x, _)| *x == l) {
            out.push((l, &r.subject));
        }
    }
    out
}

fn label(r: &StudyRow) -> String {
    if r.formula.is_empty() {
        r.subject.clone()
    } else {
        format!("{}/{}", r.subject, r.formula)
    }
}

/// Each line's legend entry: its label, with where the subject stopped if it did.
fn legend(rows: &[StudyRow], labels: &[(String, &str)]) -> Vec<LegendEntry> {
    labels
        .iter()
        .enumerate()
        .map(|(i, (l, subject))| {
            let stop = rows
                .iter()
                .filter(|r| r.subject == *subject)
                .find(|r| r.status != Status::Ok);
            let text = match stop.map(|r| (&r.status, r.n)) {
                Some((Status::Timeout, n)) => format!("{l} (timeout at n = {n})"),
                Some((Status::Error(_), n)) => format!("{l} (error at n = {n})"),
                _ => l.clone(),
            };
            LegendEntry::line(text, colour(i))
        })
        .collect()
}

/// A panel: its caption, the quantity on its y axis, and how to read it from a measurement.
type Panel = (&'static str, &'static str, fn(&Measurement) -> f64);

/// Draw the three panels as a PNG of `width` × `height` pixels into `out`.
pub fn write_png(rows: &[StudyRow], out: impl Write, width: u32, height: u32) -> io::Result<()> {
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    draw(rows, &mut pixels, (width, height))
        .map_err(|e| io::Error::other(format!("cannot draw the plot: {e}")))?;
    plot::encode_png(&pixels, width, height, out)
}

fn draw(rows: &[StudyRow], pixels: &mut [u8], size: (u32, u32)) -> Result<(), PlotError> {
    let font = plot::FONT;
    let labels = labels(rows);
    let (n_lo, n_hi) = rows
        .iter()
        .fold((usize::MAX, 0), |(lo, hi), r| (lo.min(r.n), hi.max(r.n)));
    let (x0, x1) = if n_lo > n_hi {
        (0.0, 1.0)
    } else {
        (n_lo as f64, (n_hi as f64).max(n_lo as f64 + 1.0))
    };
    // Half a member of room on each side, so that end points are not cut by the frame.
    let pad = ((x1 - x0) * 0.02).max(0.3);
    let strategy = match rows.first().map(|r| r.strategy) {
        Some(crate::translate::Strategy::Direct) => "direct",
        _ => "compositional",
    };
    let repeats = rows.iter().map(|r| r.repeats).max().unwrap_or(0);
    let title = format!(
        "bolt scale: {strategy} translation, times are medians of {repeats} run{}",
        if repeats == 1 { "" } else { "s" }
    );
    let root = Canvas::new(BitMapBackend::with_buffer(pixels, size))?.into_drawing_area();
    root.fill(&WHITE).map_err(PlotError::draw)?;
    let root = root.titled(&title, (font, 22)).map_err(PlotError::draw)?;
    let entries = legend(rows, &labels);
    let legend_h = legend_height(&root, &entries, 15)?;
    let (h, _) = (root.dim_in_pixel().1, ());
    let (charts, legend_area) = root.split_vertically(h.saturating_sub(legend_h + 8));
    let panels = charts.split_evenly((1, 3));
    let picks: [Panel; 3] = [
        ("Minimal DFA states", "states", |m| m.states as f64),
        ("Peak BDD nodes of the construction", "BDD nodes", |m| {
            m.peak_bdd_nodes as f64
        }),
        ("Translation time", "seconds", |m| m.total_seconds),
    ];
    for (area, (caption, y_desc, pick)) in panels.iter().zip(picks) {
        let lines: Vec<Vec<(f64, f64)>> = labels
            .iter()
            .map(|(l, _)| {
                rows.iter()
                    .filter(|r| &label(r) == l)
                    .filter_map(|r| r.measurement.as_ref().map(|m| (r.n as f64, pick(m))))
                    // Zero times or sizes cannot be drawn on a log axis.
                    .map(|(x, y)| (x, y.max(1e-7)))
                    .collect()
            })
            .collect();
        let (lo, hi) = lines
            .iter()
            .flatten()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &(_, y)| {
                (lo.min(y), hi.max(y))
            });
        let (y0, y1) = if lo > hi {
            (1.0, 10.0)
        } else {
            (lo / 2.0, hi * 2.0)
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, (font, 18))
            .margin(12)
            .margin_right(20)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d((x0 - pad)..(x1 + pad), (y0..y1).log_scale())
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .x_desc("n (member of the family)")
            .y_desc(format!("{y_desc} (log scale)"))
            .label_style((font, 13))
            .axis_desc_style((font, 14))
            .x_label_formatter(&|v| number(*v))
            .y_label_formatter(&|v| number(*v))
            // Grid lines at the labelled ticks only: a log axis has nine light lines a decade.
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(220, 220, 220))
            .draw()
            .map_err(PlotError::draw)?;
        for (i, line) in lines.iter().enumerate() {
            let c = colour(i);
            chart
                .draw_series(LineSeries::new(line.iter().copied(), c.stroke_width(2)))
                .map_err(PlotError::draw)?;
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(PlotError::draw)?;
        }
    }
    draw_legend(&legend_area, &entries, 15)?;
    root.present().map_err(PlotError::draw)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::translate::Strategy;

    fn row(subject: &str, formula: &str, n: usize, status: Status) -> StudyRow {
        let measurement = (status == Status::Ok).then_some(Measurement {
            states: n,
            accepting: 1,
            edges: None,
            diagram_nodes: n,
            raw_states: n,
            peak_bdd_nodes: n,
            obligations: 1,
            construct_seconds: 0.0,
            minimize_seconds: 0.0,
            total_seconds: 0.0,
        });
        StudyRow {
            subject: subject.into(),
            formula: formula.into(),
            n,
            status,
            measurement,
            expected_states: None,
            peak_rss_kib: None,
            repeats: 1,
            strategy: Strategy::Compositional,
            jobs: 1,
        }
    }

    #[test]
    fn the_legend_has_one_entry_per_line_and_says_where_a_subject_stopped() {
        let rows = [
            row("doc.bolt", "a", 1, Status::Ok),
            row("doc.bolt", "b", 1, Status::Ok),
            row("doc.bolt", "", 2, Status::Timeout),
            row("xn", "", 1, Status::Error("too many states".into())),
            row("conj_f", "", 1, Status::Ok),
        ];
        let labels: Vec<String> = legend(&rows, &labels(&rows))
            .into_iter()
            .map(|e| e.label)
            .collect();
        assert_eq!(
            labels,
            [
                "doc.bolt/a (timeout at n = 2)",
                "doc.bolt/b (timeout at n = 2)",
                "xn (error at n = 1)",
                "conj_f",
            ]
        );
    }
}
