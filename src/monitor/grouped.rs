//! How a [`Monitor`](super::Monitor) steps all its formulas at once: dense product tables for
//! groups of small DFAs, single compiled DFAs for the rest.
//!
//! Formulas are grouped greedily in their order: consecutive formulas join one group while the
//! union of their supports has at most [`GROUP_MAX_FLUENTS`] fluents (and at most the compile
//! config's table limit), their reachable product has at most [`GROUP_MAX_STATES`] states, and
//! its table (reachable product states × 2^support entries) stays within the configured entry
//! budget. A group of two or more becomes a [`Dense`] unit: one lookup steps every member, and the
//! product state decodes to the members' states and verdicts through precomputed rows. A group of
//! one stays a single [`CompiledDfa`] (its own table or decision diagram).
//!
//! Per step the letter is first packed into 64-bit words (8 bools per multiply); a dense unit
//! then gathers its table index with one shift-and-mask per run of alphabet-consecutive fluents,
//! with no per-fluent branch. A unit whose state loops on every letter (every member in a sink
//! state) is skipped: its states and verdicts can no longer change.
//!
//! Invariants: a dense unit's `current` product state always decodes to the monitor's `states`
//! and `verdicts` of its members (they are written back whenever it changes); a table entry's
//! low 15 bits are the target product state, its top bit says that some member's verdict turns
//! permanent on that transition (so `permanent_at` needs looking at only then). Stepping
//! allocates nothing; building a group's table takes O(entries × members) compiled steps and is
//! repeated for each formula that tries to join it (so O(entries × members²) per group).

use rustc_hash::FxHashMap;

use crate::alphabet::FluentId;
use crate::automaton::StateId;

use super::{CompiledDfa, Verdict};

/// Most fluents one dense group may read (its table has 2^support columns).
pub const GROUP_MAX_FLUENTS: u32 = 12;

/// Most product states one dense group may have (they must fit the entry's 15 target bits).
pub const GROUP_MAX_STATES: usize = 4096;

/// The entry bit saying that some member's verdict becomes permanent on this transition.
const NEWLY_PERMANENT: u16 = 1 << 15;

/// A contiguous run of a dense unit's fluents inside one packed word: table index bits
/// `dest .. dest + width` are bits `shift .. shift + width` of `words[word]` (`mask` has the
/// low `width` bits set).
#[derive(Clone, Debug)]
struct Run {
    word: usize,
    shift: u32,
    mask: u64,
    dest: u32,
}

/// Several consecutive formulas stepped by one product table.
#[derive(Clone, Debug)]
struct Dense {
    /// Index of the first member formula; the members are `first .. first + members`.
    first: usize,
    members: usize,
    runs: Vec<Run>,
    bits: u32,
    /// `entries[p << bits | index]`: the target product state and the [`NEWLY_PERMANENT`] bit.
    entries: Vec<u16>,
    /// `states[p * members + j]`: the state of member `j` in product state `p`.
    states: Vec<StateId>,
    /// `verdicts[p * members + j]`: its verdict.
    verdicts: Vec<Verdict>,
    /// Product states in which every member is in a sink.
    sink: Vec<bool>,
    current: u16,
    settled: bool,
}

/// One independently stepped part of the monitor.
#[derive(Clone, Debug)]
enum Unit {
    Dense(Dense),
    /// A formula stepped by its own compiled DFA; `settled` once its state is a sink.
    Single {
        formula: usize,
        settled: bool,
    },
}

/// The stepping plan of a monitor: its units and the packed-letter buffer.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    units: Vec<Unit>,
    words: Vec<u64>,
    fluents: usize,
    packs: bool,
}

/// The limits of grouping.
pub(crate) struct Limits {
    pub max_fluents: u32,
    pub max_entries: usize,
}

