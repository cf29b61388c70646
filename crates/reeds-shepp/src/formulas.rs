//! The eight base formulas of Reeds & Shepp (1990), section 8, for a unit turning radius.
//!
//! Each solves one word family for a goal `(x, y, phi)` seen from a start at the origin
//! heading along +x, and returns the word's parameters `(t, u, v)` when the word exists
//! with the signs its name demands. The formulation (including the corrections to the
//! paper's typos in 8.3/8.4 and 8.11) follows OMPL's `ReedsSheppStateSpace`, which is the
//! reference most implementations are checked against. The symmetries that turn these
//! eight into the 48 words live in [`crate::words`].

use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Slack on the sign and domain tests, in turning radii: a parameter this close to
/// zero on the wrong side counts as zero (and is set to zero), and a square root or
/// arc sine this close outside its domain is taken at the domain's edge. Goals that
/// lie on a word's boundary (`L+ R+`, which is `L+ S+ R+` with a zero line) come out of
/// the formulas a few rounding errors to either side; without the slack the optimum was
/// missed about once in a few thousand random drivable paths. Setting a parameter of at
/// most `1e-10` to zero moves the end pose by at most `1e-10 r`.
const TOL: f64 = 1e-10;

/// `x` if it is non-negative up to [`TOL`] (then clamped to >= 0).
#[inline]
fn nonneg(x: f64) -> Option<f64> {
    (x >= -TOL).then_some(x.max(0.0))
}

/// `x` if it is non-positive up to [`TOL`] (then clamped to <= 0).
#[inline]
fn nonpos(x: f64) -> Option<f64> {
    (x <= TOL).then_some(x.min(0.0))
}

/// Wraps an angle to `[-pi, pi]`.
///
/// The formulas only wrap sums of a few angles, so two conditional corrections are
/// enough and much cheaper than `fmod`, which is kept for the general case.
#[inline]
pub(crate) fn mod2pi(x: f64) -> f64 {
    if x.abs() <= 3.0 * PI {
        return if x > PI {
            x - TAU
        } else if x < -PI {
            x + TAU
        } else {
            x
        };
    }
    let v = x % TAU;
    if v < -PI {
        v + TAU
    } else if v > PI {
        v - TAU
    } else {
        v
    }
}

/// `sqrt(a^2 + b^2)` without `hypot`'s overflow protection, which costs more than the
/// rest of a formula; [`crate::solve`] keeps normalised coordinates far below `1e150`.
#[inline]
fn norm(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// A normalised query with the heading's sine and cosine computed once, because every
/// formula needs them and the symmetries only flip their signs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Query {
    pub x: f64,
    pub y: f64,
    pub phi: f64,
    pub sin_phi: f64,
    pub cos_phi: f64,
}

impl Query {
    /// Builds a query, computing `sin` and `cos` of `phi`.
    pub fn new(x: f64, y: f64, phi: f64) -> Query {
        let (sin_phi, cos_phi) = phi.sin_cos();
        Query {
            x,
            y,
            phi,
            sin_phi,
            cos_phi,
        }
    }

    /// Time flip: the goal mirrored through the start's lateral axis. Solving this and
    /// negating every length gives the same word driven in the other gear.
    pub fn timeflip(self) -> Query {
        Query {
            x: -self.x,
            phi: -self.phi,
            sin_phi: -self.sin_phi,
            ..self
        }
    }

    /// Reflection: the goal mirrored through the start's heading axis. Solving this and
    /// swapping left and right gives the mirrored word.
    pub fn reflect(self) -> Query {
        Query {
            y: -self.y,
            phi: -self.phi,
            sin_phi: -self.sin_phi,
            ..self
        }
    }

    /// Backwards: the start seen from the goal, so that solving this and reading the
    /// word in reverse order gives a word that ends where the original starts.
    pub fn backwards(self) -> Query {
        Query {
            x: self.x * self.cos_phi + self.y * self.sin_phi,
            y: self.x * self.sin_phi - self.y * self.cos_phi,
            ..self
        }
    }
}

