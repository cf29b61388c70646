//! A timed trajectory: what a car (or the TPCAP evaluator) executes, where a [`Path`] is
//! only geometry. Every row carries time, the rear-axle pose, speed, steering, and their
//! rates, so a user can check the limits row by row without re-deriving anything.
//!
//! [`Path`]: crate::model::path::Path

use crate::model::angle::wrap_pi;
use crate::model::path::{Gear, Path, Segment};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// The steering a bicycle of wheelbase `wheelbase_m` holds to drive from `a` to `b` in
/// `gear`: `atan(l dtheta / ds)`, the evaluator's reading of two rows (0 for rows at the
/// same place).
pub fn steer_between(a: Pose, b: Pose, gear: Gear, wheelbase_m: f64) -> f64 {
    let ds = (b.position() - a.position()).length();
    if ds <= 1e-9 {
        return 0.0;
    }
    (wheelbase_m * wrap_pi(b.theta - a.theta) / (gear.sign() * ds)).atan()
}

/// Largest spacing of the samples [`Trajectory::to_path`] gives a tracker, m.
pub const PATH_SPACING_M: f64 = 0.1;

/// Samples strictly between rows `a` and `b` (driven in `gear`) on the circular arc
/// from `a` that ends at `b`'s position with `b`'s heading (chord `|ab|` along the mean
/// heading, as a time-optimal trajectory's rows are), at most [`PATH_SPACING_M`] apart,
/// with the arc's curvature; none when the rows are closer than that.
fn arc_between(a: Pose, b: Pose, gear: Gear) -> Vec<(Pose, f64)> {
    let chord = (b.position() - a.position()).length();
    if chord <= PATH_SPACING_M {
        return Vec::new();
    }
    let dth = b.theta - a.theta;
    // Arc length from the chord: chord = s sinc(dth / 2).
    let half = 0.5 * dth;
    let sinc = if half.abs() < 1e-9 {
        1.0
    } else {
        half.sin() / half
    };
    let s = chord / sinc;
    let n = (s / PATH_SPACING_M).ceil() as usize;
    let kappa = gear.sign() * dth / s;
    let dir = (b.position() - a.position()) / chord;
    // The arc's points, by their chords from `a` (each along a's heading turned by half
    // the heading change so far, the chord of a circle).
    let base = dir.y.atan2(dir.x) - half;
    (1..n)
        .map(|j| {
            let u = j as f64 / n as f64;
            let th = u * dth;
            let h2 = 0.5 * th;
            let c = if h2.abs() < 1e-9 { 1.0 } else { h2.sin() / h2 };
            let len = u * s * c;
            let ang = base + h2;
            (
                Pose::new(a.x + len * ang.cos(), a.y + len * ang.sin(), a.theta + th),
                kappa,
            )
        })
        .collect()
}

/// One row of a trajectory.
///
/// Speed is the car's at the row. Steering is the one held over the interval that starts
/// at the row (a bicycle's steering is what turns its heading between two rows), and
/// acceleration and steering rate are the changes between the two intervals that meet at
/// the row, over the time between their midpoints: the same differences the TPCAP
/// evaluator takes, so that a row's figures are the ones it scores.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    /// Time from the start, s.
    pub t_s: f64,
    /// Rear-axle position, m.
    pub x_m: f64,
    /// Rear-axle position, m.
    pub y_m: f64,
    /// Heading, rad (continuous: not wrapped, so that it can be interpolated).
    pub theta_rad: f64,
    /// Signed speed at the row, m/s (negative in reverse).
    pub v_mps: f64,
    /// Steering angle over the interval that starts here, rad (positive turns left).
    pub steer_rad: f64,
    /// Signed acceleration `dv/dt` at the row, m/s^2.
    pub accel_mps2: f64,
    /// Steering rate `dphi/dt` at the row, rad/s.
    pub steer_rate_rad_s: f64,
    /// Gear of the interval that starts here.
    pub gear: Gear,
}

impl TrajectoryPoint {
    /// The pose of the row.
    pub fn pose(&self) -> Pose {
        Pose::new(self.x_m, self.y_m, self.theta_rad)
    }
}

/// A timed trajectory, rows in time order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Rows, time strictly increasing.
    pub points: Vec<TrajectoryPoint>,
}

