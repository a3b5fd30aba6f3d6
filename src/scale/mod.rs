//! Scaling studies: formula families and measurements of their automata.

mod families;

pub use families::Family;