/// Formula 8.1: `L+ S+ L+`.
pub(crate) fn lp_sp_lp(q: Query) -> Option<[f64; 3]> {
    let xi = q.x - q.sin_phi;
    let eta = q.y - 1.0 + q.cos_phi;
    let u = norm(xi, eta);
    let t = nonneg(eta.atan2(xi))?;
    let v = nonneg(mod2pi(q.phi - t))?;
    Some([t, u, v])
}

/// Formula 8.2: `L+ S+ R+`.
pub(crate) fn lp_sp_rp(q: Query) -> Option<[f64; 3]> {
    let xi = q.x + q.sin_phi;
    let eta = q.y - 1.0 - q.cos_phi;
    let u1_sq = xi * xi + eta * eta;
    if u1_sq >= 4.0 - TOL {
        let t1 = eta.atan2(xi);
        let u = (u1_sq - 4.0).max(0.0).sqrt();
        let theta = 2.0_f64.atan2(u);
        let t = nonneg(mod2pi(t1 + theta))?;
        let v = nonneg(mod2pi(t - q.phi))?;
        return Some([t, u, v]);
    }
    None
}

/// Formulas 8.3 and 8.4 together: `L+ R- L?`. The last arc may take either sign, which
/// covers both `C|C|C` and `C|CC`; the backwards symmetry adds `CC|C`.
pub(crate) fn lp_rm_l(q: Query) -> Option<[f64; 3]> {
    let xi = q.x - q.sin_phi;
    let eta = q.y - 1.0 + q.cos_phi;
    let u1 = norm(xi, eta);
    if u1 <= 4.0 + TOL {
        let theta = eta.atan2(xi);
        let u = nonpos(-2.0 * (0.25 * u1).min(1.0).asin())?;
        let t = nonneg(mod2pi(theta + 0.5 * u + PI))?;
        let v = mod2pi(q.phi - t + u);
        return Some([t, u, v]);
    }
    None
}

/// The `(tau, omega)` helper shared by the two four-arc formulas.
fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod2pi(u - v);
    let (sin_u, cos_u) = u.sin_cos();
    let (sin_d, cos_d) = delta.sin_cos();
    let a = sin_u - sin_d;
    let b = cos_u - cos_d - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (cos_d - v.cos() - cos_u) + 3.0;
    let tau = if t2 < 0.0 {
        mod2pi(t1 + PI)
    } else {
        mod2pi(t1)
    };
    let omega = mod2pi(tau - u + v - phi);
    (tau, omega)
}

/// Formula 8.7: `L+ R+(u) L-(u) R-`, returned as `[t, u, v]` with the word
/// `t, u, -u, v`.
pub(crate) fn lp_rup_lum_rm(q: Query) -> Option<[f64; 3]> {
    let xi = q.x + q.sin_phi;
    let eta = q.y - 1.0 - q.cos_phi;
    let rho = 0.25 * (2.0 + norm(xi, eta));
    if rho <= 1.0 + TOL {
        let u = rho.min(1.0).acos();
        let (t, v) = tau_omega(u, -u, xi, eta, q.phi);
        return Some([nonneg(t)?, u, nonpos(v)?]);
    }
    None
}

/// Formula 8.8: `L+ R-(u) L-(u) R+`, returned as `[t, u, v]` with the word
/// `t, u, u, v`.
pub(crate) fn lp_rum_lum_rp(q: Query) -> Option<[f64; 3]> {
    let xi = q.x + q.sin_phi;
    let eta = q.y - 1.0 - q.cos_phi;
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if (-TOL..=1.0 + TOL).contains(&rho) {
        let u = -rho.clamp(0.0, 1.0).acos();
        if u >= -FRAC_PI_2 - TOL {
            let u = u.max(-FRAC_PI_2);
            let (t, v) = tau_omega(u, u, xi, eta, q.phi);
            return Some([nonneg(t)?, u, nonneg(v)?]);
        }
    }
    None
}

