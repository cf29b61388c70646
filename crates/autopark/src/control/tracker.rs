//! Path tracking, one gear run at a time: pure fuzzy pursuit of a moving look-ahead goal,
//! or curvature feed-forward with the fuzzy controller as feedback.
//!
//! For each segment the steering goal is the point `look_ahead_m` of arc length
//! ahead of the car's projection on the reference, carrying the reference's
//! heading. The car stops at every gear change (segment boundary) and starts the
//! next segment from where it stopped. The design choices, each made because the
//! plain version measurably missed the 0.1 m / 2 deg needed at a space:
//!
//! - **Heading read at the car's projection** (`heading_point_fraction = 0`):
//!   reading it at the look-ahead point itself makes `u2 ≈ u1` on an arc, so
//!   Table 1's `2 u1 - u2` loses the curvature feed-forward and the car lags
//!   behind every bend; read at the projection, `u2 ≈ -u1` on an arc and stage 1
//!   commands a heading change proportional to curvature times look-ahead.
//! - **The look-ahead runs on past the end** along the straight extension of the
//!   end heading (`extend_past_end`): with the goal pinned to the end, `d_e -> 0`
//!   and a residual offset `e` makes `u1 ≈ e / d_e` swing without bound. The end
//!   stays the final goal: the car stops where it reaches the line through the
//!   end perpendicular to the end heading (slowing down over the last metre, so
//!   the stop lands within a few millimetres of that line), and the segment
//!   counts as reached when distance and heading error there are in tolerance.
//! - **Final approach by correction manoeuvres**: a 10 m parking manoeuvre is
//!   shorter than the distance the closed loop needs to settle from the Fig. 22
//!   initial errors, so the end of the last segment can be a few decimetres or
//!   degrees off. Then, like the iterative parking of Paromtchik & Laugier, the
//!   car drives out along the end's line (the other gear) to `correction_length_m`
//!   from the end and back in the final gear, tracking that straight line with
//!   the same controller; each round trip shrinks the errors (the loop has twice
//!   that distance to settle), and at most `max_corrections` are made.
//!
//! The deviation reported is the largest distance of the rear axle from the
//! reference polyline, over the path's own segments (not the corrections).
//!
//! # Curvature feed-forward (`feed_forward`)
//!
//! The reference paths are kinematically exact for Eq. 1, so the steering that drives a
//! car lying on the path is known: `atan(l kappa)` at its projection. The fuzzy controller
//! supplies the correction: its answer for the car toward the look-ahead goal, minus its
//! answer for a car standing on the reference at the projection toward the same goal. On
//! the path the correction is zero and the car follows the plan exactly, off the path the
//! fuzzy rules pull it back. Pure fuzzy pursuit lags on the short full-lock moves of the
//! arcs family, which are shorter than the distance the closed loop needs to settle, so
//! the simulator drives with feed-forward.

use super::at_rest::{measured_at_rest, rest, stop_and_steer};
use super::curvature_gain::CurvatureGain;
use super::goal_seek::{DriveOptions, StepRecord, Tolerance};
use super::plant::{ActuatorModel, Command, Plant};
use super::speed_profile::{braking_speed, SpeedProfile};
use super::steering_law::{self, LawInput, SteeringLaw};
use super::track_run::{SegmentRun, TrackRun};
use super::two_stage::{ControllerError, Steering, TwoStageController};
use crate::model::angle::{heading_error, wrap_pi};
use crate::model::path::{Gear, Path, Segment};
use crate::model::vehicle::{Pose, Vehicle};
use serde::{Deserialize, Serialize};

/// Arc length left (metres) above which a car past a segment's end line is taken to be
/// on a path that loops back to its end, not at the end: more than a car's stopping
/// distance from the end at cruise.
const LOOP_LEFT_M: f64 = 2.0;

/// What remains to a segment's end for the speed law: the distance to the end line
/// (`along`, negative before it), unless the car is beyond the line but `left_m` of arc
/// length from the end, on a path that loops back to its end (a garage's run round a
/// ring of aisles).
fn to_end(along: f64, left_m: f64) -> f64 {
    if along >= 0.0 && left_m > LOOP_LEFT_M {
        left_m
    } else {
        (-along).max(0.0)
    }
}

