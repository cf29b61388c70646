//! The run itself: plan, drive the plan to its end, read the drive back step by step
//! against the events, and plan again where an event or the safety stop cuts it.

use crate::collision::{Margins, ValidityChecker};
use crate::control::ActuatorModel;
use crate::control::{
    track_path_near_obstacles, StepRecord, TrackOptions, TrackRun, TwoStageController,
};
use crate::io::run_record::{
    EventRecord, MarkingRecord, Outcome, PlanRecord, RunRecord, SimStep, SpaceRecord,
    VehicleRecord, WorldRecord,
};
use crate::manoeuvre::cache::{CacheSource, LazyCaches};
use crate::model::lot_state::LotState;
use crate::model::path::Segment;
use crate::model::plant::PlantParams;
use crate::model::scenario::{Event, Scenario};
use crate::model::vehicle::Pose;
use crate::model::world::World;
use crate::planning::optimiser::{OptimiserConfig, Plan};
use crate::planning::route::RouteSource;
use crate::sim::car::SimulatedCar;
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
    /// The car driven: actuator dynamics, model mismatch, sensor errors.
    pub plant: PlantParams,
    /// Seed of the plant's noise.
    pub plant_seed: u64,
    /// Stop the car before a motion that would touch (counted as a guard stop); off, the
    /// run shows what planning and control do alone.
    pub guard: bool,
}

impl SimOptions {
    /// The scenario's controller settings.
    pub fn from_scenario(sc: &Scenario) -> Self {
        // Feed-forward and no end corrections: a drive that ends outside tolerance plans
        // again from where it stopped.
        let mut opts = SimOptions {
            track: TrackOptions::feed_forward(),
            max_time_s: sc.controller.max_time_s,
            max_replans: 5,
            plant: sc.plant,
            plant_seed: sc.seed,
            guard: true,
        };
        opts.track.drive.dt_secs = sc.controller.dt_s;
        opts.set_plant(sc.plant);
        opts
    }

    /// Drives `plant`, and tells the tracker its actuators' nominal response (the data
    /// sheet's rate limit, delays and acceleration; not the mismatch or the sensor errors).
    pub fn set_plant(&mut self, plant: PlantParams) {
        self.plant = plant;
        self.track.actuator = ActuatorModel {
            steer_rate_rad_s: plant.steer_rate_rad_s,
            steer_delay_s: plant.steer_dead_time_s + plant.steer_lag_s,
            speed_lag_s: plant.speed_lag_s,
            accel_mps2: plant.accel_mps2,
        };
    }

    /// Steps of motion ahead the guard checks: as many as the car needs to stop from
    /// cruise (one on the ideal car, which stops at once).
    fn guard_horizon(&self, cruise_mps: f64) -> usize {
        let a = &self.track.actuator;
        let brake_s = a.accel_mps2.map_or(0.0, |acc| cruise_mps / acc) + a.speed_lag_s;
        1 + (brake_s / self.track.drive.dt_secs.max(1e-3)).ceil() as usize
    }
}

/// Runs a scenario to the end.
pub fn simulate(
    scenario: &Scenario,
    controller: &mut TwoStageController,
    source: &mut dyn RouteSource,
    opts: &SimOptions,
) -> RunRecord {
    simulate_with_caches(scenario, controller, source, opts, &LazyCaches::new())
}

/// [`simulate`] with the per-space manoeuvre caches given (see
/// [`SpaceCache`](crate::manoeuvre::cache::SpaceCache)), so that many runs on one lot
/// can share them. Caches computed with fewer obstacles than the run
/// meets are still safe: every decoded path is checked against the world as it stands.
pub fn simulate_with_caches(
    scenario: &Scenario,
    controller: &mut TwoStageController,
    source: &mut dyn RouteSource,
    opts: &SimOptions,
    caches: &dyn CacheSource,
) -> RunRecord {
    let wall = std::time::Instant::now();
    let mut run = ClosedLoop::new(scenario, source, opts);
    run.run(controller, caches);
    run.record(wall.elapsed().as_secs_f64() * 1e3)
}

/// The footprint's clearance from the world at every sample of every segment of `path`
/// (for the tracker's speed profile).
pub(crate) fn clearance_along(
    sc: &Scenario,
    world: &World,
    path: &crate::model::path::Path,
) -> Vec<Vec<f64>> {
    let checker = ValidityChecker::contact(&sc.vehicle, world);
    path.segments
        .iter()
        .map(|s| {
            s.points
                .iter()
                .map(|p| checker.slack(p.pose).distance_m)
                .collect()
        })
        .collect()
}

