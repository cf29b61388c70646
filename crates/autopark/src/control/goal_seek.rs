//! Closed-loop goal seeking on the kinematic model (Eq. 1), and Eq. 17's E.

use super::{ControllerError, TwoStageController};
use crate::model::angle::heading_error;
use crate::model::path::Gear;
use crate::model::vehicle::{Pose, Vehicle};
use serde::{Deserialize, Serialize};

pub use super::step_record::StepRecord;

/// The "permissible range" that ends a manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerance {
    /// Largest distance from the goal, metres.
    pub distance_m: f64,
    /// Largest heading error, radians.
    pub heading_rad: f64,
}

impl Tolerance {
    /// At a parking space: 0.1 m and 2 deg.
    pub fn at_space() -> Self {
        Tolerance {
            distance_m: 0.1,
            heading_rad: 2f64.to_radians(),
        }
    }

    /// Anywhere else (waypoints, gear changes): 0.3 m and 5 deg.
    pub fn elsewhere() -> Self {
        Tolerance {
            distance_m: 0.3,
            heading_rad: 5f64.to_radians(),
        }
    }

    /// Whether a distance and heading error are both within the tolerance.
    pub fn contains(&self, distance_m: f64, heading_err_rad: f64) -> bool {
        distance_m <= self.distance_m && heading_err_rad <= self.heading_rad
    }
}

/// How a closed-loop run is driven.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DriveOptions {
    /// Fixed integration and control step, seconds (paper: 0.05).
    pub dt_secs: f64,
    /// Cruise speed magnitude, m/s; `None` uses the vehicle's (5 km/h for the Camry).
    pub speed_mps: Option<f64>,
    /// When the run counts as arrived.
    pub tolerance: Tolerance,
    /// Give up after this many steps.
    pub max_steps: usize,
    /// Within this distance of the goal the speed falls linearly...
    pub slow_down_within_m: f64,
    /// ...down to this fraction of the cruise speed, so that the last step before
    /// stopping is short and the stop lands close to the goal.
    pub min_speed_fraction: f64,
}

impl Default for DriveOptions {
    fn default() -> Self {
        DriveOptions {
            dt_secs: 0.05,
            speed_mps: None,
            tolerance: Tolerance::elsewhere(),
            max_steps: 5000,
            slow_down_within_m: 1.0,
            min_speed_fraction: 0.1,
        }
    }
}

impl DriveOptions {
    pub(crate) fn validate(&self, vehicle: &Vehicle) -> Result<f64, ControllerError> {
        let bad = |field: &'static str, value: f64, rule: &'static str| ControllerError::Invalid {
            field,
            value: value.to_string(),
            rule,
        };
        if !(self.dt_secs.is_finite() && self.dt_secs > 0.0) {
            return Err(bad("dt_secs", self.dt_secs, "must be finite and > 0"));
        }
        let v = self.speed_mps.unwrap_or(vehicle.speed_mps);
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(
                "speed_mps",
                v,
                "must be finite and > 0 (the gear gives the sign)",
            ));
        }
        let t = self.tolerance;
        if !(t.distance_m.is_finite() && t.distance_m > 0.0) {
            return Err(bad(
                "tolerance.distance_m",
                t.distance_m,
                "must be finite and > 0",
            ));
        }
        if !(t.heading_rad.is_finite() && t.heading_rad > 0.0) {
            return Err(bad(
                "tolerance.heading_rad",
                t.heading_rad,
                "must be finite and > 0",
            ));
        }
        if !(self.slow_down_within_m.is_finite() && self.slow_down_within_m >= 0.0) {
            return Err(bad(
                "slow_down_within_m",
                self.slow_down_within_m,
                "must be finite and >= 0",
            ));
        }
        if !(self.min_speed_fraction > 0.0 && self.min_speed_fraction <= 1.0) {
            return Err(bad(
                "min_speed_fraction",
                self.min_speed_fraction,
                "must lie in (0, 1]",
            ));
        }
        Ok(v)
    }

    /// Speed magnitude at `remaining_m` from the stop.
    pub(crate) fn speed_at(&self, cruise: f64, remaining_m: f64) -> f64 {
        if self.slow_down_within_m <= 0.0 {
            return cruise;
        }
        cruise * (remaining_m / self.slow_down_within_m).clamp(self.min_speed_fraction, 1.0)
    }
}

/// The outcome of a closed-loop run to one goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Every control step, then one final record with `v = 0` at the stop.
    pub steps: Vec<StepRecord>,
    /// Whether the run ended within tolerance.
    pub reached: bool,
    /// Pose at the stop.
    pub final_pose: Pose,
    /// Distance from the goal at the stop, metres.
    pub final_distance_m: f64,
    /// Heading error at the stop, radians.
    pub final_heading_error_rad: f64,
    /// Eq. 17 over the control steps.
    pub objective_e: f64,
}