/// How a path is tracked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackOptions {
    /// Step, speed, slow-down and step limit (per segment); `drive.tolerance`
    /// applies at the end of every segment but the last.
    pub drive: DriveOptions,
    /// Tolerance at the end of the last segment (default: at a space, 0.1 m, 2 deg).
    pub final_tolerance: Tolerance,
    /// Arc length from the car's projection to the steering goal, metres.
    pub look_ahead_m: f64,
    /// Let the look-ahead point continue past the segment's end (see the module docs).
    pub extend_past_end: bool,
    /// Where along the look-ahead the goal's heading is read: 0 = the reference
    /// heading at the car's projection, 1 = at the look-ahead point itself.
    pub heading_point_fraction: f64,
    /// Correction manoeuvres allowed after the last segment when its end is not
    /// within `final_tolerance` (see the module docs); 0 disables them.
    pub max_corrections: usize,
    /// How far each correction drives away from the end before coming back, metres.
    pub correction_length_m: f64,
    /// The steering law ([`SteeringLaw::FuzzyPursuit`] runs the paper's own loop; every
    /// other law the shared loop with the speed profile and steering stops).
    #[serde(default = "pursuit")]
    pub law: SteeringLaw,
    /// The actuator response the controller assumes (none: the ideal car).
    #[serde(default)]
    pub actuator: ActuatorModel,
    /// Told to stop at this time (s from the start of the path): the car is brought to
    /// rest from wherever it is then, and no later segment is driven. How the simulator
    /// replays an event or a guard stop on a car that rolls on.
    #[serde(default)]
    pub cut_at_s: Option<f64>,
    /// Divide the laws' curvature-to-steering conversion by an online estimate of the
    /// car's true curvature gain ([`super::curvature_gain`]); off, the planner's Eq. 1
    /// is trusted.
    #[serde(default)]
    pub adapt_gain: bool,
}

fn pursuit() -> SteeringLaw {
    SteeringLaw::FuzzyPursuit
}

impl Default for TrackOptions {
    fn default() -> Self {
        TrackOptions {
            drive: DriveOptions::default(),
            final_tolerance: Tolerance::at_space(),
            look_ahead_m: 2.0,
            extend_past_end: true,
            heading_point_fraction: 0.0,
            max_corrections: 4,
            correction_length_m: 4.0,
            law: SteeringLaw::FuzzyPursuit,
            actuator: ActuatorModel::default(),
            cut_at_s: None,
            adapt_gain: false,
        }
    }
}

impl TrackOptions {
    /// Curvature feed-forward with fuzzy feedback and no end corrections: what the
    /// simulator drives plans with (a drive that ends outside tolerance plans again
    /// instead of correcting).
    pub fn feed_forward() -> Self {
        Self::with_law(SteeringLaw::FuzzyFf)
    }

    /// The simulator's settings (no end corrections) with another steering law.
    pub fn with_law(law: SteeringLaw) -> Self {
        TrackOptions {
            law,
            max_corrections: 0,
            adapt_gain: true,
            ..TrackOptions::default()
        }
    }
}

/// Tracks `path` from `start` (normally the path's start pose) with the controller, one
/// gear run at a time, stopping at every gear change; then up to `opts.max_corrections`
/// end corrections. The only path tracker: `opts.feed_forward` selects the steering law,
/// `plant` what the controller sees and what the wheels do.
pub fn track_path(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    path: &Path,
    opts: &TrackOptions,
    plant: &mut dyn Plant,
) -> Result<TrackRun, ControllerError> {
    track_path_near_obstacles(ctrl, vehicle, start, path, opts, plant, None)
}

