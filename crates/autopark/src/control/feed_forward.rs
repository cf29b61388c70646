//! Path tracking with curvature feed-forward and the two-stage fuzzy controller as the
//! feedback.
//!
//! The reference paths are kinematically exact for Eq. 1, so the steering that drives a
//! car lying on the path is known: `atan(l kappa)` at its projection. The fuzzy controller
//! supplies the correction: its answer for the car toward the look-ahead goal, minus its
//! answer for a car standing on the reference at the projection toward the same goal. On
//! the path the correction is zero and the car follows the plan exactly, off the path the
//! fuzzy rules pull it back. Pure fuzzy pursuit (see [`crate::control::track_path`])
//! lags on the short full-lock moves of the arcs family, which are shorter than the
//! distance the closed loop needs to settle.

use crate::control::{
    ControllerError, SegmentRun, StepRecord, TrackOptions, TrackRun, TwoStageController,
};
use crate::model::angle::{heading_error, wrap_pi};
use crate::model::path::{Path, Segment};
use crate::model::vehicle::{Pose, Vehicle};
use crate::sim::faults::Faults;

/// Tracks `path` from `start` segment by segment, stopping at every gear change.
pub fn track_path_ff(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    path: &Path,
    opts: &TrackOptions,
) -> Result<TrackRun, ControllerError> {
    track_path_ff_with(ctrl, vehicle, start, path, opts, &mut Faults::none())
}

/// [`track_path_ff`] under sensor noise, steering noise and a steering-rate limit.
pub fn track_path_ff_with(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    path: &Path,
    opts: &TrackOptions,
    faults: &mut Faults,
) -> Result<TrackRun, ControllerError> {
    let cruise = opts.drive.speed_mps.unwrap_or(vehicle.speed_mps);
    if !(cruise.is_finite()
        && cruise > 0.0
        && opts.drive.dt_secs.is_finite()
        && opts.drive.dt_secs > 0.0)
    {
        return Err(ControllerError::Invalid {
            field: "drive",
            value: format!("speed {cruise}, dt {}", opts.drive.dt_secs),
            rule: "speed and step must be finite and > 0",
        });
    }
    let mut pose = start;
    let mut t = 0.0;
    let mut runs = Vec::new();
    let n = path.segments.len();
    for (k, seg) in path.segments.iter().enumerate() {
        if seg.points.len() < 2 {
            continue;
        }
        let tol = if k + 1 == n {
            opts.final_tolerance
        } else {
            opts.drive.tolerance
        };
        runs.push(track_segment(
            ctrl, vehicle, &mut pose, &mut t, seg, tol, cruise, opts, faults,
        )?);
    }
    let end = path.end().unwrap_or(start);
    let d = (end.position() - pose.position()).length();
    let h = heading_error(pose.theta, end.theta);
    Ok(TrackRun {
        reached: !runs.is_empty() && opts.final_tolerance.contains(d, h),
        max_deviation_m: runs
            .iter()
            .fold(0.0f64, |m, r: &SegmentRun| m.max(r.max_deviation_m)),
        final_pose: pose,
        final_distance_m: d,
        final_heading_error_rad: h,
        corrections: 0,
        segments: runs,
    })
}

/// Arc length before a segment's end from which crossing its end line ends the segment.
const END_ZONE_M: f64 = 1.0;

#[allow(clippy::too_many_arguments)]
fn track_segment(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    pose: &mut Pose,
    t: &mut f64,
    seg: &Segment,
    tol: crate::control::Tolerance,
    cruise: f64,
    opts: &TrackOptions,
    faults: &mut Faults,
) -> Result<SegmentRun, ControllerError> {
    let len = seg.length_m();
    let end = seg.end().unwrap_or(*pose);
    let gear = seg.gear;
    let look = opts.look_ahead_m.min(len.max(0.5));
    let reference_at = |s: f64| -> Pose { seg.pose_along(s).unwrap_or(end) };
    let mut j = 0usize;
    let mut steps = Vec::new();
    let mut max_dev: f64 = 0.0;
    let max_steps = opts
        .drive
        .max_steps
        .max(((len / (cruise * 0.1 * opts.drive.dt_secs)) as usize).saturating_mul(2));
    for _ in 0..max_steps {
        let seen = faults.measure(*pose);
        let (s_car, _) = seg.project(seen.position(), &mut j, 80);
        max_dev = max_dev.max(seg.distance_to(pose.position()));
        let along = gear.sign() * seen.to_local(&end).x; // < 0 before the end line
        let remaining = (-along).max(0.0);
        let v_mag = opts.drive.speed_at(cruise, remaining);
        let ds = v_mag * opts.drive.dt_secs;
        // The end line decides only near the end of the segment: a run that turns by
        // more than half a circle (hybrid A* and Reeds-Shepp runs can) starts beyond its
        // own end line, and was cut before its first step (found on a TPCAP variant).
        let near_end = s_car >= len - END_ZONE_M.max(2.0 * look);
        if near_end && along + 0.5 * ds >= 0.0 {
            break;
        }
        let p_ref = reference_at(s_car);
        let g = reference_at(s_car + look);
        let goal = Pose::new(g.x, g.y, p_ref.theta);
        let actual = ctrl.steer(seen, goal, gear)?;
        let ideal = ctrl.steer(p_ref, goal, gear)?;
        // Feed-forward: the curvature that turns the car by the reference's heading change
        // over this step's rear-axle travel (v cos(phi) dt in Eq. 1), so that a change of
        // curvature inside the step (arcs flip from full lock to full lock) is averaged
        // rather than applied a step late.
        let mut phi_ff = 0.0f64;
        for _ in 0..2 {
            let ds = (v_mag * phi_ff.cos() * opts.drive.dt_secs).max(1e-6);
            let ahead = reference_at(s_car + ds);
            let k_eff = wrap_pi(ahead.theta - p_ref.theta) / (gear.sign() * ds);
            phi_ff = vehicle.steer_for_curvature(k_eff);
        }
        let phi = faults.actuate(
            phi_ff + actual.phi_rad - ideal.phi_rad,
            opts.drive.dt_secs,
            vehicle.phi_max_rad,
        );
        let v = gear.sign() * v_mag;
        steps.push(StepRecord {
            t: *t,
            pose: *pose,
            phi_rad: phi,
            v_mps: v,
            gear,
            d_e_m: actual.inputs.d_e,
            u1_rad: actual.inputs.u1,
            u2_rad: actual.inputs.u2,
            theta_e_rad: actual.theta_e_rad,
        });
        let next = vehicle.step_exact(*pose, v, phi, opts.drive.dt_secs);
        *pose = Pose::new(next.x, next.y, wrap_pi(next.theta));
        *t += opts.drive.dt_secs;
    }
    let d = (end.position() - pose.position()).length();
    let h = heading_error(pose.theta, end.theta);
    steps.push(StepRecord {
        t: *t,
        pose: *pose,
        phi_rad: 0.0,
        v_mps: 0.0,
        gear,
        d_e_m: d,
        u1_rad: 0.0,
        u2_rad: 0.0,
        theta_e_rad: 0.0,
    });
    Ok(SegmentRun {
        gear,
        steps,
        reached: tol.contains(d, h),
        final_distance_m: d,
        final_heading_error_rad: h,
        max_deviation_m: max_dev,
        correction: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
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
            let run =
                track_path_ff(&mut ctrl, &car, start, &path, &TrackOptions::default()).unwrap();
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
