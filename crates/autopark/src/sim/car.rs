//! The simulated car: a [`PlantParams`] stepped with a seeded generator. The controller
//! sees the measured pose; the car moves by the actuators' response on its own (true)
//! wheelbase and steering gain; contact and errors are judged on the true pose.
//!
//! Per step, in this order: the steering command (plus its noise) enters a dead-time
//! queue; the actuator angle follows the delayed command through a first-order lag,
//! limited in rate and by the lock; the speed follows its command through a first-order
//! lag limited in acceleration; the true pose advances by Eq. 1 with the true wheelbase
//! and the wheel angle `steer_gain` times the actuator's; the biases take one
//! Gauss-Markov step. Each lag is integrated exactly for a command held over the step.

use crate::control::plant::{Applied, Command, Measurement, Plant};
use crate::model::angle::wrap_pi;
use crate::model::plant::PlantParams;
use crate::model::scenario::Scenario;
use crate::model::vehicle::{Pose, Vehicle};
use crate::sim::slot_localiser::{nearest_in_range, BiasEstimate};
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use std::collections::VecDeque;

/// Speed below which a car told to stop counts as standing still, m/s.
const REST_MPS: f64 = 1e-3;

/// A car with actuator dynamics, model mismatch and sensor errors.
#[derive(Debug)]
pub struct SimulatedCar {
    /// Its parameters.
    pub params: PlantParams,
    rng: ChaCha8Rng,
    queue: VecDeque<f64>,
    phi_rad: f64,
    v_mps: f64,
    bias: [f64; 3],
    /// The mapped spaces the car can see (with `slot_range_m` > 0).
    landmarks: Vec<Pose>,
    /// The car's estimate of its bias from them.
    estimate: BiasEstimate,
}

impl SimulatedCar {
    /// A car at rest with its wheels straight, its biases zero and its noise drawn from
    /// `seed`.
    pub fn new(params: PlantParams, seed: u64) -> Self {
        SimulatedCar {
            params,
            rng: ChaCha8Rng::seed_from_u64(seed),
            queue: VecDeque::new(),
            phi_rad: 0.0,
            v_mps: 0.0,
            bias: [0.0; 3],
            landmarks: Vec::new(),
            estimate: BiasEstimate::zero(),
        }
    }

    /// The same car with the lot's map of spaces to localise against (used only when
    /// `params.slot_range_m` > 0).
    pub fn with_landmarks(mut self, landmarks: Vec<Pose>) -> Self {
        self.landmarks = landmarks;
        self
    }

    /// [`Self::new`] in the lot of `sc`: with park sensors (`slot_range_m` > 0) the car
    /// knows the pose of every space, as the lot map holds it; without them it keeps no
    /// map (nothing is collected per run).
    pub fn in_lot(params: PlantParams, seed: u64, sc: &Scenario) -> Self {
        let car = SimulatedCar::new(params, seed);
        if params.slot_range_m > 0.0 {
            let spaces = sc.spaces.iter();
            car.with_landmarks(
                spaces
                    .map(|s| Pose::new(s.center.x, s.center.y, s.heading_rad))
                    .collect(),
            )
        } else {
            car
        }
    }

    /// The bias the car believes it has (x m, y m, heading rad), zero without slot
    /// sensing.
    pub fn estimated_bias(&self) -> [f64; 3] {
        self.estimate.mean
    }

    /// The bias it truly has.
    pub fn true_bias(&self) -> [f64; 3] {
        self.bias
    }

    /// An exact copy, noise generator included (its position in the stream), so that a
    /// drive can be driven again from the same state.
    pub fn snapshot(&self) -> Self {
        let mut rng = ChaCha8Rng::from_seed(self.rng.get_seed());
        rng.set_stream(self.rng.get_stream());
        rng.set_word_pos(self.rng.get_word_pos());
        SimulatedCar {
            params: self.params,
            rng,
            queue: self.queue.clone(),
            phi_rad: self.phi_rad,
            v_mps: self.v_mps,
            bias: self.bias,
            landmarks: self.landmarks.clone(),
            estimate: self.estimate,
        }
    }

