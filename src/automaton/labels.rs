//! Edge labels read off the shared diagram: for each (state, target), a list of cubes whose
//! disjunction is the set of letters leading there. The exports print them; no BDD is built.
//!
//! A target reached by one path of the state's diagram gets that path's cube. A state whose
//! diagram is a tree with distinct leaves (conj_f's states) is labelled by one depth-first walk
//! that emits each path as it reaches its leaf: O(its nodes). Otherwise, which targets have one
//! path follows from counting paths top-down through the state's nodes, and their cubes come
//! from one walk of the nodes reached by a single path (a tree).
//!
//! A target reached by several paths gets an irredundant cover of prime cubes (Minato–Morreale,
//! [`super::isop`]) of its indicator function: the function that is true on the letters leading
//! there, rebuilt in a scratch diagram from the nodes that reach the target (found upwards
//! through parent lists). No cube of such a label can be dropped or widened, so a disjunction
//! over independent parts is one cube per part: the letters leading from
//! `G(p_i → (q_i U r_i))`'s initial state to its rejecting sink are the 12 cubes
//! `p_i & !q_i & !r_i` for n = 12, where the paths are 5.6 million; Breakout's "a brick above a
//! hole" over 128 columns is 1,143 two-literal cubes, where its prime implicants are 72,018.
//! Cubes of one label may overlap; labels of one state never do.
//!
//! Cost per multi-path target: the target's ancestors once, then the cover's (see
//! [`super::isop`]); nothing is kept between targets.

use super::diagram::{Diagram, Ref, Walk};
use super::isop::{self, Isop};

/// A literal: `var << 1 | value`.
pub(crate) fn literal_var(lit: u32) -> u16 {
    (lit >> 1) as u16
}

/// The value a literal requires.
pub(crate) fn literal_value(lit: u32) -> bool {
    lit & 1 == 1
}

/// The cubes of one label: cube `i` is `lits[ends[i - 1] .. ends[i]]` (variables increasing);
/// an empty cube is `true`.
pub(crate) struct Cubes<'a> {
    lits: &'a [u32],
    ends: &'a [u32],
}

impl<'a> Cubes<'a> {
    /// Each cube's literals.
    pub(crate) fn iter(&self) -> impl Iterator<Item = &'a [u32]> + '_ {
        let lits = self.lits;
        self.ends.iter().scan(0usize, move |start, &end| {
            let cube = &lits[*start..end as usize];
            *start = end as usize;
            Some(cube)
        })
    }
}

/// How many paths reach a node: none, one, or several.
const MANY: u8 = 2;

/// Reusable buffers for labelling the states of one diagram.
pub(crate) struct Labeller {
    walk: Walk,
    paths: Vec<u8>,
    leaf_paths: Vec<u8>,
    /// Per leaf position: its cube's start and end in `single` (single-path leaves only).
    single_span: Vec<(u32, u32)>,
    single: Vec<u32>,
    path: Vec<u32>,
    stack: Vec<(u32, u32, u32)>,
    // Multi-path targets:
    parent_start: Vec<u32>,
    parents: Vec<u32>,
    leaf_start: Vec<u32>,
    leaf_parent: Vec<u32>,
    mark: Vec<u32>,
    generation: u32,
    ancestors: Vec<u32>,
    /// Per local node: its indicator function in `isop`'s scratch diagram.
    indicator: Vec<Ref>,
    isop: Isop,
    lits: Vec<u32>,
    ends: Vec<u32>,
}

impl Labeller {
    /// Buffers for a diagram of `nodes` inner nodes.
    pub(crate) fn new(nodes: usize) -> Labeller {
        Labeller {
            walk: Walk::new(nodes),
            paths: Vec::new(),
            leaf_paths: Vec::new(),
            single_span: Vec::new(),
            single: Vec::new(),
            path: Vec::new(),
            stack: Vec::new(),
            parent_start: Vec::new(),
            parents: Vec::new(),
            leaf_start: Vec::new(),
            leaf_parent: Vec::new(),
            mark: Vec::new(),
            generation: 0,
            ancestors: Vec::new(),
            indicator: Vec::new(),
            isop: Isop::default(),
            lits: Vec::new(),
            ends: Vec::new(),
        }
    }

