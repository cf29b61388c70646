//! Joining two poses that share a heading: the paper's trajectory1 (an Eq. 6 quintic when
//! it respects kappa_max) or trajectory1 + trajectory2 (the quintic at the sharpest
//! feasible length, then a straight line).

use crate::manoeuvre::quintic::Quintic;
use crate::model::path::{Gear, Segment};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// Sample spacing of joined paths, metres. The swept test is exact on the sampled
/// polyline, which departs from the curve by at most kappa ds^2 / 8 (0.45 mm here).
pub const SPACING_M: f64 = 0.1;

/// Why two poses cannot be joined this way.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ConnectError {
    /// The headings differ; a quintic joins poses of one heading only.
    Heading {
        /// Heading difference, radians.
        diff_rad: f64,
    },
    /// The start-slope quintic (a start turned from the goal's heading) needs more
    /// curvature than allowed.
    StartSlope {
        /// Distance along the leg where the limit is first broken, metres.
        at_m: f64,
        /// The curvature there, 1/m.
        kappa: f64,
    },
    /// The lateral offset needs more curvature than allowed over the distance available.
    Curvature {
        /// Longitudinal distance available, metres.
        available_m: f64,
        /// Shortest quintic for the offset, metres.
        needed_m: f64,
    },
}

impl std::fmt::Display for ConnectError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ConnectError::Heading { diff_rad } => {
                write!(f, "headings differ by {:.1} deg", diff_rad.to_degrees())
            }
            ConnectError::StartSlope { at_m, kappa } => write!(
                f,
                "curvature: leaving the start's heading needs {kappa:.3} 1/m at {at_m:.2} m"
            ),
            ConnectError::Curvature { available_m, needed_m } => write!(
                f,
                "curvature: the lateral shift needs {needed_m:.2} m but only {available_m:.2} m are available"
            ),
        }
    }
}

/// Largest heading difference [`join_from_any`] bends away with a start-slope quintic.
pub const MAX_START_HEADING_RAD: f64 = 0.35;

/// Like [`join`], but `from` may be turned from `to`'s heading by up to
/// [`MAX_START_HEADING_RAD`]: the car that re-plans mid-aisle rarely has exactly the
/// aisle's heading. The leg is the quintic `y = b3 s^3 + b4 s^4 + b5 s^5` (s = x / X) with
/// slope `m = tan(dtheta)` and zero curvature at the start, and value, slope and curvature
/// zero at the goal; with m = 0 it is Eq. 6 (b3 = 10Y - 4mX, b4 = 7mX - 15Y, b5 = 6Y - 3mX).
pub fn join_from_any(from: Pose, to: Pose, kappa_max: f64) -> Result<Vec<Segment>, ConnectError> {
    let local = from.to_local(&to);
    if local.theta.abs() <= 1e-6 {
        return join(from, to, kappa_max);
    }
    if local.theta.abs() > MAX_START_HEADING_RAD || local.x.abs() < 1e-6 {
        return Err(ConnectError::Heading {
            diff_rad: local.theta,
        });
    }
    let (xx, yy, m) = (local.x, local.y, local.theta.tan());
    let (b3, b4, b5) = (
        10.0 * yy - 4.0 * m * xx,
        7.0 * m * xx - 15.0 * yy,
        6.0 * yy - 3.0 * m * xx,
    );
    let y = |x: f64| {
        let s = x / xx;
        s * s * s * (b3 + s * (b4 + s * b5))
    };
    let dy = |x: f64| {
        let s = x / xx;
        s * s * (3.0 * b3 + s * (4.0 * b4 + 5.0 * s * b5)) / xx
    };
    let d2y = |x: f64| {
        let s = x / xx;
        s * (6.0 * b3 + s * (12.0 * b4 + 20.0 * s * b5)) / (xx * xx)
    };
    let n = ((local.x.hypot(local.y) / SPACING_M).ceil() as usize).max(8);
    let mut samples = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let x = xx * (1.0 - i as f64 / n as f64);
        let d = dy(x);
        let kappa = d2y(x) / (1.0 + d * d).powf(1.5);
        if kappa.abs() > kappa_max {
            return Err(ConnectError::StartSlope {
                at_m: (xx - x).abs(),
                kappa,
            });
        }
        samples.push((Pose::new(x, y(x), d.atan()).to_world(&to), kappa));
    }
    // The heading change between neighbouring samples, read as a curvature: the check
    // that does not depend on where the samples fall. With |x| far below the lateral
    // shift, the quintic in x stands almost across the aisle; its curvature peaks
    // between samples, so the samples pass the check above while the path turns by
    // about 90 deg within a few centimetres. Batch variation 135 of paper-lot (reserve
    // 0.2) had one: 1.5 m sideways within 0.1 mm along, driven into a parked car with
    // the guard off.
    let mut along = 0.0;
    for w in samples.windows(2) {
        let ds = (w[1].0.position() - w[0].0.position()).length().max(1e-9);
        along += ds;
        let k = crate::model::angle::wrap_pi(w[1].0.theta - w[0].0.theta).abs() / ds;
        if k > kappa_max * 1.05 {
            return Err(ConnectError::StartSlope {
                at_m: along,
                kappa: k,
            });
        }
    }
    let gear = if xx > 0.0 {
        Gear::Reverse
    } else {
        Gear::Forward
    };
    Ok(vec![Segment::from_samples(gear, samples)])
}