impl Plan {
    /// Group `dfas` (all over one alphabet of `fluents` fluents) within `limits`; a zero entry
    /// budget or fluent limit leaves every formula single.
    pub(crate) fn new(dfas: &[CompiledDfa], fluents: usize, limits: &Limits) -> Plan {
        let max_fluents = limits.max_fluents.min(GROUP_MAX_FLUENTS) as usize;
        let mut units = Vec::new();
        let mut start = 0;
        while start < dfas.len() {
            let mut support: Vec<FluentId> = dfas[start].support().to_vec();
            let mut group: Option<Dense> = None;
            let mut end = start + 1;
            if support.len() <= max_fluents {
                while end < dfas.len() {
                    let mut joined = support.clone();
                    joined.extend_from_slice(dfas[end].support());
                    joined.sort_unstable();
                    joined.dedup();
                    if joined.len() > max_fluents {
                        break;
                    }
                    match Dense::new(&dfas[start..=end], start, &joined, limits.max_entries) {
                        Some(d) => group = Some(d),
                        None => break,
                    }
                    support = joined;
                    end += 1;
                }
            }
            units.push(match group {
                Some(d) => Unit::Dense(d),
                None => Unit::Single {
                    formula: start,
                    settled: false,
                },
            });
            start = end;
        }
        let packs = units.iter().any(|u| matches!(u, Unit::Dense(_)));
        Plan {
            units,
            words: vec![0; fluents.div_ceil(64)],
            fluents,
            packs,
        }
    }

    /// Number of dense groups.
    pub(crate) fn num_groups(&self) -> usize {
        self.units
            .iter()
            .filter(|u| matches!(u, Unit::Dense(_)))
            .count()
    }

    /// Back to the initial states (the monitor resets its own arrays from the DFAs).
    pub(crate) fn reset(&mut self, dfas: &[CompiledDfa]) {
        for unit in &mut self.units {
            match unit {
                Unit::Dense(d) => {
                    d.current = 0;
                    d.settled = d.sink[0];
                }
                Unit::Single { formula, settled } => {
                    let dfa = &dfas[*formula];
                    *settled = dfa.is_sink(dfa.initial());
                }
            }
        }
    }

    /// Read one letter: update `states`, `verdicts` and `permanent_at` (indexed by formula).
    #[inline]
    pub(crate) fn step(
        &mut self,
        letter: &[bool],
        dfas: &[CompiledDfa],
        states: &mut [StateId],
        verdicts: &mut [Verdict],
        permanent_at: &mut [Option<u64>],
        now: u64,
    ) {
        if self.packs {
            pack(&letter[..letter.len().min(self.fluents)], &mut self.words);
        }
        let words = &self.words;
        for unit in &mut self.units {
            match unit {
                Unit::Dense(d) => {
                    if d.settled {
                        continue;
                    }
                    let mut index = 0usize;
                    for r in &d.runs {
                        index |= ((words[r.word] >> r.shift & r.mask) as usize) << r.dest;
                    }
                    let entry = d.entries[(d.current as usize) << d.bits | index];
                    let target = entry & !NEWLY_PERMANENT;
                    // Written back unconditionally: on random letters whether the product state
                    // changed is a coin flip, and a mispredicted branch costs more than the
                    // copy of a few members.
                    d.current = target;
                    d.settled = d.sink[target as usize];
                    let (m, row) = (d.members, target as usize * d.members);
                    let span = d.first..d.first + m;
                    for (s, &t) in states[span.clone()].iter_mut().zip(&d.states[row..row + m]) {
                        *s = t;
                    }
                    for (v, &t) in verdicts[span.clone()]
                        .iter_mut()
                        .zip(&d.verdicts[row..row + m])
                    {
                        *v = t;
                    }
                    if entry & NEWLY_PERMANENT != 0 {
                        for (v, p) in verdicts[span.clone()].iter().zip(&mut permanent_at[span]) {
                            if v.is_permanent() && p.is_none() {
                                *p = Some(now);
                            }
                        }
                    }
                }
                Unit::Single { formula, settled } => {
                    if *settled {
                        continue;
                    }
                    let i = *formula;
                    let (next, v) = dfas[i].step_with_verdict(states[i], letter);
                    states[i] = next;
                    verdicts[i] = v;
                    if v.is_permanent() {
                        if permanent_at[i].is_none() {
                            permanent_at[i] = Some(now);
                        }
                        *settled = dfas[i].is_sink(next);
                    }
                }
            }
        }
    }
}

/// Pack `letter` into `words` (bit `k` of word `w` is fluent `64 w + k`; bits past the letter
/// are zero). Each 8 bools are read as the bytes of one `u64` (0 or 1 each) and a multiply by
/// 2^56 + 2^49 + … + 2^7 moves byte `k`'s low bit to bit `56 + k` without carries, since all
/// shifted copies land on distinct bits.
#[inline]
fn pack(letter: &[bool], words: &mut [u64]) {
    const GATHER: u64 = 0x0102_0408_1020_4080;
    words.fill(0);
    for (w, chunk) in letter.chunks(64).enumerate() {
        let mut word = 0u64;
        let mut bytes = chunk.chunks_exact(8);
        for (k, eight) in (&mut bytes).enumerate() {
            let x = eight
                .iter()
                .enumerate()
                .fold(0u64, |x, (b, &v)| x | (v as u64) << (8 * b));
            word |= (x.wrapping_mul(GATHER) >> 56) << (8 * k);
        }
        let done = chunk.len() / 8 * 8;
        for (k, &v) in bytes.remainder().iter().enumerate() {
            word |= (v as u64) << (done + k);
        }
        words[w] = word;
    }
}

