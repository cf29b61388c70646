//! Outlines that [`Polygon::new`] refuses (zero signed area, fewer than three distinct
//! vertices) still mark ground a car must not cross: a self-crossing outline is replaced
//! by its convex hull, a collinear one by a thin rectangle.

use super::Polygon;
use glam::DVec2;

/// Width of the rectangle that replaces a degenerate outline, metres.
pub const THICKENED_WIDTH_M: f64 = 0.01;

/// The convex hull of the points, when it has an area: what replaces an outline whose
/// signed area vanishes although its points are not collinear (a self-crossing "bow
/// tie"). The hull covers every point of the outline, so nothing the outline marks is
/// lost.
pub fn convex_hull(pts: &[DVec2]) -> Option<Polygon> {
    let mut v: Vec<DVec2> = pts.to_vec();
    v.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    v.dedup();
    if v.len() < 3 {
        return None;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * v.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(v.iter())
        } else {
            Box::new(v.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 {
                let (Some(&a), Some(&b)) = (hull.get(hull.len() - 2), hull.last()) else {
                    break;
                };
                if cross(a, b, p) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        hull.pop();
    }
    Polygon::new(hull).ok()
}

/// A rectangle [`THICKENED_WIDTH_M`] wide around the extent of collinear (or
/// coincident) points: the segment between the two points farthest apart.
pub fn thicken(pts: &[DVec2]) -> Option<Polygon> {
    let first = *pts.first()?;
    let a = pts.iter().copied().fold(first, |m, p| {
        if (p - first).length() > (m - first).length() {
            p
        } else {
            m
        }
    });
    let b = pts.iter().copied().fold(a, |m, p| {
        if (p - a).length() > (m - a).length() {
            p
        } else {
            m
        }
    });
    let h = 0.5 * THICKENED_WIDTH_M;
    let d = b - a;
    let (u, v) = if d.length() > 1e-9 {
        let u = d.normalize();
        (u * h, u.perp() * h)
    } else {
        (DVec2::new(h, 0.0), DVec2::new(0.0, h))
    };
    Polygon::new(vec![a - u - v, b + u - v, b + u + v, a - u + v]).ok()
}
