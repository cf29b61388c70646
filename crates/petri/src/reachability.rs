//! The reachability graph R(N, M0), built breadth-first with a bound on markings.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use serde::{Deserialize, Serialize};

use crate::error::SearchError;
use crate::marking::Marking;
use crate::net::{Net, TransitionId};

/// One firing in the graph: `from --transition--> to` (indices into
/// [`ReachabilityGraph::markings`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Edge {
    /// Index of the marking the transition fires from.
    pub from: usize,
    /// The transition fired.
    pub transition: TransitionId,
    /// Index of the marking it leads to.
    pub to: usize,
}

/// The reachable markings of a net from M0 and the firings between them.
///
/// Markings are numbered in breadth-first discovery order (M0 is 0), expanding
/// each marking's enabled transitions in transition order, so the numbering and
/// the edge list (sorted by `from`, then `transition`) are deterministic.
///
/// When the bound on markings is hit the search stops and says so:
/// [`is_complete`](Self::is_complete) is false and
/// [`truncated_at`](Self::truncated_at) gives the bound. The markings
/// `0..expanded_count()` then have all their successors; the others have none
/// recorded.
#[derive(Debug, Clone, Serialize)]
pub struct ReachabilityGraph {
    markings: Vec<Marking>,
    edges: Vec<Edge>,
    /// `out_start[i]..out_start[i + 1]` are the edges of marking `i` (expanded ones).
    #[serde(skip)]
    out_start: Vec<usize>,
    parent: Vec<Option<(usize, TransitionId)>>,
    depth: Vec<usize>,
    expanded: usize,
    truncated_at: Option<usize>,
    transition_count: usize,
    /// Markings by the hash of their tokens: the newest marking with that hash, older
    /// ones chained through `same_hash`. The tokens are stored once, in `markings`: a
    /// map keyed by the token vectors would hold a second copy of every marking, which
    /// for a net of many places (a garage's) is most of the graph's memory.
    #[serde(skip)]
    index: HashMap<u64, usize, BuildHasherDefault<FxHasher>>,
    /// Per marking, the next older marking with the same hash (`usize::MAX`: none).
    #[serde(skip)]
    same_hash: Vec<usize>,
}

/// The hash of a token vector (two tokens per word, then the length).
fn token_hash(tokens: &[u32]) -> u64 {
    let mut h = FxHasher::default();
    for pair in tokens.chunks(2) {
        let hi = pair.get(1).copied().unwrap_or(0);
        h.add(u64::from(pair[0]) | (u64::from(hi) << 32));
    }
    h.add(tokens.len() as u64);
    h.finish()
}

/// A fast non-cryptographic hasher for token vectors (the Fx hash used by rustc):
/// markings are not attacker controlled, and SipHash would dominate the search.
#[derive(Default, Clone, Copy)]
pub(crate) struct FxHasher {
    hash: u64,
}

const FX_SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FxHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(FX_SEED);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            self.add(u64::from_le_bytes(b));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut b = [0u8; 8];
            b[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(b));
        }
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

impl Net {
    /// Breadth-first reachability graph from `m0`, holding at most `max_markings`
    /// markings.
    ///
    /// Only transitions with a marked input place (or no input place at all) are
    /// tried at each marking, which keeps the search fast on nets where few places
    /// hold tokens (a vehicle token moving through many regions).
    ///
    /// ```
    /// use petri::Net;
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 0)?;
    /// let t = net.add_transition("produce")?;
    /// net.add_arc_out(t, p, 1)?; // unbounded: p = 0, 1, 2, ...
    /// let g = net.reachability(&net.initial_marking(), 10)?;
    /// assert!(!g.is_complete());
    /// assert_eq!(g.truncated_at(), Some(10));
    /// assert_eq!(g.len(), 10);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn reachability(
        &self,
        m0: &Marking,
        max_markings: usize,
    ) -> Result<ReachabilityGraph, SearchError> {
        if m0.len() != self.place_count() {
            return Err(SearchError::MarkingSize {
                expected: self.place_count(),
                found: m0.len(),
            });
        }
        if max_markings == 0 {
            return Err(SearchError::ZeroBound);
        }
        let transitions: Vec<_> = self.transitions().map(|(_, t)| t).collect();
        let mut consumers: Vec<Vec<usize>> = vec![Vec::new(); self.place_count()];
        let mut sources = Vec::new();
        for (ti, t) in transitions.iter().enumerate() {
            if t.pre.is_empty() {
                sources.push(ti);
            }
            for &(p, _) in &t.pre {
                if let Some(list) = consumers.get_mut(p.index()) {
                    list.push(ti);
                }
            }
        }

        let mut g = ReachabilityGraph {
            markings: vec![m0.clone()],
            edges: Vec::new(),
            out_start: vec![0],
            parent: vec![None],
            depth: vec![0],
            expanded: 0,
            truncated_at: None,
            transition_count: transitions.len(),
            index: HashMap::default(),
            same_hash: Vec::new(),
        };
        g.remember(0);

        let mut stamp = vec![usize::MAX; transitions.len()];
        let mut candidates: Vec<usize> = Vec::new();
        let mut current: Vec<u32> = Vec::with_capacity(m0.len());
        let mut next: Vec<u32> = Vec::with_capacity(m0.len());
        let mut i = 0;
        'search: while i < g.markings.len() {
            current.clear();
            if let Some(m) = g.markings.get(i) {
                current.extend_from_slice(m.as_slice());
            }
            candidates.clear();
            candidates.extend_from_slice(&sources);
            for (p, &n) in current.iter().enumerate() {
                if n == 0 {
                    continue;
                }
                for &t in consumers.get(p).map(Vec::as_slice).unwrap_or(&[]) {
                    if let Some(s) = stamp.get_mut(t) {
                        if *s != i {
                            *s = i;
                            candidates.push(t);
                        }
                    }
                }
            }
            candidates.sort_unstable();
            let depth = g.depth.get(i).copied().unwrap_or(0);
            for &t in &candidates {
                let Some(tr) = transitions.get(t) else {
                    continue;
                };
                if self.block_of(&current, tr).is_some() {
                    continue;
                }
                Net::apply_into(&current, tr, &mut next);
                let to = match g.find(&next) {
                    Some(j) => j,
                    None => {
                        if g.markings.len() >= max_markings {
                            g.truncated_at = Some(max_markings);
                            let start = g.out_start.get(i).copied().unwrap_or(0);
                            g.edges.truncate(start);
                            break 'search;
                        }
                        let j = g.markings.len();
                        g.markings.push(Marking::new(next.clone()));
                        g.remember(j);
                        g.parent.push(Some((i, TransitionId(t))));
                        g.depth.push(depth + 1);
                        j
                    }
                };
                g.edges.push(Edge {
                    from: i,
                    transition: TransitionId(t),
                    to,
                });
            }
            g.out_start.push(g.edges.len());
            i += 1;
            g.expanded = i;
        }
        Ok(g)
    }
}

