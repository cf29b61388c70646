//! One control step as every driver records it (goal seeking, path tracking, the
//! standstill helpers): the state at a time and the commands applied from it.

use crate::model::path::Gear;
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// One control step: the state at time `t` and the commands applied from `t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Time, seconds from the start of the run.
    pub t: f64,
    /// Rear-axle pose at `t`.
    pub pose: Pose,
    /// Steering applied, radians.
    pub phi_rad: f64,
    /// Speed applied, m/s (negative in reverse; 0 in the final record).
    pub v_mps: f64,
    /// Gear.
    pub gear: Gear,
    /// Distance to the (steering) goal, metres.
    pub d_e_m: f64,
    /// u1, radians (of the virtual car in reverse).
    pub u1_rad: f64,
    /// u2, radians (of the virtual car in reverse).
    pub u2_rad: f64,
    /// Stage-1 output theta_e, radians.
    pub theta_e_rad: f64,
}
