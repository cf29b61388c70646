//! Dense sampling of a path on its true arcs, grouped into runs of one gear, for
//! consumers (a tracking controller, a collision checker) that need poses rather than
//! a word.

use crate::arc::advance;
use crate::error::{self, RsError};
use crate::path::RsPath;
use serde::{Deserialize, Serialize};

/// Upper bound on the samples one call may produce, so that a tiny step on a long path
/// fails with [`RsError::TooManySamples`] instead of exhausting memory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// One sample of a path: a rear-axle pose and what the car does there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Position, metres.
    pub x: f64,
    /// Position, metres.
    pub y: f64,
    /// Heading, radians, continuous along the path (not wrapped).
    pub theta: f64,
    /// Curvature `d theta / d s` along the heading, 1/m: `+1/r` on a left arc in either
    /// gear, so the steering angle needed is `atan(wheelbase * kappa)`.
    pub kappa: f64,
    /// Distance travelled from the start of the path, metres (non-decreasing).
    pub s: f64,
    /// Gear: true when driving forward.
    pub forward: bool,
}

/// A maximal stretch of a path driven in one gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearRun {
    /// Gear of the whole run.
    pub forward: bool,
    /// Samples in driving order, from the run's first pose to its last (at a cusp, the
    /// cusp pose closes one run and opens the next).
    pub samples: Vec<Sample>,
}

impl RsPath {
    /// Samples the path from `start`, at most `step` metres apart along it.
    ///
    /// Each segment is cut into equal pieces, and every sample is computed from the
    /// segment's start in closed form, so every sample lies on the true arc and the last
    /// one is exactly [`RsPath::end_pose`]. A segment's start carries that segment's
    /// curvature; a run's last sample carries its last segment's. At a cusp the pose is
    /// emitted twice, once per gear, so that splitting on `forward` yields whole runs.
    /// An empty path gives the start alone, forward, with zero curvature.
    ///
    /// ```
    /// let p = reeds_shepp::shortest_path((0.0, 0.0, 0.0), (-4.0, 0.0, 0.0), 1.0).unwrap();
    /// let s = p.sample((0.0, 0.0, 0.0), 1.0, 1.0).unwrap();
    /// assert_eq!(s.len(), 5);
    /// assert!(s.iter().all(|q| !q.forward && q.y == 0.0));
    /// assert!((s[4].x + 4.0).abs() < 1e-12 && (s[4].s - 4.0).abs() < 1e-12);
    /// ```
    pub fn sample(
        &self,
        start: (f64, f64, f64),
        turning_radius: f64,
        step: f64,
    ) -> Result<Vec<Sample>, RsError> {
        let start = error::pose(["start.x", "start.y", "start.theta"], start)?;
        let r = error::radius(turning_radius)?;
        let step = error::finite("step", step)?;
        if step <= 0.0 {
            return Err(RsError::NonPositiveStep(step));
        }
        self.check_lengths()?;
        let pieces: Vec<f64> = self
            .segments
            .iter()
            .map(|seg| (seg.length.abs() / step).ceil().max(1.0))
            .collect();
        let needed = pieces.iter().sum::<f64>() + 1.0 + self.cusps() as f64;
        if needed > MAX_SAMPLES as f64 {
            return Err(RsError::TooManySamples {
                needed,
                limit: MAX_SAMPLES,
            });
        }
        let mut out = Vec::with_capacity(needed as usize);
        let (mut pose, mut s) = (start, 0.0);
        if self.segments.is_empty() {
            out.push(at(pose, 0.0, 0.0, true));
        }
        for (i, (seg, &n)) in self.segments.iter().zip(&pieces).enumerate() {
            let kappa = seg.kind.curvature(r);
            let forward = seg.is_forward();
            let n_int = n as usize;
            for k in 0..n_int {
                let d = seg.length * (k as f64 / n);
                out.push(at(advance(pose, kappa, d), kappa, s + d.abs(), forward));
            }
            let end = advance(pose, kappa, seg.length);
            s += seg.length.abs();
            let run_ends = self
                .segments
                .get(i + 1)
                .is_none_or(|next| next.is_forward() != forward);
            if run_ends {
                out.push(at(end, kappa, s, forward));
            }
            pose = end;
        }
        Ok(out)
    }

