//! Behavioural properties read off a reachability graph: deadlocks, bounds,
//! dead transitions.
//!
//! All of them are exact only over a complete graph; over a truncated one each
//! answer says how far it can be trusted (see [`Finding`]).

use crate::finding::Finding;
use crate::net::{Net, TransitionId};
use crate::reachability::ReachabilityGraph;

impl ReachabilityGraph {
    /// Indices of the markings where no transition is enabled.
    ///
    /// Enabling is checked on `net` (the net the graph was built from), so the
    /// unexpanded markings of a truncated graph are judged correctly too. Every
    /// marking listed is a real reachable deadlock; `exact` (the list is all of
    /// them) requires a complete graph.
    pub fn deadlocks(&self, net: &Net) -> Finding<Vec<usize>> {
        let mut value = Vec::new();
        self.for_each_marking(|i, m| {
            let dead = if self.is_expanded(i) {
                self.successors(i).is_empty()
            } else {
                net.enabled(m).map(|e| e.is_empty()).unwrap_or(false)
            };
            if dead {
                value.push(i);
            }
            true
        });
        Finding {
            value,
            exact: self.is_complete(),
        }
    }

    /// The bound of each place: the most tokens it holds in any marking found.
    /// Over a truncated graph these are lower bounds (`exact` false).
    pub fn place_bounds(&self) -> Finding<Vec<u32>> {
        let mut bounds: Vec<u32> = Vec::new();
        self.for_each_marking(|i, m| {
            if i == 0 {
                bounds = m.as_slice().to_vec();
            }
            for (b, &n) in bounds.iter_mut().zip(m.as_slice()) {
                *b = (*b).max(n);
            }
            true
        });
        Finding {
            value: bounds,
            exact: self.is_complete(),
        }
    }

    /// Whether no place ever holds more than `k` tokens: `Some(false)` as soon as
    /// a marking found exceeds `k` (even in a truncated graph), `Some(true)` only
    /// over a complete graph, `None` when the explored part cannot tell.
    pub fn is_k_bounded(&self, k: u32) -> Option<bool> {
        let max = self.place_bounds().value.into_iter().max().unwrap_or(0);
        if max > k {
            Some(false)
        } else if self.is_complete() {
            Some(true)
        } else {
            None
        }
    }

    /// Transitions never enabled in any marking found (L0-dead transitions).
    ///
    /// A transition enabled somewhere in the graph is certainly not dead; the
    /// ones listed are dead for sure only over a complete graph (`exact`).
    pub fn dead_transitions(&self, net: &Net) -> Finding<Vec<TransitionId>> {
        let mut seen = vec![false; net.transition_count()];
        for e in self.edges() {
            if let Some(s) = seen.get_mut(e.transition.index()) {
                *s = true;
            }
        }
        self.for_each_marking(|i, m| {
            if !self.is_expanded(i) {
                for t in net.enabled(m).unwrap_or_default() {
                    if let Some(s) = seen.get_mut(t.index()) {
                        *s = true;
                    }
                }
            }
            true
        });
        let value = net
            .transitions()
            .filter(|(t, _)| !seen.get(t.index()).copied().unwrap_or(false))
            .map(|(t, _)| t)
            .collect();
        Finding {
            value,
            exact: self.is_complete(),
        }
    }
}
