//! Translation of formulas into minimal DFAs with BDD-labelled transitions.
//!
//! Two strategies that must agree (the tests compare them):
//! - [`Strategy::Direct`]: progression of the whole formula, symbolic over all letters at once
//!   (see `direct/`);
//! - [`Strategy::Compositional`]: the Boolean structure above the temporal operators is split,
//!   each temporal part is translated directly and minimized, and the parts are combined by
//!   products, smallest first, stopping early when a conjunction becomes empty.
//!
//! [`Translator`] is the one entry point ([`translate`] its short form with the defaults). Every
//! result is minimized with [`crate::minimize`] and numbered breadth-first from the
//! initial state, so two runs give identical automata. Potentially exponential steps have a limit
//! in [`TranslateConfig`] and fail with a typed error instead of exhausting memory: the state
//! limit, and the memory budget ([`crate::budget`]) that the node table, the states, the
//! diagram and the products' tables are checked against when they grow.

mod compositional;
mod direct;
mod order;

use std::sync::Arc;

use crate::alphabet::{Alphabet, AlphabetError};
use crate::automaton::Dfa;
use crate::budget::{MemoryBudget, OutOfMemory};
use crate::minimize::{self, Algorithm};
use crate::semantics::EmptyTrace;
use crate::syntax::{Arena, Formula};

pub use order::VariableOrder;

/// How to build the DFA.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Strategy {
    /// Progression of the whole formula.
    Direct,
    /// Split the Boolean structure, translate parts, combine by products (the default: it is
    /// faster on every conjunctive family and within a few milliseconds of direct on the
    /// others; see docs/translation.md).
    #[default]
    Compositional,
}

impl std::str::FromStr for Strategy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "direct" => Ok(Strategy::Direct),
            "compositional" => Ok(Strategy::Compositional),
            o => Err(format!(
                "unknown strategy `{o}` (expected direct or compositional)"
            )),
        }
    }
}

/// Options of a translation.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TranslateConfig {
    /// Which strategy.
    pub strategy: Strategy,
    /// How the empty trace is decided.
    pub empty_trace: EmptyTrace,
    /// Which minimization algorithm.
    pub minimization: Algorithm,
    /// Order of the fluents' BDD variables (when the alphabet is made from the formula).
    pub order: VariableOrder,
    /// Stop with [`TranslateError::TooManyStates`] past this many states (before minimization).
    pub max_states: usize,
    /// Stop with [`TranslateError::OutOfMemory`] rather than let the construction's tables
    /// (node table, states, diagram, product pair tables) pass this many bytes.
    #[serde(default)]
    pub max_memory: MemoryBudget,
}

impl Default for TranslateConfig {
    fn default() -> Self {
        TranslateConfig {
            strategy: Strategy::default(),
            empty_trace: EmptyTrace::default(),
            minimization: Algorithm::default(),
            order: VariableOrder::default(),
            max_states: 4_000_000,
            max_memory: MemoryBudget::default(),
        }
    }
}

impl TranslateConfig {
    /// The defaults: compositional, empty trace excluded, auto minimization, fluents in order
    /// of appearance, 4·10^6 states, half the machine's memory.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set the strategy.
    pub fn strategy(mut self, strategy: Strategy) -> Self {
        self.strategy = strategy;
        self
    }

    /// Set how the empty trace is decided.
    pub fn empty_trace(mut self, mode: EmptyTrace) -> Self {
        self.empty_trace = mode;
        self
    }

    /// Set the minimization algorithm.
    pub fn minimization(mut self, algorithm: Algorithm) -> Self {
        self.minimization = algorithm;
        self
    }

    /// Set the order of the fluents' BDD variables.
    pub fn order(mut self, order: VariableOrder) -> Self {
        self.order = order;
        self
    }

    /// Set the state limit.
    pub fn max_states(mut self, limit: usize) -> Self {
        self.max_states = limit;
        self
    }

    /// Set the memory budget.
    pub fn max_memory(mut self, budget: MemoryBudget) -> Self {
        self.max_memory = budget;
        self
    }
}

