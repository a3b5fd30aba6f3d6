//! Reference semantics: the oracle every translation is tested against.
//!
//! [`holds_at`] decides `π, i ⊨ φ` and [`holds`] the whole-trace verdict, both straight from the
//! normative table of `docs/semantics.md`; an [`Evaluator`] keeps the truth tables of one trace to
//! answer many questions about it. Evaluation is polynomial (one table over the positions
//! `0..=n` per subformula) and iterative over the formula, so deep formulas do not overflow the
//! stack.

mod eval;

pub use eval::{Evaluator, holds, holds_at};

/// How the empty trace ε is decided (`docs/semantics.md`, "The empty trace").
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
pub enum EmptyTrace {
    /// Standard LTLf: every formula rejects ε.
    #[default]
    Exclude,
    /// ε is accepted iff `π, 0 ⊨ φ` with `n = 0` (pure-past formulas still reject it).
    Include,
}

impl std::str::FromStr for EmptyTrace {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "exclude" => Ok(EmptyTrace::Exclude),
            "include" => Ok(EmptyTrace::Include),
            other => Err(format!(
                "unknown empty-trace mode `{other}` (expected exclude or include)"
            )),
        }
    }
}
