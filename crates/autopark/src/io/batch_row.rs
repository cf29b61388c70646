//! One row of `batch.csv`: a run of a batch, as the CSV writer and the summary read it.

use crate::io::run_record::{Outcome, RunRecord};
use serde::{Deserialize, Serialize};

/// One run of a batch: the CSV row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchRow {
    /// Run seed (reproduces the run with [`crate::sim::batch::variation`]'s inputs).
    pub seed: u64,
    /// `parked`, `failed` or `timeout`.
    pub outcome: Outcome,
    /// Why it failed (empty when parked).
    pub reason: String,
    /// Space parked in or last targeted.
    pub space: String,
    /// Re-plans.
    pub replans: usize,
    /// Gear changes driven.
    pub gear_changes: usize,
    /// Distance driven, m.
    pub length_m: f64,
    /// Steps in contact.
    pub collisions: usize,
    /// Safety-guard stops.
    pub guard_stops: usize,
    /// Steps whose motion touched.
    pub touching_motions: usize,
    /// Rests at standstill cut by the tracker's cap.
    #[serde(default)]
    pub rest_caps: usize,
    /// Final distance from the goal, m (NaN when the run never finished a drive).
    pub final_error_m: f64,
    /// Final heading error, degrees.
    pub final_error_deg: f64,
    /// Planning time summed over the run's plans, ms.
    pub plan_ms: f64,
}

impl BatchRow {
    /// The row of a run record.
    pub fn from_record(seed: u64, r: &RunRecord) -> BatchRow {
        BatchRow {
            seed,
            outcome: r.outcome,
            reason: r.reason.clone(),
            space: r.space.clone().unwrap_or_default(),
            replans: r.replans,
            gear_changes: r.gear_changes,
            length_m: r.length_m,
            collisions: r.collisions,
            guard_stops: r.guard_stops,
            touching_motions: r.touching_motions,
            rest_caps: r.rest_caps,
            final_error_m: r.final_error_m,
            final_error_deg: r.final_error_deg,
            plan_ms: r.plans.iter().fold(0.0, |a, p| a + p.plan_ms),
        }
    }
}
