//! The reachability graph R(N, M0), built breadth-first with a bound on markings.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::OnceLock;

use serde::ser::SerializeStruct;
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
///
/// **Storage.** Each marking is kept as its difference from M0: the places where it
/// differs, with their tokens. A net of many places whose markings differ in a few
/// (a lot's: one car token moving among thousands of places, each space's `Free`
/// token marked in every marking) then costs memory linear in the markings, not in
/// markings x places, and the search touches only what changed: the transitions
/// tried at a marking are those enabled at M0 and the consumers of the places that
/// changed. [`tokens`](Self::tokens) reads one place of one marking; the
/// [`markings`](Self::markings) as whole vectors are built on first use.
#[derive(Debug, Clone)]
pub struct ReachabilityGraph {
    m0: Vec<u32>,
    /// Marking `i` differs from M0 at `diff[diff_start[i]..diff_start[i + 1]]`:
    /// `(place, tokens)`, sorted by place.
    diff: Vec<(u32, u32)>,
    diff_start: Vec<usize>,
    /// The markings as whole vectors, built by [`markings`](Self::markings).
    dense: OnceLock<Vec<Marking>>,
    edges: Vec<Edge>,
    /// `out_start[i]..out_start[i + 1]` are the edges of marking `i` (expanded ones).
    out_start: Vec<usize>,
    parent: Vec<Option<(usize, TransitionId)>>,
    depth: Vec<usize>,
    expanded: usize,
    truncated_at: Option<usize>,
    transition_count: usize,
    /// Markings by the hash of their difference from M0: the newest marking with that
    /// hash, older ones chained through `same_hash` (the differences are stored once).
    index: HashMap<u64, usize, BuildHasherDefault<FxHasher>>,
    /// Per marking, the next older marking with the same hash (`usize::MAX`: none).
    same_hash: Vec<usize>,
}

/// Serialised as it always was: the markings as whole token vectors, then the edges,
/// parents, depths and the counts.
impl Serialize for ReachabilityGraph {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut st = serializer.serialize_struct("ReachabilityGraph", 7)?;
        st.serialize_field("markings", self.markings())?;
        st.serialize_field("edges", &self.edges)?;
        st.serialize_field("parent", &self.parent)?;
        st.serialize_field("depth", &self.depth)?;
        st.serialize_field("expanded", &self.expanded)?;
        st.serialize_field("truncated_at", &self.truncated_at)?;
        st.serialize_field("transition_count", &self.transition_count)?;
        st.end()
    }
}

/// The hash of a difference from M0 (one `(place, tokens)` per word, then the length).
fn diff_hash(diff: &[(u32, u32)]) -> u64 {
    let mut h = FxHasher::default();
    for &(p, n) in diff {
        h.add(u64::from(p) | (u64::from(n) << 32));
    }
    h.add(diff.len() as u64);
    h.finish()
}