    fn gauss(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            sigma * genetic::standard_normal(&mut self.rng)
        } else {
            0.0
        }
    }

    /// The steering command after the dead time: commands wait `round(dead / dt)` steps.
    fn delayed(&mut self, phi_cmd: f64, dt: f64) -> f64 {
        let n = (self.params.steer_dead_time_s / dt).round() as usize;
        if n == 0 {
            return phi_cmd;
        }
        while self.queue.len() < n {
            self.queue.push_back(self.phi_rad);
        }
        self.queue.push_back(phi_cmd);
        self.queue.pop_front().unwrap_or(phi_cmd)
    }

    fn biases(&mut self, dt: f64) {
        let p = self.params;
        let a = (-dt / p.bias_time_s).exp();
        let q = (1.0 - a * a).sqrt();
        for (k, sigma) in [p.bias_m, p.bias_m, p.bias_heading_rad]
            .into_iter()
            .enumerate()
        {
            if sigma > 0.0 {
                let n = self.gauss(sigma * q);
                self.bias[k] = a * self.bias[k] + n;
            }
        }
        if p.slot_range_m > 0.0 {
            self.estimate
                .predict(dt, p.bias_time_s, [p.bias_m, p.bias_m, p.bias_heading_rad]);
        }
    }

    /// Takes the nearest space in range into the bias estimate: its pose relative to the
    /// true car, measured with the slot sensor's noise, gives the car a pose `fix`
    /// without the bias; `measured - fix` is the bias plus the two measurements' noise.
    fn sense_slot(&mut self, truth: Pose, measured: Pose) {
        let p = self.params;
        let Some(l) = nearest_in_range(&self.landmarks, truth, p.slot_range_m) else {
            return;
        };
        let r = l.to_local(&truth);
        let seen = Pose::new(
            r.x + self.gauss(p.slot_noise_m),
            r.y + self.gauss(p.slot_noise_m),
            r.theta + self.gauss(p.slot_noise_heading_rad),
        );
        let theta = wrap_pi(l.theta - seen.theta);
        let (sn, cs) = theta.sin_cos();
        let fix = Pose::new(
            l.x - (cs * seen.x - sn * seen.y),
            l.y - (sn * seen.x + cs * seen.y),
            theta,
        );
        // The heading noise swings the fix's position by the distance times the angle.
        let dist2 = seen.x * seen.x + seen.y * seen.y;
        let r_pos = p.pose_noise_m.powi(2)
            + p.slot_noise_m.powi(2)
            + dist2 * p.slot_noise_heading_rad.powi(2);
        let r_head = p.heading_noise_rad.powi(2) + p.slot_noise_heading_rad.powi(2);
        self.estimate.update(
            [
                measured.x - fix.x,
                measured.y - fix.y,
                wrap_pi(measured.theta - fix.theta),
            ],
            [r_pos, r_pos, r_head],
        );
    }
}

/// Moves `state` toward `target` as a first-order lag of time constant `tau` over `dt`,
/// by at most `max_step`.
fn lag(state: f64, target: f64, tau: f64, dt: f64, max_step: Option<f64>) -> f64 {
    let alpha = if tau > 0.0 {
        1.0 - (-dt / tau).exp()
    } else {
        1.0
    };
    let mut d = alpha * (target - state);
    if let Some(m) = max_step {
        d = d.clamp(-m, m);
    }
    state + d
}

impl Plant for SimulatedCar {
    fn measure(&mut self, pose: Pose) -> Measurement {
        let (a, b, c) = (
            self.gauss(self.params.pose_noise_m),
            self.gauss(self.params.pose_noise_m),
            self.gauss(self.params.heading_noise_rad),
        );
        let mut measured = Pose::new(
            pose.x + self.bias[0] + a,
            pose.y + self.bias[1] + b,
            wrap_pi(pose.theta + self.bias[2] + c),
        );
        if self.params.slot_range_m > 0.0 {
            self.sense_slot(pose, measured);
            measured = self.estimate.correct(measured);
        }
        Measurement {
            pose: measured,
            phi_rad: self.phi_rad,
            v_mps: self.v_mps,
        }
    }

