//! A DFA compiled for stepping: its shared decision diagram in a compact stepping layout, the
//! verdict class of every state, and optionally a dense table.
//!
//! A [`Dfa`]'s transition function is one shared multi-terminal decision diagram (inner nodes
//! test a fluent, leaves are target states). A [`CompiledDfa`] copies that diagram into a node
//! array laid out for stepping (`next[value of the tested fluent]`, the same references: a node
//! index, or a leaf flag and a state id), so stepping walks one root-to-leaf path: at most one
//! test per fluent of the support, no BDD operation, no allocation, and a cost that does not
//! depend on the number of states. No guard is built: compiling costs one pass over the nodes
//! and, for the verdict classes, two backward passes over the diagram.
//!
//! When the support of the DFA (the fluents its diagram tests) is small, stepping can also use
//! a dense table indexed by the state and the support bits of the letter: branch-free, which
//! beats the diagram on random letters. [`CompileConfig`] bounds the support size and the table
//! size (and the diagram size). The table is filled by walking the diagram once per entry.
//!
//! Invariants: every root and every child is either a node index or a leaf (`LEAF` bit set, the
//! low bits a state id); the variables strictly increase along every path, so a walk takes at most
//! `support().len()` tests. The compiled step agrees with [`Dfa::step`] on every letter.

use std::sync::Arc;

use crate::alphabet::{Alphabet, FluentId};
use crate::automaton::{Dfa, StateId};

use super::Verdict;

/// The bit that marks a diagram reference as a leaf; the remaining bits are a state id.
const LEAF: u32 = 1 << 31;

/// Verdicts by the 2-bit code packed into table entries.
const VERDICTS: [Verdict; 4] = [
    Verdict::PermanentlySatisfied,
    Verdict::PermanentlyViolated,
    Verdict::CurrentlySatisfied,
    Verdict::CurrentlyViolated,
];

/// The low bits of a table entry: the target state.
const TARGET_MASK: u32 = (1 << 30) - 1;

fn verdict_code(v: Verdict) -> u32 {
    VERDICTS.iter().position(|&w| w == v).unwrap_or(0) as u32
}

/// Limits and choices for [`CompiledDfa::new`].
///
/// ```
/// use bolt::monitor::CompileConfig;
/// let config = CompileConfig::default().table_max_fluents(0); // never build a table
/// assert_eq!(config.max_nodes_limit(), 1 << 24);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompileConfig {
    table_max_fluents: u32,
    table_max_entries: usize,
    max_nodes: usize,
}

impl Default for CompileConfig {
    /// Tables for a support of at most 12 fluents and 2^18 entries (1 MiB), at most 2^24
    /// diagram nodes.
    fn default() -> Self {
        CompileConfig {
            table_max_fluents: 12,
            table_max_entries: 1 << 18,
            max_nodes: 1 << 24,
        }
    }
}

impl CompileConfig {
    /// Build a dense table only when the DFA's support has at most `n` fluents (0: never).
    pub fn table_max_fluents(mut self, n: u32) -> Self {
        self.table_max_fluents = n.min(24);
        self
    }

    /// Build a dense table only when it has at most `n` entries (states × 2^support; at most
    /// 2^24).
    pub fn table_max_entries(mut self, n: usize) -> Self {
        self.table_max_entries = n.min(1 << 24);
        self
    }

    /// Fail with [`CompileError::TooLarge`] when the decision diagram has more than `n` nodes.
    pub fn max_nodes(mut self, n: usize) -> Self {
        self.max_nodes = n;
        self
    }

    /// The largest support that gets a dense table (0: none).
    pub fn table_fluent_limit(&self) -> u32 {
        self.table_max_fluents
    }

    /// The node limit in force.
    pub fn max_nodes_limit(&self) -> usize {
        self.max_nodes
    }
}