/// [`track_path`] with the footprint's clearance from the obstacles at every sample of
/// every segment of `path` (`clearance_m[k][i]`, metres): where it is small the speed
/// profile slows the car (see [`super::speed_profile::clearance_speed`]), since a car
/// with actuator lag deviates from the path in proportion to its speed.
pub fn track_path_near_obstacles(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    path: &Path,
    opts: &TrackOptions,
    plant: &mut dyn Plant,
    clearance_m: Option<&[Vec<f64>]>,
) -> Result<TrackRun, ControllerError> {
    let cruise = opts.drive.validate(vehicle)?;
    let ft = opts.final_tolerance;
    if !(ft.distance_m > 0.0 && ft.heading_rad > 0.0) {
        return Err(ControllerError::Invalid {
            field: "final_tolerance",
            value: format!("{ft:?}"),
            rule: "distance and heading must be > 0",
        });
    }
    if !(opts.look_ahead_m.is_finite() && opts.look_ahead_m > 0.0) {
        return Err(ControllerError::Invalid {
            field: "look_ahead_m",
            value: opts.look_ahead_m.to_string(),
            rule: "must be finite and > 0",
        });
    }
    let mut pose = start;
    let mut t = 0.0;
    let mut runs = Vec::new();
    let mut gain = CurvatureGain::default();
    let n = path.segments.len();
    for (k, seg) in path.segments.iter().enumerate() {
        if seg.points.len() < 2 {
            continue;
        }
        let tol = if k + 1 == n { ft } else { opts.drive.tolerance };
        let near = clearance_m.and_then(|c| c.get(k)).map(Vec::as_slice);
        runs.push(follow(
            ctrl, vehicle, &mut pose, &mut t, seg, tol, cruise, opts, plant, &mut gain, near,
        )?);
        if cut(opts, t) {
            break;
        }
    }
    let end = path.end().unwrap_or(start);
    let final_gear = path.segments.last().map_or(Gear::Reverse, |s| s.gear);
    let max_deviation_m = runs
        .iter()
        .fold(0.0f64, |m, r: &SegmentRun| m.max(r.max_deviation_m));
    let within = |p: &Pose| {
        ft.contains(
            (end.position() - p.position()).length(),
            heading_error(p.theta, end.theta),
        )
    };
    let mut corrections = 0;
    while !runs.is_empty()
        && !cut(opts, t)
        && !within(&measured_at_rest(plant, pose))
        && corrections < opts.max_corrections
    {
        corrections += 1;
        // Back out along the end's line to a point `correction_length_m` from the end,
        // then drive the final gear back to the end along the same line.
        let d = opts.correction_length_m.max(0.5);
        let away = -final_gear.sign();
        let a = pose.to_local(&end).x;
        let on_line = Pose::new(a, 0.0, 0.0).to_world(&end);
        let turn = Pose::new(away * d, 0.0, 0.0).to_world(&end);
        let out_len = (away * d - a).abs().max(0.5);
        let out = Segment::line(on_line, out_len, final_gear.flip(), 0.05);
        let back = Segment::line(turn, d, final_gear, 0.05);
        for (seg, tol) in [(out, opts.drive.tolerance), (back, ft)] {
            let mut r = follow(
                ctrl, vehicle, &mut pose, &mut t, &seg, tol, cruise, opts, plant, &mut gain, None,
            )?;
            r.correction = true;
            runs.push(r);
        }
    }
    let seen = measured_at_rest(plant, pose);
    Ok(TrackRun {
        reached: !runs.is_empty() && within(&seen),
        reached_true: !runs.is_empty() && within(&pose),
        max_deviation_m,
        final_pose: pose,
        final_distance_m: (end.position() - pose.position()).length(),
        final_heading_error_rad: heading_error(pose.theta, end.theta),
        corrections,
        segments: runs,
    })
}

/// Whether the drive has been told to stop by time `t`.
fn cut(opts: &TrackOptions, t: f64) -> bool {
    opts.cut_at_s.is_some_and(|c| t >= c - 1e-9)
}

/// One gear run by the chosen steering law.
#[allow(clippy::too_many_arguments)]
fn follow(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    pose: &mut Pose,
    t: &mut f64,
    seg: &Segment,
    tol: Tolerance,
    cruise: f64,
    opts: &TrackOptions,
    plant: &mut dyn Plant,
    gain: &mut CurvatureGain,
    clearance_m: Option<&[f64]>,
) -> Result<SegmentRun, ControllerError> {
    if opts.law == SteeringLaw::FuzzyPursuit {
        pursue_segment(ctrl, vehicle, pose, t, seg, tol, cruise, opts, plant)
    } else {
        follow_segment(
            ctrl,
            vehicle,
            pose,
            t,
            seg,
            tol,
            cruise,
            opts,
            plant,
            gain,
            clearance_m,
        )
    }
}

