//! Distances: point to segment, segment to segment, rectangle to polygon.

use super::segment::point_segment_distance;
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
    // Disjoint: the nearest points of two polygons include a vertex of one of them, so
    // the vertex-to-edge distances both ways suffice (8 m point-segment distances
    // instead of 16 m segment-segment ones, each of which is four of them and a crossing
    // test; the minimum is over the same values).
    let corners = rect.corners();
    let mut best = f64::INFINITY;
    for (c, d) in poly.edges() {
        for k in corners {
            best = best.min(point_segment_distance(k, c, d));
        }
    }
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        for v in poly.vertices() {
            best = best.min(point_segment_distance(*v, a, b));
        }
    }
    best
}