/// Why a DFA could not be compiled.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum CompileError {
    /// The decision diagram has more nodes than [`CompileConfig::max_nodes`] allows.
    #[error("the decision diagram has {nodes} nodes, more than the limit {limit}")]
    TooLarge {
        /// The diagram's nodes.
        nodes: usize,
        /// The limit.
        limit: usize,
    },
    /// A compiled DFA indexes states with 31 bits.
    #[error("{0} states is more than a compiled DFA can index")]
    TooManyStates(usize),
}

/// One test of the decision diagram: `next[value of fluent var]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Node {
    var: u32,
    next: [u32; 2],
}

/// Dense successor table: `entries[state << bits | index]`, where bit `j` of `index` is the
/// value of fluent `vars[j]`. An entry packs the target state (low 30 bits; a table has at most
/// 2^24 entries, hence fewer states) and the target's verdict code (top 2 bits, [`VERDICTS`]), so
/// a monitor step needs no second lookup.
#[derive(Clone, Debug)]
struct Table {
    vars: Vec<u32>,
    bits: u32,
    entries: Vec<u32>,
}

/// A DFA compiled for fast stepping; see the module documentation.
///
/// ```
/// use std::sync::Arc;
/// use bolt::alphabet::Alphabet;
/// use bolt::automaton::{Dfa, StateId};
/// use bolt::monitor::{CompileConfig, CompiledDfa, Verdict};
/// // "some a has been read"
/// let ab = Arc::new(Alphabet::new(["a", "b"]).unwrap());
/// let a = ab.literal(ab.fluent("a").unwrap(), true);
/// let mut b = Dfa::builder(ab.clone(), 2, StateId(0));
/// b.add_edge(StateId(0), a.not(), StateId(0));
/// b.add_edge(StateId(0), a, StateId(1));
/// b.add_edge(StateId(1), ab.tt(), StateId(1));
/// b.set_accepting(StateId(1), true);
/// let dfa = b.build().unwrap();
/// let c = CompiledDfa::new(&dfa, &CompileConfig::default()).unwrap();
/// assert_eq!(c.step(StateId(0), &[true, false]), StateId(1));
/// assert_eq!(c.verdict_of(StateId(0)), Verdict::CurrentlyViolated);
/// assert_eq!(c.verdict_of(StateId(1)), Verdict::PermanentlySatisfied);
/// ```
#[derive(Clone, Debug)]
pub struct CompiledDfa {
    alphabet: Arc<Alphabet>,
    nodes: Vec<Node>,
    roots: Vec<u32>,
    table: Option<Table>,
    class: Vec<Verdict>,
    initial: StateId,
    support: Vec<FluentId>,
    state_names: Option<Vec<String>>,
}

impl CompiledDfa {
    /// Compile `dfa`: its diagram in the stepping layout, the verdict class of every state, and
    /// a dense table when the config allows one. Cost: O(nodes + states), plus the table's
    /// entries times the support size.
    pub fn new(dfa: &Dfa, config: &CompileConfig) -> Result<CompiledDfa, CompileError> {
        let n = dfa.num_states();
        if n >= LEAF as usize {
            return Err(CompileError::TooManyStates(n));
        }
        let b = dfa.backing();
        if b.diagram.len() > config.max_nodes {
            return Err(CompileError::TooLarge {
                nodes: b.diagram.len(),
                limit: config.max_nodes,
            });
        }
        // The diagram's references are node indices or flagged state ids, as here.
        let nodes: Vec<Node> = b
            .diagram
            .nodes()
            .iter()
            .map(|node| Node {
                var: u32::from(node.var),
                next: [node.lo.to_bits(), node.hi.to_bits()],
            })
            .collect();
        let roots = b.roots.iter().map(|r| r.to_bits()).collect();

        let mut used = vec![false; dfa.alphabet().len()];
        for node in &nodes {
            used[node.var as usize] = true;
        }
        let support: Vec<FluentId> = used
            .iter()
            .enumerate()
            .filter(|&(_, &u)| u)
            .map(|(i, _)| FluentId(i as u16))
            .collect();

        let decided = dfa.decided_verdicts();
        let class = dfa
            .states()
            .map(|s| {
                let d = decided[s.index()];
                Verdict::of_state(dfa.is_accepting(s), d == Some(true), d == Some(false))
            })
            .collect();

        let state_names = dfa.state_name(dfa.initial()).map(|_| {
            dfa.states()
                .map(|s| {
                    dfa.state_name(s)
                        .map_or_else(|| format!("q{}", s.0), str::to_owned)
                })
                .collect()
        });

        let mut compiled = CompiledDfa {
            alphabet: dfa.alphabet().clone(),
            nodes,
            roots,
            table: None,
            class,
            initial: dfa.initial(),
            support,
            state_names,
        };
        compiled.table = compiled.build_table(config);
        Ok(compiled)
    }

