//! One piece of a Reeds-Shepp path: a steering choice held for a signed length.

use serde::{Deserialize, Serialize};

/// Steering held over a segment. A car at full lock left follows a circle of the
/// turning radius counter-clockwise when driving forward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Steer {
    /// Full lock left: curvature `+1/r`.
    Left,
    /// Wheels straight: curvature 0.
    Straight,
    /// Full lock right: curvature `-1/r`.
    Right,
}

impl Steer {
    /// Sign of the curvature (`d theta / d s` along the heading): +1, 0 or -1.
    ///
    /// Curvature is taken along the heading, not along the direction of travel, so
    /// `Left` is +1 in both gears; this matches the steering angle the car needs.
    pub fn curvature_sign(self) -> f64 {
        match self {
            Steer::Left => 1.0,
            Steer::Straight => 0.0,
            Steer::Right => -1.0,
        }
    }

    /// Curvature in 1/m for a car of `turning_radius`, along the heading.
    pub fn curvature(self, turning_radius: f64) -> f64 {
        self.curvature_sign() / turning_radius
    }

    /// The mirror image (left and right swapped), used by the reflection symmetry.
    pub fn mirrored(self) -> Steer {
        match self {
            Steer::Left => Steer::Right,
            Steer::Straight => Steer::Straight,
            Steer::Right => Steer::Left,
        }
    }

    /// One-letter name as in the literature: `L`, `S`, `R`.
    pub fn letter(self) -> char {
        match self {
            Steer::Left => 'L',
            Steer::Straight => 'S',
            Steer::Right => 'R',
        }
    }
}

/// A steering choice held over a signed length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RsSegment {
    /// Steering over the segment.
    pub kind: Steer,
    /// Arc length in metres; negative means the segment is driven in reverse.
    pub length: f64,
}

impl RsSegment {
    /// True when the segment is driven forward (a zero length counts as forward).
    pub fn is_forward(&self) -> bool {
        self.length >= 0.0
    }
}
