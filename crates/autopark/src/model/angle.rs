//! Angle helpers. Radians everywhere inside the library; degrees only at the edges.

use std::f64::consts::{PI, TAU};

/// Wraps an angle to (-pi, pi], the interval the paper's Eqs. 14-15 assume.
///
/// ```
/// use autopark::model::angle::wrap_pi;
/// assert!((wrap_pi(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// assert!((wrap_pi(-std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// assert!((wrap_pi(0.5) - 0.5).abs() < 1e-15);
/// ```
pub fn wrap_pi(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    let mut r = a.rem_euclid(TAU); // [0, 2pi)
    if r > PI {
        r -= TAU;
    }
    r
}

/// Degrees to radians.
pub fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// The smallest absolute difference between two headings, in [0, pi].
pub fn heading_error(a: f64, b: f64) -> f64 {
    wrap_pi(a - b).abs()
}
