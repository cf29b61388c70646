//! A turn between two aisles: a straight line, a circular arc, a straight line, driven
//! forward. The paper's pieces (Eq. 6 quintics and lines) join poses of one heading
//! only; a garage's junction turns the car by a right angle, and the fillet is the
//! shortest curve of bounded curvature that does it between two poses whose heading
//! lines cross ahead of the first and behind the second.
//!
//! Written here rather than taken from Reeds-Shepp: a Reeds-Shepp path may back up or
//! loop, and a turn in an aisle must do neither; the fillet's shape has a closed form.

use crate::model::angle::wrap_pi;
use crate::model::path::{Gear, Segment};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// Smallest heading change a fillet makes, radians: below it the poses share a heading
/// and the paper's quintic joins them.
pub const MIN_TURN_RAD: f64 = 1e-3;
/// Largest heading change, radians: a U-turn's heading lines do not cross ahead.
pub const MAX_TURN_RAD: f64 = 170.0 * std::f64::consts::PI / 180.0;
/// The radius a fillet takes when it fits, as a multiple of the smallest: some room
/// under kappa_max for a car that follows with lag, and a sweep that cuts the inner
/// corner less than the widest arc would.
pub const PREFERRED_RADIUS_FACTOR: f64 = 1.25;

/// Line, arc, line from `start`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fillet {
    /// Rear-axle pose it starts from.
    pub start: Pose,
    /// Straight run before the arc, metres.
    pub lead_m: f64,
    /// Radius of the arc, metres.
    pub radius_m: f64,
    /// Signed heading change (positive: a left turn), radians.
    pub turn_rad: f64,
    /// Straight run after the arc, metres.
    pub tail_m: f64,
}

impl Fillet {
    /// The fillet from `from` to `to` with a radius of at least `min_radius_m`, if the
    /// heading line ahead of `from` crosses the one behind `to` far enough from both for
    /// the arc to fit.
    ///
    /// ```
    /// use autopark::manoeuvre::fillet::Fillet;
    /// use autopark::model::vehicle::Pose;
    /// // East along y = 0, then north along x = 20: the lines cross at (20, 0).
    /// let f = Fillet::between(
    ///     Pose::new(0.0, 0.0, 0.0),
    ///     Pose::new(20.0, 15.0, std::f64::consts::FRAC_PI_2),
    ///     4.0,
    /// )
    /// .unwrap();
    /// assert!((f.radius_m - 5.0).abs() < 1e-9);
    /// assert!((f.lead_m - 15.0).abs() < 1e-9 && (f.tail_m - 10.0).abs() < 1e-9);
    /// ```
    pub fn between(from: Pose, to: Pose, min_radius_m: f64) -> Option<Fillet> {
        let turn = wrap_pi(to.theta - from.theta);
        if !(MIN_TURN_RAD..=MAX_TURN_RAD).contains(&turn.abs())
            || min_radius_m.is_nan()
            || min_radius_m <= 0.0
        {
            return None;
        }
        // from + s h_a = to - t h_b: the corner, s ahead of `from`, t behind `to`.
        let (ha, hb) = (from.heading(), to.heading());
        let d = to.position() - from.position();
        let det = ha.perp_dot(hb);
        if det.abs() < 1e-12 {
            return None;
        }
        let s = d.perp_dot(hb) / det;
        let t = ha.perp_dot(d) / det;
        let k = (0.5 * turn.abs()).tan();
        let fits = s.min(t) / k;
        if !(fits.is_finite() && fits >= min_radius_m) {
            return None;
        }
        let radius_m = fits.min(PREFERRED_RADIUS_FACTOR * min_radius_m);
        let tangent = radius_m * k;
        Some(Fillet {
            start: from,
            lead_m: s - tangent,
            radius_m,
            turn_rad: turn,
            tail_m: t - tangent,
        })
    }

    /// Total length, metres.
    pub fn length_m(&self) -> f64 {
        self.lead_m + self.radius_m * self.turn_rad.abs() + self.tail_m
    }

