//! The closed loop: plan, drive with the fuzzy controller on Eq. 1, apply timed events,
//! re-plan when the target space is taken or the path is blocked.
//!
//! The controller is causal and deterministic, so a plan is driven to its end in one go
//! and then read back step by step against the events: the first event that takes the
//! target space or blocks the rest of the path cuts the drive at that step, where the car
//! stops (the kinematic model has no inertia) and the kernel and the optimiser plan again
//! from its pose. Every recorded step is checked for contact on the true footprint.

use crate::collision::{Margins, ValidityChecker, World};
use crate::control::{TrackOptions, TwoStageController};
use crate::io::run_record::{
    EventRecord, MarkingRecord, Outcome, PlanRecord, RunRecord, SegmentRecord, SimStep,
    SpaceRecord, VehicleRecord, WorldRecord,
};
use crate::manoeuvre::cache::space_caches;
use crate::model::path::Segment;
use crate::model::scenario::{EventKind, Scenario};
use crate::planning::optimiser::{OptimiserConfig, Plan};
use crate::planning::route::RouteSource;
use crate::sim::faults::{Faults, Noise};
pub mod batch;
pub mod faults;
pub mod tpcap;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimOptions {
    /// Tracking settings.
    pub track: TrackOptions,
    /// Longest simulated time, s.
    pub max_time_s: f64,
    /// Most re-plans before giving up.
    pub max_replans: usize,
    /// Sensor and actuator faults while driving (none by default).
    pub noise: Noise,
    /// Seed of the faults' generator.
    pub noise_seed: u64,
}

impl SimOptions {
    /// The scenario's controller settings.
    pub fn from_scenario(sc: &Scenario) -> Self {
        // Feed-forward and no end corrections: a drive that ends outside tolerance plans
        // again from where it stopped.
        let mut track = TrackOptions::feed_forward();
        track.drive.dt_secs = sc.controller.dt_s;
        SimOptions {
            track,
            max_time_s: sc.controller.max_time_s,
            max_replans: 5,
            noise: Noise::default(),
            noise_seed: sc.seed,
        }
    }
}

/// Runs a scenario to the end.
pub fn simulate(
    scenario: &Scenario,
    controller: &mut TwoStageController,
    source: &mut dyn RouteSource,
    opts: &SimOptions,
) -> RunRecord {
    simulate_with_caches(scenario, controller, source, opts, space_caches(scenario))
}