/// Why a translation failed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TranslateError {
    /// The formula mentions a fluent the alphabet does not have.
    #[error("fluent `{0}` is not in the alphabet")]
    UnknownFluent(String),
    /// A past operator contains a future operator, which the translator does not support.
    #[error("a past operator (Y, WY, S, O, H) contains a future operator; this is not supported")]
    FutureUnderPast,
    /// The DFA grew past the state limit.
    #[error("more than {0} states: raise --max-states or simplify the formula")]
    TooManyStates(usize),
    /// The construction's tables would pass the memory budget.
    #[error(transparent)]
    OutOfMemory(#[from] OutOfMemory),
    /// Progression needed more BDD nodes than its node table can hold.
    #[error("progression needs more than {0} BDD nodes: simplify the formula or split it")]
    OutOfNodes(usize),
    /// A product of the compositional strategy failed.
    #[error(transparent)]
    Product(#[from] crate::product::ProductError),
    /// The alphabet could not be built.
    #[error(transparent)]
    Alphabet(#[from] AlphabetError),
}

/// The translator: a [`TranslateConfig`] and the choices that are not plain data (the alphabet
/// to translate over, whether to minimize), applied to formulas by [`Translator::translate`].
///
/// Without [`Translator::alphabet`], each formula is translated over the fluents it mentions,
/// ordered by [`TranslateConfig::order`]; with it, over the given alphabet (which may have more
/// fluents than the formula mentions, for example every fluent of a spec document). Without
/// [`Translator::minimize`]`(false)`, the result is minimal, by [`TranslateConfig::minimization`].
///
/// ```
/// use std::sync::Arc;
/// use bolt::{alphabet::Alphabet, syntax::Arena};
/// use bolt::translate::{Strategy, TranslateConfig, Translator};
/// let mut arena = Arena::new();
/// let p = arena.atom_formula("p");
/// let f = arena.eventually(p);
/// let ab = Arc::new(Alphabet::new(["p", "q"]).unwrap());
/// let translator = Translator::new(TranslateConfig::new().strategy(Strategy::Direct)).alphabet(ab);
/// let translation = translator.translate(&arena, f).unwrap();
/// assert_eq!(translation.dfa.num_states(), 2);
/// assert_eq!(translation.dfa.alphabet().len(), 2);
/// assert!(translation.stats.raw_states >= 2);
/// ```
///
/// A translator keeps the direct engine's BDD workspace between translations (while its node
/// table is the small one it starts with), so that translating many formulas with one
/// translator does not pay for a new BDD manager and its threads each time (about 0.15 ms,
/// most of a small formula's translation). Its clones share the kept workspace; translations
/// running at the same time from clones each get one. Results do not depend on what was
/// translated before.
#[derive(Clone)]
pub struct Translator {
    config: TranslateConfig,
    alphabet: Option<Arc<Alphabet>>,
    minimize: bool,
    kept: Arc<std::sync::Mutex<Option<direct::Workspace>>>,
}

impl std::fmt::Debug for Translator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Translator")
            .field("config", &self.config)
            .field("alphabet", &self.alphabet)
            .field("minimize", &self.minimize)
            .finish_non_exhaustive()
    }
}

/// What [`Translator::translate`] returns: the DFA and what its construction cost.
#[derive(Clone, Debug)]
pub struct Translation {
    /// The DFA (minimal and numbered breadth-first unless [`Translator::minimize`] is off).
    pub dfa: Dfa,
    /// What the construction cost.
    pub stats: TranslateStats,
}

impl Default for Translator {
    /// [`Translator::new`] with the default [`TranslateConfig`].
    fn default() -> Self {
        Translator::new(TranslateConfig::default())
    }
}

impl Translator {
    /// A translator with these options, over each formula's own fluents, minimizing.
    pub fn new(config: TranslateConfig) -> Self {
        Translator {
            config,
            alphabet: None,
            minimize: true,
            kept: Arc::default(),
        }
    }

