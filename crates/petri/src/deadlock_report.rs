//! A deadlock verdict from a bounded reachability search, with its evidence.
//!
//! Structural checks ([`crate::CommonerReport`]) prove deadlock-freedom only in
//! one direction and for some nets; a search of the state space decides it for
//! any bounded net but may have to stop. This report keeps the three outcomes
//! apart so that "none found so far" is never read as "none": a complete graph
//! without dead markings, a dead marking with the firing sequence that reaches
//! it (a counterexample anyone can replay), or the bound reached with how much
//! was seen.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::SearchError;
use crate::marking::Marking;
use crate::net::{Net, TransitionId};
use crate::sequences::FiringSequence;

/// A firing sequence from M0 to a dead marking.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct DeadlockTrace {
    /// The transitions fired, in order.
    pub transitions: Vec<TransitionId>,
    /// Their ids, in the same order.
    pub labels: Vec<String>,
    /// The markings visited, M0 first and the dead marking last (one more than
    /// `transitions`).
    pub markings: Vec<Marking>,
    /// Whether no shorter sequence reaches a dead marking (certain when the
    /// dead marking lies within the depth the search covered completely).
    pub shortest: bool,
}

impl DeadlockTrace {
    /// The dead marking reached.
    pub fn dead_marking(&self) -> Option<&Marking> {
        self.markings.last()
    }
}

/// The outcome of [`Net::deadlock_report`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum DeadlockReport {
    /// The whole reachability graph was built and no marking in it is dead.
    NoDeadlock {
        /// Reachable markings (all of them).
        markings: usize,
    },
    /// A reachable dead marking, with a sequence leading to it.
    Deadlock {
        /// The shortest sequence found (the first dead marking in breadth-first
        /// order) to a dead marking.
        trace: DeadlockTrace,
        /// Dead markings among those explored.
        dead_markings: usize,
        /// Markings explored.
        explored: usize,
        /// Whether the graph was complete (then `dead_markings` is all of them).
        complete: bool,
    },
    /// The bound on markings was reached before the graph was complete, and
    /// none of the markings explored is dead.
    BoundReached {
        /// Markings explored (the bound).
        explored: usize,
    },
}

impl DeadlockReport {
    /// `Some(true)` for a deadlock found, `Some(false)` for a complete graph
    /// without one, `None` when the bound cut the search first.
    pub fn has_deadlock(&self) -> Option<bool> {
        match self {
            DeadlockReport::NoDeadlock { .. } => Some(false),
            DeadlockReport::Deadlock { .. } => Some(true),
            DeadlockReport::BoundReached { .. } => None,
        }
    }
}

impl fmt::Display for DeadlockReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeadlockReport::NoDeadlock { markings } => {
                write!(f, "no deadlock in the complete graph ({markings} markings)")
            }
            DeadlockReport::Deadlock {
                trace,
                dead_markings,
                explored,
                complete,
            } => {
                let seq = if trace.labels.is_empty() {
                    "(M0 itself)".to_string()
                } else {
                    trace.labels.join(" ")
                };
                let dead = trace
                    .dead_marking()
                    .map(ToString::to_string)
                    .unwrap_or_default();
                let scope = if *complete {
                    "complete graph"
                } else {
                    "explored"
                };
                write!(
                    f,
                    "deadlock found: {seq} -> {dead} ({dead_markings} dead of {explored} markings, {scope})"
                )
            }
            DeadlockReport::BoundReached { explored } => write!(
                f,
                "bound reached: {explored} markings explored, none dead so far"
            ),
        }
    }
}

impl Net {
    /// Explore the reachability graph from M0 up to `max_markings` markings and
    /// report a deadlock (with the shortest firing sequence to it found), its
    /// absence (complete graph) or the bound reached.
    ///
    /// A dead marking is one where no transition is enabled, capacities
    /// included, as in [`crate::ReachabilityGraph::deadlocks`].
    ///
    /// ```
    /// use petri::{DeadlockReport, Net};
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 1)?;
    /// let q = net.add_place("q", 0)?;
    /// let t = net.add_transition("t")?;
    /// net.add_arc_in(p, t, 1)?;
    /// net.add_arc_out(t, q, 1)?;
    /// let r = net.deadlock_report(100)?;
    /// assert_eq!(r.to_string(), "deadlock found: t -> (0, 1) (1 dead of 2 markings, complete graph)");
    /// assert_eq!(r.has_deadlock(), Some(true));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn deadlock_report(&self, max_markings: usize) -> Result<DeadlockReport, SearchError> {
        let g = self.reachability(&self.initial_marking(), max_markings)?;
        let dead = g.deadlocks(self);
        let Some(&first) = dead.value.first() else {
            return Ok(if g.is_complete() {
                DeadlockReport::NoDeadlock { markings: g.len() }
            } else {
                DeadlockReport::BoundReached { explored: g.len() }
            });
        };
        // The first dead marking in discovery order is the one the shortest
        // sequence reaches; trace it back through the search's parents.
        let found = g.shortest_sequence(|m| g.index_of(m) == Some(first));
        // `first` is in the graph, so a sequence is always found; the fallback
        // (M0 alone) only keeps this free of a panic path.
        let seq = found.value.unwrap_or(FiringSequence {
            transitions: Vec::new(),
            markings: vec![0],
        });
        let trace = DeadlockTrace {
            labels: seq
                .transitions
                .iter()
                .map(|&t| {
                    self.transition(t)
                        .map(|tr| tr.id().to_string())
                        .unwrap_or_default()
                })
                .collect(),
            transitions: seq.transitions,
            markings: seq
                .markings
                .iter()
                .filter_map(|&i| g.marking(i).cloned())
                .collect(),
            shortest: found.exact,
        };
        Ok(DeadlockReport::Deadlock {
            trace,
            dead_markings: dead.value.len(),
            explored: g.len(),
            complete: g.is_complete(),
        })
    }
}
