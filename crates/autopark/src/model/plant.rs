//! The car as it is, not as the planner believes it: actuator dynamics, model mismatch and
//! sensor errors, as plain data with named presets. A scenario file writes them as its
//! `[plant]` table; [`crate::sim::car::SimulatedCar`] steps them.
//!
//! Why presets: the planner and the controller are designed on Eq. 1 with steering that
//! turns at once and a car whose wheelbase and steering gain are exact. `ideal` is that
//! car; `realistic` is what a production electric power steering and a parking-speed
//! drive give (a rate limit of 0.5 rad/s at the wheels, a lag and a dead time, a speed
//! loop with a lag and an acceleration limit), a few percent of model mismatch, and a
//! localisation with centimetre noise and a drifting bias; `harsh` is about twice that.

use serde::{Deserialize, Serialize};

/// Everything between the controller's commands and the car's true motion, and between
/// the true pose and what the controller sees. SI units, radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// Largest rate of the wheels' steering angle, rad/s; `None`: they turn at once.
    pub steer_rate_rad_s: Option<f64>,
    /// Time constant of the steering's first-order lag, s (0: none).
    pub steer_lag_s: f64,
    /// Dead time between a steering command and the actuator's response, s.
    pub steer_dead_time_s: f64,
    /// Standard deviation of white noise on the commanded steering, radians.
    pub steer_noise_rad: f64,
    /// Time constant of the speed loop's first-order lag, s (0: none).
    pub speed_lag_s: f64,
    /// Largest |acceleration|, m/s^2; `None`: unlimited.
    pub accel_mps2: Option<f64>,
    /// True wheelbase over the planner's.
    pub wheelbase_factor: f64,
    /// True wheel angle over the actuator's angle (steering gain).
    pub steer_gain: f64,
    /// Standard deviation of white noise on the measured position, per axis, metres.
    pub pose_noise_m: f64,
    /// Standard deviation of white noise on the measured heading, radians.
    pub heading_noise_rad: f64,
    /// Stationary standard deviation of the position bias (first-order Gauss-Markov,
    /// zero at the start of a run), per axis, metres.
    pub bias_m: f64,
    /// Stationary standard deviation of the heading bias, radians.
    pub bias_heading_rad: f64,
    /// Correlation time of the biases, s.
    pub bias_time_s: f64,
    /// Distance from the rear axle's centre to a space's centre within which the car's
    /// own sensors (surround cameras, ultrasonic park sensors) see the space and measure
    /// its pose relative to the car, m; 0: no such sensing. Why: the bias is the drift of
    /// an absolute localisation, common to the whole lot map; a pose measured relative to
    /// a mapped space does not share it, which is how parking systems place the car in a
    /// space to centimetres (`sim::slot_localiser`).
    #[serde(default)]
    pub slot_range_m: f64,
    /// Standard deviation of that relative measurement's position, per axis, m.
    #[serde(default)]
    pub slot_noise_m: f64,
    /// Standard deviation of its heading, radians.
    #[serde(default)]
    pub slot_noise_heading_rad: f64,
}

/// The named presets, in the order the docs list them.
pub const PRESETS: [&str; 3] = ["ideal", "realistic", "harsh"];

impl PlantParams {
    /// The planner's own car: steering at once, exact model, exact measurement.
    pub fn ideal() -> Self {
        PlantParams {
            steer_rate_rad_s: None,
            steer_lag_s: 0.0,
            steer_dead_time_s: 0.0,
            steer_noise_rad: 0.0,
            speed_lag_s: 0.0,
            accel_mps2: None,
            wheelbase_factor: 1.0,
            steer_gain: 1.0,
            pose_noise_m: 0.0,
            heading_noise_rad: 0.0,
            bias_m: 0.0,
            bias_heading_rad: 0.0,
            bias_time_s: 60.0,
            slot_range_m: 0.0,
            slot_noise_m: 0.0,
            slot_noise_heading_rad: 0.0,
        }
    }

