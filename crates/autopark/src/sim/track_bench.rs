//! Steering laws compared on the same paths and the same cars: for each seeded variation
//! of a lot (start pose, occupancy) the planner plans once, and every law drives that
//! plan on its own copy of the same plant (same seed, so the same sensor noise draws as
//! far as the drives coincide). No events and no re-planning: this measures tracking,
//! not the closed loop, so a difference between two rows is the laws' alone.
//!
//! Per law: parked within the tolerance (judged on the true pose at the plan's end),
//! runs in which the guard would have stopped the car (a driven motion that touched),
//! lateral deviation of the true rear axle from the reference (pooled over every step
//! of every run), final errors and the drive's simulated time.

use crate::collision::{Margins, ValidityChecker};
use crate::control::{
    track_path_near_obstacles, SteeringLaw, TrackOptions, TrackRun, TwoStageController,
};
use crate::kernel::routes::KernelRoutes;
use crate::kernel::Kernel;
use crate::model::lot_state::LotState;
use crate::model::path::{Path, Segment};
use crate::model::plant::PlantParams;
use crate::model::scenario::Scenario;
use crate::planning::optimiser::OptimiserConfig;
use crate::sim::batch::{
    apply, percentile, variation, wilson_95, BatchConfig, BatchError, CacheStore, CacheStrategy,
    MAX_RUNS,
};
use crate::sim::car::SimulatedCar;
use crate::sim::SimOptions;
use serde::{Deserialize, Serialize};

/// What to compare.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchConfig {
    /// Variations (each planned once, driven by every law).
    pub runs: usize,
    /// Seed; variation `i` draws from `(seed, i)` as a batch run does.
    pub seed: u64,
    /// The car.
    pub plant: PlantParams,
    /// The laws, in the table's order.
    pub laws: Vec<SteeringLaw>,
    /// Draw the start in the aisle (else the scenario's).
    pub random_start: bool,
    /// Occupancy probability (`None`: the scenario's).
    pub random_occupancy: Option<f64>,
}

/// One law on one variation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRun {
    /// Variation index.
    pub index: u64,
    /// The law.
    pub law: SteeringLaw,
    /// Whether a plan was found (the other fields are empty when not).
    pub planned: bool,
    /// Within 0.1 m / 2 deg at the end, on the true pose.
    pub parked: bool,
    /// Driven motions whose swept footprint touched (the guard would have stopped).
    pub touching_motions: usize,
    /// Lateral deviation of every driven step from its reference, metres.
    pub lateral_m: Vec<f64>,
    /// Final distance and heading error (degrees).
    pub final_error: (f64, f64),
    /// Simulated time of the drive, s.
    pub time_s: f64,
    /// For variation 0 only (the figure): the true rear-axle positions driven...
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub xy: Vec<[f64; 2]>,
    /// ...and the reference's.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reference_xy: Vec<[f64; 2]>,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LawSummary {
    /// The law.
    pub law: SteeringLaw,
    /// Variations with a plan.
    pub runs: usize,
    /// Parked within tolerance.
    pub parked: usize,
    /// 95 % Wilson interval of parked / runs.
    pub parked_95: [f64; 2],
    /// Runs in which the guard would have stopped the car.
    pub guard_stops: usize,
    /// Lateral deviation p50, p95, max over every step, metres.
    pub lateral_m: [f64; 3],
    /// Final position error p50, p95, metres.
    pub final_m: [f64; 2],
    /// Final heading error p50, p95, degrees.
    pub final_deg: [f64; 2],
    /// Drive time p50, s.
    pub time_s_p50: f64,
}

impl BenchConfig {
    /// Checks the sizes and the plant.
    pub fn validate(&self) -> Result<(), BatchError> {
        let bad = |field: &str, value: String, rule: &str| BatchError::Invalid {
            field: field.into(),
            value,
            rule: rule.into(),
        };
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(bad(
                "runs",
                self.runs.to_string(),
                "must lie in 1..=10000000",
            ));
        }
        if self.laws.is_empty() {
            return Err(bad("laws", "[]".into(), "must name at least one law"));
        }
        if let Some(p) = self.random_occupancy {
            if !(0.0..=1.0).contains(&p) {
                return Err(bad("random_occupancy", p.to_string(), "must lie in [0, 1]"));
            }
        }
        self.plant
            .check()
            .map_err(|(f, v, r)| bad(&format!("plant.{f}"), v.to_string(), r))
    }
}

/// Lateral distance of each driven step of `track` from its reference segment of `path`.
fn lateral(track: &TrackRun, path: &Path) -> Vec<f64> {
    let refs: Vec<&Segment> = path
        .segments
        .iter()
        .filter(|s| s.points.len() >= 2)
        .collect();
    track
        .segments
        .iter()
        .zip(refs)
        .flat_map(|(run, seg)| {
            run.steps
                .iter()
                .filter(|st| st.v_mps != 0.0)
                .map(|st| seg.distance_to(st.pose.position()))
        })
        .collect()
}