    /// The whole turn as one forward segment, sampled `spacing_m` apart; where two
    /// pieces meet, the sample is kept once (with the arc's curvature).
    pub fn segment(&self, spacing_m: f64) -> Segment {
        let mut samples: Vec<(Pose, f64)> = Vec::new();
        for piece in self.segments(spacing_m) {
            let skip = usize::from(!samples.is_empty());
            let joint = piece.points.first().map(|p| p.kappa);
            if let (Some(last), Some(k)) = (samples.last_mut(), joint) {
                if k.abs() > last.1.abs() {
                    last.1 = k;
                }
            }
            samples.extend(piece.points.iter().skip(skip).map(|p| (p.pose, p.kappa)));
        }
        Segment::from_samples(Gear::Forward, samples)
    }

    /// The three pieces, sampled `spacing_m` apart (a piece of zero length is left out).
    pub fn segments(&self, spacing_m: f64) -> Vec<Segment> {
        let mut out = Vec::with_capacity(3);
        let mut at = self.start;
        if self.lead_m > 1e-9 {
            let s = Segment::line(at, self.lead_m, Gear::Forward, spacing_m);
            at = s.end().unwrap_or(at);
            out.push(s);
        }
        let kappa = self.turn_rad.signum() / self.radius_m;
        let arc = Segment::arc(
            at,
            kappa,
            self.radius_m * self.turn_rad.abs(),
            Gear::Forward,
            spacing_m,
        );
        at = arc.end().unwrap_or(at);
        out.push(arc);
        if self.tail_m > 1e-9 {
            out.push(Segment::line(at, self.tail_m, Gear::Forward, spacing_m));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn right_turn_ends_on_the_goal() {
        // East, then south along x = 30 to (30, -12): corner (30, 0), s = 30, t = 12;
        // with r_min 4 the radius is 5 (the preferred 1.25 x), tangents of 5 m.
        let to = Pose::new(30.0, -12.0, -FRAC_PI_2);
        let f = Fillet::between(Pose::new(0.0, 0.0, 0.0), to, 4.0).unwrap();
        assert_relative_eq!(f.radius_m, 5.0, epsilon = 1e-9);
        assert_relative_eq!(f.lead_m, 25.0, epsilon = 1e-9);
        assert_relative_eq!(f.tail_m, 7.0, epsilon = 1e-9);
        assert_relative_eq!(
            f.length_m(),
            32.0 + 2.5 * std::f64::consts::PI,
            epsilon = 1e-9
        );
        let segs = f.segments(0.05);
        let end = segs.last().and_then(|s| s.end()).unwrap();
        assert_relative_eq!(end.x, to.x, epsilon = 1e-6);
        assert_relative_eq!(end.y, to.y, epsilon = 1e-6);
        assert_relative_eq!(wrap_pi(end.theta - to.theta), 0.0, epsilon = 1e-9);
        let k: f64 = segs.iter().map(|s| s.max_abs_kappa()).fold(0.0, f64::max);
        assert_relative_eq!(k, 0.2, epsilon = 1e-9);
        let one = f.segment(0.05);
        assert_relative_eq!(one.length_m(), f.length_m(), epsilon = 1e-3);
        assert_eq!(one.end().map(|p| (p.x - to.x).abs() < 1e-6), Some(true));
    }

    #[test]
    fn tight_corners_and_behind_are_refused() {
        let from = Pose::new(0.0, 0.0, 0.0);
        // Corner 3 m ahead: a 4 m radius needs 4 m of tangent.
        assert!(Fillet::between(from, Pose::new(3.0, 10.0, FRAC_PI_2), 4.0).is_none());
        // Corner behind the start.
        assert!(Fillet::between(from, Pose::new(-10.0, 10.0, FRAC_PI_2), 4.0).is_none());
        // Same heading: a quintic's job.
        assert!(Fillet::between(from, Pose::new(10.0, 1.0, 0.0), 4.0).is_none());
        // A tight fit takes the largest radius that fits, not less than the smallest.
        let f = Fillet::between(from, Pose::new(4.5, 9.0, FRAC_PI_2), 4.0).unwrap();
        assert_relative_eq!(f.radius_m, 4.5, epsilon = 1e-9);
        assert_relative_eq!(f.lead_m, 0.0, epsilon = 1e-9);
    }
}
