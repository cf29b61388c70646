//! Oriented rectangles: the car's footprint.

use crate::model::vehicle::{Pose, Vehicle};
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
    /// The car's footprint at a rear-axle pose.
    pub fn footprint(vehicle: &Vehicle, pose: Pose) -> OrientedRect {
        let u = pose.heading();
        let ahead = vehicle.wheelbase + vehicle.front_overhang;
        let offset = 0.5 * (ahead - vehicle.rear_overhang);
        OrientedRect {
            center: pose.position() + u * offset,
            half: DVec2::new(0.5 * (ahead + vehicle.rear_overhang), 0.5 * vehicle.width),
            axis_u: u,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_corners_equal_vehicle_corners() {
        let car = Vehicle::camry();
        let pose = Pose::new(1.0, 2.0, -0.8);
        let r = OrientedRect::footprint(&car, pose);
        for (a, b) in r.corners().iter().zip(car.corners(pose)) {
            assert!((*a - b).length() < 1e-12);
        }
    }
}
