//! `plan.json`: one plan with what a viewer needs to draw it (`autopark plan`, and the
//! Python package's `plan(...).to_dict()`).

use crate::collision::World;
use crate::io::run_record::{SegmentRecord, VehicleRecord, WorldRecord};
use crate::model::scenario::Scenario;
use crate::planning::optimiser::Plan;
use serde::{Deserialize, Serialize};

/// The chosen plan with what a viewer needs to draw it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanFile {
    /// Target space id.
    pub space: String,
    /// The kernel's transitions of the chosen route.
    pub route: Vec<String>,
    /// D, metres.
    pub length_m: f64,
    /// N_g.
    pub gear_changes: usize,
    /// Sum |phi| over samples every 0.5 m, radians.
    pub steer_sum_rad: f64,
    /// Eq. 11 fitness within the final population.
    pub fitness: f64,
    /// The path: gear and poses `[x, y, theta]` per segment.
    pub segments: Vec<SegmentRecord>,
    /// The car.
    pub vehicle: VehicleRecord,
    /// Obstacles, occupied spaces included.
    pub world: WorldRecord,
}

impl PlanFile {
    /// The record of `plan`, planned on `sc` among `world`'s obstacles.
    pub fn new(plan: &Plan, sc: &Scenario, world: &World) -> PlanFile {
        PlanFile {
            space: plan.space.clone(),
            route: plan.route.clone(),
            length_m: plan.objectives.length_m,
            gear_changes: plan.objectives.gear_changes,
            steer_sum_rad: plan.objectives.steer_sum_rad,
            fitness: plan.fitness,
            segments: SegmentRecord::from_path(&plan.path, 1),
            vehicle: VehicleRecord::from(&sc.vehicle),
            world: WorldRecord::from(world),
        }
    }
}
