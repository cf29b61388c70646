//! Sensor and actuator faults for robustness runs: what lies between the controller and
//! the car. The controller sees the measured pose; the car moves by the applied steering.

use crate::control::Plant;
use crate::model::angle::wrap_pi;
use crate::model::vehicle::Pose;
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use serde::{Deserialize, Serialize};

/// Sensor and actuator faults for robustness runs. All zero by default.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Noise {
    /// Standard deviation of the measured position, per axis, metres.
    pub pose_m: f64,
    /// Standard deviation of the measured heading, radians.
    pub heading_rad: f64,
    /// Standard deviation added to the commanded steering, radians.
    pub steer_rad: f64,
    /// Largest steering rate, rad/s (`None`: the wheels turn at once).
    pub steer_rate_limit_rad_s: Option<f64>,
}

/// Faults while driving: the noise settings and their seeded generator. The controller
/// sees the measured pose; the car moves by the applied steering; contact and errors are
/// judged on the true pose.
#[derive(Debug)]
pub struct Faults {
    /// What to add.
    pub noise: Noise,
    rng: ChaCha8Rng,
    last_phi: f64,
}

impl Faults {
    /// No faults.
    pub fn none() -> Faults {
        Faults::new(Noise::default(), 0)
    }
    /// Faults drawn from `seed`.
    pub fn new(noise: Noise, seed: u64) -> Faults {
        Faults {
            noise,
            rng: ChaCha8Rng::seed_from_u64(seed),
            last_phi: 0.0,
        }
    }
    fn gauss(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            sigma * genetic::standard_normal(&mut self.rng)
        } else {
            0.0
        }
    }
    fn measure_pose(&mut self, p: Pose) -> Pose {
        let (a, b, c) = (
            self.gauss(self.noise.pose_m),
            self.gauss(self.noise.pose_m),
            self.gauss(self.noise.heading_rad),
        );
        Pose::new(p.x + a, p.y + b, wrap_pi(p.theta + c))
    }
    fn steer(&mut self, phi_cmd: f64, dt: f64, phi_max: f64) -> f64 {
        let mut phi = phi_cmd + self.gauss(self.noise.steer_rad);
        if let Some(rate) = self.noise.steer_rate_limit_rad_s {
            let d = rate.abs() * dt;
            phi = phi.clamp(self.last_phi - d, self.last_phi + d);
        }
        phi = phi.clamp(-phi_max, phi_max);
        self.last_phi = phi;
        phi
    }
}

impl Plant for Faults {
    /// The true pose plus the position and heading noise.
    fn measure(&mut self, pose: Pose) -> Pose {
        self.measure_pose(pose)
    }
    /// The command plus the steering noise, then the rate limit, then the lock.
    fn actuate(&mut self, phi_cmd_rad: f64, dt_secs: f64, phi_max_rad: f64) -> f64 {
        self.steer(phi_cmd_rad, dt_secs, phi_max_rad)
    }
}