/// What the car's motion from step `a` to step `b` touches (swept), if anything.
fn touch_between(
    vehicle: &crate::model::vehicle::Vehicle,
    w: &World,
    a: &StepRecord,
    b: &StepRecord,
) -> Option<String> {
    let piece = Segment::from_samples(a.gear, [(a.pose, 0.0), (b.pose, 0.0)]);
    let guard = ValidityChecker::new(vehicle, w, Margins::uniform(1e-3));
    guard
        .check_segment(&piece, 0)
        .err()
        .map(|c| guard.what(c.obstacle))
}

/// Every step of a drive with the index of its segment, in time order.
fn tag(track: &TrackRun) -> Vec<(usize, &StepRecord)> {
    track
        .segments
        .iter()
        .enumerate()
        .flat_map(|(k, seg)| seg.steps.iter().map(move |st| (k, st)))
        .collect()
}

/// How replaying a drive against the events ended.
enum Replay {
    /// An event or the safety stop cut the drive: plan again from where the car stands.
    Cut,
    /// Cut past the time limit.
    TimedOut,
    /// Driven to its end; the drive's last step time.
    Completed(f64),
}

/// The state of one run.
pub(super) struct ClosedLoop<'a> {
    pub(super) scenario: &'a Scenario,
    pub(super) source: &'a mut dyn RouteSource,
    opts: &'a SimOptions,
    pub(super) lot: LotState,
    pub(super) pending: Vec<Event>,
    pub(super) events: Vec<EventRecord>,
    pub(super) plans: Vec<PlanRecord>,
    pub(super) markings: Vec<MarkingRecord>,
    /// The source's fingerprint of the marking last compared (see
    /// [`RouteSource::marking_fingerprint`]).
    pub(super) last_fingerprint: Option<u64>,
    pub(super) steps: Vec<SimStep>,
    pose: Pose,
    pub(super) t: f64,
    collisions: usize,
    guard_stops: usize,
    touching_motions: usize,
    /// Rests at standstill cut by the tracker's cap, over the drives as driven.
    rest_caps: usize,
    outcome: Outcome,
    pub(super) reason: String,
    pub(super) target: Option<String>,
    final_err: (f64, f64),
    car: SimulatedCar,
    /// The live clock and sensors, if the run is fed live (`live.rs`).
    pub(super) feed: Option<&'a mut dyn super::live_feed::LiveFeed>,
    /// The last cut was for the sensors' link: wait for it before planning again.
    link_stop: bool,
    /// Simulated time the car stood waiting for the link, s: added to the time limit,
    /// which bounds driving, not waiting.
    pub(super) stood_s: f64,
    /// The target space whose taking cut the last drive (told to the feed with the plan
    /// that follows).
    pub(super) target_taken: Option<String>,
    /// Markings and events the feed was told of (`live.rs`).
    pub(super) told: (usize, usize),
}

impl<'a> ClosedLoop<'a> {
    pub(super) fn new(
        scenario: &'a Scenario,
        source: &'a mut dyn RouteSource,
        opts: &'a SimOptions,
    ) -> Self {
        let lot = LotState::new(scenario);
        let markings = vec![MarkingRecord {
            t: 0.0,
            tokens: source.marking(scenario, scenario.start, lot.occupancy()),
        }];
        ClosedLoop {
            scenario,
            source,
            opts,
            lot,
            pending: scenario.events.clone(),
            events: Vec::new(),
            plans: Vec::new(),
            markings,
            last_fingerprint: None,
            steps: Vec::new(),
            pose: scenario.start,
            t: 0.0,
            collisions: 0,
            guard_stops: 0,
            touching_motions: 0,
            rest_caps: 0,
            outcome: Outcome::Failed,
            reason: String::new(),
            target: None,
            final_err: (f64::NAN, f64::NAN),
            car: SimulatedCar::in_lot(opts.plant, opts.plant_seed, scenario),
            feed: None,
            link_stop: false,
            stood_s: 0.0,
            target_taken: None,
            told: (0, 0),
        }
    }

    pub(super) fn event(&mut self, t: f64, kind: &str, detail: String) {
        self.events.push(EventRecord {
            t,
            kind: kind.into(),
            detail,
        });
    }