    fn build_table(&self, config: &CompileConfig) -> Option<Table> {
        let bits = self.support.len() as u32;
        if config.table_max_fluents == 0 || bits > config.table_max_fluents {
            return None;
        }
        let entries_needed = self.roots.len().checked_mul(1usize << bits)?;
        if entries_needed > config.table_max_entries {
            return None;
        }
        let vars: Vec<u32> = self.support.iter().map(|f| f.0 as u32).collect();
        let mut position = vec![0u32; self.alphabet.len()];
        for (j, &v) in vars.iter().enumerate() {
            position[v as usize] = j as u32;
        }
        let mut entries = Vec::with_capacity(entries_needed);
        for &root in &self.roots {
            for index in 0..1u32 << bits {
                let mut r = root;
                while r & LEAF == 0 {
                    let node = &self.nodes[r as usize];
                    r = node.next[(index >> position[node.var as usize] & 1) as usize];
                }
                let target = r & !LEAF;
                entries.push(target | verdict_code(self.class[target as usize]) << 30);
            }
        }
        Some(Table {
            vars,
            bits,
            entries,
        })
    }

    /// The successor of `s` on `letter` (one bool per fluent in alphabet order; missing fluents
    /// are false, extra values are ignored). Uses the table when there is one, else walks the
    /// diagram: O(support) at most, no allocation. Panics if `s` is not a state of this DFA.
    #[inline]
    pub fn step(&self, s: StateId, letter: &[bool]) -> StateId {
        self.step_with_verdict(s, letter).0
    }

    /// The successor of `s` on `letter` and its verdict, as [`Self::step`] and
    /// [`Self::verdict_of`] together (one table lookup gives both).
    #[inline]
    pub fn step_with_verdict(&self, s: StateId, letter: &[bool]) -> (StateId, Verdict) {
        match &self.table {
            Some(t) => {
                let mut index = 0usize;
                for (j, &v) in t.vars.iter().enumerate() {
                    index |= (letter.get(v as usize).copied().unwrap_or(false) as usize) << j;
                }
                let entry = t.entries[(s.index() << t.bits) | index];
                (
                    StateId(entry & TARGET_MASK),
                    VERDICTS[(entry >> 30) as usize],
                )
            }
            None => {
                let t = self.step_diagram(s, letter);
                (t, self.class[t.index()])
            }
        }
    }

    /// When stepping uses a dense table, the fluents whose values make up a table index (bit
    /// `j` is the value of fluent `j` of this list, which is the support); `None` without one.
    /// A caller stepping many states on one letter computes the index once and steps each
    /// state with [`Self::step_table`].
    pub fn table_fluents(&self) -> Option<&[FluentId]> {
        self.table.as_ref().map(|_| self.support.as_slice())
    }

    /// The successor of `s` and its verdict for a table index (see [`Self::table_fluents`]):
    /// one lookup. Panics when there is no table or the index is out of range.
    #[inline]
    pub fn step_table(&self, s: StateId, index: usize) -> (StateId, Verdict) {
        let t = self
            .table
            .as_ref()
            .expect("step_table needs a compiled table (see table_fluents)");
        assert!(index >> t.bits == 0, "table index out of range");
        let entry = t.entries[(s.index() << t.bits) | index];
        (
            StateId(entry & TARGET_MASK),
            VERDICTS[(entry >> 30) as usize],
        )
    }