    fn step(&mut self, pose: Pose, cmd: Command, dt: f64, vehicle: &Vehicle) -> Applied {
        let p = self.params;
        let noisy = cmd.phi_rad + self.gauss(p.steer_noise_rad);
        let target = self.delayed(noisy, dt);
        let rate = p.steer_rate_rad_s.map(|r| r * dt);
        self.phi_rad = lag(self.phi_rad, target, p.steer_lag_s, dt, rate)
            .clamp(-vehicle.phi_max_rad, vehicle.phi_max_rad);
        let accel = p.accel_mps2.map(|a| a * dt);
        self.v_mps = lag(self.v_mps, cmd.v_mps, p.speed_lag_s, dt, accel);
        if cmd.v_mps == 0.0 && self.v_mps.abs() < REST_MPS {
            self.v_mps = 0.0;
        }
        let truth = Vehicle {
            wheelbase: vehicle.wheelbase * p.wheelbase_factor,
            ..*vehicle
        };
        let next = truth.step_exact(pose, self.v_mps, p.steer_gain * self.phi_rad, dt);
        self.biases(dt);
        Applied {
            pose: Pose::new(next.x, next.y, wrap_pi(next.theta)),
            phi_rad: self.phi_rad,
            v_mps: self.v_mps,
        }
    }