impl ReachabilityGraph {
    /// Indexes marking `j` (the last one pushed) by its hash.
    fn remember(&mut self, j: usize) {
        let Some(m) = self.markings.get(j) else {
            return;
        };
        let older = self.index.insert(token_hash(m.as_slice()), j);
        self.same_hash.push(older.unwrap_or(usize::MAX));
    }

    /// The index of the marking with these tokens, if it was reached.
    fn find(&self, tokens: &[u32]) -> Option<usize> {
        let mut j = *self.index.get(&token_hash(tokens))?;
        loop {
            if self.markings.get(j)?.as_slice() == tokens {
                return Some(j);
            }
            j = *self.same_hash.get(j)?;
            if j == usize::MAX {
                return None;
            }
        }
    }

    /// Reachable markings in discovery order; index 0 is M0.
    pub fn markings(&self) -> &[Marking] {
        &self.markings
    }

    /// The marking with this index.
    pub fn marking(&self, index: usize) -> Option<&Marking> {
        self.markings.get(index)
    }

    /// Index of a marking, if it was reached.
    pub fn index_of(&self, marking: &Marking) -> Option<usize> {
        self.find(marking.as_slice())
    }

    /// Number of markings found.
    pub fn len(&self) -> usize {
        self.markings.len()
    }

    /// Never true: M0 is always in the graph. Provided for API symmetry.
    pub fn is_empty(&self) -> bool {
        self.markings.is_empty()
    }

    /// All firings, sorted by `(from, transition)`.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The firings out of one marking (empty for an unexpanded marking of a
    /// truncated graph).
    pub fn successors(&self, index: usize) -> &[Edge] {
        if index >= self.expanded {
            return &[];
        }
        match (self.out_start.get(index), self.out_start.get(index + 1)) {
            (Some(&a), Some(&b)) => self.edges.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// True when every reachable marking was found and expanded.
    pub fn is_complete(&self) -> bool {
        self.truncated_at.is_none()
    }

    /// The bound on markings, if the search stopped because it was reached.
    pub fn truncated_at(&self) -> Option<usize> {
        self.truncated_at
    }

    /// How many markings (the first ones) have all their successors recorded.
    pub fn expanded_count(&self) -> usize {
        self.expanded
    }

    /// Whether marking `index` has all its successors recorded.
    pub fn is_expanded(&self, index: usize) -> bool {
        index < self.expanded
    }

    /// Number of firings on a shortest path from M0 (the BFS level).
    pub fn depth(&self, index: usize) -> Option<usize> {
        self.depth.get(index).copied()
    }

    /// The marking and transition through which `index` was first discovered;
    /// following parents back to M0 gives the lexicographically first shortest
    /// firing sequence.
    pub fn parent(&self, index: usize) -> Option<(usize, TransitionId)> {
        self.parent.get(index).copied().flatten()
    }

    /// Number of transitions of the net (length of a Parikh vector).
    pub fn transition_count(&self) -> usize {
        self.transition_count
    }

    /// Depth up to which every marking has been discovered, so answers about
    /// markings that close to M0 are exact even in a truncated graph.
    pub(crate) fn exact_depth(&self) -> usize {
        if self.is_complete() {
            usize::MAX
        } else {
            self.depth.get(self.expanded).copied().unwrap_or(0)
        }
    }

    /// Graphviz DOT of the graph: one node per marking labelled with its
    /// non-empty places, one edge per firing labelled with the transition id.
    pub fn to_dot(&self, net: &Net) -> String {
        let mut s =
            String::from("digraph reachability {\n  node [shape=box, fontname=\"monospace\"];\n");
        for (i, m) in self.markings.iter().enumerate() {
            let style = if self.is_expanded(i) {
                ""
            } else {
                ", style=dashed"
            };
            s.push_str(&format!(
                "  m{i} [label=\"M{i}: {}\"{style}];\n",
                crate::dot::escape(&net.describe_marking(m))
            ));
        }
        for e in &self.edges {
            let label = net.transition(e.transition).map(|t| t.id()).unwrap_or("?");
            s.push_str(&format!(
                "  m{} -> m{} [label=\"{}\"];\n",
                e.from,
                e.to,
                crate::dot::escape(label)
            ));
        }
        s.push_str("}\n");
        s
    }
}
