//! Oriented rectangles: the car's footprint.

use glam::DVec2;

/// A rectangle with centre, half extents along its own axes and a rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedRect {
    /// Centre.
    pub center: DVec2,
    /// Half length along `axis_u` and half width along `axis_v`.
    pub half: DVec2,
    /// Unit axis along the length.
    pub axis_u: DVec2,
}

impl OrientedRect {
    /// Unit axis along the width (`axis_u` turned 90 degrees left).
    pub fn axis_v(&self) -> DVec2 {
        self.axis_u.perp()
    }
    /// Corners, counter-clockwise starting at rear-right.
    pub fn corners(&self) -> [DVec2; 4] {
        let u = self.axis_u * self.half.x;
        let v = self.axis_v() * self.half.y;
        [
            self.center - u - v,
            self.center + u - v,
            self.center + u + v,
            self.center - u + v,
        ]
    }
    /// Radius of the circle around the centre that holds the rectangle.
    pub fn radius(&self) -> f64 {
        self.half.length()
    }
    /// Whether `p` lies inside or on the boundary.
    pub fn contains(&self, p: DVec2) -> bool {
        let d = p - self.center;
        d.dot(self.axis_u).abs() <= self.half.x + 1e-12
            && d.dot(self.axis_v()).abs() <= self.half.y + 1e-12
    }
}