#[allow(clippy::too_many_arguments)]
fn pursue_segment(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    pose: &mut Pose,
    t: &mut f64,
    seg: &Segment,
    tol: Tolerance,
    cruise: f64,
    opts: &TrackOptions,
    plant: &mut dyn Plant,
) -> Result<SegmentRun, ControllerError> {
    let len = seg.length_m();
    let end = seg.end().unwrap_or(*pose);
    let gear = seg.gear;
    let mut j = 0usize;
    let mut steps = Vec::new();
    let mut max_dev: f64 = 0.0;
    let mut phi_cmd = 0.0;
    let goal_at = |s: f64| -> Pose {
        if opts.extend_past_end {
            seg.pose_along(s).unwrap_or(end)
        } else {
            seg.pose_at(s.min(len)).unwrap_or(end)
        }
    };
    let record = |pose: Pose, t: f64, phi: f64, v: f64, s: &Steering| StepRecord {
        t,
        pose,
        phi_rad: phi,
        v_mps: v,
        gear,
        d_e_m: s.inputs.d_e,
        u1_rad: s.inputs.u1,
        u2_rad: s.inputs.u2,
        theta_e_rad: s.theta_e_rad,
    };
    for _ in 0..opts.drive.max_steps {
        if cut(opts, *t) {
            break;
        }
        let seen = plant.measure(*pose).pose;
        let here = seen.position();
        max_dev = max_dev.max(seg.distance_to(pose.position()));
        let (s_car, _) = seg.project(here, &mut j, 60);
        let along = gear.sign() * seen.to_local(&end).x;
        if along >= 0.0 && len - s_car < opts.look_ahead_m.max(1.0) {
            break;
        }
        let g = goal_at(s_car + opts.look_ahead_m);
        let h = goal_at(s_car + opts.heading_point_fraction * opts.look_ahead_m);
        let goal = Pose::new(g.x, g.y, h.theta);
        let st = ctrl.steer(seen, goal, gear)?;
        let remaining = (end.position() - here).length().min((len - s_car).max(0.0));
        let v = gear.sign() * opts.drive.speed_at(cruise, remaining);
        phi_cmd = st.phi_rad;
        let cmd = Command {
            phi_rad: phi_cmd,
            v_mps: v,
        };
        let applied = plant.step(*pose, cmd, opts.drive.dt_secs, vehicle);
        steps.push(record(*pose, *t, applied.phi_rad, applied.v_mps, &st));
        *pose = applied.pose;
        *t += opts.drive.dt_secs;
    }
    let still = Command {
        phi_rad: phi_cmd,
        v_mps: 0.0,
    };
    let capped = rest(
        vehicle,
        gear,
        pose,
        t,
        &mut steps,
        still,
        false,
        opts.drive.dt_secs,
        plant,
    );
    let st = ctrl.steer(*pose, end, gear)?;
    steps.push(record(*pose, *t, 0.0, 0.0, &st));
    let seen = plant.measure(*pose).pose;
    let mut run = stopped(gear, steps, *pose, seen, end, tol, max_dev);
    run.rest_caps = usize::from(capped);
    Ok(run)
}

/// A gear run stopped at the true pose `pose`, measured at `seen`: how far from its end
/// `end`, and whether within `tol` as the car measures it.
fn stopped(
    gear: Gear,
    steps: Vec<StepRecord>,
    pose: Pose,
    seen: Pose,
    end: Pose,
    tol: Tolerance,
    max_dev: f64,
) -> SegmentRun {
    let d = (end.position() - pose.position()).length();
    let h = heading_error(pose.theta, end.theta);
    SegmentRun {
        gear,
        steps,
        reached: tol.contains(
            (end.position() - seen.position()).length(),
            heading_error(seen.theta, end.theta),
        ),
        final_distance_m: d,
        final_heading_error_rad: h,
        max_deviation_m: max_dev,
        correction: false,
        rest_caps: 0,
    }
}

/// Arc length before a segment's end from which crossing its end line ends the segment.
const END_ZONE_M: f64 = 1.0;

