//! Reference paths: a [`Path`] is a list of [`Segment`]s, each driven in one gear.
//!
//! Curvature is stored as `d theta / d s` along the car's heading direction, whatever the
//! gear, so that the steering needed at a point is always `atan(l kappa)` (Eq. 1 with
//! either sign of `v`).

use crate::model::vehicle::{advance_arc, Pose, Vehicle};
use serde::{Deserialize, Serialize};

/// Direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Gear {
    /// Driving forward, `v > 0`.
    Forward,
    /// Reversing, `v < 0`.
    Reverse,
}

impl Gear {
    /// +1 forward, -1 reverse.
    pub fn sign(self) -> f64 {
        match self {
            Gear::Forward => 1.0,
            Gear::Reverse => -1.0,
        }
    }
    /// The other gear.
    pub fn flip(self) -> Gear {
        match self {
            Gear::Forward => Gear::Reverse,
            Gear::Reverse => Gear::Forward,
        }
    }
}

impl std::fmt::Display for Gear {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Gear::Forward => "forward",
            Gear::Reverse => "reverse",
        })
    }
}

/// One sample of a reference path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathPoint {
    /// Rear-axle pose.
    pub pose: Pose,
    /// Curvature `d theta / d s` along the heading direction, 1/m (positive turns left).
    pub kappa: f64,
    /// Arc length travelled from the start of the segment, metres (non-negative).
    pub s: f64,
}

/// A piece of path driven in one gear, sampled densely.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Gear for the whole segment.
    pub gear: Gear,
    /// Samples in driving order; the first is the segment's start.
    pub points: Vec<PathPoint>,
}