    /// A translator with other options, over each formula's own fluents, minimizing, that
    /// shares this one's kept workspace.
    ///
    /// ```
    /// use bolt::syntax::Arena;
    /// use bolt::semantics::EmptyTrace;
    /// use bolt::translate::{TranslateConfig, Translator};
    /// let mut arena = Arena::new();
    /// let p = arena.atom_formula("p");
    /// let f = arena.always(p);
    /// let base = Translator::default();
    /// let weak = base.with_config(TranslateConfig::new().empty_trace(EmptyTrace::Include));
    /// let empty: &[Vec<bool>] = &[];
    /// assert!(weak.translate(&arena, f).unwrap().dfa.accepts(empty));
    /// assert!(!base.translate(&arena, f).unwrap().dfa.accepts(empty));
    /// ```
    pub fn with_config(&self, config: TranslateConfig) -> Translator {
        Translator {
            config,
            alphabet: None,
            minimize: true,
            kept: self.kept.clone(),
        }
    }

    /// Translate over `alphabet` instead of the fluents each formula mentions.
    pub fn alphabet(mut self, alphabet: Arc<Alphabet>) -> Self {
        self.alphabet = Some(alphabet);
        self
    }

    /// Minimize the result (the default), or keep the construction's automaton as built, for
    /// tests and studies of the construction itself.
    pub fn minimize(mut self, yes: bool) -> Self {
        self.minimize = yes;
        self
    }

    /// The options.
    pub fn config(&self) -> &TranslateConfig {
        &self.config
    }

    /// Translate `f`, a formula of `arena`.
    ///
    /// # Errors
    /// A fluent outside the given alphabet, a past operator over a future one, or a limit of
    /// the [`TranslateConfig`] passed (see [`TranslateError`]).
    pub fn translate(&self, arena: &Arena, f: Formula) -> Result<Translation, TranslateError> {
        let config = &self.config;
        let alphabet = match &self.alphabet {
            Some(alphabet) => alphabet.clone(),
            None => Arc::new(Alphabet::new(config.order.arrange(arena, f)?)?),
        };
        let start = std::time::Instant::now();
        let mut ws = self.workspace(&alphabet);
        let (raw, construction) = match config.strategy {
            Strategy::Direct => {
                let at_last = arena.is_pure_past(f);
                direct::translate_direct(
                    &mut ws,
                    &mut arena.clone(),
                    f,
                    &alphabet,
                    config,
                    at_last,
                )?
            }
            Strategy::Compositional => {
                compositional::translate_compositional(&mut ws, arena, f, &alphabet, config)?
            }
        };
        self.keep(ws);
        let construct_seconds = start.elapsed().as_secs_f64();
        let start = std::time::Instant::now();
        let raw_states = raw.num_states();
        let dfa = if construction.minimal || !self.minimize {
            raw.into_dfa(&alphabet)
        } else {
            minimize::minimize_shared(raw, config.minimization).into_dfa(&alphabet)
        };
        debug_assert_eq!(dfa.validate(), Ok(()));
        let stats = TranslateStats {
            raw_states,
            peak_bdd_nodes: construction.peak_bdd_nodes,
            obligations: construction.obligations,
            construct_seconds,
            minimize_seconds: start.elapsed().as_secs_f64(),
        };
        Ok(Translation { dfa, stats })
    }
}

impl Translator {
    /// The kept workspace made ready for a translation over `alphabet`, or a new one when
    /// none is kept, it is in use, or it cannot be reused.
    fn workspace(&self, alphabet: &Alphabet) -> direct::Workspace {
        let budget = self.config.max_memory;
        let kept = self.kept.try_lock().ok().and_then(|mut kept| kept.take());
        kept.and_then(|mut ws| ws.reuse(alphabet, budget).then_some(ws))
            .unwrap_or_else(|| direct::Workspace::new(alphabet, budget))
    }

    /// Keep `ws` for the next translation unless its node table grew (a failed translation's
    /// is dropped instead, by `?`).
    fn keep(&self, ws: direct::Workspace) {
        if !ws.worth_keeping() {
            return;
        }
        if let Ok(mut kept) = self.kept.try_lock() {
            *kept = Some(ws);
        }
    }
}

