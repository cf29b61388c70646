//! Separating-axis test between an oriented rectangle and a convex polygon.
//!
//! Two convex shapes are disjoint exactly when their projections are disjoint on one of
//! the edge normals of either shape: the rectangle's two axes and each polygon edge's.

use super::{OrientedRect, Polygon};
use glam::DVec2;

/// Whether the rectangle and the convex polygon overlap (touching counts as overlap).
/// The caller guarantees `poly.is_convex()`; for other polygons use
/// [`super::rect_intersects_polygon`].
pub fn rect_intersects_convex(rect: &OrientedRect, poly: &Polygon) -> bool {
    let corners = rect.corners();
    let verts = poly.vertices();
    let axes_separate = |axis: DVec2| -> bool {
        let (mut a0, mut a1) = (f64::INFINITY, f64::NEG_INFINITY);
        for c in &corners {
            let p = c.dot(axis);
            a0 = a0.min(p);
            a1 = a1.max(p);
        }
        let (mut b0, mut b1) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in verts {
            let p = v.dot(axis);
            b0 = b0.min(p);
            b1 = b1.max(p);
        }
        a1 < b0 || b1 < a0
    };
    if axes_separate(rect.axis_u) || axes_separate(rect.axis_v()) {
        return false;
    }
    for (a, b) in poly.edges() {
        let n = (b - a).perp();
        if n.length_squared() > 0.0 && axes_separate(n) {
            return false;
        }
    }
    true
}