impl Segment {
    /// Arc length of the segment.
    pub fn length_m(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.s)
    }
    /// First pose, if any.
    pub fn start(&self) -> Option<Pose> {
        self.points.first().map(|p| p.pose)
    }
    /// Last pose, if any.
    pub fn end(&self) -> Option<Pose> {
        self.points.last().map(|p| p.pose)
    }

    /// A circular arc (or a straight line when `kappa == 0`) of arc length `length_m` from
    /// `start`, sampled at most `spacing_m` apart. Exact: every sample lies on the arc.
    pub fn arc(start: Pose, kappa: f64, length_m: f64, gear: Gear, spacing_m: f64) -> Segment {
        // A non-finite length or spacing gives an empty arc rather than a huge allocation.
        let length = if length_m.is_finite() {
            length_m.max(0.0)
        } else {
            0.0
        };
        let spacing = if spacing_m.is_finite() {
            spacing_m.max(1e-3)
        } else {
            1.0
        };
        let n = ((length / spacing).ceil() as usize).clamp(1, 1_000_000);
        let mut points = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let s = length * i as f64 / n as f64;
            let signed = gear.sign() * s;
            let pose = advance_arc(start, signed, kappa * signed);
            points.push(PathPoint { pose, kappa, s });
        }
        Segment { gear, points }
    }

    /// A straight line.
    pub fn line(start: Pose, length_m: f64, gear: Gear, spacing_m: f64) -> Segment {
        Segment::arc(start, 0.0, length_m, gear, spacing_m)
    }

    /// Builds a segment from poses and curvatures, computing arc length by chords.
    pub fn from_samples(gear: Gear, samples: impl IntoIterator<Item = (Pose, f64)>) -> Segment {
        let mut points: Vec<PathPoint> = Vec::new();
        let mut s = 0.0;
        for (pose, kappa) in samples {
            if let Some(prev) = points.last() {
                s += (pose.position() - prev.pose.position()).length();
            }
            points.push(PathPoint { pose, kappa, s });
        }
        Segment { gear, points }
    }

    /// Pose at arc length `s`, continuing past the end along the straight extension of
    /// the end heading in the direction of travel (trackers aim there so that the steering
    /// goal does not collapse onto the end point). Before the start it is the start pose.
    pub fn pose_along(&self, s: f64) -> Option<Pose> {
        let len = self.length_m();
        let end = self.end()?;
        if s <= len {
            return self.pose_at(s.max(0.0));
        }
        let d = (s - len) * self.gear.sign();
        Some(Pose::new(
            end.x + d * end.theta.cos(),
            end.y + d * end.theta.sin(),
            end.theta,
        ))
    }

    /// The same piece driven the other way: samples reversed, gear flipped. Curvature is
    /// along the heading, so it keeps its sign.
    pub fn reversed(&self) -> Segment {
        let total = self.length_m();
        Segment {
            gear: self.gear.flip(),
            points: self
                .points
                .iter()
                .rev()
                .map(|p| PathPoint {
                    pose: p.pose,
                    kappa: p.kappa,
                    s: total - p.s,
                })
                .collect(),
        }
    }

    /// Projects `p` on the segment's polyline, searching the `window` pieces after
    /// `*hint` (and two before), so that progress stays monotone along a path that comes
    /// back near itself; updates `*hint`. Returns the arc length of the projection and
    /// the distance to it.
    pub fn project(&self, p: glam::DVec2, hint: &mut usize, window: usize) -> (f64, f64) {
        let pts = &self.points;
        let lo = hint.saturating_sub(2);
        let hi = (*hint + window).min(pts.len().saturating_sub(1));
        let mut best = (f64::INFINITY, *hint, 0.0);
        for i in lo..hi {
            let (Some(a), Some(b)) = (pts.get(i), pts.get(i + 1)) else {
                continue;
            };
            let (u, d) = piece_projection(a.pose.position(), b.pose.position(), p);
            if d < best.0 {
                best = (d, i, u);
            }
        }
        *hint = best.1;
        match (pts.get(best.1), pts.get(best.1 + 1)) {
            (Some(a), Some(b)) => (a.s + best.2 * (b.s - a.s), best.0),
            (Some(a), None) => (a.s, (a.pose.position() - p).length()),
            _ => (0.0, f64::INFINITY),
        }
    }

    /// Distance from `p` to the segment's polyline (all pieces).
    pub fn distance_to(&self, p: glam::DVec2) -> f64 {
        self.points.windows(2).fold(f64::INFINITY, |m, w| {
            m.min(piece_projection(w[0].pose.position(), w[1].pose.position(), p).1)
        })
    }

    /// Largest |curvature| over the samples.
    pub fn max_abs_kappa(&self) -> f64 {
        self.points.iter().fold(0.0, |m, p| m.max(p.kappa.abs()))
    }

    /// Pose at arc length `s` (clamped), interpolated linearly between samples with the
    /// heading interpolated along the shorter way.
    pub fn pose_at(&self, s: f64) -> Option<Pose> {
        let first = self.points.first()?;
        if s <= first.s {
            return Some(first.pose);
        }
        let i = self.points.partition_point(|p| p.s < s);
        let (a, b) = match (self.points.get(i.wrapping_sub(1)), self.points.get(i)) {
            (Some(a), Some(b)) => (a, b),
            _ => return self.end(),
        };
        let span = (b.s - a.s).max(1e-12);
        let t = ((s - a.s) / span).clamp(0.0, 1.0);
        let dth = crate::model::angle::wrap_pi(b.pose.theta - a.pose.theta);
        Some(Pose::new(
            a.pose.x + t * (b.pose.x - a.pose.x),
            a.pose.y + t * (b.pose.y - a.pose.y),
            a.pose.theta + t * dth,
        ))
    }
}

/// Where `p` projects on the piece `ab` (fraction in [0, 1]) and how far it is from it.
fn piece_projection(a: glam::DVec2, b: glam::DVec2, p: glam::DVec2) -> (f64, f64) {
    let ab = b - a;
    let u = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (u, (a + ab * u - p).length())
}

/// A whole manoeuvre: segments in driving order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    /// Segments in driving order.
    pub segments: Vec<Segment>,
}

