//! Distances: point to segment, segment to segment, rectangle to polygon.

use super::segment::segment_distance;
use super::{rect_intersects_polygon, OrientedRect, Polygon};

/// Euclidean distance between the rectangle and the polygon: zero when they overlap.
/// This is the clearance that a margin (the paper's eps_safe) is compared with, so a
/// margin acts as an exact inflation of the obstacle by a disc.
///
/// ```
/// use autopark::geometry::{rect_polygon_distance, OrientedRect, Polygon};
/// use glam::DVec2;
/// let r = OrientedRect { center: DVec2::ZERO, half: DVec2::new(1.0, 0.5), axis_u: DVec2::X };
/// let p = Polygon::rect(DVec2::new(4.0, 4.5), DVec2::new(5.0, 6.0)).unwrap();
/// assert!((rect_polygon_distance(&r, &p) - 5.0).abs() < 1e-12); // corner (1, 0.5) to (4, 4.5)
/// ```
pub fn rect_polygon_distance(rect: &OrientedRect, poly: &Polygon) -> f64 {
    if rect_intersects_polygon(rect, poly) {
        return 0.0;
    }
    let corners = rect.corners();
    let mut best = f64::INFINITY;
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        for (c, d) in poly.edges() {
            best = best.min(segment_distance(a, b, c, d));
        }
    }
    best
}