/// [`simulate`] with the per-space manoeuvre caches given (see
/// [`crate::manoeuvre::cache::SpaceCache`]), so that many runs on one lot can share them. Caches
/// computed with fewer obstacles than the run meets are still safe: every decoded path is
/// checked against the world as it stands.
pub fn simulate_with_caches(
    scenario: &Scenario,
    controller: &mut TwoStageController,
    source: &mut dyn RouteSource,
    opts: &SimOptions,
    caches: Vec<crate::manoeuvre::cache::SpaceCache>,
) -> RunRecord {
    let wall = std::time::Instant::now();
    let vehicle = scenario.vehicle;
    let mut sc = scenario.clone();
    let mut extra_obstacles = Vec::new();
    let mut occupied: BTreeMap<String, bool> = sc
        .spaces
        .iter()
        .map(|s| (s.id.clone(), s.occupied))
        .collect();
    let mut occupied_at: BTreeMap<String, f64> = BTreeMap::new();
    let mut pending: Vec<_> = sc.events.clone();
    let mut events = Vec::new();
    let mut plans: Vec<PlanRecord> = Vec::new();
    let mut markings = Vec::new();
    let mut steps: Vec<SimStep> = Vec::new();
    let mut pose = sc.start;
    let mut t = 0.0;
    let mut collisions = 0;
    let mut outcome = Outcome::Failed;
    let mut reason = String::new();
    let mut target: Option<String> = None;
    let mut final_err = (f64::NAN, f64::NAN);

    let world_of = |sc: &Scenario, extra: &[crate::collision::Obstacle]| -> World {
        let mut w = sc.world();
        w.obstacles.extend(extra.iter().cloned());
        w
    };
    markings.push(MarkingRecord {
        t,
        tokens: source.marking(&sc, pose, &occupied),
    });

    let mut faults = Faults::new(opts.noise, opts.noise_seed);

    'plans: loop {
        if plans.len() > opts.max_replans {
            reason = format!("gave up after {} re-plans", opts.max_replans);
            break;
        }
        let world = world_of(&sc, &extra_obstacles);
        let t0 = std::time::Instant::now();
        let mut cfg = OptimiserConfig::from_scenario(&sc);
        cfg.seed = cfg.seed.wrapping_add(plans.len() as u64);
        let (routes, planned) =
            crate::planning::plan(source, &sc, &world, &caches, pose, &occupied, &cfg);
        let plan: Plan = match planned {
            Ok(p) => p,
            Err(e) => {
                reason = if routes.is_empty() {
                    "no free space reachable".to_string()
                } else {
                    e.to_string()
                };
                events.push(EventRecord {
                    t,
                    kind: "failed".into(),
                    detail: reason.clone(),
                });
                break;
            }
        };
        let plan_ms = t0.elapsed().as_secs_f64() * 1e3;
        if !plans.is_empty() {
            events.push(EventRecord {
                t,
                kind: "replan".into(),
                detail: format!(
                    "new target {} ({} gear changes, {:.1} m)",
                    plan.space, plan.objectives.gear_changes, plan.objectives.length_m
                ),
            });
        }
        target = Some(plan.space.clone());
        let plan_index = plans.len();
        plans.push(PlanRecord {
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
        });
        let run = match crate::control::track_path(
            controller,
            &vehicle,
            pose,
            &plan.path,
            &opts.track,
            &mut faults,
        ) {
            Ok(r) => r,
            Err(e) => {
                reason = format!("controller: {e}");
                break;
            }
        };
        let mut last_t = 0.0;
        let tagged = run
            .segments
            .iter()
            .enumerate()
            .flat_map(|(k, seg)| seg.steps.iter().map(move |st| (k, st)))
            .collect::<Vec<_>>();
        for (i, &(segment, st)) in tagged.iter().enumerate() {
            let abs_t = t + st.t;
            last_t = st.t;
            let mut interrupt: Option<String> = None;
            while pending.first().is_some_and(|e| e.at_s <= abs_t) {
                let ev = pending.remove(0);
                match &ev.kind {
                    EventKind::Occupy(id) => {
                        // Nobody can park where our car stands: such an event is refused.
                        let ours = vehicle.footprint(st.pose);
                        let under_us = sc.space(id).and_then(|s| s.polygon()).is_some_and(|p| {
                            crate::geometry::rect_polygon_distance(&ours, &p) <= 0.0
                        });
                        if under_us {
                            events.push(EventRecord {
                                t: abs_t,
                                kind: "occupy-refused".into(),
                                detail: format!("{id} cannot be taken: our car stands in it"),
                            });
                            continue;
                        }
                        occupied.insert(id.clone(), true);
                        occupied_at.insert(id.clone(), abs_t);
                        if let Some(s) = sc.spaces.iter_mut().find(|s| &s.id == id) {
                            s.occupied = true;
                        }
                        events.push(EventRecord {
                            t: abs_t,
                            kind: "occupy".into(),
                            detail: format!("{id} is taken"),
                        });
                        if target.as_deref() == Some(id.as_str()) {
                            interrupt = Some(format!("target {id} taken"));
                        }
                    }
                    EventKind::Obstacle(o) => {
                        extra_obstacles.push(o.clone());
                        events.push(EventRecord {
                            t: abs_t,
                            kind: "obstacle".into(),
                            detail: format!("{} appears", o.id),
                        });
                        let w = world_of(&sc, &extra_obstacles);
                        if ValidityChecker::contact(&vehicle, &w)
                            .check_path(&plan.path)
                            .is_err()
                        {
                            interrupt = Some(format!("{} blocks the path", o.id));
                        }
                    }
                }
                markings.push(MarkingRecord {
                    t: abs_t,
                    tokens: source.marking(&sc, st.pose, &occupied),
                });
            }
            if let Some(last) = markings.last() {
                let now = source.marking(&sc, st.pose, &occupied);
                if now != last.tokens {
                    markings.push(MarkingRecord {
                        t: abs_t,
                        tokens: now,
                    });
                }
            }
            let w = world_of(&sc, &extra_obstacles);
            // Safety stop: if the motion to the next step would touch anything (a car
            // parked since the plan was made, or the car off its path under faults), the
            // car stops here, before the contact, and plans again.
            if interrupt.is_none() {
                if let Some(&(_, next)) = tagged.get(i + 1) {
                    let piece = Segment::from_samples(st.gear, [(st.pose, 0.0), (next.pose, 0.0)]);
                    let guard = ValidityChecker::new(&vehicle, &w, Margins::uniform(1e-3));
                    if let Err(c) = guard.check_segment(&piece, 0) {
                        let what = guard.what(c.obstacle);
                        interrupt = Some(format!("safety stop: the next step would touch {what}"));
                    }
                }
            }
            if ValidityChecker::contact(&vehicle, &w)
                .slack(st.pose)
                .distance_m
                <= 0.0
            {
                collisions += 1;
            }
            steps.push(SimStep {
                t: abs_t,
                x: st.pose.x,
                y: st.pose.y,
                theta: st.pose.theta,
                phi: st.phi_rad,
                v: st.v_mps,
                gear: st.gear,
                plan: plan_index,
                segment,
                d_e: st.d_e_m,
                u1: st.u1_rad,
                u2: st.u2_rad,
            });
            if let Some(why) = interrupt {
                pose = st.pose;
                t = abs_t;
                events.push(EventRecord {
                    t,
                    kind: "stop".into(),
                    detail: format!("car stops: {why}"),
                });
                if let Some(last) = steps.last_mut() {
                    last.v = 0.0;
                }
                if t > opts.max_time_s {
                    outcome = Outcome::Timeout;
                    reason = format!("simulated time exceeded {} s", opts.max_time_s);
                    break 'plans;
                }
                continue 'plans;
            }
        }
        t += last_t;
        pose = run.final_pose;
        final_err = (
            run.final_distance_m,
            run.final_heading_error_rad.to_degrees(),
        );
        if t > opts.max_time_s {
            outcome = Outcome::Timeout;
            reason = format!("simulated time exceeded {} s", opts.max_time_s);
        } else if run.reached {
            outcome = Outcome::Parked;
            reason.clear();
            events.push(EventRecord {
                t,
                kind: "parked".into(),
                detail: format!("in {}", plan.space),
            });
        } else {
            reason = format!(
                "tracking stopped {:.3} m and {:.2} deg from the goal, outside tolerance",
                run.final_distance_m,
                run.final_heading_error_rad.to_degrees()
            );
            // From where it stopped the car plans again (the kernel connects it to the
            // goal when no paper move starts there), while re-plans remain.
            if plans.len() <= opts.max_replans {
                events.push(EventRecord {
                    t,
                    kind: "stop".into(),
                    detail: format!("{reason}: planning again from here"),
                });
                markings.push(MarkingRecord {
                    t,
                    tokens: source.marking(&sc, pose, &occupied),
                });
                continue 'plans;
            }
            events.push(EventRecord {
                t,
                kind: "failed".into(),
                detail: reason.clone(),
            });
        }
        let mut tokens = source.marking(&sc, pose, &occupied);
        if outcome == Outcome::Parked {
            // park_k fired: the car's token and Free_k go, PG_k holds the car.
            let pg = format!("PG_{}", plan.space);
            let free = format!("Free_{}", plan.space);
            for (place, n) in tokens.iter_mut() {
                if *place == pg {
                    *n = 1;
                } else if *place == free
                    || !(place.starts_with("Free_") || place.starts_with("PG_"))
                {
                    *n = 0;
                }
            }
        }
        markings.push(MarkingRecord { t, tokens });
        break;
    }
    if outcome == Outcome::Parked && collisions > 0 {
        outcome = Outcome::Failed;
        reason = format!("{collisions} steps touched an obstacle");
    }
    let world = world_of(&sc, &extra_obstacles);
    let mut length_m = 0.0;
    let mut runs = 0;
    let mut last_gear = None;
    for w in steps.windows(2) {
        length_m += (w[1].x - w[0].x).hypot(w[1].y - w[0].y);
    }
    for s in steps.iter().filter(|s| s.v != 0.0) {
        if last_gear != Some(s.gear) {
            runs += 1;
            last_gear = Some(s.gear);
        }
    }
    RunRecord {
        scenario: sc.name.clone(),
        outcome,
        reason,
        space: target,
        replans: plans.len().saturating_sub(1),
        gear_changes: runs,
        length_m,
        collisions,
        final_error_m: final_err.0,
        final_error_deg: final_err.1,
        events,
        vehicle: VehicleRecord {
            length: vehicle.length,
            width: vehicle.width,
            wheelbase: vehicle.wheelbase,
            front_overhang: vehicle.front_overhang,
            rear_overhang: vehicle.rear_overhang,
            phi_max_deg: vehicle.phi_max_rad.to_degrees(),
        },
        world: WorldRecord {
            obstacles: world
                .obstacles
                .iter()
                .map(|o| o.polygon.vertices().iter().map(|v| [v.x, v.y]).collect())
                .collect(),
        },
        spaces: sc
            .spaces
            .iter()
            .map(|s| SpaceRecord {
                id: s.id.clone(),
                corners: s.corners().iter().map(|c| [c.x, c.y]).collect(),
                occupied: s.occupied,
                occupied_at_s: occupied_at.get(&s.id).copied(),
            })
            .collect(),
        plans,
        markings,
        steps,
        wall_ms: wall.elapsed().as_secs_f64() * 1e3,
    }
}
