//! The car's estimate of its own localisation bias, from spaces it sees.
//!
//! The simulated car's absolute pose measurement carries a slowly drifting bias
//! (first-order Gauss-Markov, [`crate::model::plant::PlantParams::bias_m`]), which no
//! controller can see: parking 0.1 m from a space's centre then fails whenever the bias
//! alone is larger. A car with park sensors also measures a mapped space's pose relative
//! to itself, without that bias. The difference of the two measurements is the bias plus
//! white noise, so a Kalman filter per axis (x, y, heading) estimates it, and the car
//! reports the absolute measurement less the estimate. The plant's biases are independent
//! per axis; the observation's errors are not quite (the relative heading's noise swings
//! the position fix by the distance times the angle), and three scalar filters treat them
//! as independent, with that swing added to the position's variance: an approximation, which the
//! test in `sim::car` checks by holding the estimate's error to the filter's own variance.
//!
//! Written here rather than taken from a crate: three scalar filters of a known
//! Gauss-Markov model are a few lines, and a general Kalman crate would bring matrices
//! for what is a division.

use crate::model::angle::wrap_pi;
use crate::model::vehicle::Pose;

/// The bias estimate per axis (x m, y m, heading rad) and its variance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasEstimate {
    /// Estimated bias.
    pub mean: [f64; 3],
    /// Variance of the estimate's error.
    pub var: [f64; 3],
}

impl BiasEstimate {
    /// The bias is zero at the start of a run, and known to be.
    pub fn zero() -> Self {
        BiasEstimate {
            mean: [0.0; 3],
            var: [0.0; 3],
        }
    }

    /// One step of the bias model over `dt_secs`: the bias decays with time constant
    /// `tau_secs` toward zero and gains the variance that keeps it at its stationary
    /// standard deviations `sigma` (as the plant steps it).
    pub fn predict(&mut self, dt_secs: f64, tau_secs: f64, sigma: [f64; 3]) {
        let a = (-dt_secs / tau_secs).exp();
        for ((m, v), s) in self.mean.iter_mut().zip(&mut self.var).zip(sigma) {
            *m *= a;
            *v = a * a * *v + s * s * (1.0 - a * a);
        }
    }

    /// Takes one observation `z` of the bias (the absolute measurement less the pose
    /// from a space) with noise variances `r` per axis.
    pub fn update(&mut self, z: [f64; 3], r: [f64; 3]) {
        for k in 0..3 {
            let s = self.var[k] + r[k];
            if s <= 0.0 {
                continue;
            }
            let gain = self.var[k] / s;
            let innovation = if k == 2 {
                wrap_pi(z[k] - self.mean[k])
            } else {
                z[k] - self.mean[k]
            };
            self.mean[k] += gain * innovation;
            self.var[k] *= 1.0 - gain;
        }
    }

    /// `measured` less the estimated bias.
    pub fn correct(&self, measured: Pose) -> Pose {
        Pose::new(
            measured.x - self.mean[0],
            measured.y - self.mean[1],
            wrap_pi(measured.theta - self.mean[2]),
        )
    }
}

/// The mapped space pose nearest to `truth` within `range_m` of it, if any.
pub fn nearest_in_range(landmarks: &[Pose], truth: Pose, range_m: f64) -> Option<Pose> {
    landmarks
        .iter()
        .map(|l| (l.position().distance(truth.position()), *l))
        .filter(|(d, _)| *d <= range_m)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, l)| l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With no observation the estimate stays at zero and its variance grows to the
    /// stationary one, as the bias's own does: sigma^2 (1 - a^(2n)).
    #[test]
    fn the_variance_grows_as_the_bias_does() {
        let mut b = BiasEstimate::zero();
        let (dt, tau, sigma) = (0.05, 60.0, 0.05);
        for _ in 0..400 {
            b.predict(dt, tau, [sigma; 3]);
        }
        let a2n = (-2.0 * 400.0 * dt / tau).exp();
        assert!((b.var[0] - sigma * sigma * (1.0 - a2n)).abs() < 1e-12);
        assert_eq!(b.mean, [0.0; 3]);
    }

    /// A constant bias seen through noise-free observations is learnt; with equal prior
    /// and noise variance, one update goes half way (gain 1/2).
    #[test]
    fn one_update_with_equal_variances_goes_half_way() {
        let mut b = BiasEstimate {
            mean: [0.0; 3],
            var: [1e-4; 3],
        };
        b.update([0.04, -0.02, 0.01], [1e-4; 3]);
        assert!((b.mean[0] - 0.02).abs() < 1e-15);
        assert!((b.mean[1] + 0.01).abs() < 1e-15);
        assert!((b.var[2] - 0.5e-4).abs() < 1e-15);
        let p = b.correct(Pose::new(1.0, 1.0, 0.0));
        assert!((p.x - 0.98).abs() < 1e-15 && (p.y - 1.01).abs() < 1e-15);
    }

    #[test]
    fn the_nearest_space_in_range() {
        let ls = [Pose::new(0.0, 0.0, 0.0), Pose::new(4.0, 0.0, 0.0)];
        let car = Pose::new(3.0, 0.0, 1.0);
        assert_eq!(nearest_in_range(&ls, car, 5.0), Some(ls[1]));
        assert_eq!(nearest_in_range(&ls, car, 0.5), None);
    }
}