impl Dense {
    /// The product table of `members` (formulas `first ..`) over the sorted `support`, on the
    /// product states reachable from the initial tuple (numbered in breadth-first order, so the
    /// initial one is 0); `None` when it would have more than [`GROUP_MAX_STATES`] states or
    /// `max_entries` entries.
    fn new(
        members: &[CompiledDfa],
        first: usize,
        support: &[FluentId],
        max_entries: usize,
    ) -> Option<Dense> {
        let m = members.len();
        let bits = support.len() as u32;
        let max_states = GROUP_MAX_STATES.min(max_entries >> bits);
        let mut states: Vec<StateId> = members.iter().map(CompiledDfa::initial).collect();
        let mut number: FxHashMap<Vec<StateId>, u16> = FxHashMap::default();
        number.insert(states.clone(), 0);
        if max_states == 0 {
            return None;
        }
        let mut letter = vec![false; members[0].alphabet().len()];
        let mut target = vec![StateId(0); m];
        let mut entries = Vec::new();
        let mut p = 0;
        while p * m < states.len() {
            for index in 0..1usize << bits {
                for (k, f) in support.iter().enumerate() {
                    letter[f.index()] = index >> k & 1 == 1;
                }
                let mut newly = false;
                for (j, d) in members.iter().enumerate() {
                    let s = states[p * m + j];
                    let (t, v) = d.step_with_verdict(s, &letter);
                    target[j] = t;
                    newly |= v.is_permanent() && !d.verdict_of(s).is_permanent();
                }
                let e = match number.get(&target) {
                    Some(&e) => e,
                    None => {
                        let e = number.len();
                        if e >= max_states {
                            return None;
                        }
                        number.insert(target.clone(), e as u16);
                        states.extend_from_slice(&target);
                        e as u16
                    }
                };
                entries.push(if newly { e | NEWLY_PERMANENT } else { e });
            }
            p += 1;
        }
        let verdicts: Vec<Verdict> = states
            .chunks_exact(m)
            .flat_map(|tuple| tuple.iter().zip(members).map(|(&s, d)| d.verdict_of(s)))
            .collect();
        let sink = states
            .chunks_exact(m)
            .map(|tuple| tuple.iter().zip(members).all(|(&s, d)| d.is_sink(s)))
            .collect();
        let mut runs: Vec<Run> = Vec::new();
        for (k, f) in support.iter().enumerate() {
            let (word, shift) = (f.index() / 64, (f.index() % 64) as u32);
            match runs.last_mut() {
                Some(r) if r.word == word && r.shift + r.mask.count_ones() == shift => {
                    r.mask = r.mask << 1 | 1;
                }
                _ => runs.push(Run {
                    word,
                    shift,
                    mask: 1,
                    dest: k as u32,
                }),
            }
        }
        Some(Dense {
            first,
            members: m,
            runs,
            bits,
            entries,
            states,
            verdicts,
            sink,
            current: 0,
            settled: false,
        })
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::*;
    use crate::alphabet::Alphabet;
    use crate::automaton::Dfa;
    use crate::monitor::{Monitor, MonitorConfig};

    /// A random complete DFA reading only the fluents `support`: every state splits on all
    /// cubes over a random non-empty subset of them, each cube to a random target; about one
    /// state in five is a self-looping sink, so verdicts turn permanent and units settle.
    fn random_dfa(rng: &mut Pcg64, ab: &Arc<Alphabet>, support: &[FluentId]) -> Dfa {
        let n = rng.random_range(1..5u32);
        let mut d = Dfa::builder(ab.clone(), n as usize, StateId(rng.random_range(0..n)));
        for s in 0..n {
            d.set_accepting(StateId(s), rng.random_bool(0.5));
            if rng.random_bool(0.2) {
                d.add_edge(StateId(s), ab.tt(), StateId(s));
                continue;
            }
            let tested: Vec<FluentId> = support
                .iter()
                .copied()
                .filter(|_| rng.random_bool(0.7))
                .collect();
            for cube in 0..1u32 << tested.len() {
                let guard = tested.iter().enumerate().fold(ab.tt(), |g, (k, &f)| {
                    g.and(&ab.literal(f, cube >> k & 1 == 1))
                });
                d.add_edge(StateId(s), guard, StateId(rng.random_range(0..n)));
            }
        }
        d.build().unwrap()
    }

    #[test]
    fn grouped_monitor_agrees_with_dfa_step_and_the_ungrouped_monitor() {
        // 70 fluents so that groups read two packed words; supports of 1-4 fluents drawn from a
        // window that slides over the alphabet, so neighbours share fluents, runs are split, and
        // some formulas (window 16 wide, 4 fluents) do not fit a group with their neighbour.
        let names: Vec<String> = (0..70).map(|i| format!("f{i}")).collect();
        let ab = Arc::new(Alphabet::new(&names).unwrap());
        let mut rng = Pcg64::seed_from_u64(99);
        let mut grouped_formulas = 0;
        for round in 0..40 {
            let dfas: Vec<Dfa> = (0..12)
                .map(|i| {
                    let base = (round * 7 + i * 5) % 54;
                    let width = if i % 4 == 3 { 16 } else { 4 };
                    let mut support: Vec<FluentId> = (0..rng.random_range(1..5))
                        .map(|_| FluentId((base + rng.random_range(0..width)) as u16))
                        .collect();
                    support.sort_unstable();
                    support.dedup();
                    random_dfa(&mut rng, &ab, &support)
                })
                .collect();
            let mut grouped = Monitor::new(&dfas, &MonitorConfig::default()).unwrap();
            let single_config = MonitorConfig::default().group_max_entries(0);
            let mut single = Monitor::new(&dfas, &single_config).unwrap();
            assert_eq!(single.num_groups(), 0);
            grouped_formulas += grouped
                .plan
                .units
                .iter()
                .map(|u| match u {
                    Unit::Dense(d) => d.members,
                    Unit::Single { .. } => 0,
                })
                .sum::<usize>();
            let mut states: Vec<StateId> = dfas.iter().map(Dfa::initial).collect();
            // A random initial state may already be a sink: permanent at step 0.
            let mut first_permanent: Vec<Option<u64>> = (0..dfas.len())
                .map(|i| {
                    single
                        .dfa(i)
                        .verdict_of(states[i])
                        .is_permanent()
                        .then_some(0)
                })
                .collect();
            for step in 1..=60u64 {
                // Letters of the first rounds are short, so missing fluents read as false.
                let len = if round < 5 { 40 } else { 70 };
                let letter: Vec<bool> = (0..len).map(|_| rng.random_bool(0.5)).collect();
                grouped.step(&letter);
                single.step(&letter);
                let mut padded = letter.clone();
                padded.resize(70, false);
                for (i, d) in dfas.iter().enumerate() {
                    states[i] = d.step(states[i], &padded);
                    let want = single.dfa(i).verdict_of(states[i]);
                    if want.is_permanent() && first_permanent[i].is_none() {
                        first_permanent[i] = Some(step);
                    }
                    assert_eq!(grouped.states()[i], states[i], "round {round}, formula {i}");
                    assert_eq!(grouped.verdicts()[i], want, "round {round}, formula {i}");
                }
                assert_eq!(grouped.permanent_at(), &first_permanent[..]);
                assert_eq!(single.states(), grouped.states());
                assert_eq!(single.permanent_at(), grouped.permanent_at());
            }
            grouped.reset();
            let initials: Vec<StateId> = dfas.iter().map(Dfa::initial).collect();
            assert_eq!(grouped.states(), &initials[..]);
        }
        assert!(
            grouped_formulas > 200,
            "most formulas are stepped in groups ({grouped_formulas} of 480)"
        );
    }

    #[test]
    fn pack_sets_bit_k_of_word_w_for_fluent_64w_plus_k() {
        // 70 fluents, true at 0, 9, 63, 64 and 69: word 0 gets bits 0, 9, 63; word 1 bits 0, 5.
        let mut letter = vec![false; 70];
        for i in [0, 9, 63, 64, 69] {
            letter[i] = true;
        }
        let mut words = vec![u64::MAX; 2];
        pack(&letter, &mut words);
        assert_eq!(words, vec![1 | 1 << 9 | 1 << 63, 1 | 1 << 5]);
        pack(&letter[..5], &mut words);
        assert_eq!(words, vec![1, 0], "bits past a short letter are cleared");
    }
}
