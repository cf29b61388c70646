//! Exact motion along a circular arc or a line, the one primitive every pose and sample
//! of a path is computed with.

/// The pose reached from `pose = (x, y, theta)` after a signed distance `d` (negative:
/// in reverse) at constant curvature `kappa` (`d theta / d s` along the heading).
///
/// Uses the chord form: the displacement is `d * sinc(dtheta / 2)` along the mean
/// heading, which is exact for any arc and stays well conditioned as `kappa -> 0`, so
/// lines and arcs need no separate code path.
pub(crate) fn advance(pose: (f64, f64, f64), kappa: f64, d: f64) -> (f64, f64, f64) {
    let dtheta = kappa * d;
    let half = 0.5 * dtheta;
    let sinc = if half.abs() < 1e-4 {
        // Taylor series to the h^4 term: the error (h^6/5040) is below 1e-27.
        let h2 = half * half;
        1.0 - h2 / 6.0 + h2 * h2 / 120.0
    } else {
        half.sin() / half
    };
    let chord = d * sinc;
    let (sin_m, cos_m) = (pose.2 + half).sin_cos();
    (
        pose.0 + chord * cos_m,
        pose.1 + chord * sin_m,
        pose.2 + dtheta,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn a_half_circle_left_of_radius_two_ends_four_metres_to_the_left() {
        let (x, y, th) = advance((0.0, 0.0, 0.0), 0.5, 2.0 * PI);
        assert!(x.abs() < 1e-12 && (y - 4.0).abs() < 1e-12 && (th - PI).abs() < 1e-12);
    }

    #[test]
    fn reversing_on_full_right_lock_follows_the_same_circle_backwards() {
        // Radius 1, right lock, reverse a quarter turn from heading +x: the centre is at
        // (0, -1); backing up moves the car to (-1, -1) heading +y.
        let (x, y, th) = advance((0.0, 0.0, 0.0), -1.0, -FRAC_PI_2);
        assert!(
            (x + 1.0).abs() < 1e-12 && (y + 1.0).abs() < 1e-12,
            "{x} {y}"
        );
        assert!((th - FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn the_series_branch_agrees_with_the_closed_form_near_its_threshold() {
        // Just below and above |dtheta/2| = 1e-4 the two branches must agree.
        for d in [1.999e-4, 2.001e-4] {
            let (x, y, _) = advance((0.0, 0.0, 0.0), 1.0, d);
            // Closed forms without cancellation: x = sin d, y = 1 - cos d = 2 sin^2(d/2).
            let (cx, cy) = (d.sin(), 2.0 * (0.5 * d).sin().powi(2));
            assert!(
                (x - cx).abs() < 1e-15 * cx && (y - cy).abs() < 1e-14 * cy,
                "{x} {y}"
            );
        }
    }
}
