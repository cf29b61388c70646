//! A Reeds-Shepp path: a word of at most five segments and its length.

use crate::arc::advance;
use crate::error::{self, RsError};
use crate::segment::RsSegment;
use serde::{Deserialize, Serialize};

/// A path for a car with a given turning radius, as a sequence of segments in metres.
///
/// A path does not store its start pose or radius: the same word, placed at another
/// start, is the optimal path between the correspondingly moved poses, which is what
/// makes it cheap to store and compare.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RsPath {
    /// Segments in driving order. Zero-length segments of the word are dropped.
    pub segments: Vec<RsSegment>,
    /// Total length travelled, metres: the sum of `|segment.length|` (up to rounding).
    pub length: f64,
}

impl RsPath {
    /// Builds a path from segments, computing the length.
    pub fn new(segments: Vec<RsSegment>) -> RsPath {
        let length = segments.iter().map(|s| s.length.abs()).sum();
        RsPath { segments, length }
    }

    /// The pose reached by driving the path from `start` with `turning_radius`.
    ///
    /// The heading is not wrapped: it is `start.2` plus the signed turning of every
    /// arc, so compare it with a goal heading modulo `2 pi`.
    ///
    /// ```
    /// let path = reeds_shepp::shortest_path((0.0, 0.0, 0.0), (3.0, 4.0, 1.0), 2.0).unwrap();
    /// let (x, y, th) = path.end_pose((0.0, 0.0, 0.0), 2.0).unwrap();
    /// assert!((x - 3.0).abs() < 1e-9 && (y - 4.0).abs() < 1e-9);
    /// assert!((th - 1.0).rem_euclid(std::f64::consts::TAU).min(
    ///     (1.0 - th).rem_euclid(std::f64::consts::TAU)) < 1e-9);
    /// ```
    pub fn end_pose(
        &self,
        start: (f64, f64, f64),
        turning_radius: f64,
    ) -> Result<(f64, f64, f64), RsError> {
        let start = error::pose(["start.x", "start.y", "start.theta"], start)?;
        let r = error::radius(turning_radius)?;
        self.check_lengths()?;
        Ok(self.segments.iter().fold(start, |pose, seg| {
            advance(pose, seg.kind.curvature(r), seg.length)
        }))
    }

    /// Refuses hand-built paths with a NaN or infinite segment length, which would
    /// otherwise turn every pose after them into NaN.
    pub(crate) fn check_lengths(&self) -> Result<(), RsError> {
        for seg in &self.segments {
            error::finite("segment.length", seg.length)?;
        }
        Ok(())
    }

    /// Number of gear changes (cusps) along the path.
    pub fn cusps(&self) -> usize {
        self.segments
            .windows(2)
            .filter(|w| matches!(w, [a, b] if a.is_forward() != b.is_forward()))
            .count()
    }

    /// The word in the paper's notation, e.g. `"L+ R- L+"`; `"empty"` for a path of
    /// length zero. Meant for logs and test messages.
    pub fn word(&self) -> String {
        if self.segments.is_empty() {
            return "empty".to_string();
        }
        self.segments
            .iter()
            .map(|s| {
                format!(
                    "{}{}",
                    s.kind.letter(),
                    if s.is_forward() { '+' } else { '-' }
                )
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::Steer;

    #[test]
    fn word_and_cusps_describe_a_three_point_turn() {
        let p = RsPath::new(vec![
            RsSegment {
                kind: Steer::Left,
                length: 1.0,
            },
            RsSegment {
                kind: Steer::Right,
                length: -2.0,
            },
            RsSegment {
                kind: Steer::Left,
                length: 0.5,
            },
        ]);
        assert_eq!(p.word(), "L+ R- L+");
        assert_eq!(p.cusps(), 2);
        assert_eq!(p.length, 3.5);
    }

    #[test]
    fn end_pose_rejects_a_bad_radius_and_a_nan_start() {
        let p = RsPath::new(vec![]);
        assert_eq!(
            p.end_pose((0.0, 0.0, 0.0), 0.0),
            Err(RsError::NonPositiveRadius(0.0))
        );
        assert!(matches!(
            p.end_pose((0.0, f64::NAN, 0.0), 1.0),
            Err(RsError::NonFinite {
                field: "start.y",
                ..
            })
        ));
    }
}