/// Eq. 17: `E = sum_i [ d_e,i^2 / |goal - start|^2 + theta_e,i^2 / |theta_G - theta_0|^2 ]`
/// over the control steps (records with `v != 0`), with `theta_G - theta_0` the
/// first record's `u1` (the initial bearing error; 1 rad is used if it is zero).
///
/// ```
/// use autopark::control::{objective_e, StepRecord};
/// use autopark::model::path::Gear;
/// use autopark::model::vehicle::Pose;
/// let rec = |d: f64, te: f64| StepRecord { t: 0.0, pose: Pose::new(0.0, 0.0, 0.0), phi_rad: 0.0,
///     v_mps: 1.0, gear: Gear::Forward, d_e_m: d, u1_rad: 0.5, u2_rad: 0.0, theta_e_rad: te };
/// // two steps: (2/2)^2 + (0.5/0.5)^2 = 2, then (1/2)^2 + (0.25/0.5)^2 = 0.5
/// let e = objective_e(&[rec(2.0, 0.5), rec(1.0, 0.25)]);
/// assert!((e - 2.5).abs() < 1e-12);
/// ```
pub fn objective_e(steps: &[StepRecord]) -> f64 {
    let Some(first) = steps.first() else {
        return 0.0;
    };
    let d0 = first.d_e_m * first.d_e_m;
    let a0 = if first.u1_rad.abs() > 1e-12 {
        first.u1_rad * first.u1_rad
    } else {
        1.0
    };
    steps
        .iter()
        .filter(|s| s.v_mps != 0.0)
        .map(|s| {
            let d = if d0 > 0.0 {
                s.d_e_m * s.d_e_m / d0
            } else {
                0.0
            };
            d + s.theta_e_rad * s.theta_e_rad / a0
        })
        .sum()
}

/// Drives from `start` to `goal` in `gear` with the controller, stepping Eq. 1
/// exactly at a fixed `dt`.
///
/// The run stops when the car is within tolerance and has reached the line
/// through the goal perpendicular to its heading (or is within a quarter of the
/// distance tolerance), so that it stops at its closest approach rather than at
/// the edge of the tolerance disc; it gives up after `max_steps`. The speed falls
/// near the goal (see [`DriveOptions`]).
pub fn seek_goal(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    goal: Pose,
    gear: Gear,
    opts: &DriveOptions,
) -> Result<Run, ControllerError> {
    seek_goal_on(
        ctrl,
        vehicle,
        start,
        goal,
        gear,
        opts,
        &mut super::plant::Ideal::default(),
    )
}

/// [`seek_goal`] on the car `plant`: the controller steers and decides on what the car
/// measures; the car moves as `plant` does and is brought to rest at the end (a car
/// with a speed lag rolls on). Records and errors are the true pose's.
pub fn seek_goal_on(
    ctrl: &mut TwoStageController,
    vehicle: &Vehicle,
    start: Pose,
    goal: Pose,
    gear: Gear,
    opts: &DriveOptions,
    plant: &mut dyn super::plant::Plant,
) -> Result<Run, ControllerError> {
    let cruise = opts.validate(vehicle)?;
    if !start.is_finite() || !goal.is_finite() {
        return Err(ControllerError::Invalid {
            field: "start/goal",
            value: format!("{start:?} / {goal:?}"),
            rule: "poses must be finite",
        });
    }
    let mut pose = start;
    let mut steps = Vec::new();
    let mut t = 0.0;
    let mut reached = false;
    let mut phi_cmd = 0.0;
    for _ in 0..opts.max_steps {
        let seen = plant.measure(pose).pose;
        let d = (goal.position() - seen.position()).length();
        let herr = heading_error(seen.theta, goal.theta);
        let along = gear.sign() * seen.to_local(&goal).x;
        if opts.tolerance.contains(d, herr)
            && (along >= 0.0 || d <= 0.25 * opts.tolerance.distance_m)
        {
            reached = true;
            break;
        }
        let s = ctrl.steer(seen, goal, gear)?;
        phi_cmd = s.phi_rad;
        let v = gear.sign() * opts.speed_at(cruise, d);
        let cmd = super::plant::Command {
            phi_rad: phi_cmd,
            v_mps: v,
        };
        let applied = plant.step(pose, cmd, opts.dt_secs, vehicle);
        steps.push(StepRecord {
            t,
            pose,
            phi_rad: applied.phi_rad,
            v_mps: applied.v_mps,
            gear,
            d_e_m: s.inputs.d_e,
            u1_rad: s.inputs.u1,
            u2_rad: s.inputs.u2,
            theta_e_rad: s.theta_e_rad,
        });
        pose = applied.pose;
        t += opts.dt_secs;
    }
    let hold = super::plant::Command {
        phi_rad: phi_cmd,
        v_mps: 0.0,
    };
    let driven = steps.len();
    super::at_rest::rest(
        vehicle,
        gear,
        &mut pose,
        &mut t,
        &mut steps,
        hold,
        false,
        opts.dt_secs,
        plant,
    );
    // The roll-out after the stop command: its distance to the goal (the controller no
    // longer steers, so u1 and u2 stay 0).
    for st in steps.iter_mut().skip(driven) {
        st.d_e_m = (goal.position() - st.pose.position()).length();
    }
    let s = ctrl.steer(pose, goal, gear)?;
    steps.push(StepRecord {
        t,
        pose,
        phi_rad: 0.0,
        v_mps: 0.0,
        gear,
        d_e_m: s.inputs.d_e,
        u1_rad: s.inputs.u1,
        u2_rad: s.inputs.u2,
        theta_e_rad: s.theta_e_rad,
    });
    Ok(Run {
        objective_e: objective_e(&steps),
        reached,
        final_pose: pose,
        final_distance_m: (goal.position() - pose.position()).length(),
        final_heading_error_rad: heading_error(pose.theta, goal.theta),
        steps,
    })
}
