//! The four RV-LTL verdicts on finite traces (`docs/semantics.md`, "Verdicts on prefixes").
//!
//! A verdict says what the prefix read so far means for the formula: *permanently* when every
//! continuation (the empty one included) gets the same answer, *currently* when the answer still
//! depends on what comes next. Permanent verdicts are absorbing: once a prefix has one, every
//! extension of the prefix has it too.

use std::fmt;

/// What a trace prefix says about a formula.
///
/// ```
/// use bolt::monitor::Verdict;
/// assert_eq!(Verdict::PermanentlyViolated.to_string(), "permanently violated");
/// assert!(Verdict::CurrentlySatisfied.is_satisfied());
/// assert!(!Verdict::CurrentlySatisfied.is_permanent());
/// assert_eq!(serde_json::to_string(&Verdict::CurrentlyViolated).unwrap(), "\"currently_violated\"");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every continuation of the prefix, the empty one included, is accepted.
    PermanentlySatisfied,
    /// No continuation of the prefix, the empty one included, is accepted.
    PermanentlyViolated,
    /// The prefix is accepted, but some continuation is not.
    CurrentlySatisfied,
    /// The prefix is rejected, but some continuation is accepted.
    CurrentlyViolated,
}

impl Verdict {
    /// The verdict of a DFA state from its acceptance and its sink class: `accepting_sink` means
    /// no rejecting state is reachable, `rejecting_region` means no accepting state is.
    pub fn of_state(accepting: bool, accepting_sink: bool, rejecting_region: bool) -> Verdict {
        if accepting_sink {
            Verdict::PermanentlySatisfied
        } else if rejecting_region {
            Verdict::PermanentlyViolated
        } else if accepting {
            Verdict::CurrentlySatisfied
        } else {
            Verdict::CurrentlyViolated
        }
    }

    /// True for the two permanent verdicts, which no continuation can change.
    pub fn is_permanent(self) -> bool {
        matches!(
            self,
            Verdict::PermanentlySatisfied | Verdict::PermanentlyViolated
        )
    }

    /// True when the prefix read so far is accepted.
    pub fn is_satisfied(self) -> bool {
        matches!(
            self,
            Verdict::PermanentlySatisfied | Verdict::CurrentlySatisfied
        )
    }

    /// The verdict in words, as printed: `permanently satisfied`, `currently violated`, ….
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::PermanentlySatisfied => "permanently satisfied",
            Verdict::PermanentlyViolated => "permanently violated",
            Verdict::CurrentlySatisfied => "currently satisfied",
            Verdict::CurrentlyViolated => "currently violated",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sink_classes_take_precedence_over_acceptance() {
        // An accepting sink is accepting by definition, a rejecting region rejecting; the pair
        // (accepting, class) therefore decides the verdict as the RV-LTL table says.
        assert_eq!(
            Verdict::of_state(true, true, false),
            Verdict::PermanentlySatisfied
        );
        assert_eq!(
            Verdict::of_state(false, false, true),
            Verdict::PermanentlyViolated
        );
        assert_eq!(
            Verdict::of_state(true, false, false),
            Verdict::CurrentlySatisfied
        );
        assert_eq!(
            Verdict::of_state(false, false, false),
            Verdict::CurrentlyViolated
        );
    }

    #[test]
    fn permanence_and_satisfaction_are_independent_bits() {
        let all = [
            Verdict::PermanentlySatisfied,
            Verdict::PermanentlyViolated,
            Verdict::CurrentlySatisfied,
            Verdict::CurrentlyViolated,
        ];
        let bits: Vec<(bool, bool)> = all
            .iter()
            .map(|v| (v.is_permanent(), v.is_satisfied()))
            .collect();
        assert_eq!(
            bits,
            vec![(true, true), (true, false), (false, true), (false, false)]
        );
    }
}
