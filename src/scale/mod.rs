//! Scaling studies: formula families and measurements of their automata.
//!
//! [`Family`] builds the members of the built-in families; [`run_study`] / [`measure`]
//! translate them (or the members of a parameterised spec document, [`Subject::Spec`]) and
//! record sizes and times; [`write_csv`] and [`write_png`] save a study; [`emit`] prints members
//! as text for other tools.

mod emit;
mod families;
mod jobs;
mod output;
mod range;
mod study;

pub use emit::emit;
pub use families::Family;
pub use jobs::{Cancel, run_study_with};
pub use output::{CSV_COLUMNS, write_csv, write_png};
pub use range::{MAX_SIZES, parse_sizes};
pub use study::{
    MAX_MEMBER, Measurement, ScaleError, SpecSubject, Status, StudyConfig, StudyRow, Subject,
    measure, measure_with, peak_rss_kib, run_study,
};
