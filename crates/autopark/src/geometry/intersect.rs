//! Rectangle against any simple polygon.
//!
//! Convex polygons go to the separating-axis test. Non-convex ones are tested edge by
//! edge: two simple polygons overlap exactly when an edge of one crosses an edge of the
//! other, or one holds a vertex of the other.

use super::segment::segments_intersect;
use super::{sat::rect_intersects_convex, OrientedRect, Polygon};

/// Whether the rectangle and the polygon overlap (touching counts).
pub fn rect_intersects_polygon(rect: &OrientedRect, poly: &Polygon) -> bool {
    if poly.is_convex() {
        return rect_intersects_convex(rect, poly);
    }
    let corners = rect.corners();
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        for (c, d) in poly.edges() {
            if segments_intersect(a, b, c, d) {
                return true;
            }
        }
    }
    poly.vertices().first().is_some_and(|v| rect.contains(*v)) || poly.contains(rect.center)
}