/// The minimal DFA of `f` over the fluents it mentions: exactly
/// `Translator::new(config.clone()).translate(arena, f)` with the stats dropped, the short form
/// for the common case (see [`Translator`] for a given alphabet, the stats, or no minimization).
///
/// ```
/// use bolt::syntax::Arena;
/// use bolt::translate::{translate, TranslateConfig};
/// let mut arena = Arena::new();
/// let (a, b) = (arena.atom_formula("a"), arena.atom_formula("b"));
/// let (fa, fb) = (arena.eventually(a), arena.eventually(b));
/// let f = arena.and2(fa, fb);
/// let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
/// assert_eq!(dfa.num_states(), 4); // seen neither, only a, only b, both
/// assert!(dfa.accepts(&[vec![true, false], vec![false, true]]));
/// ```
pub fn translate(
    arena: &Arena,
    f: Formula,
    config: &TranslateConfig,
) -> Result<Dfa, TranslateError> {
    Translator::new(config.clone())
        .translate(arena, f)
        .map(|t| t.dfa)
}

/// What a translation cost, for scaling studies.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct TranslateStats {
    /// States before minimization.
    pub raw_states: usize,
    /// BDD nodes that progression created (all of a run's transitions share them; for the
    /// compositional strategy, the largest part's count).
    pub peak_bdd_nodes: usize,
    /// Obligations (temporal subformulas tracked for the next position).
    pub obligations: usize,
    /// Wall time of the construction, seconds.
    pub construct_seconds: f64,
    /// Wall time of the final minimization, seconds: zero when the construction's result is
    /// minimal already, as the compositional strategy's usually is (it minimizes every part
    /// and product, counted in `construct_seconds`), or when minimization is off.
    pub minimize_seconds: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::Node;

    fn size(arena: &Arena, f: Formula, mode: EmptyTrace) -> usize {
        let config = TranslateConfig {
            empty_trace: mode,
            ..TranslateConfig::default()
        };
        let d = translate(arena, f, &config).unwrap();
        d.validate().unwrap();
        d.num_states()
    }

    #[test]
    fn small_known_sizes() {
        let mut ar = Arena::new();
        let p = ar.atom_formula("p");
        let q = ar.atom_formula("q");
        // X[!] X[!] p: initial, one letter read, two read, p seen (accepting sink), sink.
        let x1 = ar.next(p);
        let x2 = ar.next(x1);
        assert_eq!(size(&ar, x1, EmptyTrace::Exclude), 4);
        assert_eq!(size(&ar, x2, EmptyTrace::Exclude), 5);
        // G p: accepting while p, sink otherwise; the initial state rejects ε in exclude mode.
        let gp = ar.always(p);
        assert_eq!(size(&ar, gp, EmptyTrace::Exclude), 3);
        assert_eq!(size(&ar, gp, EmptyTrace::Include), 2);
        // p U q: waiting, accepted forever, sink.
        let u = ar.until(p, q);
        assert_eq!(size(&ar, u, EmptyTrace::Exclude), 3);
        // last: accepts exactly the words of length 1.
        let last = ar.intern(Node::Last);
        assert_eq!(size(&ar, last, EmptyTrace::Exclude), 3);
        // Y p (pure past): the last-but-one letter has p.
        let yp = ar.yesterday(p);
        assert_eq!(size(&ar, yp, EmptyTrace::Exclude), 4);
    }

    #[test]
    fn ldlf_star_with_test_terminates() {
        let mut ar = Arena::new();
        let p = ar.atom_formula("p");
        let tt = ar.tt();
        let test = ar.intern_regex(crate::syntax::RegexNode::Test(p));
        let star = ar.intern_regex(crate::syntax::RegexNode::Star(test));
        let f = ar.diamond(star, tt);
        // <(p?)*>tt is tt: accepts every non-empty word in exclude mode.
        assert_eq!(size(&ar, f, EmptyTrace::Exclude), 2);
    }
}