    pub(super) fn marking_at(&self, pose: Pose) -> BTreeMap<String, u32> {
        self.source
            .marking(self.scenario, pose, self.lot.occupancy())
    }

    /// Plans, drives and re-plans until the car parks, gives up or runs out of time.
    pub(super) fn run(&mut self, controller: &mut TwoStageController, caches: &dyn CacheSource) {
        loop {
            let Some((plan, index)) = self.plan_next(caches) else {
                return;
            };
            let before = self.car.snapshot();
            let track = match self.drive(controller, &plan, None) {
                Ok(r) => r,
                Err(e) => {
                    self.reason = format!("controller: {e}");
                    return;
                }
            };
            match self.replay(controller, &plan, index, &track, before) {
                Replay::Cut => {
                    if std::mem::take(&mut self.link_stop) && !self.wait_link() {
                        return;
                    }
                    continue;
                }
                Replay::TimedOut => return,
                Replay::Completed(last_t) => {
                    self.rest_caps += track.rest_caps();
                    if !self.end_drive(&plan, &track, last_t) {
                        return;
                    }
                }
            }
        }
    }

    /// Drives `plan` from where the car stands, told to stop at `cut_at_s` if set.
    fn drive(
        &mut self,
        controller: &mut TwoStageController,
        plan: &Plan,
        cut_at_s: Option<f64>,
    ) -> Result<TrackRun, crate::control::ControllerError> {
        let mut opts = self.opts.track;
        opts.cut_at_s = cut_at_s;
        let clearance = clearance_along(self.scenario, &self.lot.world(self.scenario), &plan.path);
        track_path_near_obstacles(
            controller,
            &self.scenario.driven_vehicle(),
            self.pose,
            &plan.path,
            &opts,
            &mut self.car,
            Some(&clearance),
        )
    }

    /// The next plan from where the car stands, recorded; `None` (with the reason) when
    /// there is none or the re-plans are used up.
    fn plan_next(&mut self, caches: &dyn CacheSource) -> Option<(Plan, usize)> {
        if self.plans.len() > self.opts.max_replans {
            self.reason = format!("gave up after {} re-plans", self.opts.max_replans);
            return None;
        }
        let world = self.lot.world(self.scenario);
        let t0 = std::time::Instant::now();
        let mut cfg = OptimiserConfig::from_scenario(self.scenario);
        cfg.seed = cfg.seed.wrapping_add(self.plans.len() as u64);
        let (routes, planned) = crate::planning::plan(
            self.source,
            self.scenario,
            &world,
            caches,
            self.pose,
            self.lot.occupancy(),
            &cfg,
        );
        let plan = match planned {
            Ok(p) => p,
            Err(e) => {
                self.reason = if routes.is_empty() {
                    "no free space reachable".to_string()
                } else {
                    e.to_string()
                };
                self.event(self.t, "failed", self.reason.clone());
                return None;
            }
        };
        let plan_ms = t0.elapsed().as_secs_f64() * 1e3;
        if !self.plans.is_empty() {
            let detail = format!(
                "new target {} ({} gear runs, {:.1} m)",
                plan.space, plan.objectives.gear_changes, plan.objectives.length_m
            );
            self.event(self.t, "replan", detail);
        }
        self.target = Some(plan.space.clone());
        let index = self.plans.len();
        self.plans
            .push(PlanRecord::from_plan(self.t, &plan, plan_ms));
        self.tell_plan();
        Some((plan, index))
    }