/// The difference from `m0` of the marking `current` (whose difference is `base`)
/// after firing `t`: `base` with the places `t` touches set to their new counts,
/// those equal to M0 dropped, sorted by place.
fn diff_after(
    m0: &[u32],
    current: &[u32],
    base: &[(u32, u32)],
    t: &crate::net::Transition,
    out: &mut Vec<(u32, u32)>,
) {
    let mut touched: Vec<(u32, u32)> = Vec::with_capacity(t.pre.len() + t.post.len());
    for &(p, _) in t.pre.iter().chain(&t.post) {
        let q = p.0 as u32;
        if touched.iter().any(|&(r, _)| r == q) {
            continue;
        }
        let mut n = current.get(p.0).copied().unwrap_or(0);
        for &(pp, w) in &t.pre {
            if pp == p {
                n -= w;
            }
        }
        for &(pp, w) in &t.post {
            if pp == p {
                n += w;
            }
        }
        touched.push((q, n));
    }
    touched.sort_unstable();
    out.clear();
    let (mut a, mut b) = (0, 0);
    let keep = |out: &mut Vec<(u32, u32)>, (p, n): (u32, u32)| {
        if m0.get(p as usize).copied() != Some(n) {
            out.push((p, n));
        }
    };
    while a < base.len() || b < touched.len() {
        match (base.get(a), touched.get(b)) {
            (Some(&x), Some(&y)) if x.0 == y.0 => {
                keep(out, y);
                a += 1;
                b += 1;
            }
            (Some(&x), Some(&y)) if x.0 < y.0 => {
                out.push(x);
                a += 1;
            }
            (Some(_), Some(&y)) => {
                keep(out, y);
                b += 1;
            }
            (Some(&x), None) => {
                out.push(x);
                a += 1;
            }
            (None, Some(&y)) => {
                keep(out, y);
                b += 1;
            }
            (None, None) => break,
        }
    }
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

        let m0v = m0.as_slice().to_vec();
        let mut g = ReachabilityGraph {
            m0: m0v.clone(),
            diff: Vec::new(),
            diff_start: vec![0, 0],
            dense: OnceLock::new(),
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

        // The transitions enabled at M0: at any marking, a transition none of whose
        // input places changed is enabled exactly when it is at M0.
        let at_m0: Vec<usize> = (0..transitions.len())
            .filter(|&t| {
                transitions
                    .get(t)
                    .is_some_and(|tr| self.block_of(&m0v, tr).is_none())
            })
            .collect();
        let mut stamp = vec![usize::MAX; transitions.len()];
        let mut candidates: Vec<usize> = Vec::new();
        // Marking i as a whole vector: M0 with its difference applied, undone after.
        let mut current: Vec<u32> = m0v.clone();
        let mut base: Vec<(u32, u32)> = Vec::new();
        let mut next: Vec<(u32, u32)> = Vec::new();
        let mut i = 0;
        'search: while i < g.len() {
            base.clear();
            base.extend_from_slice(g.diff_of(i));
            for &(p, n) in &base {
                if let Some(slot) = current.get_mut(p as usize) {
                    *slot = n;
                }
            }
            candidates.clear();
            let mut consider = |t: usize, candidates: &mut Vec<usize>| {
                if let Some(s) = stamp.get_mut(t) {
                    if *s != i {
                        *s = i;
                        candidates.push(t);
                    }
                }
            };
            for &t in sources.iter().chain(&at_m0) {
                consider(t, &mut candidates);
            }
            for &(p, n) in &base {
                if n == 0 {
                    continue;
                }
                for &t in consumers.get(p as usize).map(Vec::as_slice).unwrap_or(&[]) {
                    consider(t, &mut candidates);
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
                diff_after(&m0v, &current, &base, tr, &mut next);
                let to = match g.find(&next) {
                    Some(j) => j,
                    None => {
                        if g.len() >= max_markings {
                            g.truncated_at = Some(max_markings);
                            let start = g.out_start.get(i).copied().unwrap_or(0);
                            g.edges.truncate(start);
                            break 'search;
                        }
                        let j = g.len();
                        g.diff.extend_from_slice(&next);
                        g.diff_start.push(g.diff.len());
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
            for &(p, _) in &base {
                if let (Some(slot), Some(&was)) = (current.get_mut(p as usize), m0v.get(p as usize))
                {
                    *slot = was;
                }
            }
            g.out_start.push(g.edges.len());
            i += 1;
            g.expanded = i;
        }
        Ok(g)
    }
}

impl ReachabilityGraph {
    /// The difference of marking `i` from M0 (empty for M0 and out of range).
    fn diff_of(&self, i: usize) -> &[(u32, u32)] {
        match (self.diff_start.get(i), self.diff_start.get(i + 1)) {
            (Some(&a), Some(&b)) => self.diff.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// Indexes marking `j` (the last one pushed) by its hash.
    fn remember(&mut self, j: usize) {
        let h = diff_hash(self.diff_of(j));
        let older = self.index.insert(h, j);
        self.same_hash.push(older.unwrap_or(usize::MAX));
    }

    /// The index of the marking with this difference from M0, if it was reached.
    fn find(&self, diff: &[(u32, u32)]) -> Option<usize> {
        let mut j = *self.index.get(&diff_hash(diff))?;
        loop {
            if self.diff_of(j) == diff {
                return Some(j);
            }
            j = *self.same_hash.get(j)?;
            if j == usize::MAX {
                return None;
            }
        }
    }

    /// Marking `i` as a whole vector.
    fn build(&self, i: usize) -> Marking {
        let mut tokens = self.m0.clone();
        for &(p, n) in self.diff_of(i) {
            if let Some(slot) = tokens.get_mut(p as usize) {
                *slot = n;
            }
        }
        Marking::new(tokens)
    }

    /// Reachable markings in discovery order; index 0 is M0. Built as whole vectors on
    /// the first call (markings x places of memory): [`tokens`](Self::tokens) and
    /// [`for_each_marking`](Self::for_each_marking) read a large graph without that.
    pub fn markings(&self) -> &[Marking] {
        self.dense
            .get_or_init(|| (0..self.len()).map(|i| self.build(i)).collect())
    }

    /// The marking with this index (see [`markings`](Self::markings)).
    pub fn marking(&self, index: usize) -> Option<&Marking> {
        self.markings().get(index)
    }

    /// Tokens of `place` in marking `index`, without building whole markings.
    pub fn tokens(&self, index: usize, place: crate::net::PlaceId) -> Option<u32> {
        if index >= self.len() {
            return None;
        }
        let d = self.diff_of(index);
        match d.binary_search_by_key(&(place.0 as u32), |&(p, _)| p) {
            Ok(k) => d.get(k).map(|&(_, n)| n),
            Err(_) => self.m0.get(place.0).copied(),
        }
    }

    /// Calls `f` with each marking in discovery order, through one reused vector
    /// (no whole copy of the graph's markings is made); stops when `f` returns false.
    pub fn for_each_marking(&self, mut f: impl FnMut(usize, &Marking) -> bool) {
        let mut m = Marking::new(self.m0.clone());
        for i in 0..self.len() {
            let d = self.diff_of(i);
            for &(p, n) in d {
                let _ = m.set(crate::net::PlaceId(p as usize), n);
            }
            let go_on = f(i, &m);
            for &(p, _) in d {
                let was = self.m0.get(p as usize).copied().unwrap_or(0);
                let _ = m.set(crate::net::PlaceId(p as usize), was);
            }
            if !go_on {
                return;
            }
        }
    }

    /// `(place, tokens)` pairs stored for all markings (their differences from M0):
    /// the graph's marking memory, which grows with what the firings change, not with
    /// the places.
    pub fn stored_entries(&self) -> usize {
        self.diff.len()
    }

    /// Index of a marking, if it was reached.
    pub fn index_of(&self, marking: &Marking) -> Option<usize> {
        if marking.len() != self.m0.len() {
            return None;
        }
        let diff: Vec<(u32, u32)> = marking
            .as_slice()
            .iter()
            .zip(&self.m0)
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(p, (&a, _))| (p as u32, a))
            .collect();
        self.find(&diff)
    }

    /// Number of markings found.
    pub fn len(&self) -> usize {
        self.diff_start.len().saturating_sub(1)
    }

    /// Never true: M0 is always in the graph. Provided for API symmetry.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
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
        self.for_each_marking(|i, m| {
            let style = if self.is_expanded(i) {
                ""
            } else {
                ", style=dashed"
            };
            s.push_str(&format!(
                "  m{i} [label=\"M{i}: {}\"{style}];\n",
                crate::dot::escape(&net.describe_marking(m))
            ));
            true
        });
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