/// The feed-forward steering at arc length `s` for a step of `ds_m` (front-wheel travel)
/// and the reference's `d theta / ds` there: the curvature that turns the car by the
/// reference's heading change over the step's rear-axle travel (`v cos(phi) dt` in
/// Eq. 1), divided by the car's estimated curvature gain `k_gain`.
fn feed_forward(
    vehicle: &Vehicle,
    reference_at: &dyn Fn(f64) -> Pose,
    s: f64,
    ds_m: f64,
    gear: Gear,
    k_gain: f64,
) -> (f64, f64) {
    let pre = reference_at(s);
    let mut phi_ff = 0.0f64;
    let mut kappa_m = 0.0;
    for _ in 0..2 {
        let ds = (ds_m * phi_ff.cos()).max(1e-6);
        let ahead = reference_at(s + ds);
        kappa_m = wrap_pi(ahead.theta - pre.theta) / ds;
        phi_ff = vehicle.steer_for_curvature(kappa_m / gear.sign() / k_gain);
    }
    (phi_ff, kappa_m)
}

/// One gear run by a steering law of [`steering_law`], with the speed profile and the
/// steering stops of [`SpeedProfile`] (both empty for an ideal actuator).
#[allow(clippy::too_many_arguments)]
fn follow_segment(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    pose: &mut Pose,
    t: &mut f64,
    seg: &Segment,
    tol: Tolerance,
    cruise: f64,
    opts: &TrackOptions,
    plant: &mut dyn Plant,
    gain: &mut CurvatureGain,
    clearance_m: Option<&[f64]>,
) -> Result<SegmentRun, ControllerError> {
    let len = seg.length_m();
    let end = seg.end().unwrap_or(*pose);
    let gear = seg.gear;
    let act = opts.actuator;
    let dt = opts.drive.dt_secs;
    let look = opts.look_ahead_m.min(len.max(0.5));
    let reference_at = |s: f64| -> Pose { seg.pose_along(s).unwrap_or(end) };
    let profile = SpeedProfile::new(seg, vehicle, cruise, &act, clearance_m);
    let mut next_stop = 0usize;
    let mut j = 0usize;
    let mut steps = Vec::new();
    let mut caps = 0usize;
    let mut max_dev: f64 = 0.0;
    let mut phi_cmd = 0.0;
    let max_steps = opts
        .drive
        .max_steps
        .max(((len / (cruise * 0.1 * dt)) as usize).saturating_mul(2));
    for _ in 0..max_steps {
        if cut(opts, *t) {
            break;
        }
        let m = plant.measure(*pose);
        let seen = m.pose;
        gain.observe(vehicle, seen.theta, m.phi_rad, m.v_mps, dt);
        let k_gain = if opts.adapt_gain { gain.k() } else { 1.0 };
        let (s_car, _) = seg.project(seen.position(), &mut j, 80);
        max_dev = max_dev.max(seg.distance_to(pose.position()));
        let along = gear.sign() * seen.to_local(&end).x; // < 0 before the end line
                                                         // How far the car rolls on after a stop command (a first-order speed lag: v tau).
        let coast = m.v_mps.abs() * act.speed_lag_s;
        let stop = profile.stops.get(next_stop).copied();
        if let Some(st) = stop {
            if st.s - s_car <= coast + 0.5 * m.v_mps.abs() * dt {
                next_stop += 1;
                let at = [phi_cmd, st.phi_rad];
                caps += stop_and_steer(pose, t, &mut steps, at, (vehicle, gear, dt), plant);
                gain.pause();
                phi_cmd = st.phi_rad;
                continue;
            }
        }
        let to_stop = stop.map_or(f64::INFINITY, |st| st.s - s_car);
        let remaining = to_end(along, len - s_car).min(to_stop);
        let v_mag = opts
            .drive
            .speed_at(cruise, remaining)
            .min(braking_speed(&act, remaining - coast).max(opts.drive.min_speed_fraction * cruise))
            .min(profile.v_at(s_car + coast, cruise));
        let ds = v_mag * dt;
        // The end line decides only near the end of the segment: a run that turns by
        // more than half a circle (hybrid A* and Reeds-Shepp runs can) starts beyond its
        // own end line, and was cut before its first step (found on a TPCAP variant).
        let near_end = s_car >= len - END_ZONE_M.max(2.0 * look);
        if near_end && along + coast + 0.5 * ds >= 0.0 {
            break;
        }
        let p_ref = reference_at(s_car);
        let g = reference_at(s_car + look);
        let goal = Pose::new(g.x, g.y, p_ref.theta);
        let fuzzy_car = ctrl.steer(seen, goal, gear)?;
        let fuzzy_ref = if opts.law == SteeringLaw::FuzzyFf {
            Some(ctrl.steer(p_ref, goal, gear)?)
        } else {
            None
        };
        // Feed-forward: the curvature that turns the car by the reference's heading change
        // over this step's rear-axle travel (v cos(phi) dt in Eq. 1), so that a change of
        // curvature inside the step (arcs flip from full lock to full lock) is averaged
        // rather than applied a step late; read ahead by the steering's delay, and not
        // past the next steering stop.
        let s_pre = (s_car + v_mag * act.steer_delay_s)
            .min(to_stop + s_car - 1e-6)
            .max(s_car);
        let (phi_ff, kappa_m) =
            feed_forward(vehicle, &reference_at, s_pre, v_mag * dt, gear, k_gain);
        let input = LawInput {
            seen,
            gear,
            speed_mps: v_mag,
            seg,
            s_car,
            p_ref,
            goal,
            kappa_m,
            phi_ff,
            fuzzy_car: &fuzzy_car,
            fuzzy_ref: fuzzy_ref.as_ref(),
            curvature_gain: k_gain,
        };
        phi_cmd = steering_law::steer(opts.law, vehicle, &input);
        let cmd = Command {
            phi_rad: phi_cmd,
            v_mps: gear.sign() * v_mag,
        };
        let applied = plant.step(*pose, cmd, dt, vehicle);
        steps.push(StepRecord {
            t: *t,
            pose: *pose,
            phi_rad: applied.phi_rad,
            v_mps: applied.v_mps,
            gear,
            d_e_m: fuzzy_car.inputs.d_e,
            u1_rad: fuzzy_car.inputs.u1,
            u2_rad: fuzzy_car.inputs.u2,
            theta_e_rad: fuzzy_car.theta_e_rad,
        });
        *pose = applied.pose;
        *t += dt;
    }
    let hold = Command {
        phi_rad: phi_cmd,
        v_mps: 0.0,
    };
    caps += usize::from(rest(
        vehicle, gear, pose, t, &mut steps, hold, false, dt, plant,
    ));
    gain.pause();
    steps.push(StepRecord {
        t: *t,
        pose: *pose,
        phi_rad: 0.0,
        v_mps: 0.0,
        gear,
        d_e_m: (end.position() - pose.position()).length(),
        u1_rad: 0.0,
        u2_rad: 0.0,
        theta_e_rad: 0.0,
    });
    let seen = plant.measure(*pose).pose;
    let mut run = stopped(gear, steps, *pose, seen, end, tol, max_dev);
    run.rest_caps = caps;
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Ideal;
    use crate::model::path::{Gear, Segment};

    /// A run that turns by more than half a circle starts beyond its own end line; it
    /// is still driven to its end (before the fix it ended at once, and the next run
    /// was tracked from the wrong place: 445 m driven on a TPCAP variant).
    #[test]
    fn a_run_turning_more_than_half_a_circle_is_driven_to_its_end() {
        let car = Vehicle::camry();
        let start = Pose::new(0.0, 0.0, 0.3);
        for gear in [Gear::Forward, Gear::Reverse] {
            let turn = 200f64.to_radians();
            let r = car.min_turn_radius();
            let seg = Segment::arc(start, car.kappa_max(), r * turn, gear, 0.05);
            let end = seg.end().unwrap();
            // The start lies beyond the end line, in the direction of travel.
            assert!(gear.sign() * start.to_local(&end).x > 0.0);
            let mut ctrl = TwoStageController::paper_unoptimised();
            let path = Path::new(vec![seg]);
            let run = track_path(
                &mut ctrl,
                &car,
                start,
                &path,
                &TrackOptions::feed_forward(),
                &mut Ideal::default(),
            )
            .unwrap();
            let driven: f64 = run
                .segments
                .iter()
                .flat_map(|s| s.steps.windows(2))
                .map(|w| (w[1].pose.position() - w[0].pose.position()).length())
                .sum();
            assert!(
                (driven - r * turn).abs() < 0.3,
                "{gear:?}: drove {driven:.2} m of {:.2} m",
                r * turn
            );
            assert!(
                run.final_distance_m < 0.1,
                "{gear:?}: {}",
                run.final_distance_m
            );
        }
    }
}
