//! Built-in rules: the "visit these fluents in order" DFA ([`sequence_dfa`]) and the bolts of
//! environments without a spec document ([`builtin_rules`]). Each is built directly with the
//! DFA builder, in time linear in its states.

use std::sync::Arc;

use super::Rule;
use crate::automaton::{Dfa, StateId};

/// A DFA for "`f_1`, then later `f_2`, …, then later `f_n`" over `alphabet`: state i waits
/// for fluent i, state n accepts forever. n + 1 states; fails when a name is not a fluent.
///
/// ```
/// use std::sync::Arc;
/// use bolt::{alphabet::Alphabet, bolt::sequence_dfa};
/// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
/// let d = sequence_dfa(&ab, &["a", "b"]).unwrap();
/// assert!(d.accepts(&[vec![true, false], vec![false, false], vec![false, true]]));
/// assert!(!d.accepts(&[vec![false, true], vec![true, false]]));
/// ```
pub fn sequence_dfa(alphabet: &Arc<crate::alphabet::Alphabet>, order: &[&str]) -> Option<Dfa> {
    let mut dfa = Dfa::builder(alphabet.clone(), order.len() + 1, StateId(0));
    for (i, name) in order.iter().enumerate() {
        let g = alphabet.literal(alphabet.fluent(name)?, true);
        dfa.add_edge(StateId(i as u32), g.not(), StateId(i as u32));
        dfa.add_edge(StateId(i as u32), g, StateId(i as u32 + 1));
    }
    let last = StateId(order.len() as u32);
    dfa.add_edge(last, alphabet.tt(), last);
    dfa.set_accepting(last, true);
    dfa.build().ok()
}

/// Built-in bolts for environments whose spec documents cannot be compiled yet: `rgb` is the
/// grid world's "visit red, then green, then blue", reward 1.
pub fn builtin_rules(name: &str) -> Option<Vec<Rule>> {
    match name {
        "rgb" => {
            let ab = Arc::new(crate::alphabet::Alphabet::new(crate::env::gridworld::COLOURS).ok()?);
            let dfa = sequence_dfa(&ab, &crate::env::gridworld::COLOURS)?;
            Some(vec![Rule {
                name: "rgb".into(),
                dfa,
                reward: 1.0,
            }])
        }
        _ => None,
    }
}
