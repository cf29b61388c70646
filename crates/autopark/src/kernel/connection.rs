//! Free-space connections: the kernel's `connect_k` transitions (issue 7).
//!
//! The paper's moves start in an aisle cell with the car heading along the aisle. A car
//! anywhere else (part-way into a space after an aborted manoeuvre, across the aisle,
//! facing the wrong way) has no move to fire. A connection is a path found by a
//! free-space planner (hybrid A*) from where the car is to a pose in RFP_k from which
//! the space's own manoeuvre enters, or straight to the goal pose in PG_k. The kernel
//! adds it to the net as one transition, and only when the planner found the path, so
//! decisions (which spaces are free, which routes exist) still come from the net.

use crate::model::path::{Gear, Path};
use serde::{Deserialize, Serialize};

/// Where a connection ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ConnectEnd {
    /// In RFP_k, at a pose the space's manoeuvre starts from; `park_k` follows.
    Ready,
    /// In PG_k, at the space's goal pose: the transition also takes the space's `Free`
    /// token, as `park_k` does.
    Parked,
}

/// A planned free-space path to one space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Connection {
    /// The space's id in the scenario.
    pub space: String,
    /// Where the path ends.
    pub end: ConnectEnd,
    /// The path, from the car's pose.
    pub path: Path,
}

impl Connection {
    /// The gear the path starts in: the kernel books a transition in one gear, and a
    /// connection's later gear runs are counted by the optimiser on the path itself.
    pub fn first_gear(&self) -> Gear {
        self.path.segments.first().map_or(Gear::Forward, |s| s.gear)
    }

    /// The transition's id: `connect_k`.
    pub fn transition_id(&self) -> String {
        format!("connect_{}", sanitise(&self.space))
    }
}

/// A space id made safe for a node id (letters, digits, `_`, `-`, `.`).
pub(crate) fn sanitise(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