impl Trajectory {
    /// Time of the last row, s.
    pub fn duration_s(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.t_s)
    }

    /// Changes of the direction of travel.
    pub fn gear_changes(&self) -> usize {
        self.points
            .windows(2)
            .filter(|w| w[0].gear != w[1].gear)
            .count()
    }

    /// Distance driven, m (sum of the chords between rows).
    pub fn length_m(&self) -> f64 {
        self.points
            .windows(2)
            .map(|w| (w[1].x_m - w[0].x_m).hypot(w[1].y_m - w[0].y_m))
            .sum()
    }

    /// The largest |value| of each quantity: `(v, a, phi, omega)`.
    pub fn peaks(&self) -> (f64, f64, f64, f64) {
        self.points.iter().fold((0.0, 0.0, 0.0, 0.0), |m, p| {
            (
                m.0.max(p.v_mps.abs()),
                m.1.max(p.accel_mps2.abs()),
                m.2.max(p.steer_rad.abs()),
                m.3.max(p.steer_rate_rad_s.abs()),
            )
        })
    }

    /// The rows as a path of gear runs (curvature `tan(phi) / l` from each row's
    /// steering), for a tracker to follow. Rows more than [`PATH_SPACING_M`] apart (a
    /// time-optimal trajectory's, a step of 0.3 s apart) are joined by the circular arc
    /// through both with the heading change between them, sampled at that spacing: a
    /// tracker reads curvature from its path's samples, and a polyline of 0.7 m chords
    /// gives it kinks, not the arcs the car drives.
    pub fn to_path(&self, wheelbase_m: f64) -> Path {
        let mut segments: Vec<Segment> = Vec::new();
        let mut run: Vec<(Pose, f64)> = Vec::new();
        let mut gear = self.points.first().map_or(Gear::Forward, |p| p.gear);
        for (i, p) in self.points.iter().enumerate() {
            let kappa = p.steer_rad.tan() / wheelbase_m;
            if p.gear != gear && i > 0 {
                // The cusp row ends this run and starts the next.
                run.push((p.pose(), run.last().map_or(kappa, |r| r.1)));
                segments.push(Segment::from_samples(gear, std::mem::take(&mut run)));
                gear = p.gear;
            }
            run.push((p.pose(), kappa));
            if let Some(next) = self.points.get(i + 1).filter(|q| q.gear == p.gear) {
                run.extend(arc_between(p.pose(), next.pose(), p.gear));
            }
        }
        if run.len() > 1 {
            segments.push(Segment::from_samples(gear, run));
        }
        Path::new(segments)
    }

    /// The pose at time `t_s`, interpolated linearly in position and heading between
    /// rows (as the TPCAP evaluator does), clamped to the ends.
    pub fn pose_at(&self, t_s: f64) -> Option<Pose> {
        let first = self.points.first()?;
        if t_s <= first.t_s {
            return Some(first.pose());
        }
        let i = self.points.partition_point(|p| p.t_s < t_s);
        let (Some(a), Some(b)) = (self.points.get(i.wrapping_sub(1)), self.points.get(i)) else {
            return self.points.last().map(|p| p.pose());
        };
        let u = ((t_s - a.t_s) / (b.t_s - a.t_s).max(1e-12)).clamp(0.0, 1.0);
        Some(Pose::new(
            a.x_m + u * (b.x_m - a.x_m),
            a.y_m + u * (b.y_m - a.y_m),
            a.theta_rad + u * (b.theta_rad - a.theta_rad),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_far_apart_become_a_path_on_the_arc_between_them() {
        // Rows 0.7 m apart (chords) on a circle of radius 5 m around (0, 5), driven in
        // reverse: the path's samples lie on that circle, at most 0.1 m apart, with the
        // curvature the rows' steering reads (`atan(l dtheta / (-ds))`, so -1/5 with l
        // = 1 and the heading growing as the car backs away).
        let r: f64 = 5.0;
        let chord: f64 = 0.7;
        let dth = 2.0 * (chord / (2.0 * r)).asin();
        let points: Vec<TrajectoryPoint> = (0..6)
            .map(|i| {
                let th = -(i as f64) * dth;
                TrajectoryPoint {
                    t_s: i as f64 * 0.3,
                    x_m: r * th.sin(),
                    y_m: r - r * th.cos(),
                    theta_rad: th,
                    v_mps: 0.0,
                    steer_rad: (1.0 / r).atan(),
                    accel_mps2: 0.0,
                    steer_rate_rad_s: 0.0,
                    gear: Gear::Reverse,
                }
            })
            .collect();
        let path = Trajectory { points }.to_path(1.0);
        let pts = &path.segments[0].points;
        assert!(pts.len() > 5 * 7, "{} samples", pts.len());
        for w in pts.windows(2) {
            assert!((w[1].pose.position() - w[0].pose.position()).length() <= 0.1 + 1e-9);
        }
        for p in pts {
            let d = (p.pose.position() - glam::DVec2::new(0.0, r)).length();
            assert!((d - r).abs() < 1e-9, "off the circle by {}", d - r);
            assert!((p.kappa - 1.0 / r).abs() < 1e-9, "kappa {}", p.kappa);
        }
    }
}