    /// Reads the drive back step by step: events due by each step, the marking, the
    /// safety guard, contact. Where an event or the guard cuts the drive, the car is told
    /// to stop at that step: the drive is driven again from `before` (the car as it was
    /// when the drive began) with that stop, so a car that rolls on is seen rolling on.
    fn replay(
        &mut self,
        controller: &mut TwoStageController,
        plan: &Plan,
        index: usize,
        track: &TrackRun,
        before: SimulatedCar,
    ) -> Replay {
        let tagged = tag(track);
        let cruise = self
            .opts
            .track
            .drive
            .speed_mps
            .unwrap_or(self.scenario.vehicle.speed_mps);
        let horizon = self.opts.guard_horizon(cruise);
        let mut last_t = 0.0;
        // The world changes only when an event applies: built once, rebuilt after events;
        // which motions touch it is worked out once per world.
        let mut w = self.lot.world(self.scenario);
        let mut touches: Vec<Option<Option<String>>> = vec![None; tagged.len()];
        for (i, &(segment, st)) in tagged.iter().enumerate() {
            let abs_t = self.t + st.t;
            last_t = st.t;
            let applied = self.events.len();
            let link_lost = self.poll_feed(abs_t, st.pose, st.v_mps);
            let mut interrupt = self.apply_due_events(abs_t, st.pose, plan);
            if link_lost && interrupt.is_none() {
                interrupt = Some("the sensors' link is lost".to_string());
                self.link_stop = true;
                self.event(abs_t, "link-lost", "the car stops until it returns".into());
            }
            if self.events.len() != applied {
                w = self.lot.world(self.scenario);
                touches.iter_mut().for_each(|t| *t = None);
            }
            self.note_marking(abs_t, st.pose);
            let vehicle = self.scenario.vehicle;
            let mut touch = |k: usize, w: &World| -> Option<String> {
                touches[k]
                    .get_or_insert_with(|| match (tagged.get(k), tagged.get(k + 1)) {
                        (Some(&(_, a)), Some(&(_, b))) => touch_between(&vehicle, w, a, b),
                        _ => None,
                    })
                    .clone()
            };
            // Safety guard: if the motion over the next `horizon` steps (what the car
            // needs to stop) would touch anything (a car parked since the plan was made,
            // or the car off its path), the car is told to stop here and plans again.
            let mut guarded = false;
            if interrupt.is_none() && self.opts.guard {
                let last = (i + horizon).min(tagged.len().saturating_sub(1));
                if let Some(what) = (i..last).find_map(|k| touch(k, &w)) {
                    interrupt = Some(format!("safety stop: the motion ahead would touch {what}"));
                    guarded = true;
                }
            }
            if interrupt.is_none() && i + 1 < tagged.len() && touch(i, &w).is_some() {
                self.touching_motions += 1;
            }
            self.count_contact(&w, st.pose);
            if let Some(why) = interrupt {
                self.guard_stops += usize::from(guarded);
                let start_t = self.t;
                self.car = before;
                // Driven again from the drive's start (self.pose is still there).
                let again = self.drive(controller, plan, Some(st.t));
                self.t = abs_t;
                self.pose = st.pose;
                let rolled = match again {
                    Ok(again) => {
                        // The drive as driven up to the stop: its rests are counted.
                        self.rest_caps += again.rest_caps();
                        self.roll_out(&w, &again, i, start_t, index)
                    }
                    Err(_) => false,
                };
                if !rolled {
                    self.steps
                        .push(SimStep::from_step(st, abs_t, index, segment));
                    if let Some(last) = self.steps.last_mut() {
                        last.v = 0.0;
                    }
                }
                self.event(self.t, "stop", format!("car stops: {why}"));
                if self.t > self.opts.max_time_s + self.stood_s {
                    self.outcome = Outcome::Timeout;
                    self.reason = format!("simulated time exceeded {} s", self.opts.max_time_s);
                    return Replay::TimedOut;
                }
                return Replay::Cut;
            }
            self.steps
                .push(SimStep::from_step(st, abs_t, index, segment));
        }
        Replay::Completed(last_t)
    }

    /// The steps of a drive told to stop at step `from`, from that step on, when the car
    /// rolled on after the stop command (nothing is recorded and `false` returned when it
    /// stood still at once, as the ideal car does). Contact is counted on them.
    fn roll_out(
        &mut self,
        w: &World,
        again: &TrackRun,
        from: usize,
        start_t: f64,
        index: usize,
    ) -> bool {
        let tail = tag(again).into_iter().skip(from).collect::<Vec<_>>();
        if tail.len() <= 1 {
            return false;
        }
        for (k, &(segment, st)) in tail.iter().enumerate() {
            // A live run's clock paces the roll-out too; what the sensors say meanwhile
            // waits in `pending` for the next drive's first step, as timed events do.
            self.poll_feed(start_t + st.t, st.pose, st.v_mps);
            self.count_contact(w, st.pose);
            if let Some(&(_, next)) = tail.get(k + 1) {
                if touch_between(&self.scenario.vehicle, w, st, next).is_some() {
                    self.touching_motions += 1;
                }
            }
            self.steps
                .push(SimStep::from_step(st, start_t + st.t, index, segment));
        }
        if let Some(&(_, last)) = tail.last() {
            self.t = start_t + last.t;
        }
        self.pose = again.final_pose;
        true
    }

