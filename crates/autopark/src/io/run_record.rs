//! What `run.json` holds: the records of a run, a plan and its steps. Plain data,
//! serialised in a stable order; built from the domain's types by the `From` impls here.

use crate::control::StepRecord;
use crate::model::path::{Gear, Path};
use crate::model::space::Space;
use crate::model::vehicle::Vehicle;
use crate::model::world::World;
use crate::planning::optimiser::{GenerationRecord, Plan};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Within tolerance inside a free space.
    Parked,
    /// Gave up, with a reason.
    Failed,
    /// Ran out of simulated time.
    Timeout,
}

/// One event as it happened.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// Time, s.
    pub t: f64,
    /// `occupy`, `obstacle`, `replan`, `parked`, `failed`.
    pub kind: String,
    /// What, in words.
    pub detail: String,
}

/// The vehicle as `run.json` reports it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleRecord {
    /// Length, m.
    pub length: f64,
    /// Width, m.
    pub width: f64,
    /// Wheelbase, m.
    pub wheelbase: f64,
    /// Front overhang, m.
    pub front_overhang: f64,
    /// Rear overhang, m.
    pub rear_overhang: f64,
    /// Steering limit, degrees.
    pub phi_max_deg: f64,
}

/// Obstacles as they stood at the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldRecord {
    /// Every obstacle polygon (occupied spaces included) as `[x, y]` vertices.
    pub obstacles: Vec<Vec<[f64; 2]>>,
}

/// One plan made during the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanRecord {
    /// Time it was made, s.
    pub t: f64,
    /// Target space.
    pub space: String,
    /// Route transitions.
    pub route: Vec<String>,
    /// D, m.
    pub length_m: f64,
    /// N_g.
    pub gear_changes: usize,
    /// Sum |phi|, rad.
    pub steer_sum_rad: f64,
    /// Fitness.
    pub fitness: f64,
    /// Segments: gear and poses `[x, y, theta]`.
    pub segments: Vec<SegmentRecord>,
    /// GA history.
    pub history: Vec<GenerationRecord>,
    /// Planning wall time, ms.
    pub plan_ms: f64,
}

/// A segment of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentRecord {
    /// Gear.
    pub gear: Gear,
    /// Poses `[x, y, theta]`.
    pub poses: Vec<[f64; 3]>,
}

impl SegmentRecord {
    /// The segments of a path, poses thinned to one every `every` samples (ends kept).
    pub fn from_path(path: &Path, every: usize) -> Vec<SegmentRecord> {
        path.segments
            .iter()
            .map(|s| {
                let n = s.points.len();
                SegmentRecord {
                    gear: s.gear,
                    poses: s
                        .points
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % every.max(1) == 0 || *i + 1 == n)
                        .map(|(_, p)| [p.pose.x, p.pose.y, p.pose.theta])
                        .collect(),
                }
            })
            .collect()
    }
}

/// One simulation step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimStep {
    /// Time, s.
    pub t: f64,
    /// Rear-axle x, m.
    pub x: f64,
    /// Rear-axle y, m.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
    /// Steering, rad.
    pub phi: f64,
    /// Speed, m/s.
    pub v: f64,
    /// Gear.
    pub gear: Gear,
    /// Index of the plan being driven.
    pub plan: usize,
    /// Index of the segment of that plan being driven (past the plan's segments: an
    /// end correction).
    pub segment: usize,
    /// Distance to the steering goal, m.
    pub d_e: f64,
    /// u1, rad.
    pub u1: f64,
    /// u2, rad.
    pub u2: f64,
}

/// The kernel's marking at a time: tokens by place name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarkingRecord {
    /// Time, s.
    pub t: f64,
    /// Tokens by place.
    pub tokens: BTreeMap<String, u32>,
}

