//! Compositional translation: split the Boolean structure above the temporal operators,
//! translate each temporal part directly and minimize it, and combine the parts by products,
//! smallest first, minimizing after every product and stopping as soon as a conjunction is empty
//! (Lydia's and Spot's default approach).
//!
//! Empty-trace handling: every part is translated with the empty trace decided by the table
//! (`include`), because the value of a Boolean combination on ε is the same combination of the
//! parts' values; the required mode is imposed once at the end on a fresh initial state.
//!
//! Parts are read where the whole formula is read: at position 0 for a future formula, at the
//! last position when the whole formula is pure past (`F(last ∧ ·)` distributes over the Boolean
//! connectives on non-empty traces, and ε is fixed at the end).

use std::sync::Arc;

use super::direct::{Construction, translate_direct};
use super::{TranslateConfig, TranslateError};
use crate::alphabet::Alphabet;
use crate::automaton::{Dfa, StateId};
use crate::minimize::{minimize, minimize_shared};
use crate::product::{BoolOp, ProductConfig, intersect_all_with, product_with_config};
use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Formula, Node};

struct Parts<'a> {
    arena: &'a Arena,
    alphabet: &'a Arc<Alphabet>,
    config: TranslateConfig,
    products: ProductConfig,
    at_last: bool,
    construction: Construction,
}

impl Parts<'_> {
    fn reduce(&self, d: Dfa) -> Dfa {
        minimize(&d, self.config.minimization)
    }

    fn dfa(&mut self, f: Formula) -> Result<Dfa, TranslateError> {
        match self.arena.node(f).clone() {
            Node::And(cs) => {
                let parts = cs
                    .iter()
                    .map(|&c| self.dfa(c))
                    .collect::<Result<Vec<_>, _>>()?;
                let minimization = self.config.minimization;
                Ok(intersect_all_with(&parts, &self.products, |d| {
                    minimize(&d, minimization)
                })?)
            }
            Node::Or(cs) => {
                let mut parts = cs
                    .iter()
                    .map(|&c| self.dfa(c))
                    .collect::<Result<Vec<_>, _>>()?;
                // Smallest first: keep the two smallest at the end of the list.
                while parts.len() > 1 {
                    parts.sort_by_key(|d| std::cmp::Reverse(d.num_states()));
                    let (a, b) = (parts.pop(), parts.pop());
                    if let (Some(a), Some(b)) = (a, b) {
                        let p = product_with_config(&a, &b, BoolOp::Or, &self.products)?;
                        parts.push(self.reduce(p));
                    }
                }
                parts.pop().ok_or(TranslateError::Product(
                    crate::product::ProductError::NoOperands,
                ))
            }
            Node::Not(a) => Ok(self.dfa(a)?.complement()),
            Node::Implies(a, b) => self.binary(a, b, BoolOp::Implies),
            Node::Equiv(a, b) => self.binary(a, b, BoolOp::Equiv),
            Node::Xor(a, b) => self.binary(a, b, BoolOp::Xor),
            _ => {
                let leaf = TranslateConfig {
                    empty_trace: EmptyTrace::Include,
                    ..self.config.clone()
                };
                let (d, c) = translate_direct(self.arena, f, self.alphabet, &leaf, self.at_last)?;
                self.construction.peak_bdd_nodes =
                    self.construction.peak_bdd_nodes.max(c.peak_bdd_nodes);
                self.construction.obligations += c.obligations;
                Ok(minimize_shared(&d, self.config.minimization).to_dfa(self.alphabet))
            }
        }
    }

    fn binary(&mut self, a: Formula, b: Formula, op: BoolOp) -> Result<Dfa, TranslateError> {
        let (x, y) = (self.dfa(a)?, self.dfa(b)?);
        let p = product_with_config(&x, &y, op, &self.products)?;
        Ok(self.reduce(p))
    }
}

/// Make the initial state decide ε as `accept`, without changing any other state's acceptance:
/// when they differ, a fresh copy of the initial state becomes the initial state.
fn with_empty_word(dfa: Dfa, accept: bool) -> Dfa {
    if dfa.is_accepting(dfa.initial()) == accept {
        return dfa;
    }
    let mut d = dfa;
    let edges = d.edges(d.initial()).to_vec();
    let fresh: StateId = d.add_state(accept);
    d.set_edges(fresh, edges);
    d.set_initial(fresh);
    d
}

pub(crate) fn translate_compositional(
    arena: &Arena,
    f: Formula,
    alphabet: &Arc<Alphabet>,
    config: &TranslateConfig,
) -> Result<(Dfa, Construction), TranslateError> {
    let at_last = arena.is_pure_past(f);
    let mut parts = Parts {
        arena,
        alphabet,
        config: config.clone(),
        products: ProductConfig::new().max_states(config.max_states),
        at_last,
        construction: Construction {
            peak_bdd_nodes: 0,
            obligations: 0,
        },
    };
    let combined = parts.dfa(f)?;
    let accept_empty = match config.empty_trace {
        EmptyTrace::Exclude => false,
        EmptyTrace::Include => !at_last && combined.is_accepting(combined.initial()),
    };
    Ok((with_empty_word(combined, accept_empty), parts.construction))
}