    /// [`RsPath::sample`] split into runs of one gear, ready to become one tracked
    /// segment each.
    pub fn gear_runs(
        &self,
        start: (f64, f64, f64),
        turning_radius: f64,
        step: f64,
    ) -> Result<Vec<GearRun>, RsError> {
        let mut runs: Vec<GearRun> = Vec::new();
        for sample in self.sample(start, turning_radius, step)? {
            match runs.last_mut() {
                Some(run) if run.forward == sample.forward => run.samples.push(sample),
                _ => runs.push(GearRun {
                    forward: sample.forward,
                    samples: vec![sample],
                }),
            }
        }
        Ok(runs)
    }
}

fn at(pose: (f64, f64, f64), kappa: f64, s: f64, forward: bool) -> Sample {
    Sample {
        x: pose.0,
        y: pose.1,
        theta: pose.2,
        kappa,
        s,
        forward,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::{RsSegment, Steer};
    use std::f64::consts::PI;

    fn three_point_turn() -> RsPath {
        RsPath::new(vec![
            RsSegment {
                kind: Steer::Left,
                length: PI / 2.0,
            },
            RsSegment {
                kind: Steer::Straight,
                length: 1.0,
            },
            RsSegment {
                kind: Steer::Right,
                length: -PI / 2.0,
            },
        ])
    }

    #[test]
    fn every_sample_lies_on_its_segment() {
        // Radius 1 from the origin: the left arc is on the circle centred (0, 1); the line
        // then runs from (1, 1) to (1, 2) heading +y; the reversed right arc is on the
        // circle centred (2, 2).
        let path = three_point_turn();
        let samples = path.sample((0.0, 0.0, 0.0), 1.0, 0.1).unwrap_or_default();
        for q in &samples {
            let on_arc = |cx: f64, cy: f64| ((q.x - cx).hypot(q.y - cy) - 1.0).abs() < 1e-12;
            let ok = match (q.kappa, q.forward) {
                (k, true) if k > 0.0 => on_arc(0.0, 1.0),
                (0.0, true) => (q.x - 1.0).abs() < 1e-12,
                (k, false) if k < 0.0 => on_arc(2.0, 2.0),
                _ => false,
            };
            assert!(ok, "{q:?}");
        }
        let last = samples.last().copied();
        assert_eq!(
            last.map(|q| (q.x, q.y, q.theta)),
            path.end_pose((0.0, 0.0, 0.0), 1.0).ok()
        );
    }

    #[test]
    fn runs_split_at_the_cusp_and_share_its_pose() {
        let runs = three_point_turn()
            .gear_runs((0.0, 0.0, 0.0), 1.0, 0.25)
            .unwrap_or_default();
        assert_eq!(runs.len(), 2);
        assert!(runs[0].forward && !runs[1].forward);
        let (a, b) = (runs[0].samples.last(), runs[1].samples.first());
        assert_eq!(a.map(|q| (q.x, q.y, q.s)), b.map(|q| (q.x, q.y, q.s)));
        // Forward run: ceil((pi/2)/0.25) = 7 pieces + 4 pieces + its end = 12 samples.
        assert_eq!(runs[0].samples.len(), 12);
        // s is the distance from the start of the path and never decreases.
        let all: Vec<f64> = runs
            .iter()
            .flat_map(|r| r.samples.iter().map(|q| q.s))
            .collect();
        assert!(all.windows(2).all(|w| w[1] >= w[0]));
        assert!((all[all.len() - 1] - (PI + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn bad_steps_are_refused() {
        let p = three_point_turn();
        let o = (0.0, 0.0, 0.0);
        assert_eq!(p.sample(o, 1.0, 0.0), Err(RsError::NonPositiveStep(0.0)));
        assert!(matches!(
            p.sample(o, 1.0, f64::NAN),
            Err(RsError::NonFinite { field: "step", .. })
        ));
        assert!(matches!(
            p.sample(o, 1.0, 1e-12),
            Err(RsError::TooManySamples { .. })
        ));
    }
}
