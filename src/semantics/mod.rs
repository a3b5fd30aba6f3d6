//! Reference semantics: a direct recursive evaluator of `π, i ⊨ φ` (placeholder until it lands).

/// How the empty trace ε is decided (`DESIGN.md` §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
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
            other => Err(format!("unknown empty-trace mode `{other}` (expected exclude or include)")),
        }
    }
}
