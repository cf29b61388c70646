//! A move of the lot net: what one transition means for the car (its kind, gear, places
//! and the shape of its piece of path), apart from the geometry that finds the moves
//! ([`super::lot_geometry`], [`super::junction`]).

use super::local_net::ManoeuvreKind;
use crate::manoeuvre::quintic::Quintic;
use crate::model::path::{Gear, Segment};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// Sample spacing of the pieces of path that are checked, metres.
pub const SPACING_M: f64 = 0.05;

/// A place of the lot net, by what it stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Node {
    /// The car in a cell of the aisle (index into [`AisleGrid::cells`]).
    Cell(usize),
    /// The car in space k's ready-for-parking region (index into the scenario's spaces).
    Ready(usize),
    /// The car parked in space k.
    Parked(usize),
    /// The car off the aisle's cells, or in one but heading across the aisle: where
    /// the paper's moves cannot start and only a `connect_k` transition leads on.
    Off,
}

/// What a transition of the lot net does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum MoveKind {
    /// One of the paper's six manoeuvres between two cells.
    Move(ManoeuvreKind),
    /// A manoeuvre of that shape from a cell into a ready-for-parking region.
    Approach(ManoeuvreKind),
    /// The space's parking manoeuvre, from its ready-for-parking region.
    Park,
    /// A free-space path (hybrid A*) from where the car is to RFP_k, or straight to
    /// PG_k: added by [`Kernel::connect`](super::Kernel::connect) only when the search
    /// found one.
    Connect,
    /// A turn at a junction, from a cell of one aisle to a cell of another
    /// ([`super::junction`]).
    Turn,
}

impl MoveKind {
    /// `T1`..`T6` for moves and approaches, `park` for parking, `connect` for
    /// free-space connections.
    pub fn label(self) -> &'static str {
        match self {
            MoveKind::Move(k) | MoveKind::Approach(k) => k.label(),
            MoveKind::Park => "park",
            MoveKind::Connect => "connect",
            MoveKind::Turn => "turn",
        }
    }
}

/// The shape of a piece of path, enough to rebuild it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A straight line of this length from the start pose, in the move's gear.
    Line {
        /// Length, metres.
        length_m: f64,
    },
    /// The Eq. 6 quintic from the start pose to the end pose, in the end pose's frame.
    Quintic(Quintic),
    /// The space's own parking manoeuvre (rebuilt by `regions::Manoeuvre`).
    Park,
    /// A planned free-space path, kept with the connection that added the transition
    /// (see [`Connection`](super::Connection)).
    Planned,
    /// Line, arc, line from the start pose: a junction's turn.
    Fillet(crate::manoeuvre::fillet::Fillet),
}

/// One feasible manoeuvre between two places.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LotMove {
    /// What it is.
    pub kind: MoveKind,
    /// Gear it is driven in (reverse for parking: the space's manoeuvre starts backing).
    pub gear: Gear,
    /// Place left.
    pub from: Node,
    /// Place reached.
    pub to: Node,
    /// Rear-axle pose it starts from (the cell's centre pose; for parking, the end of
    /// the approach is not known here, so this is the space's goal pose too).
    pub start: Pose,
    /// Rear-axle pose it ends at: the waypoint an optimiser rebuilds the path through.
    pub end: Pose,
    /// How to rebuild the piece of path.
    pub shape: Shape,
}

impl LotMove {
    /// The piece of path, sampled `spacing_m` apart; `None` for parking, whose path
    /// depends on where the approach ended (use `regions::Manoeuvre`).
    pub fn segment(&self, spacing_m: f64) -> Option<Segment> {
        match self.shape {
            Shape::Line { length_m } => {
                Some(Segment::line(self.start, length_m, self.gear, spacing_m))
            }
            Shape::Quintic(q) => Some(q.segment(&self.end, spacing_m)),
            Shape::Fillet(f) => Some(f.segment(spacing_m)),
            Shape::Park | Shape::Planned => None,
        }
    }
}