/// Joins `from` to `to` (same heading within 1e-6 rad): a single quintic if it is within
/// `kappa_max`, else the shortest feasible quintic followed by a straight line. The gear
/// follows from whether `to` lies ahead of or behind `from`. Returns no segment when the
/// poses coincide.
pub fn join(from: Pose, to: Pose, kappa_max: f64) -> Result<Vec<Segment>, ConnectError> {
    let local = from.to_local(&to); // `from` in the frame of `to`
    if local.theta.abs() > 1e-6 {
        return Err(ConnectError::Heading {
            diff_rad: local.theta,
        });
    }
    let (x, y) = (local.x, local.y);
    if x.abs() < 1e-9 && y.abs() < 1e-9 {
        return Ok(Vec::new());
    }
    if y.abs() < 1e-9 {
        let gear = if x < 0.0 {
            Gear::Forward
        } else {
            Gear::Reverse
        };
        return Ok(vec![Segment::line(from, x.abs(), gear, SPACING_M)]);
    }
    let q = Quintic { x_e: x, y_e: y };
    if q.is_feasible(kappa_max) {
        return Ok(vec![q.segment(&to, SPACING_M)]);
    }
    let need = Quintic::min_length_for_offset(y, kappa_max);
    if need > x.abs() {
        return Err(ConnectError::Curvature {
            available_m: x.abs(),
            needed_m: need,
        });
    }
    // Shift laterally first (the sharpest feasible quintic), then run straight to `to`.
    let sign = x.signum();
    let mid = Pose::new(sign * (x.abs() - need), 0.0, 0.0).to_world(&to);
    let q = Quintic {
        x_e: sign * need,
        y_e: y,
    };
    let curve = q.segment(&mid, SPACING_M);
    let gear = curve.gear;
    let line = Segment::line(mid, x.abs() - need, gear, SPACING_M);
    Ok(vec![curve, line])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_offsets_take_a_line_after_the_curve() {
        let k = 1.0 / 2.755;
        let from = Pose::new(0.0, 0.0, 0.0);
        let to = Pose::new(20.0, 2.0, 0.0);
        let segs = join(from, to, k).unwrap();
        // A single quintic over 20 m for 2 m is feasible.
        assert_eq!(segs.len(), 1);
        assert_eq!(segs[0].gear, Gear::Forward);
        let end = segs[0].end().unwrap();
        assert!((end.x - 20.0).abs() < 1e-9 && (end.y - 2.0).abs() < 1e-9);
        // 4 m over 6 m is not: the sharpest quintic then a line, or an error if too short.
        let segs = join(from, Pose::new(12.0, 4.0, 0.0), k).unwrap();
        assert!(segs.iter().all(|s| s.max_abs_kappa() <= k + 1e-9));
        let end = segs.last().unwrap().end().unwrap();
        assert!((end.x - 12.0).abs() < 1e-9 && (end.y - 4.0).abs() < 1e-9);
        assert!(matches!(
            join(from, Pose::new(3.0, 4.0, 0.0), k),
            Err(ConnectError::Curvature { .. })
        ));
        assert!(matches!(
            join(from, Pose::new(3.0, 4.0, 0.3), k),
            Err(ConnectError::Heading { .. })
        ));
        // Behind: reverse.
        assert_eq!(
            join(from, Pose::new(-5.0, 0.0, 0.0), k).unwrap()[0].gear,
            Gear::Reverse
        );
    }

    #[test]
    fn a_shift_with_no_room_along_the_aisle_is_refused() {
        // Batch variation 135 (paper-lot, reserve 0.2): 1.49 m sideways, 0.1 mm along.
        let to = Pose::new(15.0625, 5.715, 0.0);
        let from = Pose::new(1e-4, -1.49, 0.068).to_world(&to);
        let r = join_from_any(
            from,
            to,
            crate::model::vehicle::Vehicle::camry().kappa_max() * 0.8,
        );
        assert!(
            matches!(r, Err(ConnectError::StartSlope { .. })),
            "{:?}",
            r.map(|s| s[0].points.len())
        );
    }

    #[test]
    fn start_slope_quintic_meets_both_ends() {
        let k = 1.0 / 2.755;
        let from = Pose::new(0.0, 0.0, 0.1);
        let to = Pose::new(15.0, 1.0, 0.0);
        let seg = join_from_any(from, to, k).unwrap().remove(0);
        let (a, b) = (seg.start().unwrap(), seg.end().unwrap());
        assert!((a.position() - from.position()).length() < 1e-9 && (a.theta - 0.1).abs() < 1e-9);
        assert!((b.position() - to.position()).length() < 1e-9 && b.theta.abs() < 1e-9);
        assert!(seg.points.first().unwrap().kappa.abs() < 1e-9);
        assert!(seg.points.last().unwrap().kappa.abs() < 1e-9);
    }
}
