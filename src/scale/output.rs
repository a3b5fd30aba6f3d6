//! A study as files: `scale.csv` (one row per member and formula) and `scale.png`.
//!
//! CSV columns, in order ([`CSV_COLUMNS`]); sizes are counts, times seconds, memory KiB; cells
//! of rows that did not finish are empty except `subject, formula, n, status, expected_states,
//! peak_rss_kib, repeats, strategy`:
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
//!
//! The PNG has three panels side by side, each with a logarithmic y axis against n: minimal
//! states, peak BDD nodes of the construction, and total seconds. One line per subject (and
//! formula), in the colours of [`COLOURS`] in order of first appearance in the CSV; the bitmap
//! backend is built without fonts, so there is no text — [`legend`] gives the colour of each
//! line, and `bolt scale` prints it. Light grey horizontal lines mark the powers of ten
//! (1, 10, 100, … states or nodes; 10^-6 … 1, 10 seconds); the x axis runs from the smallest to
//! the largest n of the study.

use std::path::Path;

use plotters::prelude::*;

use super::study::{Measurement, ScaleError, StudyRow};

/// The CSV header.
pub const CSV_COLUMNS: [&str; 18] = [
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
];

/// Line colours of the plot, by name, in the order lines get them (then repeating).
pub const COLOURS: [(&str, (u8, u8, u8)); 10] = [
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

/// Write the rows as CSV.
pub fn write_csv(rows: &[StudyRow], path: &Path) -> Result<(), ScaleError> {
    let name = path.display().to_string();
    let csv_err = |source| ScaleError::Csv {
        path: name.clone(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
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
        ])
        .map_err(csv_err)?;
    }
    w.flush()
        .map_err(|source| ScaleError::Io { path: name, source })
}

/// The plotted lines' labels (`subject` or `subject/formula`) in order of first appearance.
fn labels(rows: &[StudyRow]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        let l = label(r);
        if !out.contains(&l) {
            out.push(l);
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

/// Each plotted line's label with the name of its colour in the PNG.
///
/// ```
/// use bolt::scale::{legend, run_study, Family, StudyConfig, Subject};
/// let config = StudyConfig { repeat: 1, ..StudyConfig::default() };
/// let subjects = [Subject::Family(Family::Xn), Subject::Family(Family::ConjF)];
/// let rows = run_study(&subjects, &[1, 2], &config);
/// assert_eq!(legend(&rows), [("xn".to_owned(), "blue"), ("conj_f".to_owned(), "orange")]);
/// ```
pub fn legend(rows: &[StudyRow]) -> Vec<(String, &'static str)> {
    labels(rows)
        .into_iter()
        .enumerate()
        .map(|(i, l)| (l, COLOURS[i % COLOURS.len()].0))
        .collect()
}

/// Draw the three panels as a PNG of `width` × `height` pixels.
pub fn write_png(
    rows: &[StudyRow],
    path: &Path,
    width: u32,
    height: u32,
) -> Result<(), ScaleError> {
    let name = path.display().to_string();
    let plot_err = |e: &dyn std::fmt::Display| ScaleError::Plot {
        path: name.clone(),
        message: e.to_string(),
    };
    let labels = labels(rows);
    let (n_lo, n_hi) = rows
        .iter()
        .fold((usize::MAX, 0), |(lo, hi), r| (lo.min(r.n), hi.max(r.n)));
    let (x0, x1) = if n_lo > n_hi {
        (0.0, 1.0)
    } else {
        (n_lo as f64, (n_hi as f64).max(n_lo as f64 + 1.0))
    };
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(&e))?;
    let panels = root.split_evenly((1, 3));
    let picks: [fn(&Measurement) -> f64; 3] = [
        |m| m.states as f64,
        |m| m.peak_bdd_nodes as f64,
        |m| m.total_seconds,
    ];
    for (area, pick) in panels.iter().zip(picks) {
        let lines: Vec<Vec<(f64, f64)>> = labels
            .iter()
            .map(|l| {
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
            .margin(14)
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(|e| plot_err(&e))?;
        chart
            .configure_mesh()
            .x_labels(0)
            .y_labels(0)
            .light_line_style(WHITE)
            .draw()
            .map_err(|e| plot_err(&e))?;
        // Without tick labels, grey lines at the powers of ten are how the axis is read.
        let decades = (y0.log10().ceil() as i32)..=(y1.log10().floor() as i32);
        for e in decades {
            let y = 10f64.powi(e);
            chart
                .draw_series(LineSeries::new([(x0, y), (x1, y)], RGBColor(210, 210, 210)))
                .map_err(|e| plot_err(&e))?;
        }
        for (i, line) in lines.iter().enumerate() {
            let (r, g, b) = COLOURS[i % COLOURS.len()].1;
            let colour = RGBColor(r, g, b);
            chart
                .draw_series(LineSeries::new(
                    line.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(|e| plot_err(&e))?;
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(|e| plot_err(&e))?;
        }
        let frame = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
        chart
            .draw_series(LineSeries::new(frame, &BLACK))
            .map_err(|e| plot_err(&e))?;
    }
    root.present().map_err(|e| plot_err(&e))
}
