//! Input dialects: the same logic written with the conventions of other tools.
//!
//! The default dialect follows tl-grammars and Spot (`DESIGN.md` §3). The others change only how
//! plain `X` is read and how `U` binds; printing is always in the default dialect unless a
//! dialect is asked for, and the printer makes `X[!]` / `WX` explicit so that no reading is
//! ambiguous.

use std::fmt;
use std::str::FromStr;

/// How a formula's text is to be read.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
pub enum Dialect {
    /// tl-grammars / Spot: plain `X` is weak next, `U` binds tighter than `&`.
    #[default]
    Default,
    /// LTLf2DFA and flloat: plain `X` is *strong* next (`WX` is weak).
    Ltlf2dfa,
    /// Lydia: `U` and `R` bind looser than `&` and `|`, and associate to the left.
    Lydia,
}

impl Dialect {
    /// Every dialect, for tests and help texts.
    pub const ALL: [Dialect; 3] = [Dialect::Default, Dialect::Ltlf2dfa, Dialect::Lydia];

    /// Is plain `X` strong next in this dialect?
    pub fn x_is_strong(self) -> bool {
        matches!(self, Dialect::Ltlf2dfa)
    }

    /// The dialect's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Dialect::Default => "default",
            Dialect::Ltlf2dfa => "ltlf2dfa",
            Dialect::Lydia => "lydia",
        }
    }
}

impl fmt::Display for Dialect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Dialect {
    type Err = String;
    /// ```
    /// use bolt::syntax::Dialect;
    /// assert_eq!("flloat".parse::<Dialect>(), Ok(Dialect::Ltlf2dfa));
    /// ```
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "default" | "spot" | "tl-grammars" => Ok(Dialect::Default),
            "ltlf2dfa" | "flloat" => Ok(Dialect::Ltlf2dfa),
            "lydia" => Ok(Dialect::Lydia),
            other => Err(format!(
                "unknown dialect `{other}` (expected default, ltlf2dfa, flloat or lydia)"
            )),
        }
    }
}
