//! Bolts from spec documents: each named formula translated to a minimal DFA over the
//! document's one alphabet ([`Spec::alphabet`]: every declared fluent, in the configured
//! variable order), with the formula's reward.
//!
//! Translating over the full list (rather than each formula's own fluents) puts every DFA on
//! one alphabet, so they all read the same letters; the bolt's tables only range over the
//! fluents a DFA's diagram tests, so the wider alphabet costs nothing per step. Cost: one
//! translation per formula (see [`crate::translate`] for its limits).

use std::sync::Arc;

use super::{Bolt, BoltConfig, BoltError, Rule};
use crate::spec::Spec;
use crate::translate::{TranslateConfig, Translator};

/// The rules of a spec document, one per named formula, in document order.
///
/// ```
/// use bolt::bolt::rules_from_spec;
/// use bolt::spec::Spec;
/// use bolt::translate::TranslateConfig;
/// let spec = Spec::parse("fluent a, b;\nformula ab reward 5: F (a & F b);", &[]).unwrap();
/// let rules = rules_from_spec(&spec, &TranslateConfig::default()).unwrap();
/// assert_eq!((rules[0].name.as_str(), rules[0].reward), ("ab", 5.0));
/// assert_eq!(rules[0].dfa.num_states(), 3);
/// ```
pub fn rules_from_spec(spec: &Spec, config: &TranslateConfig) -> Result<Vec<Rule>, BoltError> {
    let alphabet = Arc::new(
        spec.alphabet(&config.order)
            .map_err(|e| BoltError::Spec(e.to_string()))?,
    );
    let translator = Translator::new(config.clone()).alphabet(alphabet);
    spec.formulas
        .iter()
        .map(|f| {
            let dfa = translator
                .translate(&spec.arena, f.formula)
                .map(|t| t.dfa)
                .map_err(|e| BoltError::Spec(format!("formula `{}`: {e}", f.name)))?;
            Ok(Rule {
                name: f.name.clone(),
                dfa,
                reward: f.reward,
            })
        })
        .collect()
}

impl Bolt {
    /// A bolt of every named formula of `spec` over an environment sensing `fluents`.
    pub fn from_spec(
        spec: &Spec,
        translate: &TranslateConfig,
        config: BoltConfig,
        fluents: &[String],
    ) -> Result<Bolt, BoltError> {
        Bolt::new(rules_from_spec(spec, translate)?, config, fluents)
    }
}
