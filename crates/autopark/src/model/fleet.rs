//! Many cars in one lot (issue #15, "Many cars"): what each car of a scenario's `[[cars]]`
//! is asked to do. Plain data; the file form and its checks are in
//! [`crate::io::fleet_toml`], the simulation in [`crate::sim::fleet`].

use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// Most cars one scenario may hold: a bound on the input, far above what a single-aisle
/// lot can serve (each car is planned and simulated; 10^4 cars are hours of simulation).
pub const MAX_CARS: usize = 10_000;

/// What a car does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CarKind {
    /// Arrives at the gate at `start` (outside the lot until its route is granted) and
    /// parks in a free space the planner chooses.
    Park {
        /// The pose at which the car enters the lot.
        start: Pose,
    },
    /// Stands parked in `space` from the start and, from `arrive_s` on, drives to
    /// `exit`, where it leaves the lot.
    Leave {
        /// The space it stands in (occupied in the file).
        space: String,
        /// The pose at which it leaves the lot.
        exit: Pose,
    },
}

/// One car of a fleet scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CarTask {
    /// Unique id, used in every output.
    pub id: String,
    /// When the car asks to move, s: its arrival at the gate (`Park`) or its departure
    /// time (`Leave`, the file's `depart_s`).
    pub arrive_s: f64,
    /// What it does.
    pub kind: CarKind,
}

impl CarTask {
    /// Whether the car leaves (it starts parked).
    pub fn is_leaving(&self) -> bool {
        matches!(self.kind, CarKind::Leave { .. })
    }
}
