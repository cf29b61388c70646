//! Rectangle against any simple polygon.
//!
//! Convex polygons go to the separating-axis test. Non-convex ones are tested edge by
//! edge: two simple polygons overlap exactly when an edge of one crosses an edge of the
//! other, or one holds a vertex of the other.

use super::{sat::rect_intersects_convex, OrientedRect, Polygon};
use glam::DVec2;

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

/// Whether the closed segments `ab` and `cd` share a point.
pub fn segments_intersect(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let d1 = (b - a).perp_dot(c - a);
    let d2 = (b - a).perp_dot(d - a);
    let d3 = (d - c).perp_dot(a - c);
    let d4 = (d - c).perp_dot(b - c);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: DVec2, q: DVec2, r: DVec2, o: f64| {
        o == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4)
}
