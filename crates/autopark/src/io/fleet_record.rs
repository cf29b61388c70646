//! `run.json` of a fleet run (many cars, [`crate::sim::fleet`]): per car its outcome,
//! space, waiting time, re-plans, gear runs, length and contacts; the deadlocks; the
//! policy; who held which resource over time; every car's steps. Every map is a
//! `BTreeMap` and every list in a fixed order, so the same seed gives the same file.

use crate::io::run_record::EventRecord;
use crate::kernel::reservation::Policy;
use crate::model::path::Gear;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How a car's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CarOutcome {
    /// Parked in its space.
    Parked,
    /// Left the lot.
    Left,
    /// Stuck in a deadlock (no car could move).
    Deadlock,
    /// Not done by the time limit.
    Timeout,
    /// No plan (no free space reachable, or re-plans used up).
    Failed,
    /// Its time had not come when the run ended.
    NotStarted,
}

/// One car in `run.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CarRecord {
    /// Id.
    pub id: String,
    /// Outcome.
    pub outcome: CarOutcome,
    /// Why, when not done.
    pub reason: String,
    /// The space parked in, or left.
    pub space: Option<String>,
    /// Time from its arrival (or departure time) to being granted, plus time blocked
    /// on its route, s.
    pub waited_s: f64,
    /// Plans after the first.
    pub replans: usize,
    /// Gear runs driven (N_g).
    pub gear_changes: usize,
    /// Path length driven, m.
    pub length_m: f64,
    /// Simulated steps at which its footprint touched another car or the static world.
    pub collisions: usize,
    /// Of those, steps touching another car.
    pub car_contacts: usize,
    /// When it asked to move, s.
    pub arrive_s: f64,
    /// When it parked or left, s.
    pub done_s: Option<f64>,
    /// A leaving car whose way out (its last plan) went through the lot net's cells,
    /// hybrid A* having found none (`sim::fleet_plan::through_cells`); absent when false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub out_through_cells: bool,
}

/// Who holds which resource from time `t` on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeldRecord {
    /// Time, s.
    pub t: f64,
    /// Held resource place -> car id (a free resource is absent).
    pub held: BTreeMap<String, String>,
}

/// One car at one simulated step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FleetStep {
    /// Time, s.
    pub t: f64,
    /// Car id.
    pub car: String,
    /// Rear-axle x, m.
    pub x: f64,
    /// Rear-axle y, m.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
    /// Speed, m/s (negative in reverse, zero standing).
    pub v: f64,
    /// Gear.
    pub gear: Gear,
}

/// The fleet's `run.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FleetRecord {
    /// Scenario name.
    pub scenario: String,
    /// The reservation policy.
    pub policy: Policy,
    /// Every car parked or left, with no contact.
    pub all_done: bool,
    /// Deadlocks detected (0 or 1: the run ends at the first).
    pub deadlocks: usize,
    /// Contact steps summed over the cars.
    pub collisions: usize,
    /// Cars parked per hour, from the first arrival to the last car done.
    pub throughput_per_h: f64,
    /// Waiting time percentiles over the cars that asked to move, s.
    pub waited_p50_s: f64,
    /// 95th percentile.
    pub waited_p95_s: f64,
    /// Simulated time at the end, s.
    pub end_s: f64,
    /// The cars, in file order.
    pub cars: Vec<CarRecord>,
    /// Run events (grant, replan, parked, left, deadlock, failed).
    pub events: Vec<EventRecord>,
    /// The resource places, in the net's order.
    pub resources: Vec<String>,
    /// Holders over time, a record at each change.
    pub markings: Vec<HeldRecord>,
    /// Every moving car's steps, by time then car order.
    pub steps: Vec<FleetStep>,
    /// Wall time, ms (the one field that differs between runs of one seed).
    pub wall_ms: f64,
}

impl FleetRecord {
    /// The cars that went out through the kernel's cells because hybrid A* found no way
    /// out (the fallback, counted), in file order.
    pub fn out_through_cells(&self) -> Vec<&str> {
        self.cars
            .iter()
            .filter(|c| c.out_through_cells)
            .map(|c| c.id.as_str())
            .collect()
    }
}

/// The `q` quantile (0..=1) of `values` by nearest rank; 0 for none.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let rank = (q * v.len() as f64).ceil().max(1.0) as usize;
    v[rank.min(v.len()) - 1]
}
