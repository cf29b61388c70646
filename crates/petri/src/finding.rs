//! Results of analyses that may only be partial.

use serde::{Deserialize, Serialize};

/// A result computed over a reachability graph, with whether it is exact.
///
/// A graph cut off at its bound on markings only shows part of the state space:
/// what it finds is real (a deadlock found is a reachable deadlock), but what it
/// does not find may still exist. `exact` is true when the answer covers the
/// whole state space, normally because the graph is complete.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Finding<T> {
    /// The answer over the explored markings.
    pub value: T,
    /// True when the answer holds for the whole reachable state space.
    pub exact: bool,
}