/// Formula 8.9: `L+ R-(pi/2) S- L-`, returned as `[t, u, v]` with the word
/// `t, -pi/2, u, v`.
pub(crate) fn lp_rm_sm_lm(q: Query) -> Option<[f64; 3]> {
    let xi = q.x - q.sin_phi;
    let eta = q.y - 1.0 + q.cos_phi;
    let rho = norm(xi, eta);
    if rho >= 2.0 - TOL {
        let theta = eta.atan2(xi);
        let r = (rho * rho - 4.0).max(0.0).sqrt();
        let u = nonpos(2.0 - r)?;
        let t = nonneg(mod2pi(theta + r.atan2(-2.0)))?;
        let v = nonpos(mod2pi(q.phi - FRAC_PI_2 - t))?;
        return Some([t, u, v]);
    }
    None
}

/// Formula 8.10: `L+ R-(pi/2) S- R-`, returned as `[t, u, v]` with the word
/// `t, -pi/2, u, v`.
pub(crate) fn lp_rm_sm_rm(q: Query) -> Option<[f64; 3]> {
    let xi = q.x + q.sin_phi;
    let eta = q.y - 1.0 - q.cos_phi;
    let rho = norm(eta, xi);
    if rho >= 2.0 - TOL {
        let t = nonneg(xi.atan2(-eta))?;
        let u = nonpos(2.0 - rho)?;
        let v = nonpos(mod2pi(t + FRAC_PI_2 - q.phi))?;
        return Some([t, u, v]);
    }
    None
}

/// Formula 8.11: `L+ R-(pi/2) S- L-(pi/2) R+`, returned as `[t, u, v]` with the word
/// `t, -pi/2, u, -pi/2, v`.
pub(crate) fn lp_rm_s_lm_rp(q: Query) -> Option<[f64; 3]> {
    let xi = q.x + q.sin_phi;
    let eta = q.y - 1.0 - q.cos_phi;
    let rho = norm(xi, eta);
    if rho >= 2.0 - TOL {
        let u = nonpos(4.0 - (rho * rho - 4.0).max(0.0).sqrt())?;
        let t = nonneg(mod2pi(
            ((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta),
        ))?;
        let v = nonneg(mod2pi(t - q.phi))?;
        return Some([t, u, v]);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mod2pi_wraps_into_the_closed_half_turn_range() {
        assert!((mod2pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((mod2pi(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-15);
        assert!((mod2pi(7.0 * TAU + 0.25) - 0.25).abs() < 1e-12);
        assert_eq!(mod2pi(0.5), 0.5);
        // Both branches agree at the switch-over.
        for x in [2.9 * PI, 3.1 * PI, -2.9 * PI, -3.1 * PI, 1e6] {
            let reference = (x + PI).rem_euclid(TAU) - PI;
            assert!((mod2pi(x) - reference).abs() < 1e-9, "{x}");
        }
    }

    #[test]
    fn lsl_for_a_goal_straight_ahead_is_a_pure_line() {
        // Goal 3 radii ahead, same heading: t = v = 0, u = 3.
        let p = lp_sp_lp(Query::new(3.0, 0.0, 0.0)).unwrap_or([f64::NAN; 3]);
        assert!(p[0].abs() < 1e-15 && (p[1] - 3.0).abs() < 1e-15 && p[2].abs() < 1e-15);
    }

    #[test]
    fn lsl_for_a_quarter_turn_left_is_one_arc() {
        // A quarter circle of radius 1 from the origin ends at (1, 1) heading +y.
        let p = lp_sp_lp(Query::new(1.0, 1.0, FRAC_PI_2)).unwrap_or([f64::NAN; 3]);
        // The two arcs of the word are interchangeable here; only their sum is fixed.
        assert!((p[0] + p[2] - FRAC_PI_2).abs() < 1e-12, "{p:?}");
        assert!(p[1].abs() < 1e-12, "{p:?}");
    }
}