    /// The successor of `s` by walking the decision diagram, never the table.
    #[inline]
    pub fn step_diagram(&self, s: StateId, letter: &[bool]) -> StateId {
        let mut r = self.roots[s.index()];
        while r & LEAF == 0 {
            let node = &self.nodes[r as usize];
            r = node.next[letter.get(node.var as usize).copied().unwrap_or(false) as usize];
        }
        StateId(r & !LEAF)
    }

    /// The successor of `s`, and in `tested` (cleared first) the fluents the decision diagram
    /// tested on the way, with their values in `letter`: the fluents of the letter that decided
    /// the transition. Does not allocate once `tested` has room for `support().len()` entries.
    pub fn step_explained(
        &self,
        s: StateId,
        letter: &[bool],
        tested: &mut Vec<(FluentId, bool)>,
    ) -> StateId {
        tested.clear();
        let mut r = self.roots[s.index()];
        while r & LEAF == 0 {
            let node = &self.nodes[r as usize];
            let value = letter.get(node.var as usize).copied().unwrap_or(false);
            tested.push((FluentId(node.var as u16), value));
            r = node.next[value as usize];
        }
        StateId(r & !LEAF)
    }

    /// Of the fluents `tested` on the way from `s` on `letter` (as [`Self::step_explained`]
    /// returns them), those whose value alone decides the transition: flipping it sends the
    /// letter to another state. They are written to `out` (cleared first). `letter` is flipped
    /// in place and restored; fluents beyond its end are skipped. Cost O(tested × support), no
    /// allocation once `out` has room.
    pub fn decisive_fluents(
        &self,
        s: StateId,
        letter: &mut [bool],
        tested: &[(FluentId, bool)],
        out: &mut Vec<(FluentId, bool)>,
    ) {
        out.clear();
        let target = self.step_diagram(s, letter);
        for &(f, value) in tested {
            let Some(slot) = letter.get_mut(f.index()) else {
                continue;
            };
            *slot = !*slot;
            let flipped = self.step_diagram(s, letter);
            letter[f.index()] = value;
            if flipped != target {
                out.push((f, value));
            }
        }
    }

    /// The verdict of a prefix that leads to `s`.
    #[inline]
    pub fn verdict_of(&self, s: StateId) -> Verdict {
        self.class[s.index()]
    }

    /// True when `s` goes to itself on every letter, so a monitor need not step it any more.
    #[inline]
    pub fn is_sink(&self, s: StateId) -> bool {
        self.roots[s.index()] == LEAF | s.0
    }

    /// The initial state (the state of the empty prefix).
    pub fn initial(&self) -> StateId {
        self.initial
    }

    /// Number of states.
    pub fn num_states(&self) -> usize {
        self.roots.len()
    }

    /// Number of inner decision-diagram nodes over all states (shared nodes counted once).
    pub fn num_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// True when stepping uses a dense table.
    pub fn has_table(&self) -> bool {
        self.table.is_some()
    }

    /// The fluents the DFA's transitions depend on, in alphabet order.
    pub fn support(&self) -> &[FluentId] {
        &self.support
    }

    /// The alphabet.
    pub fn alphabet(&self) -> &Arc<Alphabet> {
        &self.alphabet
    }

