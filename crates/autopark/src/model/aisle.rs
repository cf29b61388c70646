//! A declared aisle of a garage: a straight band the cars drive along, from one end of
//! its centreline to the other.
//!
//! A lot with one aisle needs none declared: the kernel takes the band between the rows
//! of spaces (docs/design.md §4.6.3). A garage has several, meeting at junctions, and
//! which band is an aisle (and which way it runs) is a fact of the garage's design, not
//! something to guess from the spaces, so it is written down.

use crate::model::vehicle::Pose;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Most aisles one scenario may declare: junctions are found between every pair, so
/// the cost grows with the square of the count; 256 aisles is a large multi-storey
/// garage's floor many times over.
pub const MAX_AISLES: usize = 256;

/// One aisle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aisle {
    /// Its id, unique in the scenario.
    pub id: String,
    /// Start of the centreline: cars enter here.
    pub from: DVec2,
    /// End of the centreline; the aisle's heading points from `from` to `to`.
    pub to: DVec2,
    /// Width of the band, metres.
    pub width_m: f64,
    /// Whether cars may only drive from `from` to `to`: no move between the aisle's
    /// cells is driven in reverse (a car may still back into a space from it).
    pub one_way: bool,
}

impl Aisle {
    /// Heading along the aisle, radians.
    pub fn heading_rad(&self) -> f64 {
        let d = self.to - self.from;
        d.y.atan2(d.x)
    }

    /// Length of the centreline, metres.
    pub fn length_m(&self) -> f64 {
        (self.to - self.from).length()
    }

    /// The aisle's frame as the kernel's cells use it: origin at the start on the right
    /// edge, x along the aisle, y across it to the left.
    pub fn frame(&self) -> Pose {
        let theta = self.heading_rad();
        let left = DVec2::new(-theta.sin(), theta.cos());
        let o = self.from - left * (0.5 * self.width_m);
        Pose::new(o.x, o.y, theta)
    }

    /// Distance from `p` to the centreline segment, metres.
    pub fn distance_to_centreline(&self, p: DVec2) -> f64 {
        let d = self.to - self.from;
        let t = ((p - self.from).dot(d) / d.length_squared().max(1e-12)).clamp(0.0, 1.0);
        (p - (self.from + d * t)).length()
    }

    /// Whether `p` lies in the band (with `tol_m` of slack on every side).
    pub fn contains(&self, p: DVec2, tol_m: f64) -> bool {
        let local = Pose::new(p.x, p.y, 0.0).to_local(&self.frame()).position();
        (-tol_m..=self.length_m() + tol_m).contains(&local.x)
            && (-tol_m..=self.width_m + tol_m).contains(&local.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn frame_sits_on_the_right_edge() {
        // An aisle heading north along x = 10, 6 m wide: its right edge is x = 13.
        let a = Aisle {
            id: "A".into(),
            from: DVec2::new(10.0, 0.0),
            to: DVec2::new(10.0, 20.0),
            width_m: 6.0,
            one_way: true,
        };
        let f = a.frame();
        assert_relative_eq!(f.x, 13.0, epsilon = 1e-12);
        assert_relative_eq!(f.y, 0.0, epsilon = 1e-12);
        assert_relative_eq!(f.theta, std::f64::consts::FRAC_PI_2, epsilon = 1e-12);
        assert!(a.contains(DVec2::new(8.0, 19.0), 0.0));
        assert!(!a.contains(DVec2::new(6.5, 19.0), 0.0));
        assert_relative_eq!(a.distance_to_centreline(DVec2::new(10.0, 25.0)), 5.0);
    }
}
