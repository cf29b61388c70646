//! Firing sequences from M0 to target markings, read off the reachability graph.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::finding::Finding;
use crate::marking::Marking;
use crate::net::TransitionId;
use crate::reachability::ReachabilityGraph;

/// A firing sequence M0 -t1-> M1 -t2-> ... -tn-> Mn through a reachability graph.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FiringSequence {
    /// The transitions fired, in order.
    pub transitions: Vec<TransitionId>,
    /// Indices (into [`ReachabilityGraph::markings`]) of the visited markings,
    /// starting with M0 = 0; one more than `transitions`.
    pub markings: Vec<usize>,
}

impl FiringSequence {
    /// Number of firings.
    pub fn len(&self) -> usize {
        self.transitions.len()
    }

    /// True for the empty sequence (M0 itself is a target).
    pub fn is_empty(&self) -> bool {
        self.transitions.is_empty()
    }

    /// Index of the marking reached.
    pub fn end(&self) -> usize {
        self.markings.last().copied().unwrap_or(0)
    }

    /// The Parikh vector sigma: how many times each transition fires, so that the
    /// marking reached is M0 + W sigma (the state equation).
    pub fn parikh(&self, transition_count: usize) -> Vec<u32> {
        let mut v = vec![0u32; transition_count];
        for t in &self.transitions {
            if let Some(slot) = v.get_mut(t.index()) {
                *slot = slot.saturating_add(1);
            }
        }
        v
    }
}

impl ReachabilityGraph {
    fn path_to(&self, end: usize) -> FiringSequence {
        let mut transitions = Vec::new();
        let mut markings = vec![end];
        let mut at = end;
        while let Some((from, t)) = self.parent(at) {
            transitions.push(t);
            markings.push(from);
            at = from;
        }
        transitions.reverse();
        markings.reverse();
        FiringSequence {
            transitions,
            markings,
        }
    }

    /// The shortest firing sequence from M0 to a marking satisfying `target`;
    /// among equally short ones the lexicographically first by transition index.
    ///
    /// Breadth-first discovery order is exactly that order, so this is the first
    /// target marking in [`markings`](Self::markings), traced back through
    /// [`parent`](Self::parent). `exact` is false only when the graph is truncated
    /// and the answer (or its absence) could change with the unexplored markings.
    pub fn shortest_sequence(
        &self,
        target: impl Fn(&Marking) -> bool,
    ) -> Finding<Option<FiringSequence>> {
        let exact_depth = self.exact_depth();
        let mut first = None;
        self.for_each_marking(|i, m| {
            if target(m) {
                first = Some(i);
            }
            first.is_none()
        });
        match first {
            Some(i) => Finding {
                value: Some(self.path_to(i)),
                exact: self.depth(i).is_some_and(|d| d <= exact_depth),
            },
            None => Finding {
                value: None,
                exact: self.is_complete(),
            },
        }
    }

    /// Every simple firing sequence (no marking visited twice) of at most
    /// `max_len` firings from M0 that ends at its first marking satisfying
    /// `target` (a sequence is not continued past a target).
    ///
    /// Sorted by length, then lexicographically by transition index. The search is
    /// pruned with each marking's distance to the nearest target, so it only walks
    /// branches that can still arrive in time; the number of sequences itself can
    /// still grow exponentially with `max_len`. `exact` is false when the graph is
    /// truncated.
    pub fn simple_sequences(
        &self,
        target: impl Fn(&Marking) -> bool,
        max_len: usize,
    ) -> Finding<Vec<FiringSequence>> {
        let n = self.len();
        let mut is_target: Vec<bool> = Vec::with_capacity(n);
        self.for_each_marking(|_, m| {
            is_target.push(target(m));
            true
        });

        // Distance (in firings) from each marking to the nearest target, by a
        // multi-source BFS on reversed edges.
        let mut reverse: Vec<Vec<usize>> = vec![Vec::new(); n];
        for e in self.edges() {
            if let Some(list) = reverse.get_mut(e.to) {
                list.push(e.from);
            }
        }
        let mut dist = vec![usize::MAX; n];
        let mut queue = VecDeque::new();
        for (i, &t) in is_target.iter().enumerate() {
            if t {
                if let Some(d) = dist.get_mut(i) {
                    *d = 0;
                }
                queue.push_back(i);
            }
        }
        while let Some(i) = queue.pop_front() {
            let d = dist.get(i).copied().unwrap_or(usize::MAX);
            for &j in reverse.get(i).map(Vec::as_slice).unwrap_or(&[]) {
                if let Some(dj) = dist.get_mut(j) {
                    if *dj == usize::MAX {
                        *dj = d + 1;
                        queue.push_back(j);
                    }
                }
            }
        }

        let mut found = Vec::new();
        let reachable_in_time = |i: usize, used: usize| {
            dist.get(i)
                .is_some_and(|&d| d != usize::MAX && used + d <= max_len)
        };
        if is_target.first().copied().unwrap_or(false) {
            found.push(FiringSequence {
                transitions: Vec::new(),
                markings: vec![0],
            });
        } else if n > 0 && reachable_in_time(0, 0) {
            // Iterative DFS over non-target markings: (marking, next edge cursor).
            let mut on_path = vec![false; n];
            let mut stack: Vec<(usize, usize)> = vec![(0, 0)];
            let mut transitions: Vec<TransitionId> = Vec::new();
            let mut markings: Vec<usize> = vec![0];
            if let Some(f) = on_path.get_mut(0) {
                *f = true;
            }
            while let Some(top) = stack.last_mut() {
                let (node, cursor) = *top;
                match self.successors(node).get(cursor) {
                    Some(&e) => {
                        top.1 += 1;
                        let used = transitions.len() + 1;
                        if on_path.get(e.to).copied().unwrap_or(true)
                            || !reachable_in_time(e.to, used)
                        {
                            continue;
                        }
                        transitions.push(e.transition);
                        markings.push(e.to);
                        if is_target.get(e.to).copied().unwrap_or(false) {
                            found.push(FiringSequence {
                                transitions: transitions.clone(),
                                markings: markings.clone(),
                            });
                            transitions.pop();
                            markings.pop();
                        } else {
                            if let Some(f) = on_path.get_mut(e.to) {
                                *f = true;
                            }
                            stack.push((e.to, 0));
                        }
                    }
                    None => {
                        stack.pop();
                        if let Some(f) = on_path.get_mut(node) {
                            *f = false;
                        }
                        if !stack.is_empty() {
                            transitions.pop();
                            markings.pop();
                        }
                    }
                }
            }
        }
        found.sort_by(|a, b| {
            a.len()
                .cmp(&b.len())
                .then_with(|| a.transitions.cmp(&b.transitions))
                .then_with(|| a.markings.cmp(&b.markings))
        });
        Finding {
            value: found,
            exact: self.is_complete(),
        }
    }
}
