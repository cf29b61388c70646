//! The car as the tracker meets it: what its sensors report and how it moves for a
//! command. The tracker holds the true pose only to hand it to the plant; every decision
//! it takes reads the [`Measurement`].

use crate::model::vehicle::{Pose, Vehicle};
use serde::{Deserialize, Serialize};

/// What the car's sensors report: localisation, the steering-angle sensor, wheel speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Measured rear-axle pose.
    pub pose: Pose,
    /// Actuator steering angle, radians.
    pub phi_rad: f64,
    /// Signed speed, m/s.
    pub v_mps: f64,
}

/// One step's commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Steering angle asked for, radians.
    pub phi_rad: f64,
    /// Signed speed asked for, m/s.
    pub v_mps: f64,
}

/// What a step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Applied {
    /// True pose after the step.
    pub pose: Pose,
    /// Actuator steering angle over the step, radians.
    pub phi_rad: f64,
    /// Signed speed over the step, m/s.
    pub v_mps: f64,
}

/// The actuator response the controller designer assumes (the car's data sheet): used
/// to brake before the end of a run and to steer at standstill where the path's
/// curvature jumps. Model mismatch and sensor errors are not in it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ActuatorModel {
    /// Largest steering rate, rad/s; `None`: the wheels turn at once.
    pub steer_rate_rad_s: Option<f64>,
    /// Steering dead time plus lag time constant, s: how far ahead to read the reference.
    pub steer_delay_s: f64,
    /// Speed lag time constant, s: how far the car rolls after a stop command.
    pub speed_lag_s: f64,
    /// Largest |acceleration|, m/s^2; `None`: unlimited.
    pub accel_mps2: Option<f64>,
}

/// A car the tracker can drive.
pub trait Plant {
    /// What the sensors report, the true pose being `pose`.
    fn measure(&mut self, pose: Pose) -> Measurement;
    /// Moves the car from the true pose `pose` for `dt_secs` under `cmd`; `vehicle` is
    /// the planner's car (its lock bounds the steering).
    fn step(&mut self, pose: Pose, cmd: Command, dt_secs: f64, vehicle: &Vehicle) -> Applied;
    /// Whether the car stands still the instant it is told to stop (an ideal car always
    /// does; a real one rolls on for a while).
    fn at_rest(&self) -> bool;
}

/// The planner's own car: measures exactly, steers and reaches speed at once (within the
/// lock), moves by Eq. 1.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ideal {
    phi_rad: f64,
    v_mps: f64,
}

impl Plant for Ideal {
    fn measure(&mut self, pose: Pose) -> Measurement {
        Measurement {
            pose,
            phi_rad: self.phi_rad,
            v_mps: self.v_mps,
        }
    }
    fn step(&mut self, pose: Pose, cmd: Command, dt_secs: f64, vehicle: &Vehicle) -> Applied {
        let phi = cmd.phi_rad.clamp(-vehicle.phi_max_rad, vehicle.phi_max_rad);
        self.phi_rad = phi;
        self.v_mps = cmd.v_mps;
        let next = vehicle.step_exact(pose, cmd.v_mps, phi, dt_secs);
        Applied {
            pose: Pose::new(next.x, next.y, crate::model::angle::wrap_pi(next.theta)),
            phi_rad: phi,
            v_mps: cmd.v_mps,
        }
    }
    fn at_rest(&self) -> bool {
        true
    }
}
