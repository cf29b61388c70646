//! A polygon clipped to an axis-aligned box (Sutherland-Hodgman).
//!
//! Written here, not taken from a crate: the one use is the manoeuvre caches' key (the
//! world near a space, seen from the space), which needs the clipped outline of a few
//! rectangles and the drivable area against one box; `geo`'s boolean operations would
//! bring a large dependency for twenty lines. A convex clip window makes the algorithm
//! exact for any simple subject polygon (a non-convex one may gain zero-width bridges
//! along the window's edges, which do not change the area it covers).

use glam::DVec2;

/// The part of the closed polygon `points` inside the box `[lo, hi]`, as a vertex list
/// (empty when they do not overlap). Consecutive duplicate vertices are dropped.
///
/// ```
/// use autopark::geometry::clip::clip_to_box;
/// use glam::DVec2;
/// let square = [DVec2::new(-1.0, -1.0), DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0)];
/// let part = clip_to_box(&square, DVec2::ZERO, DVec2::new(2.0, 2.0));
/// assert_eq!(part.len(), 4); // the quarter [0,1] x [0,1]
/// assert!(part.contains(&DVec2::new(1.0, 1.0)) && part.contains(&DVec2::ZERO));
/// ```
pub fn clip_to_box(points: &[DVec2], lo: DVec2, hi: DVec2) -> Vec<DVec2> {
    // Each edge of the box as (axis, bound, keep the side above the bound).
    let planes = [
        (0, lo.x, true),
        (0, hi.x, false),
        (1, lo.y, true),
        (1, hi.y, false),
    ];
    let mut out: Vec<DVec2> = points.to_vec();
    for (axis, bound, above) in planes {
        if out.is_empty() {
            break;
        }
        let inside = |p: DVec2| {
            let c = if axis == 0 { p.x } else { p.y };
            if above {
                c >= bound
            } else {
                c <= bound
            }
        };
        let cross = |a: DVec2, b: DVec2| {
            let (ca, cb) = if axis == 0 { (a.x, b.x) } else { (a.y, b.y) };
            let t = (bound - ca) / (cb - ca);
            let mut p = a + (b - a) * t;
            // Exactly on the bound, whatever the rounding of t.
            if axis == 0 {
                p.x = bound;
            } else {
                p.y = bound;
            }
            p
        };
        let input = std::mem::take(&mut out);
        for (i, &b) in input.iter().enumerate() {
            let a = input[(i + input.len() - 1) % input.len()];
            match (inside(a), inside(b)) {
                (true, true) => out.push(b),
                (true, false) => out.push(cross(a, b)),
                (false, true) => {
                    out.push(cross(a, b));
                    out.push(b);
                }
                (false, false) => {}
            }
        }
    }
    out.dedup_by(|a, b| (*a - *b).length_squared() <= 1e-24);
    if out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    if out.len() < 3 {
        out.clear();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(p: &[DVec2]) -> f64 {
        let n = p.len();
        0.5 * (0..n).map(|i| p[i].perp_dot(p[(i + 1) % n])).sum::<f64>()
    }

    #[test]
    fn a_long_kerb_clips_to_the_window() {
        // A 100 m x 1 m kerb, window 10 m wide starting 20 m in: a 10 m x 1 m piece.
        let kerb = [
            DVec2::new(0.0, 0.0),
            DVec2::new(100.0, 0.0),
            DVec2::new(100.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let part = clip_to_box(&kerb, DVec2::new(20.0, -5.0), DVec2::new(30.0, 5.0));
        assert_eq!(part.len(), 4);
        assert!((area(&part) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn disjoint_and_contained() {
        let tri = [DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)];
        assert!(clip_to_box(&tri, DVec2::splat(2.0), DVec2::splat(3.0)).is_empty());
        let all = clip_to_box(&tri, DVec2::splat(-1.0), DVec2::splat(3.0));
        assert_eq!(all, tri.to_vec());
        // A corner cut: the triangle x + y <= 1 inside [0, 0.5]^2 is the whole square
        // but for the corner (0.5, 0.5), cut off along x + y = 1: area 0.25 - 0.0 = 0.25
        // (the corner lies on the hypotenuse, so nothing is lost).
        let cut = clip_to_box(&tri, DVec2::ZERO, DVec2::splat(0.5));
        assert!((area(&cut) - 0.25).abs() < 1e-12);
        let cut = clip_to_box(&tri, DVec2::ZERO, DVec2::splat(0.75));
        // 0.75^2 minus the triangle beyond x + y = 1: 0.5625 - 0.5 * 0.5^2 = 0.4375.
        assert!((area(&cut) - 0.4375).abs() < 1e-12);
    }
}
