//! # bolt — symbolic automata for LTLf, LDLf and PLTLf, and restraining bolts
//!
//! bolt turns temporal formulas over finite traces into minimal complete DFAs whose transitions
//! are labelled by BDDs over the fluents, checks traces against them, and trains reinforcement
//! learning agents restrained by them ("Foundations for Restraining Bolts", ICAPS 2019).
//!
//! ## Tutorial: formula → DFA → check → train
//!
//! ```
//! use bolt::syntax::{parse_formula, Arena, Dialect};
//! use bolt::translate::{translate, TranslateConfig};
//! use bolt::monitor::{Monitor, MonitorConfig, Verdict};
//!
//! // 1. Parse (default dialect: X is weak next, X[!] strong next).
//! let mut arena = Arena::new();
//! let f = parse_formula(&mut arena, "G(request -> F grant)", Dialect::Default).unwrap();
//!
//! // 2. Translate to the minimal DFA (fluents in order of first appearance).
//! let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
//! assert_eq!(dfa.num_states(), 3);
//! let letter = |request, grant| vec![request, grant];
//! assert!(dfa.accepts(&[letter(true, false), letter(false, true)]));
//!
//! // 3. Monitor a trace step by step, with RV-LTL verdicts.
//! let mut monitor = Monitor::new([&dfa], &MonitorConfig::default()).unwrap();
//! monitor.step(&letter(true, false));
//! assert_eq!(monitor.verdicts()[0], Verdict::CurrentlyViolated);
//! monitor.step(&letter(false, true));
//! assert_eq!(monitor.verdicts()[0], Verdict::CurrentlySatisfied);
//! ```
//!
//! 4. Train: a [`bolt::Bolt`](crate::bolt::Bolt) built from a spec document pays rewards as its
//!    DFAs progress on what an [`env::Environment`] senses, and [`agent::train`] learns over
//!    (agent features, DFA states) — see `bolt train --help` and `examples/`.
//!
//! ## Layers
//! Each module depends only on those listed before it:
//! [`syntax`] (formulas, parsing, printing, NNF) → [`spec`] (spec documents) → [`semantics`]
//! (the reference evaluator) → [`trace`] (trace files) → [`alphabet`] (fluents and guards) →
//! [`automaton`] (the `Dfa` type) → [`minimize`], [`product`], [`translate`], [`export`] →
//! [`monitor`] → [`env`], [`bolt`], [`agent`] → [`scale`] (scaling studies), [`picture`]
//! (episodes as animated GIFs). [`plot`] (the bundled font, colours and legends of every
//! picture) and [`platform`] (the operating system's controls) depend on none of them.

pub mod agent;
pub mod alphabet;
pub mod automaton;
pub mod bolt;
pub mod budget;
pub mod env;
pub mod error;
pub mod export;
pub mod minimize;
pub mod monitor;
pub mod picture;
pub mod platform;
pub mod plot;
pub mod product;
pub mod scale;
pub mod semantics;
pub mod spec;
pub mod syntax;
pub mod trace;
pub mod translate;

pub use error::{Error, Result};