/// Everything a run did: what `run.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Scenario name.
    pub scenario: String,
    /// How it ended.
    pub outcome: Outcome,
    /// Why it failed or timed out (empty when parked).
    pub reason: String,
    /// The space parked in (or last targeted).
    pub space: Option<String>,
    /// Re-plans after the first plan.
    pub replans: usize,
    /// Gear changes driven (runs of one gear over the whole run).
    pub gear_changes: usize,
    /// Distance driven, m.
    pub length_m: f64,
    /// Steps whose footprint touched an obstacle.
    pub collisions: usize,
    /// Times the safety guard stopped the car because its motion ahead would touch: each
    /// is an incident the planner and controller did not avoid on their own.
    pub guard_stops: usize,
    /// Steps whose motion to the next step touched an obstacle (swept, not only sampled).
    pub touching_motions: usize,
    /// Times the car's stop or steering at standstill was cut short by the tracker's 20 s
    /// cap and it drove on (a safety net against a car that never settles: counted).
    #[serde(default)]
    pub rest_caps: usize,
    /// Final distance from the goal, m.
    pub final_error_m: f64,
    /// Final heading error, degrees.
    pub final_error_deg: f64,
    /// Events as they happened.
    pub events: Vec<EventRecord>,
    /// The vehicle.
    pub vehicle: VehicleRecord,
    /// The obstacles at the end.
    pub world: WorldRecord,
    /// Space outlines by id, with their occupancy at the end.
    pub spaces: Vec<SpaceRecord>,
    /// Every plan, in order (the last one is the one driven to the end).
    pub plans: Vec<PlanRecord>,
    /// The kernel's marking each time it changed.
    pub markings: Vec<MarkingRecord>,
    /// Every step.
    pub steps: Vec<SimStep>,
    /// Wall time of the whole run, ms.
    pub wall_ms: f64,
}

/// A space in the record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpaceRecord {
    /// Id.
    pub id: String,
    /// Corners `[x, y]`.
    pub corners: Vec<[f64; 2]>,
    /// Occupied at the end.
    pub occupied: bool,
    /// When it became occupied during the run, s.
    pub occupied_at_s: Option<f64>,
}

impl From<&Vehicle> for VehicleRecord {
    fn from(v: &Vehicle) -> Self {
        VehicleRecord {
            length: v.length,
            width: v.width,
            wheelbase: v.wheelbase,
            front_overhang: v.front_overhang,
            rear_overhang: v.rear_overhang,
            phi_max_deg: v.phi_max_rad.to_degrees(),
        }
    }
}

impl From<&World> for WorldRecord {
    fn from(w: &World) -> Self {
        WorldRecord {
            obstacles: w
                .obstacles
                .iter()
                .map(|o| o.polygon.vertices().iter().map(|v| [v.x, v.y]).collect())
                .collect(),
        }
    }
}

impl PlanRecord {
    /// A GA plan made at `t`, its poses thinned to every fourth sample.
    pub fn from_plan(t: f64, plan: &Plan, plan_ms: f64) -> PlanRecord {
        PlanRecord {
            t,
            space: plan.space.clone(),
            route: plan.route.clone(),
            length_m: plan.objectives.length_m,
            gear_changes: plan.objectives.gear_changes,
            steer_sum_rad: plan.objectives.steer_sum_rad,
            fitness: plan.fitness,
            segments: SegmentRecord::from_path(&plan.path, 4),
            history: plan.history.clone(),
            plan_ms,
        }
    }
}

impl SimStep {
    /// A controller step at run time `t` (the step's own time is from the start of its
    /// drive), on segment `segment` of plan `plan`.
    pub fn from_step(st: &StepRecord, t: f64, plan: usize, segment: usize) -> SimStep {
        SimStep {
            t,
            x: st.pose.x,
            y: st.pose.y,
            theta: st.pose.theta,
            phi: st.phi_rad,
            v: st.v_mps,
            gear: st.gear,
            plan,
            segment,
            d_e: st.d_e_m,
            u1: st.u1_rad,
            u2: st.u2_rad,
        }
    }
}

impl SpaceRecord {
    /// A space's outline with its occupancy at the end of a run.
    pub fn new(space: &Space, occupied: bool, occupied_at_s: Option<f64>) -> SpaceRecord {
        SpaceRecord {
            id: space.id.clone(),
            corners: space.corners().iter().map(|c| [c.x, c.y]).collect(),
            occupied,
            occupied_at_s,
        }
    }
}
