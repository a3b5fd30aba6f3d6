//! Input dialects: the same logic written with the conventions of other tools.
//!
//! The default dialect follows tl-grammars and Spot (`docs/semantics.md`). The others read a formula
//! as the tool they are named after does: how plain `X` is read, and the precedence and grouping
//! of every binary operator ([`Dialect::binding`], tabulated in `docs/dialects.md`); `ltlf2dfa`
//! also accepts flloat's prefix test `?φ`. Lexing is the same in every dialect. The printer's
//! text reads the same in all of them: `X[!]` / `WX` are explicit and every binary operand is
//! parenthesised.

use std::fmt;
use std::str::FromStr;

use super::lexer::TempOp;
use super::precedence::{Assoc, BinOp};

/// How a formula's text is to be read.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
pub enum Dialect {
    /// tl-grammars / Spot: plain `X` is weak next, `U` binds tighter than `&`.
    #[default]
    Default,
    /// LTLf2DFA and flloat: plain `X` is *strong* next (`WX` is weak); `<->` is loosest and
    /// "all equal" when chained, `->` groups to the left, `R` binds tighter than `U`.
    Ltlf2dfa,
    /// Lydia: `U` and `R` bind looser than `&` and `|` (`R` tighter than `U`) and group to the
    /// left; `<->` is looser than `->` and groups to the left.
    Lydia,
}

impl Dialect {
    /// Every dialect, for tests and help texts.
    pub const ALL: [Dialect; 3] = [Dialect::Default, Dialect::Ltlf2dfa, Dialect::Lydia];

    /// Is plain `X` strong next in this dialect?
    pub fn x_is_strong(self) -> bool {
        matches!(self, Dialect::Ltlf2dfa)
    }

    /// The level (higher binds tighter) and grouping of a binary operator: the tables of
    /// `docs/dialects.md`, taken from each tool's grammar file. Every unary operator (`!`, `X`,
    /// `F`, `<ρ>`, …) binds tighter than every binary one, in every dialect.
    pub(crate) fn binding(self, op: BinOp) -> (u8, Assoc) {
        use Assoc::{AllEqual, Left, Right};
        use TempOp::{Release, Since, StrongRelease, Until, WeakUntil};
        match self {
            // tl-grammars / Spot, with `^` below `|`.
            Dialect::Default => match op {
                BinOp::Equiv | BinOp::Implies => (1, Right),
                BinOp::Xor => (2, Left),
                BinOp::Or => (3, Left),
                BinOp::And => (4, Left),
                BinOp::Temporal(_) => (5, Right),
            },
            // ltlf.lark / ppltl.lark: equivalence, implication, or, and, until (since),
            // release, each `x (OP x)*`; the transformers read `->` to the left, `U R S` to
            // the right and `<->` as "all equal".
            Dialect::Ltlf2dfa => match op {
                BinOp::Equiv => (1, AllEqual),
                BinOp::Implies => (2, Left),
                BinOp::Xor => (3, Left),
                BinOp::Or => (4, Left),
                BinOp::And => (5, Left),
                BinOp::Temporal(Until | WeakUntil | Since) => (6, Right),
                BinOp::Temporal(Release | StrongRelease) => (7, Right),
            },
            // Lydia's parser.yy: %left EQUIVALENCE, %right IMPLICATION, %left UNTIL,
            // %left RELEASE, %left OR, %left AND.
            Dialect::Lydia => match op {
                BinOp::Equiv => (1, Left),
                BinOp::Implies => (2, Right),
                BinOp::Temporal(Until | WeakUntil | Since) => (3, Left),
                BinOp::Temporal(Release | StrongRelease) => (4, Left),
                BinOp::Xor => (5, Left),
                BinOp::Or => (6, Left),
                BinOp::And => (7, Left),
            },
        }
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