    fn note_marking(&mut self, abs_t: f64, pose: Pose) {
        let print = self.source.marking_fingerprint(pose, self.lot.occupancy());
        if print.is_some() && print == self.last_fingerprint {
            return;
        }
        self.last_fingerprint = print;
        if let Some(last) = self.markings.last() {
            let now = self.marking_at(pose);
            if now != last.tokens {
                self.markings.push(MarkingRecord {
                    t: abs_t,
                    tokens: now,
                });
            }
        }
    }

    fn count_contact(&mut self, w: &World, pose: Pose) {
        if ValidityChecker::contact(&self.scenario.vehicle, w)
            .slack(pose)
            .distance_m
            <= 0.0
        {
            self.collisions += 1;
        }
    }

    /// After a drive to its end: parked, timed out, or (outside the tolerance) planning
    /// again from where it stopped while re-plans remain. Returns whether to plan again.
    fn end_drive(&mut self, plan: &Plan, track: &TrackRun, last_t: f64) -> bool {
        self.t += last_t;
        self.pose = track.final_pose;
        self.final_err = (
            track.final_distance_m,
            track.final_heading_error_rad.to_degrees(),
        );
        if self.t > self.opts.max_time_s + self.stood_s {
            self.outcome = Outcome::Timeout;
            self.reason = format!("simulated time exceeded {} s", self.opts.max_time_s);
        } else if track.reached && !track.reached_true {
            self.reason = format!(
                "the car measured itself parked, but it stands {:.3} m and {:.2} deg from the goal",
                track.final_distance_m,
                track.final_heading_error_rad.to_degrees()
            );
            self.event(self.t, "failed", self.reason.clone());
        } else if track.reached {
            self.outcome = Outcome::Parked;
            self.reason.clear();
            self.event(self.t, "parked", format!("in {}", plan.space));
        } else {
            self.reason = format!(
                "tracking stopped {:.3} m and {:.2} deg from the goal, outside tolerance",
                track.final_distance_m,
                track.final_heading_error_rad.to_degrees()
            );
            // From where it stopped the car plans again (the kernel connects it to the
            // goal when no paper move starts there), while re-plans remain.
            if self.plans.len() <= self.opts.max_replans {
                let detail = format!("{}: planning again from here", self.reason);
                self.event(self.t, "stop", detail);
                self.markings.push(MarkingRecord {
                    t: self.t,
                    tokens: self.marking_at(self.pose),
                });
                self.last_fingerprint = None;
                return true;
            }
            self.event(self.t, "failed", self.reason.clone());
        }
        let mut tokens = self.marking_at(self.pose);
        if self.outcome == Outcome::Parked {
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
        self.markings.push(MarkingRecord { t: self.t, tokens });
        self.last_fingerprint = None;
        false
    }

    /// What `run.json` holds.
    pub(super) fn record(mut self, wall_ms: f64) -> RunRecord {
        if self.outcome == Outcome::Parked && self.collisions > 0 {
            self.outcome = Outcome::Failed;
            self.reason = format!("{} steps touched an obstacle", self.collisions);
        }
        let sc = self.scenario;
        let world = self.lot.world(sc);
        let length_m = self
            .steps
            .windows(2)
            .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
            .fold(0.0, |a, d| a + d);
        let mut runs = 0;
        let mut last_gear = None;
        for s in self.steps.iter().filter(|s| s.v != 0.0) {
            if last_gear != Some(s.gear) {
                runs += 1;
                last_gear = Some(s.gear);
            }
        }
        RunRecord {
            scenario: sc.name.clone(),
            outcome: self.outcome,
            reason: self.reason,
            space: self.target,
            replans: self.plans.len().saturating_sub(1),
            gear_changes: runs,
            length_m,
            collisions: self.collisions,
            guard_stops: self.guard_stops,
            touching_motions: self.touching_motions,
            rest_caps: self.rest_caps,
            final_error_m: self.final_err.0,
            final_error_deg: self.final_err.1,
            events: self.events,
            vehicle: VehicleRecord::from(&sc.vehicle),
            world: WorldRecord::from(&world),
            spaces: sc
                .spaces
                .iter()
                .map(|s| {
                    SpaceRecord::new(
                        s,
                        self.lot.is_occupied(&s.id),
                        self.lot.occupied_at_s(&s.id),
                    )
                })
                .collect(),
            plans: self.plans,
            markings: self.markings,
            steps: self.steps,
            wall_ms,
        }
    }
}