    /// Call `emit(target, cubes)` for every target of the state whose diagram is rooted at
    /// `root`, in the order a low-first walk meets the targets.
    pub(crate) fn state<E>(
        &mut self,
        diagram: &Diagram,
        root: Ref,
        mut emit: impl FnMut(u32, Cubes<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        if let Some(t) = root.target() {
            return emit(
                t,
                Cubes {
                    lits: &[],
                    ends: &[0],
                },
            );
        }
        if self.walk.is_tree(diagram, root) {
            return self.tree(diagram, root, emit);
        }
        self.walk.walk(diagram, root);
        self.count_paths(diagram);
        self.single_paths(diagram);
        let multi = self.leaf_paths.contains(&MANY);
        if multi {
            self.parent_lists(diagram);
            // The covers of one state's targets share sub-functions (the same condition on
            // other fluents under different tests), so they share one scratch diagram and memo.
            self.isop.clear();
        }
        for leaf in 0..self.walk.leaves.len() {
            let target = self.walk.leaves[leaf];
            if self.leaf_paths[leaf] == 1 {
                let (start, end) = self.single_span[leaf];
                let end = end - start;
                emit(
                    target,
                    Cubes {
                        lits: &self.single[start as usize..],
                        ends: &[end],
                    },
                )?;
            } else {
                self.multi_path_cover(diagram, leaf, target);
                emit(
                    target,
                    Cubes {
                        lits: &self.lits,
                        ends: &self.ends,
                    },
                )?;
            }
        }
        Ok(())
    }

    /// A state whose diagram is a tree with distinct leaves: one depth-first walk, false
    /// branches first (the order of [`Walk::walk`]), emitting each leaf's path when it is met.
    fn tree<E>(
        &mut self,
        diagram: &Diagram,
        root: Ref,
        mut emit: impl FnMut(u32, Cubes<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        self.path.clear();
        self.stack.clear();
        // (reference, path length before it, literal leading into it)
        self.stack.push((root.to_bits(), 0, u32::MAX));
        while let Some((r, depth, into)) = self.stack.pop() {
            self.path.truncate(depth as usize);
            if into != u32::MAX {
                self.path.push(into);
            }
            let r = Ref::from_bits(r);
            match r.target() {
                Some(t) => emit(
                    t,
                    Cubes {
                        lits: &self.path,
                        ends: &[self.path.len() as u32],
                    },
                )?,
                None => {
                    let node = diagram.node(r);
                    let len = self.path.len() as u32;
                    let var = u32::from(node.var) << 1;
                    self.stack.push((node.hi.to_bits(), len, var | 1));
                    self.stack.push((node.lo.to_bits(), len, var));
                }
            }
        }
        Ok(())
    }

    /// Paths from the root to each local node and leaf (0, 1 or [`MANY`]), parents first.
    fn count_paths(&mut self, diagram: &Diagram) {
        let n = self.walk.order.len();
        self.paths.clear();
        self.paths.resize(n, 0);
        self.leaf_paths.clear();
        self.leaf_paths.resize(self.walk.leaves.len(), 0);
        self.paths[n - 1] = 1;
        for i in (0..n).rev() {
            let p = self.paths[i];
            let node = diagram.node(Ref::node(self.walk.order[i]));
            for c in [node.lo, node.hi] {
                let slot = match c.target() {
                    Some(t) => &mut self.leaf_paths[self.walk.leaf_pos[t as usize] as usize],
                    None => &mut self.paths[self.walk.local[c.index()] as usize],
                };
                *slot = (*slot + p).min(MANY);
            }
        }
    }

    /// The cube of every leaf reached by one path, from a walk of the nodes reached by one path
    /// (they form a tree, so each is entered once).
    fn single_paths(&mut self, diagram: &Diagram) {
        self.single.clear();
        self.single_span.clear();
        self.single_span.resize(self.walk.leaves.len(), (0, 0));
        self.path.clear();
        self.stack.clear();
        // (local node, path length before it, literal leading into it)
        self.stack
            .push((self.walk.order.len() as u32 - 1, 0, u32::MAX));
        while let Some((a, depth, into)) = self.stack.pop() {
            self.path.truncate(depth as usize);
            if into != u32::MAX {
                self.path.push(into);
            }
            let node = diagram.node(Ref::node(self.walk.order[a as usize]));
            for (c, value) in [(node.hi, 1u32), (node.lo, 0)] {
                let lit = u32::from(node.var) << 1 | value;
                match c.target() {
                    Some(t) => {
                        let leaf = self.walk.leaf_pos[t as usize] as usize;
                        if self.leaf_paths[leaf] == 1 {
                            let start = self.single.len() as u32;
                            self.single.extend_from_slice(&self.path);
                            self.single.push(lit);
                            self.single_span[leaf] = (start, self.single.len() as u32);
                        }
                    }
                    None => {
                        let local = self.walk.local[c.index()];
                        if self.paths[local as usize] == 1 {
                            self.stack.push((local, self.path.len() as u32, lit));
                        }
                    }
                }
            }
        }
    }

    /// Parent lists of the local nodes and of the leaves of the last walk.
    fn parent_lists(&mut self, diagram: &Diagram) {
        let n = self.walk.order.len();
        let leaves = self.walk.leaves.len();
        let mut count = vec![0u32; n + 1];
        self.leaf_start.clear();
        self.leaf_start.resize(leaves + 1, 0);
        for &id in &self.walk.order {
            let node = diagram.node(Ref::node(id));
            for c in [node.lo, node.hi] {
                match c.target() {
                    Some(t) => self.leaf_start[self.walk.leaf_pos[t as usize] as usize + 1] += 1,
                    None => count[self.walk.local[c.index()] as usize + 1] += 1,
                }
            }
        }
        for l in 0..leaves {
            self.leaf_start[l + 1] += self.leaf_start[l];
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        self.leaf_parent.clear();
        self.leaf_parent.resize(self.leaf_start[leaves] as usize, 0);
        self.parents.clear();
        self.parents.resize(count[n] as usize, 0);
        let mut leaf_fill = self.leaf_start.clone();
        let mut fill = count.clone();
        for (i, &id) in self.walk.order.iter().enumerate() {
            let node = diagram.node(Ref::node(id));
            for c in [node.lo, node.hi] {
                match c.target() {
                    Some(t) => {
                        let l = self.walk.leaf_pos[t as usize] as usize;
                        self.leaf_parent[leaf_fill[l] as usize] = i as u32;
                        leaf_fill[l] += 1;
                    }
                    None => {
                        let c = self.walk.local[c.index()] as usize;
                        self.parents[fill[c] as usize] = i as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        self.parent_start = count;
        self.mark.clear();
        self.mark.resize(n, 0);
        self.generation = 0;
        self.indicator.clear();
        self.indicator.resize(n, isop::FALSE);
    }

    /// The irredundant cover of the leaf at position `leaf` (see the module documentation),
    /// into `lits` and `ends`.
    fn multi_path_cover(&mut self, diagram: &Diagram, leaf: usize, target: u32) {
        self.generation += 1;
        let g = self.generation;
        self.ancestors.clear();
        for k in self.leaf_start[leaf]..self.leaf_start[leaf + 1] {
            let p = self.leaf_parent[k as usize];
            if self.mark[p as usize] != g {
                self.mark[p as usize] = g;
                self.ancestors.push(p);
            }
        }
        let mut head = 0;
        while head < self.ancestors.len() {
            let a = self.ancestors[head] as usize;
            head += 1;
            for k in self.parent_start[a]..self.parent_start[a + 1] {
                let p = self.parents[k as usize];
                if self.mark[p as usize] != g {
                    self.mark[p as usize] = g;
                    self.ancestors.push(p);
                }
            }
        }
        // Children before parents: the walk's post-order, by a scan of the marks when the
        // ancestors are a large part of the state's nodes, by sorting them otherwise.
        let n = self.walk.order.len();
        if self.ancestors.len() * 16 > n {
            self.ancestors.clear();
            self.ancestors
                .extend((0..n as u32).filter(|&a| self.mark[a as usize] == g));
        } else {
            self.ancestors.sort_unstable();
        }
        for &a in &self.ancestors {
            let node = diagram.node(Ref::node(self.walk.order[a as usize]));
            let side = |c: Ref| match c.target() {
                Some(t) if t == target => isop::TRUE,
                Some(_) => isop::FALSE,
                None => {
                    let local = self.walk.local[c.index()] as usize;
                    if self.mark[local] == g {
                        self.indicator[local]
                    } else {
                        isop::FALSE
                    }
                }
            };
            let (lo, hi) = (side(node.lo), side(node.hi));
            self.indicator[a as usize] = self.isop.bdd.mk(node.var, lo, hi);
        }
        let root = self.walk.order.len() - 1;
        self.lits.clear();
        self.ends.clear();
        self.isop
            .cover(self.indicator[root], &mut self.lits, &mut self.ends);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{Arena, Dialect, parse_formula};
    use crate::translate::{TranslateConfig, translate};

    /// The labels of a state: (target, cubes as literal lists).
    fn labels(dfa: &crate::automaton::Dfa, s: u32) -> Vec<(u32, Vec<Vec<u32>>)> {
        let b = dfa.backing();
        let mut l = Labeller::new(b.diagram.len());
        let mut out = Vec::new();
        l.state(&b.diagram, b.roots[s as usize], |t, cubes| {
            out.push((t, cubes.iter().map(<[u32]>::to_vec).collect()));
            Ok::<(), ()>(())
        })
        .unwrap();
        out
    }

    /// From the initial state of G(p_i -> (q_i U r_i)), i = 1..n, the rejecting sink is reached
    /// by 1 + 4 + … + 4^(n−1) paths (each earlier request has four ways not to fail) but its
    /// label is the n cubes `p_i & !q_i & !r_i`.
    #[test]
    fn a_disjunction_of_independent_failures_is_one_cube_each() {
        let n = 5;
        let text: Vec<String> = (1..=n)
            .map(|i| format!("G(p{i} -> (q{i} U r{i}))"))
            .collect();
        let mut arena = Arena::new();
        let f = parse_formula(&mut arena, &text.join(" & "), Dialect::Default).unwrap();
        let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
        let sink = *dfa.rejecting_sinks().first().expect("a rejecting sink");
        let ab = dfa.alphabet();
        let (_, cubes) = labels(&dfa, dfa.initial().0)
            .into_iter()
            .find(|&(t, _)| t == sink.0)
            .expect("the initial state can fail");
        let mut got: Vec<String> = cubes
            .iter()
            .map(|c| {
                c.iter()
                    .map(|&lit| {
                        let name = ab.name(crate::alphabet::FluentId(literal_var(lit)));
                        if literal_value(lit) {
                            name.to_owned()
                        } else {
                            format!("!{name}")
                        }
                    })
                    .collect::<Vec<_>>()
                    .join("&")
            })
            .collect();
        got.sort();
        let want: Vec<String> = (1..=n).map(|i| format!("p{i}&!q{i}&!r{i}")).collect();
        assert_eq!(got, want);
    }

    /// Every label's cubes cover exactly the letters that lead to its target, and none can be
    /// dropped (each covers a letter no other cube of its label covers), checked on every letter,
    /// on translated DFAs whose states reach targets by several paths (the Breakout rule "a
    /// brick only above a full row" over 4 × 2 and 3 × 4 bricks among them).
    #[test]
    fn labels_cover_exactly_the_letters_of_their_target() {
        for text in [
            "G(a -> F b) & (c U (a & X[!] b)) & F(c & !a)",
            "G(p1 -> (q1 U r1)) & G(p2 -> (q2 U r2))",
            "F((a & b) | (c & d))",
            "(a U b) | G(c -> X d)",
            "G((b12 | b22 | b32 | b42) -> (b11 & b21 & b31 & b41))",
            "G((b12 | b22 | b32) -> (b11 & b21 & b31)) & G((b13 | b23 | b33) -> (b12 & b22 & b32)) & G((b14 | b24 | b34) -> (b13 & b23 & b33))",
        ] {
            let mut arena = Arena::new();
            let f = parse_formula(&mut arena, text, Dialect::Default).unwrap();
            let dfa = translate(&arena, f, &TranslateConfig::default()).unwrap();
            let n = dfa.alphabet().len();
            for s in dfa.states() {
                let edges = labels(&dfa, s.0);
                let targets: Vec<u32> = edges.iter().map(|&(t, _)| t).collect();
                let want: Vec<u32> = dfa.successors(s).iter().map(|t| t.0).collect();
                assert_eq!(targets, want, "{text}");
                for bits in 0..1u32 << n {
                    let letter: Vec<bool> = (0..n).map(|i| bits >> i & 1 == 1).collect();
                    let holds = |cube: &[u32]| {
                        cube.iter()
                            .all(|&l| letter[literal_var(l) as usize] == literal_value(l))
                    };
                    let hit: Vec<u32> = edges
                        .iter()
                        .filter(|(_, cubes)| cubes.iter().any(|c| holds(c)))
                        .map(|&(t, _)| t)
                        .collect();
                    assert_eq!(hit, vec![dfa.step(s, &letter).0], "{text}");
                }
                for (t, cubes) in &edges {
                    for (i, cube) in cubes.iter().enumerate() {
                        let needed = (0..1u32 << n).any(|bits| {
                            let letter: Vec<bool> = (0..n).map(|i| bits >> i & 1 == 1).collect();
                            let holds = |c: &[u32]| {
                                c.iter()
                                    .all(|&l| letter[literal_var(l) as usize] == literal_value(l))
                            };
                            holds(cube)
                                && !cubes
                                    .iter()
                                    .enumerate()
                                    .any(|(j, other)| j != i && holds(other))
                        });
                        assert!(needed, "{text}: a redundant cube into {t}");
                    }
                }
            }
        }
    }
}