/// One variation planned once: its scenario, seed, plan, world and the footprint's
/// clearance along the plan (what the simulator hands the tracker).
struct Planned {
    sc: Scenario,
    seed: u64,
    path: Path,
    world: crate::model::world::World,
    clearance: Vec<Vec<f64>>,
}

/// What drawing and planning variations share: the batch draw, the caches, the kernel.
struct Variations {
    batch: BatchConfig,
    store: CacheStore,
    kernel: Option<Kernel>,
}

impl Variations {
    fn new(base: &Scenario, cfg: &BenchConfig) -> Self {
        Variations {
            batch: BatchConfig {
                runs: cfg.runs,
                seed: cfg.seed,
                random_start: cfg.random_start,
                random_occupancy: cfg.random_occupancy,
                ..BatchConfig::default()
            },
            store: CacheStore::new(base, CacheStrategy::default()),
            kernel: Kernel::new(base).ok(),
        }
    }

    /// Variation `i` (drawn as a batch run is) and its plan, if it has one.
    fn plan(&self, base: &Scenario, i: u64) -> Option<Planned> {
        let v = variation(base, &self.batch, i, self.kernel.as_ref());
        let sc = apply(base, &v, None);
        let mut source = KernelRoutes::new(&sc).ok()?;
        let lot = LotState::new(&sc);
        let world = lot.world(&sc);
        let mut ocfg = OptimiserConfig::from_scenario(&sc);
        ocfg.seed = v.seed;
        let plan = crate::planning::plan(
            &mut source,
            &sc,
            &world,
            &self.store,
            sc.start,
            lot.occupancy(),
            &ocfg,
        )
        .1
        .ok()?;
        let clearance = super::closed_loop::clearance_along(&sc, &world, &plan.path);
        Some(Planned {
            sc,
            seed: v.seed,
            path: plan.path,
            world,
            clearance,
        })
    }
}

/// Drives a planned variation with `law` on its own copy of the car `plant` (seeded by
/// the variation), as the simulator sets the tracker up.
fn drive(
    p: &Planned,
    law: SteeringLaw,
    plant: PlantParams,
    controller: &TwoStageController,
) -> Result<TrackRun, crate::control::ControllerError> {
    let mut opts = SimOptions::from_scenario(&p.sc);
    opts.set_plant(plant);
    opts.track.law = law;
    let track_opts: TrackOptions = opts.track;
    let mut car = SimulatedCar::in_lot(plant, p.seed, &p.sc);
    let mut ctrl = controller.clone();
    track_path_near_obstacles(
        &mut ctrl,
        &p.sc.driven_vehicle(),
        p.sc.start,
        &p.path,
        &track_opts,
        &mut car,
        Some(&p.clearance),
    )
}

/// Driven motions of `track` whose swept footprint touches the variation's world.
fn touching(p: &Planned, track: &TrackRun) -> usize {
    let guard = ValidityChecker::new(&p.sc.vehicle, &p.world, Margins::uniform(1e-3));
    let steps: Vec<_> = track.steps().collect();
    steps
        .windows(2)
        .filter(|w| {
            let piece = Segment::from_samples(w[0].gear, [(w[0].pose, 0.0), (w[1].pose, 0.0)]);
            guard.check_segment(&piece, 0).is_err()
        })
        .count()
}

/// Runs the comparison in parallel over the variations; rows in (variation, law) order.
pub fn run_bench(
    base: &Scenario,
    cfg: &BenchConfig,
    controller: &TwoStageController,
    on_done: &(dyn Fn() + Sync),
) -> Result<Vec<BenchRun>, BatchError> {
    use rayon::prelude::*;
    cfg.validate()?;
    let vars = Variations::new(base, cfg);
    let rows = (0..cfg.runs as u64)
        .into_par_iter()
        .flat_map_iter(|i| {
            let plan = vars.plan(base, i);
            let rows: Vec<BenchRun> = cfg
                .laws
                .iter()
                .map(|&law| {
                    let empty = BenchRun {
                        index: i,
                        law,
                        planned: false,
                        parked: false,
                        touching_motions: 0,
                        lateral_m: Vec::new(),
                        final_error: (f64::NAN, f64::NAN),
                        time_s: f64::NAN,
                        xy: Vec::new(),
                        reference_xy: Vec::new(),
                    };
                    let Some(plan) = &plan else { return empty };
                    match drive(plan, law, cfg.plant, controller) {
                        Ok(track) => BenchRun {
                            planned: true,
                            parked: track.reached_true,
                            touching_motions: touching(plan, &track),
                            lateral_m: lateral(&track, &plan.path),
                            final_error: (
                                track.final_distance_m,
                                track.final_heading_error_rad.to_degrees(),
                            ),
                            time_s: track.steps().last().map_or(0.0, |s| s.t),
                            xy: if i == 0 {
                                track.steps().map(|s| [s.pose.x, s.pose.y]).collect()
                            } else {
                                Vec::new()
                            },
                            reference_xy: if i == 0 {
                                plan.path
                                    .segments
                                    .iter()
                                    .flat_map(|s| s.points.iter())
                                    .map(|p| [p.pose.x, p.pose.y])
                                    .collect()
                            } else {
                                Vec::new()
                            },
                            ..empty
                        },
                        Err(_) => empty,
                    }
                })
                .collect();
            on_done();
            rows
        })
        .collect();
    Ok(rows)
}

