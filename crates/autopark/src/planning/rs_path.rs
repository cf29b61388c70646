//! Reeds-Shepp paths as our [`Path`]: one [`Segment`] per gear run.
//!
//! The `reeds_shepp` crate knows nothing of parking; this is the seam. Samples come from
//! the exact arcs (see [`reeds_shepp::RsPath::gear_runs`]), so the segments are
//! kinematically exact for Eq. 1 and can be tracked with curvature feed-forward.

use crate::model::path::{Gear, Path, PathPoint, Segment};
use crate::model::vehicle::Pose;
use reeds_shepp::{RsError, RsPath};

/// The shortest Reeds-Shepp path from `start` to `goal` for turning radius `radius_m`,
/// as a [`Path`] sampled at most `spacing_m` apart, with the word it came from.
///
/// ```
/// use autopark::planning::rs_path::shortest;
/// use autopark::model::vehicle::Pose;
/// // Straight back by 4 m: one reverse segment of length 4.
/// let (rs, path) = shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(-4.0, 0.0, 0.0), 3.0, 0.1).unwrap();
/// assert_eq!(rs.word(), "S-");
/// assert_eq!(path.segments.len(), 1);
/// assert!((path.length_m() - 4.0).abs() < 1e-9);
/// ```
pub fn shortest(
    start: Pose,
    goal: Pose,
    radius_m: f64,
    spacing_m: f64,
) -> Result<(RsPath, Path), RsError> {
    let rs = reeds_shepp::solve(
        (start.x, start.y, start.theta),
        (goal.x, goal.y, goal.theta),
        radius_m,
    )?;
    let path = to_path(&rs, start, radius_m, spacing_m)?;
    Ok((rs, path))
}

/// Places `rs` at `start` and samples it into one segment per gear run.
///
/// Each segment's arc length starts from 0 (the exact distance along the arcs, not
/// chords); curvature is the Reeds-Shepp one (`+-1/r` or 0), which is `d theta / d s`
/// along the heading in either gear, as [`PathPoint::kappa`] wants.
pub fn to_path(rs: &RsPath, start: Pose, radius_m: f64, spacing_m: f64) -> Result<Path, RsError> {
    let runs = rs.gear_runs((start.x, start.y, start.theta), radius_m, spacing_m)?;
    let segments = runs
        .into_iter()
        .map(|run| {
            let s0 = run.samples.first().map_or(0.0, |q| q.s);
            Segment {
                gear: if run.forward {
                    Gear::Forward
                } else {
                    Gear::Reverse
                },
                points: run
                    .samples
                    .iter()
                    .map(|q| PathPoint {
                        pose: Pose::new(q.x, q.y, q.theta),
                        kappa: q.kappa,
                        s: q.s - s0,
                    })
                    .collect(),
            }
        })
        .collect();
    Ok(Path::new(segments))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn quarter_turn_is_one_forward_arc() {
        // From the origin to (r, r, pi/2): a left quarter circle of radius r, length r pi/2.
        let r = 3.0;
        let (_, p) = shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(r, r, PI / 2.0), r, 0.05)
            .expect("a quarter turn exists");
        assert_eq!(p.segments.len(), 1);
        assert_eq!(p.segments[0].gear, Gear::Forward);
        assert!((p.length_m() - r * PI / 2.0).abs() < 1e-9);
        for q in &p.segments[0].points {
            assert!((q.kappa - 1.0 / r).abs() < 1e-12);
            assert!(((q.pose.x).hypot(q.pose.y - r) - r).abs() < 1e-9);
        }
    }

    #[test]
    fn sideways_shift_has_a_segment_per_gear_run_with_s_from_zero() {
        let (rs, p) = shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 2.0, 0.0), 3.0, 0.1)
            .expect("a shift exists");
        assert_eq!(p.segments.len(), rs.cusps() + 1);
        for w in p.segments.windows(2) {
            assert_ne!(w[0].gear, w[1].gear);
            assert_eq!(w[0].end(), w[1].start());
        }
        for seg in &p.segments {
            assert_eq!(seg.points.first().map(|q| q.s), Some(0.0));
        }
        assert!((p.length_m() - rs.length).abs() < 1e-9);
    }
}
