//! The seam of a live run: what the closed loop asks of a clock and the lot's sensors
//! (`live.rs` runs it). No network or clock here: `autopark serve` implements it over
//! MQTT, a test may implement it with a script.

use crate::io::run_record::{EventRecord, MarkingRecord, PlanRecord};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

pub use crate::model::space_state::SpaceState;

/// One space's new state.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SpaceChange {
    /// Space id (a space of the scenario; the feed drops others).
    pub space: String,
    /// Its state now.
    pub state: SpaceState,
}

/// The feed's answer at a step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tick {
    /// Changes since the last tick, in arrival order.
    pub changes: Vec<SpaceChange>,
    /// The link to the sensors is down: the car must stop until it returns.
    pub link_lost: bool,
}

/// The clock and the sensors of a live run (a message broker in `autopark serve`).
pub trait LiveFeed {
    /// The replay reached the step at simulated `t_s` with the car at `pose`, moving at
    /// `v_mps`: wait until it is due, then say what changed.
    fn tick(&mut self, t_s: f64, pose: Pose, v_mps: f64) -> Tick;
    /// A plan was made at `t_s` (the first, or a re-plan); `taken` is the space whose
    /// taking cut the drive before it, if that is why the car planned again.
    fn planned(&mut self, t_s: f64, plan: &PlanRecord, taken: Option<&str>);
    /// The car stands at `t_s` because the link is down: wait until it returns, and say
    /// the simulated time at which the car may go on, or `None` to give up.
    fn wait_for_link(&mut self, t_s: f64) -> Option<f64>;
    /// What the run recorded since the last call, in order: the kernel's markings and
    /// the run's events (what a live view shows besides the car; `run.json` has them
    /// all at the end). Told before each tick and plan, and once when the run ends. By
    /// default ignored.
    fn recorded(&mut self, _markings: &[MarkingRecord], _events: &[EventRecord]) {}
}
