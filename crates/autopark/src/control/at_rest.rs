//! The car at standstill: stopping (a car with a speed lag rolls on), steering in place
//! to a stop's wheel angle, and reading the localisation before deciding it has parked.

use super::plant::{Command, Plant};
use super::step_record::StepRecord;
use crate::model::path::Gear;
use crate::model::vehicle::{Pose, Vehicle};

/// Measurements averaged for a decision at standstill (one second at 0.05 s): a car at
/// rest averages its localisation before it decides it has parked, so that white noise
/// does not decide; a bias still does.
const REST_SAMPLES: usize = 20;

/// The pose as the car measures it at rest: the mean of [`REST_SAMPLES`] measurements
/// (heading by its circular mean).
pub(super) fn measured_at_rest(plant: &mut dyn Plant, pose: Pose) -> Pose {
    let (mut x, mut y, mut c, mut s) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..REST_SAMPLES {
        let m = plant.measure(pose).pose;
        x += m.x;
        y += m.y;
        c += m.theta.cos();
        s += m.theta.sin();
    }
    let n = REST_SAMPLES as f64;
    Pose::new(x / n, y / n, s.atan2(c))
}

/// Steps at standstill a stop or a steering change may take: 20 s.
const MAX_REST_STEPS_S: f64 = 20.0;
/// How close the measured wheel angle must come to a stop's angle before driving on, rad.
const STEER_AT_REST_TOL_RAD: f64 = 0.01;

/// Commands `cmd` (speed zero) until the car stands still and, with `turn`, its measured
/// wheel angle is within [`STEER_AT_REST_TOL_RAD`] of the command's (within the lock);
/// each step is recorded. Nothing is recorded for a car already there (the ideal car,
/// which stops at once, always is when only stopping). Returns whether the
/// [`MAX_REST_STEPS_S`] cap cut it short, the car then driving on neither still nor
/// steered: the caller counts it (`SegmentRun::rest_caps`).
#[allow(clippy::too_many_arguments)]
pub(super) fn rest(
    vehicle: &Vehicle,
    gear: Gear,
    pose: &mut Pose,
    t: &mut f64,
    steps: &mut Vec<StepRecord>,
    cmd: Command,
    turn: bool,
    dt: f64,
    plant: &mut dyn Plant,
) -> bool {
    let max = (MAX_REST_STEPS_S / dt).ceil() as usize;
    let target = cmd.phi_rad.clamp(-vehicle.phi_max_rad, vehicle.phi_max_rad);
    for _ in 0..max {
        let turning = turn && (plant.measure(*pose).phi_rad - target).abs() > STEER_AT_REST_TOL_RAD;
        if plant.at_rest() && !turning {
            return false;
        }
        let a = plant.step(*pose, cmd, dt, vehicle);
        steps.push(StepRecord {
            t: *t,
            pose: *pose,
            phi_rad: a.phi_rad,
            v_mps: a.v_mps,
            gear,
            d_e_m: 0.0,
            u1_rad: 0.0,
            u2_rad: 0.0,
            theta_e_rad: 0.0,
        });
        *pose = a.pose;
        *t += dt;
    }
    let turning = turn && (plant.measure(*pose).phi_rad - target).abs() > STEER_AT_REST_TOL_RAD;
    !plant.at_rest() || turning
}

/// A stop on the path: the car stops holding the wheel angle `phi_rad[0]`, then steers at
/// standstill to `phi_rad[1]`; returns how many of the two rests the cap cut.
pub(super) fn stop_and_steer(
    pose: &mut Pose,
    t: &mut f64,
    steps: &mut Vec<StepRecord>,
    phi_rad: [f64; 2],
    (vehicle, gear, dt): (&Vehicle, Gear, f64),
    plant: &mut dyn Plant,
) -> usize {
    let cmd = |phi_rad| Command {
        phi_rad,
        v_mps: 0.0,
    };
    let held = rest(
        vehicle,
        gear,
        pose,
        t,
        steps,
        cmd(phi_rad[0]),
        false,
        dt,
        plant,
    );
    let turned = rest(
        vehicle,
        gear,
        pose,
        t,
        steps,
        cmd(phi_rad[1]),
        true,
        dt,
        plant,
    );
    usize::from(held) + usize::from(turned)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::plant::{Applied, Ideal, Measurement};

    /// A car that never settles: always rolling at 0.1 m/s, wherever it is.
    struct Restless;

    impl Plant for Restless {
        fn measure(&mut self, pose: Pose) -> Measurement {
            Measurement {
                pose,
                phi_rad: 0.0,
                v_mps: 0.1,
            }
        }
        fn step(&mut self, pose: Pose, _: Command, _: f64, _: &Vehicle) -> Applied {
            Applied {
                pose,
                phi_rad: 0.0,
                v_mps: 0.1,
            }
        }
        fn at_rest(&self) -> bool {
            false
        }
    }

    /// A rest of a car at the origin told to stand still: (cut by the cap, steps, time).
    fn rest_of(plant: &mut dyn Plant, turn: bool) -> (bool, usize, f64) {
        let cmd = Command {
            phi_rad: 0.0,
            v_mps: 0.0,
        };
        let (mut pose, mut t, mut steps) = (Pose::new(0.0, 0.0, 0.0), 0.0, Vec::new());
        let v = Vehicle::camry();
        let cut = rest(
            &v,
            Gear::Forward,
            &mut pose,
            &mut t,
            &mut steps,
            cmd,
            turn,
            0.05,
            plant,
        );
        (cut, steps.len(), t)
    }

    /// The cap cuts a rest at 20 s (400 steps of 0.05 s) and says so; a car that stops
    /// at once is not cut.
    #[test]
    fn a_car_that_never_settles_is_cut_at_20_s_and_says_so() {
        let (cut, steps, t) = rest_of(&mut Restless, false);
        assert!(cut);
        assert_eq!(steps, 400);
        assert!((t - 20.0).abs() < 1e-9, "{t}");
        assert_eq!(rest_of(&mut Ideal::default(), true), (false, 0, 0.0));
    }
}
