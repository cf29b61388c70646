//! Path tracking: a moving look-ahead goal on the reference, one segment at a time.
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

use super::goal_seek::{DriveOptions, StepRecord, Tolerance};
use super::{ControllerError, TwoStageController};
use crate::model::angle::{heading_error, wrap_pi};
use crate::model::path::{Gear, Path, Segment};
use crate::model::vehicle::{Pose, Vehicle};
use serde::{Deserialize, Serialize};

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
        }
    }
}

/// The outcome of tracking one segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentRun {
    /// Gear of the segment.
    pub gear: Gear,
    /// Control steps, then a final record with `v = 0`.
    pub steps: Vec<StepRecord>,
    /// Whether the stop was within the segment's tolerance.
    pub reached: bool,
    /// Distance from the segment's end at the stop, metres.
    pub final_distance_m: f64,
    /// Heading error from the segment's end heading at the stop, radians.
    pub final_heading_error_rad: f64,
    /// Largest distance of the rear axle from the reference polyline, metres.
    pub max_deviation_m: f64,
    /// True for a correction manoeuvre (not part of the reference path).
    pub correction: bool,
}

/// The outcome of tracking a whole path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackRun {
    /// One entry per segment driven (stops early after a segment that failed).
    pub segments: Vec<SegmentRun>,
    /// Whether every segment ended within its tolerance.
    pub reached: bool,
    /// Pose at the final stop.
    pub final_pose: Pose,
    /// Distance from the path's end at the final stop, metres.
    pub final_distance_m: f64,
    /// Heading error from the path's end heading at the final stop, radians.
    pub final_heading_error_rad: f64,
    /// Largest deviation from the reference over the path's own segments, metres.
    pub max_deviation_m: f64,
    /// Number of correction manoeuvres driven (each is two segments).
    pub corrections: usize,
}

impl TrackRun {
    /// Every step record of every segment, in time order.
    pub fn steps(&self) -> impl Iterator<Item = &StepRecord> {
        self.segments.iter().flat_map(|s| s.steps.iter())
    }
}

/// Tracks `path` from `start` (normally the path's start pose) with the controller.
pub fn track_path(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    path: &Path,
    opts: &TrackOptions,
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
    let n = path.segments.len();
    for (k, seg) in path.segments.iter().enumerate() {
        if seg.points.len() < 2 {
            continue;
        }
        let tol = if k + 1 == n { ft } else { opts.drive.tolerance };
        runs.push(track_segment(
            ctrl, vehicle, &mut pose, &mut t, seg, tol, cruise, opts,
        )?);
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
    while !runs.is_empty() && !within(&pose) && corrections < opts.max_corrections {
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
            let mut r = track_segment(ctrl, vehicle, &mut pose, &mut t, &seg, tol, cruise, opts)?;
            r.correction = true;
            runs.push(r);
        }
    }
    Ok(TrackRun {
        reached: !runs.is_empty() && within(&pose),
        max_deviation_m,
        final_pose: pose,
        final_distance_m: (end.position() - pose.position()).length(),
        final_heading_error_rad: heading_error(pose.theta, end.theta),
        corrections,
        segments: runs,
    })
}

#[allow(clippy::too_many_arguments)]
fn track_segment(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    pose: &mut Pose,
    t: &mut f64,
    seg: &Segment,
    tol: Tolerance,
    cruise: f64,
    opts: &TrackOptions,
) -> Result<SegmentRun, ControllerError> {
    let len = seg.length_m();
    let end = seg.end().unwrap_or(*pose);
    let gear = seg.gear;
    let mut j = 0usize;
    let mut steps = Vec::new();
    let mut max_dev: f64 = 0.0;
    let goal_at = |s: f64| -> Pose {
        if opts.extend_past_end {
            seg.pose_along(s).unwrap_or(end)
        } else {
            seg.pose_at(s.min(len)).unwrap_or(end)
        }
    };
    let record = |pose: Pose, t: f64, phi: f64, v: f64, s: &super::Steering| StepRecord {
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
        let here = pose.position();
        max_dev = max_dev.max(seg.distance_to(here));
        let (s_car, _) = seg.project(here, &mut j, 60);
        let along = gear.sign() * pose.to_local(&end).x;
        if along >= 0.0 && len - s_car < opts.look_ahead_m.max(1.0) {
            break;
        }
        let g = goal_at(s_car + opts.look_ahead_m);
        let h = goal_at(s_car + opts.heading_point_fraction * opts.look_ahead_m);
        let goal = Pose::new(g.x, g.y, h.theta);
        let st = ctrl.steer(*pose, goal, gear)?;
        let phi = st.phi_rad.clamp(-vehicle.phi_max_rad, vehicle.phi_max_rad);
        let remaining = (end.position() - here).length().min((len - s_car).max(0.0));
        let v = gear.sign() * opts.drive.speed_at(cruise, remaining);
        steps.push(record(*pose, *t, phi, v, &st));
        let next = vehicle.step_exact(*pose, v, phi, opts.drive.dt_secs);
        *pose = Pose::new(next.x, next.y, wrap_pi(next.theta));
        *t += opts.drive.dt_secs;
    }
    let st = ctrl.steer(*pose, end, gear)?;
    steps.push(record(*pose, *t, 0.0, 0.0, &st));
    let d = (end.position() - pose.position()).length();
    let h = heading_error(pose.theta, end.theta);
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