    /// A car without a speed lag or acceleration limit stops the instant it is told to.
    fn at_rest(&self) -> bool {
        self.v_mps == 0.0 || (self.params.speed_lag_s == 0.0 && self.params.accel_mps2.is_none())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car(params: PlantParams) -> (SimulatedCar, Vehicle) {
        (SimulatedCar::new(params, 1), Vehicle::camry())
    }

    /// A full-lock flip at 0.5 rad/s takes 2 phi_max / 0.5 s, plus the dead time.
    #[test]
    fn steering_is_rate_limited_and_delayed() {
        let mut p = PlantParams::ideal();
        p.steer_rate_rad_s = Some(0.5);
        p.steer_dead_time_s = 0.1;
        let (mut c, v) = car(p);
        let dt = 0.05;
        let lock = v.phi_max_rad;
        let pose = Pose::new(0.0, 0.0, 0.0);
        let mut t = 0.0;
        let mut first_move = None;
        while c.phi_rad < lock - 1e-9 && t < 10.0 {
            c.step(
                pose,
                Command {
                    phi_rad: lock,
                    v_mps: 0.0,
                },
                dt,
                &v,
            );
            t += dt;
            if first_move.is_none() && c.phi_rad > 0.0 {
                first_move = Some(t);
            }
        }
        assert!((first_move.unwrap() - 0.15).abs() < 1e-9, "{first_move:?}");
        let expected = 0.1 + lock / 0.5;
        assert!((t - expected).abs() <= dt + 1e-9, "{t} vs {expected}");
    }

    /// With a 0.4 s lag and no acceleration limit, a car at v0 told to stop rolls v0 tau.
    #[test]
    fn a_lagging_car_rolls_v_tau_after_a_stop() {
        let mut p = PlantParams::ideal();
        p.speed_lag_s = 0.4;
        let (mut c, v) = car(p);
        c.v_mps = 0.5;
        let mut pose = Pose::new(0.0, 0.0, 0.0);
        let mut steps = 0;
        while !c.at_rest() && steps < 10_000 {
            pose = c
                .step(
                    pose,
                    Command {
                        phi_rad: 0.0,
                        v_mps: 0.0,
                    },
                    0.001,
                    &v,
                )
                .pose;
            steps += 1;
        }
        assert!((pose.x - 0.5 * 0.4).abs() < 2e-3, "{}", pose.x);
    }

    /// The true car turns on its own wheelbase and gain: curvature gain tan(g phi) / (f l).
    #[test]
    fn the_true_car_turns_less_than_the_planner_believes() {
        let mut p = PlantParams::ideal();
        p.wheelbase_factor = 1.03;
        p.steer_gain = 0.95;
        let (mut c, v) = car(p);
        let phi = 0.3;
        let mut pose = Pose::new(0.0, 0.0, 0.0);
        for _ in 0..20 {
            pose = c
                .step(
                    pose,
                    Command {
                        phi_rad: phi,
                        v_mps: 1.0,
                    },
                    0.05,
                    &v,
                )
                .pose;
        }
        // Over 1 s at 1 m/s (front-wheel speed): dtheta = sin(g phi) / (f l).
        let expected = (0.95 * phi).sin() / (1.03 * v.wheelbase);
        assert!(
            (pose.theta - expected).abs() < 1e-9,
            "{} vs {expected}",
            pose.theta
        );
    }

    #[test]
    fn the_bias_starts_at_zero_and_drifts() {
        let (mut c, v) = car(PlantParams::realistic());
        let pose = Pose::new(0.0, 0.0, 0.0);
        assert_eq!(c.bias, [0.0; 3]);
        for _ in 0..400 {
            c.step(
                pose,
                Command {
                    phi_rad: 0.0,
                    v_mps: 0.0,
                },
                0.05,
                &v,
            );
        }
        assert!(c.bias[0] != 0.0 && c.bias[0].abs() < 0.3, "{:?}", c.bias);
    }

    /// Standing 3 m from a mapped space for 40 s, the car learns its drifted bias from the
    /// space to about a centimetre (and its measured pose with it); with the space out of
    /// range it learns nothing and its measurement keeps the whole bias.
    #[test]
    fn a_car_with_park_sensors_learns_its_bias_from_a_space() {
        let mut p = PlantParams::realistic();
        p.slot_range_m = 5.0;
        let v = Vehicle::camry();
        let pose = Pose::new(0.0, 0.0, 0.3);
        let stand = |c: &mut SimulatedCar| {
            let mut last = pose;
            for _ in 0..800 {
                let cmd = Command {
                    phi_rad: 0.0,
                    v_mps: 0.0,
                };
                c.step(pose, cmd, 0.05, &v);
                last = c.measure(pose).pose;
            }
            last
        };
        // Over 20 seeds: the estimate's error is a small part of the bias it removes,
        // and each axis within three of the filter's own standard deviations, which are
        // about a centimetre (the steady state of sqrt(Q R): a slow drift seen through
        // 4 cm of noise per step).
        let (mut err2, mut bias2) = (0.0, 0.0);
        for seed in 0..20 {
            let mut near =
                SimulatedCar::new(p, seed).with_landmarks(vec![Pose::new(3.0, 0.5, 0.1)]);
            let seen = stand(&mut near);
            let (b, e) = (near.true_bias(), near.estimated_bias());
            let sd = near.estimate.var.map(f64::sqrt);
            for k in 0..3 {
                assert!(
                    (b[k] - e[k]).abs() < 3.0 * sd[k],
                    "seed {seed} axis {k}: {b:?} vs {e:?}, sd {sd:?}"
                );
            }
            assert!(sd[0] < 0.012 && sd[2] < 0.2f64.to_radians(), "{sd:?}");
            // The measurement is then the truth to the white noise's size.
            assert!(seen.position().distance(pose.position()) < 0.1, "{seen:?}");
            err2 += (b[0] - e[0]).powi(2) + (b[1] - e[1]).powi(2);
            bias2 += b[0].powi(2) + b[1].powi(2);
        }
        assert!(err2 < 0.1 * bias2, "error^2 {err2} against bias^2 {bias2}");

        let mut far = SimulatedCar::new(p, 3).with_landmarks(vec![Pose::new(30.0, 0.0, 0.0)]);
        stand(&mut far);
        assert_eq!(far.estimated_bias(), [0.0; 3]);
        assert!(far.true_bias()[0] != 0.0);
    }
}
