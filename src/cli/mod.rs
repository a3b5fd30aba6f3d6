//! The command-line interface: argument parsing and output only; the work is the library's.
//!
//! Output goes through [`outln!`] (or an [`output::Sink`]), which returns a failed write (a
//! closed pipe, a full disk) as an error instead of panicking as `println!` does; `main` ends
//! quietly on a closed pipe. `check` and `eval`, whose exit code is a verdict, write through
//! [`output::stdout_to_the_end`] instead, which lets them finish.

/// `println!` into [`output::stdout`] that returns the write error to the caller (which must
/// return a `Result` whose error converts from `std::io::Error`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!($crate::cli::output::stdout(), $($arg)*)?;
    }};
}

pub mod check;
pub mod demo;
pub mod diagnostic;
pub mod eval;
pub mod input;
pub mod interrupt;
pub mod output;
pub mod parse;
pub mod run;
pub mod scale;
pub mod train;
pub mod train_seeds;
pub mod translate;
pub mod verify;
