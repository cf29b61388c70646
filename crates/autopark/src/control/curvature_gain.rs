//! Online estimate of how much the car really turns for a steering angle: the ratio `k`
//! of the measured heading change to the heading change Eq. 1 predicts from the
//! steering-angle sensor and the wheel speed. A car whose steering is 5 % weaker and
//! wheelbase 3 % longer than believed has `k` of about 0.92; feed-forward divided by the
//! estimate then asks for the curvature the path needs instead of 8 % less, which
//! proportional feedback (fuzzy or not) can only partly make up.
//!
//! Least squares through the origin, `k = sum(x y) / sum(x^2)`, with `x` the predicted
//! and `y` the measured heading change of a step, and both sums forgotten over
//! [`FORGET_M`] of travel. Heading noise does not accumulate: summed over a turn the
//! measured changes telescope to the difference of two measurements. Until the car has
//! turned by [`MIN_TURN_RAD`] (the forgotten sum of `|x|`) the estimate is 1.

use crate::model::angle::wrap_pi;
use crate::model::vehicle::Vehicle;

/// Distance over which old steps' weight falls by `e`, metres.
pub const FORGET_M: f64 = 20.0;
/// Turning to be seen before the estimate is used, radians.
pub const MIN_TURN_RAD: f64 = 0.3;
/// The estimate is kept within this factor of 1 either way.
pub const MAX_DEVIATION: f64 = 0.3;

/// The running estimate.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CurvatureGain {
    sxy: f64,
    sxx: f64,
    turn: f64,
    last_theta: Option<f64>,
}

impl CurvatureGain {
    /// Takes one measurement: heading `theta_rad`, actuator angle `phi_rad` and signed
    /// speed `v_mps`, the last two being what the car did over the step of `dt_secs`
    /// that ended at this measurement.
    pub fn observe(
        &mut self,
        vehicle: &Vehicle,
        theta_rad: f64,
        phi_rad: f64,
        v_mps: f64,
        dt_secs: f64,
    ) {
        if let Some(theta0) = self.last_theta {
            // Eq. 1: d theta = v dt sin(phi) / l.
            let x = v_mps * dt_secs * phi_rad.sin() / vehicle.wheelbase;
            let y = wrap_pi(theta_rad - theta0);
            let ds = (v_mps * dt_secs * phi_rad.cos()).abs();
            let keep = (-ds / FORGET_M).exp();
            self.sxy = keep * self.sxy + x * y;
            self.sxx = keep * self.sxx + x * x;
            self.turn = keep * self.turn + x.abs();
        }
        self.last_theta = Some(theta_rad);
    }

    /// The estimate of the true over the believed curvature gain (1 until enough turning
    /// is seen).
    pub fn k(&self) -> f64 {
        if self.turn < MIN_TURN_RAD || self.sxx <= 0.0 {
            return 1.0;
        }
        (self.sxy / self.sxx).clamp(1.0 - MAX_DEVIATION, 1.0 + MAX_DEVIATION)
    }

    /// Forgets the last measurement (the car stood still or a new run starts), keeping
    /// the sums.
    pub fn pause(&mut self) {
        self.last_theta = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A car that turns 8 % less than Eq. 1 says, measured exactly: the estimate is 0.92.
    #[test]
    fn recovers_the_gain_of_a_weaker_car() {
        let car = Vehicle::camry();
        let mut g = CurvatureGain::default();
        assert_eq!(g.k(), 1.0);
        let (phi, v, dt) = (0.4f64, 1.0, 0.05);
        let mut theta = 0.0;
        for _ in 0..200 {
            g.observe(&car, theta, phi, v, dt);
            theta += 0.92 * v * dt * phi.sin() / car.wheelbase;
        }
        assert!((g.k() - 0.92).abs() < 1e-9, "{}", g.k());
    }
}