    /// A production car at parking speed (see the module docs). The bias, zero at the
    /// start, has a standard deviation of about 3.5 cm per axis (4.4 cm in distance on
    /// average) after a 20 s manoeuvre.
    pub fn realistic() -> Self {
        PlantParams {
            steer_rate_rad_s: Some(0.5),
            steer_lag_s: 0.15,
            steer_dead_time_s: 0.1,
            steer_noise_rad: 0.0,
            speed_lag_s: 0.4,
            accel_mps2: Some(1.0),
            wheelbase_factor: 1.03,
            steer_gain: 0.95,
            pose_noise_m: 0.02,
            heading_noise_rad: 0.5f64.to_radians(),
            bias_m: 0.05,
            bias_heading_rad: 0.5f64.to_radians(),
            bias_time_s: 60.0,
            // Off in the preset (the car has no such sensor); a scenario turns it
            // on with `[plant] slot_range_m`, and these are its errors then.
            slot_range_m: 0.0,
            slot_noise_m: 0.02,
            slot_noise_heading_rad: 0.5f64.to_radians(),
        }
    }

    /// About twice [`Self::realistic`]: half the steering rate and acceleration, twice the
    /// lags, dead time, mismatch, noise and bias.
    pub fn harsh() -> Self {
        PlantParams {
            steer_rate_rad_s: Some(0.25),
            steer_lag_s: 0.3,
            steer_dead_time_s: 0.2,
            steer_noise_rad: 0.0,
            speed_lag_s: 0.8,
            accel_mps2: Some(0.5),
            wheelbase_factor: 1.06,
            steer_gain: 0.90,
            pose_noise_m: 0.04,
            heading_noise_rad: 1f64.to_radians(),
            bias_m: 0.10,
            bias_heading_rad: 1f64.to_radians(),
            bias_time_s: 60.0,
            slot_range_m: 0.0,
            slot_noise_m: 0.04,
            slot_noise_heading_rad: 1f64.to_radians(),
        }
    }

    /// The preset of this name.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "ideal" => Some(Self::ideal()),
            "realistic" => Some(Self::realistic()),
            "harsh" => Some(Self::harsh()),
            _ => None,
        }
    }

    /// The first field that breaks its bound, as `(field, value, rule)`; field names are
    /// the scenario file's (degrees where the file writes degrees).
    pub fn check(&self) -> Result<(), (&'static str, f64, &'static str)> {
        let deg = f64::to_degrees;
        let in_range = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if let Some(r) = self.steer_rate_rad_s {
            if !(r.is_finite() && r > 0.0) {
                return Err(("steer_rate_deg_s", deg(r), "must be finite and > 0"));
            }
        }
        if let Some(a) = self.accel_mps2 {
            if !(a.is_finite() && a > 0.0) {
                return Err(("accel_mps2", a, "must be finite and > 0"));
            }
        }
        let spans: [(&'static str, f64, f64, f64, &'static str); 14] = [
            (
                "steer_lag_s",
                self.steer_lag_s,
                0.0,
                5.0,
                "must lie in [0, 5] s",
            ),
            (
                "steer_dead_time_s",
                self.steer_dead_time_s,
                0.0,
                2.0,
                "must lie in [0, 2] s",
            ),
            (
                "steer_noise_deg",
                deg(self.steer_noise_rad),
                0.0,
                10.0,
                "must lie in [0, 10] deg",
            ),
            (
                "speed_lag_s",
                self.speed_lag_s,
                0.0,
                5.0,
                "must lie in [0, 5] s",
            ),
            (
                "wheelbase_factor",
                self.wheelbase_factor,
                0.5,
                2.0,
                "must lie in [0.5, 2]",
            ),
            (
                "steer_gain",
                self.steer_gain,
                0.5,
                1.5,
                "must lie in [0.5, 1.5]",
            ),
            (
                "pose_noise_m",
                self.pose_noise_m,
                0.0,
                1.0,
                "must lie in [0, 1] m",
            ),
            (
                "heading_noise_deg",
                deg(self.heading_noise_rad),
                0.0,
                10.0,
                "must lie in [0, 10] deg",
            ),
            ("bias_m", self.bias_m, 0.0, 1.0, "must lie in [0, 1] m"),
            (
                "bias_heading_deg",
                deg(self.bias_heading_rad),
                0.0,
                10.0,
                "must lie in [0, 10] deg",
            ),
            (
                "bias_time_s",
                self.bias_time_s,
                0.1,
                1e4,
                "must lie in [0.1, 10000] s",
            ),
            (
                "slot_range_m",
                self.slot_range_m,
                0.0,
                50.0,
                "must lie in [0, 50] m",
            ),
            (
                "slot_noise_m",
                self.slot_noise_m,
                0.0,
                1.0,
                "must lie in [0, 1] m",
            ),
            (
                "slot_noise_heading_deg",
                deg(self.slot_noise_heading_rad),
                0.0,
                10.0,
                "must lie in [0, 10] deg",
            ),
        ];
        for (field, v, lo, hi, rule) in spans {
            if !in_range(v, lo, hi) {
                return Err((field, v, rule));
            }
        }
        Ok(())
    }
}