impl Path {
    /// A path from segments, dropping empty ones.
    pub fn new(segments: Vec<Segment>) -> Path {
        Path {
            segments: segments
                .into_iter()
                .filter(|s| s.points.len() >= 2 && s.length_m() > 1e-9)
                .collect(),
        }
    }
    /// Total arc length D.
    pub fn length_m(&self) -> f64 {
        self.segments.iter().map(Segment::length_m).sum()
    }
    /// The number of gear changes N_g as the paper counts it: the number of maximal runs of
    /// one gear (reverse, forward, reverse counts three; a single reverse manoeuvre one).
    ///
    /// ```
    /// use autopark::model::path::{Gear, Path, Segment};
    /// use autopark::model::vehicle::Pose;
    /// let p0 = Pose::new(0.0, 0.0, 0.0);
    /// let seg = |g| Segment::line(p0, 1.0, g, 0.1);
    /// let path = Path::new(vec![seg(Gear::Reverse), seg(Gear::Reverse), seg(Gear::Forward), seg(Gear::Reverse)]);
    /// assert_eq!(path.gear_runs(), 3);
    /// ```
    pub fn gear_runs(&self) -> usize {
        let mut runs = 0;
        let mut last = None;
        for s in &self.segments {
            if last != Some(s.gear) {
                runs += 1;
                last = Some(s.gear);
            }
        }
        runs
    }
    /// Sum of |phi_i| over samples taken every `spacing_m` of arc length (the paper's
    /// steering term of Eq. 11), with `phi = atan(l kappa)`.
    pub fn steer_sum_rad(&self, vehicle: &Vehicle, spacing_m: f64) -> f64 {
        let mut sum = 0.0;
        for seg in &self.segments {
            let len = seg.length_m();
            let n = (len / spacing_m.max(1e-3)).floor() as usize;
            let mut j = 0usize;
            for k in 0..=n {
                let s = k as f64 * spacing_m;
                while j + 1 < seg.points.len() && seg.points[j + 1].s <= s {
                    j += 1;
                }
                let kappa = seg.points.get(j).map_or(0.0, |p| p.kappa);
                sum += vehicle.steer_for_curvature(kappa).abs();
            }
        }
        sum
    }
    /// Largest |curvature| over all samples.
    pub fn max_abs_kappa(&self) -> f64 {
        self.segments
            .iter()
            .fold(0.0, |m, s| m.max(s.max_abs_kappa()))
    }
    /// First pose of the path.
    pub fn start(&self) -> Option<Pose> {
        self.segments.first().and_then(Segment::start)
    }
    /// Last pose of the path.
    pub fn end(&self) -> Option<Pose> {
        self.segments.last().and_then(Segment::end)
    }
    /// The same path driven backwards, from its end to its start.
    pub fn reversed(&self) -> Path {
        Path {
            segments: self.segments.iter().rev().map(Segment::reversed).collect(),
        }
    }
    /// Appends another path's segments.
    pub fn extend(&mut self, other: Path) {
        self.segments.extend(other.segments);
    }
    /// Every sample pose, in driving order.
    pub fn poses(&self) -> impl Iterator<Item = Pose> + '_ {
        self.segments
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.pose))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn arc_samples_lie_on_the_circle_and_reverse_goes_backward() {
        let start = Pose::new(0.0, 0.0, 0.0);
        let seg = Segment::arc(start, 0.5, 2.0 * std::f64::consts::PI, Gear::Forward, 0.05);
        let end = seg.end().unwrap();
        // Half a circle of radius 2 to the left.
        assert_abs_diff_eq!(end.x, 0.0, epsilon = 1e-9);
        assert_abs_diff_eq!(end.y, 4.0, epsilon = 1e-9);
        assert_abs_diff_eq!(seg.length_m(), 2.0 * std::f64::consts::PI, epsilon = 1e-12);
        for p in &seg.points {
            assert_abs_diff_eq!(
                (p.pose.position() - glam::DVec2::new(0.0, 2.0)).length(),
                2.0,
                epsilon = 1e-9
            );
        }
        let rev = Segment::line(start, 2.0, Gear::Reverse, 0.1);
        assert_abs_diff_eq!(rev.end().unwrap().x, -2.0, epsilon = 1e-12);
    }

    #[test]
    fn steer_sum_counts_samples() {
        let car = Vehicle::camry();
        let k = 0.2;
        let path = Path::new(vec![Segment::arc(
            Pose::default(),
            k,
            1.0,
            Gear::Forward,
            0.01,
        )]);
        // Samples at s = 0, 0.1, ..., 1.0: eleven of them.
        let expect = 11.0 * (car.wheelbase * k).atan();
        assert_abs_diff_eq!(path.steer_sum_rad(&car, 0.1), expect, epsilon = 1e-9);
    }
}