    /// The name of a state: the DFA's own name when it had names, else `None`.
    pub fn state_name(&self, s: StateId) -> Option<&str> {
        self.state_names
            .as_ref()
            .and_then(|n| n.get(s.index()))
            .map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ab(names: &[&str]) -> Arc<Alphabet> {
        Arc::new(Alphabet::new(names).unwrap())
    }

    #[test]
    fn three_way_split_tests_each_fluent_once() {
        // q0 --a--> q1, --!a&b--> q2, --!a&!b--> q0: the diagram tests a, then b only when a
        // is false, so it has exactly two inner nodes.
        let ab = ab(&["a", "b"]);
        let a = ab.literal(FluentId(0), true);
        let b = ab.literal(FluentId(1), true);
        let mut d = Dfa::builder(ab.clone(), 3, StateId(0));
        d.add_edge(StateId(0), a.clone(), StateId(1));
        d.add_edge(StateId(0), a.not().and(&b), StateId(2));
        d.add_edge(StateId(0), a.not().and(&b.not()), StateId(0));
        for s in [1, 2] {
            d.add_edge(StateId(s), ab.tt(), StateId(s));
        }
        let d = d.build().unwrap();
        let c = CompiledDfa::new(&d, &CompileConfig::default().table_max_fluents(0)).unwrap();
        assert_eq!(c.num_nodes(), 2);
        assert!(!c.has_table());
        assert_eq!(c.table_fluents(), None);
        let mut tested = Vec::new();
        assert_eq!(
            c.step_explained(StateId(0), &[true, true], &mut tested),
            StateId(1)
        );
        assert_eq!(tested, vec![(FluentId(0), true)]);
        assert_eq!(
            c.step_explained(StateId(0), &[false, true], &mut tested),
            StateId(2)
        );
        assert_eq!(tested, vec![(FluentId(0), false), (FluentId(1), true)]);
        assert_eq!(
            c.step_explained(StateId(1), &[false, true], &mut tested),
            StateId(1)
        );
        assert!(tested.is_empty());
        // With a table, an index built from the table's fluents steps like the letter.
        let t = CompiledDfa::new(&d, &CompileConfig::default()).unwrap();
        let fluents = t.table_fluents().unwrap().to_vec();
        for bits in 0..4usize {
            let letter = [bits & 1 == 1, bits & 2 == 2];
            let index = fluents
                .iter()
                .enumerate()
                .map(|(j, f)| usize::from(letter[f.index()]) << j)
                .sum();
            for s in d.states() {
                assert_eq!(t.step_table(s, index), t.step_with_verdict(s, &letter));
                assert_eq!(t.step_table(s, index).0, d.step(s, &letter));
            }
        }
    }

    #[test]
    fn decisive_fluents_are_those_whose_flip_changes_the_target() {
        // q0 --a&b--> q1, else q0. On a=1,b=1 flipping either leaves a&b: both decide. On
        // a=0,b=1 the diagram tests only a, and flipping it makes a&b true: a decides. On
        // a=0,b=0 flipping a alone still misses a&b: no single fluent decides.
        let ab = ab(&["a", "b"]);
        let g = ab
            .literal(FluentId(0), true)
            .and(&ab.literal(FluentId(1), true));
        let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
        d.add_edge(StateId(0), g.clone(), StateId(1));
        d.add_edge(StateId(0), g.not(), StateId(0));
        d.add_edge(StateId(1), ab.tt(), StateId(1));
        let c = CompiledDfa::new(&d.build().unwrap(), &CompileConfig::default()).unwrap();
        let (mut tested, mut out) = (Vec::new(), Vec::new());
        let cases = [
            ([true, true], vec![(FluentId(0), true), (FluentId(1), true)]),
            ([false, true], vec![(FluentId(0), false)]),
            ([false, false], vec![]),
        ];
        for (mut letter, want) in cases {
            let before = letter;
            c.step_explained(StateId(0), &letter, &mut tested);
            c.decisive_fluents(StateId(0), &mut letter, &tested, &mut out);
            assert_eq!(out, want, "letter {before:?}");
            assert_eq!(letter, before, "the letter is restored");
        }
    }

    #[test]
    fn node_limit_is_a_typed_error() {
        let ab = ab(&["a"]);
        let a = ab.literal(FluentId(0), true);
        let mut d = Dfa::builder(ab.clone(), 2, StateId(0));
        d.add_edge(StateId(0), a.clone(), StateId(1));
        d.add_edge(StateId(0), a.not(), StateId(0));
        d.add_edge(StateId(1), ab.tt(), StateId(1));
        let d = d.build().unwrap();
        let err = CompiledDfa::new(&d, &CompileConfig::default().max_nodes(0)).unwrap_err();
        assert_eq!(err, CompileError::TooLarge { nodes: 1, limit: 0 });
        assert!(CompiledDfa::new(&d, &CompileConfig::default().max_nodes(1)).is_ok());
    }
}