/// Extra sensor and actuator faults laid over a plant for robustness runs (`batch
/// --noise`): each field that is set replaces the plant's.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Noise {
    /// Standard deviation of the measured position, per axis, metres.
    pub pose_m: f64,
    /// Standard deviation of the measured heading, radians.
    pub heading_rad: f64,
    /// Standard deviation added to the commanded steering, radians.
    pub steer_rad: f64,
    /// Largest steering rate, rad/s.
    pub steer_rate_limit_rad_s: Option<f64>,
}

impl PlantParams {
    /// This plant with the faults that `noise` sets (non-zero fields) in place of its own.
    pub fn with_noise(mut self, noise: &Noise) -> Self {
        if noise.pose_m > 0.0 {
            self.pose_noise_m = noise.pose_m;
        }
        if noise.heading_rad > 0.0 {
            self.heading_noise_rad = noise.heading_rad;
        }
        if noise.steer_rad > 0.0 {
            self.steer_noise_rad = noise.steer_rad;
        }
        if noise.steer_rate_limit_rad_s.is_some() {
            self.steer_rate_rad_s = noise.steer_rate_limit_rad_s;
        }
        self
    }
}

impl Default for PlantParams {
    /// The realistic car: what `run`, `demo`, `batch` and `tpcap` drive unless told.
    fn default() -> Self {
        Self::realistic()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_pass_their_own_bounds_and_harsh_is_about_twice_realistic() {
        for name in PRESETS {
            assert_eq!(PlantParams::preset(name).map(|p| p.check()), Some(Ok(())));
        }
        let (r, h) = (PlantParams::realistic(), PlantParams::harsh());
        assert_eq!(h.steer_lag_s, 2.0 * r.steer_lag_s);
        assert_eq!(h.speed_lag_s, 2.0 * r.speed_lag_s);
        assert!(((h.wheelbase_factor - 1.0) - 2.0 * (r.wheelbase_factor - 1.0)).abs() < 1e-12);
        assert_eq!(h.bias_m, 2.0 * r.bias_m);
        assert!(PlantParams::preset("sporty").is_none());
    }

    #[test]
    fn a_bad_value_names_its_field() {
        let mut p = PlantParams::realistic();
        p.steer_gain = 3.0;
        assert_eq!(p.check().unwrap_err().0, "steer_gain");
        p = PlantParams::realistic();
        p.steer_rate_rad_s = Some(-1.0);
        assert_eq!(p.check().unwrap_err().0, "steer_rate_deg_s");
        p = PlantParams::realistic();
        p.bias_time_s = f64::NAN;
        assert_eq!(p.check().unwrap_err().0, "bias_time_s");
    }
}
