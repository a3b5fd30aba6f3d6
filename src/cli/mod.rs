//! The command-line interface: argument parsing and output only; the work is the library's.

pub mod check;
pub mod demo;
pub mod diagnostic;
pub mod eval;
pub mod input;
pub mod parse;
pub mod run;
pub mod scale;
pub mod train;
pub mod translate;