/// The table: one row per law, in `laws` order.
pub fn summarise_bench(rows: &[BenchRun], laws: &[SteeringLaw]) -> Vec<LawSummary> {
    laws.iter()
        .map(|&law| {
            let mine: Vec<&BenchRun> = rows.iter().filter(|r| r.law == law && r.planned).collect();
            let parked = mine.iter().filter(|r| r.parked).count();
            let (lo, hi) = wilson_95(parked, mine.len());
            let lat: Vec<f64> = mine
                .iter()
                .flat_map(|r| r.lateral_m.iter().copied())
                .collect();
            let q = |v: &[f64], p: f64| percentile(v, p).unwrap_or(f64::NAN);
            let fm: Vec<f64> = mine.iter().map(|r| r.final_error.0).collect();
            let fd: Vec<f64> = mine.iter().map(|r| r.final_error.1).collect();
            let ts: Vec<f64> = mine.iter().map(|r| r.time_s).collect();
            LawSummary {
                law,
                runs: mine.len(),
                parked,
                parked_95: [lo, hi],
                guard_stops: mine.iter().filter(|r| r.touching_motions > 0).count(),
                lateral_m: [
                    q(&lat, 50.0),
                    q(&lat, 95.0),
                    lat.iter().copied().fold(f64::NAN, f64::max),
                ],
                final_m: [q(&fm, 50.0), q(&fm, 95.0)],
                final_deg: [q(&fd, 50.0), q(&fd, 95.0)],
                time_s_p50: q(&ts, 50.0),
            }
        })
        .collect()
}

/// A tuning objective on a car that is not Eq. 1: the variations are planned once, then
/// every controller the GA proposes drives all of them (fuzzy + feed-forward, the
/// simulator's law) on the same seeded cars. A variation costs `sum(lateral^2) dt`
/// (m^2 s) over its driven steps; one that does not end within 0.1 m / 2 deg on the
/// true pose adds `failure_penalty (1 + (d / 0.1 m)^2 + (psi / 2 deg)^2)`.
pub struct TrackingObjective {
    runs: Vec<Planned>,
    plant: PlantParams,
    /// Penalty scale for a variation that does not park.
    pub failure_penalty: f64,
}

impl TrackingObjective {
    /// Plans variations `first..first + count` of `base` as [`run_bench`] draws them.
    pub fn new(base: &Scenario, cfg: &BenchConfig, first: u64, count: u64) -> Self {
        let vars = Variations::new(base, cfg);
        let runs = (first..first + count)
            .filter_map(|i| vars.plan(base, i))
            .collect();
        TrackingObjective {
            runs,
            plant: cfg.plant,
            failure_penalty: 10.0,
        }
    }

    /// Variations with a plan.
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    /// Whether no variation had a plan.
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    /// The objective of `controller` (a case per variation, in order).
    pub fn cost(
        &self,
        controller: &TwoStageController,
    ) -> Result<crate::control::tuning::Objective, crate::control::tuning::TuningError> {
        use crate::control::tuning::{CaseCost, Objective};
        let mut cases = Vec::with_capacity(self.runs.len());
        for p in &self.runs {
            let track = drive(p, SteeringLaw::FuzzyFf, self.plant, controller)?;
            let dt = p.sc.controller.dt_s;
            let e_run: f64 = lateral(&track, &p.path).iter().map(|d| d * d * dt).sum();
            let (d, h) = (track.final_distance_m, track.final_heading_error_rad);
            let penalty = if track.reached_true {
                0.0
            } else {
                self.failure_penalty * (1.0 + (d / 0.1).powi(2) + (h / 2f64.to_radians()).powi(2))
            };
            cases.push(CaseCost {
                e_run,
                penalty,
                reached: track.reached_true,
                final_distance_m: d,
                final_heading_error_rad: h,
                steps: track.steps().count(),
            });
        }
        Ok(Objective {
            e: cases.iter().map(|c| c.e_run + c.penalty).sum(),
            cases,
        })
    }
}
