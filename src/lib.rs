//! # bolt — symbolic automata for LTLf, LDLf and PLTLf, and restraining bolts
//!
//! bolt turns temporal formulas over finite traces into minimal DFAs whose transitions are
//! labelled by BDDs over the fluents, checks traces against them, and trains reinforcement
//! learning agents restrained by them ("Foundations for Restraining Bolts", ICAPS 2019).
//!
//! The layers, each a module that depends only on those before it:
//! [`syntax`] (formulas, parsing, printing) → [`spec`] (spec documents) → [`semantics`]
//! (the reference evaluator) → [`trace`] (trace files).

pub mod error;
pub mod semantics;
pub mod spec;
pub mod syntax;
pub mod trace;

pub use error::{Error, Result};
pub mod alphabet;
pub mod automaton;
pub mod monitor;
pub mod export;
pub mod product;
pub mod minimize;
pub mod translate;
pub mod env;
pub mod bolt;
pub mod agent;
pub mod scale;
