//! Simple polygons, convex or not, normalised to counter-clockwise order.

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A simple polygon. Construction removes repeated consecutive vertices and makes the
/// winding counter-clockwise, so inputs of either winding behave alike.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Polygon {
    vertices: Vec<DVec2>,
    convex: bool,
    aabb_min: DVec2,
    aabb_max: DVec2,
}

/// Why a list of points is not a usable polygon.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three distinct vertices.
    #[error("a polygon needs at least 3 distinct vertices, got {0}")]
    TooFewVertices(usize),
    /// A coordinate is NaN or infinite.
    #[error("vertex {index} is not finite: ({x}, {y})")]
    NotFinite {
        /// Vertex index in the input.
        index: usize,
        /// x as given.
        x: f64,
        /// y as given.
        y: f64,
    },
    /// Zero area (all vertices on a line).
    #[error("the polygon has zero area")]
    Degenerate,
}

impl Polygon {
    /// Builds a polygon from vertices in either winding.
    ///
    /// ```
    /// use autopark::geometry::Polygon;
    /// use glam::DVec2;
    /// let p = Polygon::new(vec![DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::new(1.0, 1.0), DVec2::new(1.0, 0.0)]).unwrap();
    /// assert!((p.area() - 1.0).abs() < 1e-12); // clockwise input, made counter-clockwise
    /// assert!(p.is_convex());
    /// ```
    pub fn new(points: Vec<DVec2>) -> Result<Polygon, PolygonError> {
        for (index, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(PolygonError::NotFinite {
                    index,
                    x: p.x,
                    y: p.y,
                });
            }
        }
        let mut v: Vec<DVec2> = Vec::with_capacity(points.len());
        for p in points {
            if v.last()
                .is_none_or(|q: &DVec2| (*q - p).length_squared() > 1e-18)
            {
                v.push(p);
            }
        }
        while v.len() > 1
            && v.first()
                .zip(v.last())
                .is_some_and(|(a, b)| (*a - *b).length_squared() <= 1e-18)
        {
            v.pop();
        }
        if v.len() < 3 {
            return Err(PolygonError::TooFewVertices(v.len()));
        }
        let area2 = signed_area2(&v);
        let scale = v
            .iter()
            .fold(0.0f64, |m, p| m.max(p.abs().max_element()))
            .max(1.0);
        if area2.abs() <= 1e-12 * scale * scale {
            return Err(PolygonError::Degenerate);
        }
        if area2 < 0.0 {
            v.reverse();
        }
        let convex = is_convex_ccw(&v);
        let (mut lo, mut hi) = (v[0], v[0]);
        for p in &v {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        Ok(Polygon {
            vertices: v,
            convex,
            aabb_min: lo,
            aabb_max: hi,
        })
    }

    /// An axis-aligned rectangle.
    pub fn rect(min: DVec2, max: DVec2) -> Result<Polygon, PolygonError> {
        Polygon::new(vec![
            min,
            DVec2::new(max.x, min.y),
            max,
            DVec2::new(min.x, max.y),
        ])
    }

    /// Vertices, counter-clockwise.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }
    /// Edges as (start, end) pairs, closing the ring.
    pub fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }
    /// Whether every interior angle is at most 180 degrees.
    pub fn is_convex(&self) -> bool {
        self.convex
    }
    /// Area (positive).
    pub fn area(&self) -> f64 {
        0.5 * signed_area2(&self.vertices)
    }
    /// Lower corner of the bounding box.
    pub fn aabb_min(&self) -> DVec2 {
        self.aabb_min
    }
    /// Upper corner of the bounding box.
    pub fn aabb_max(&self) -> DVec2 {
        self.aabb_max
    }
    /// Centre and radius of a circle that holds the polygon (the bounding box's circle).
    pub fn bounding_circle(&self) -> (DVec2, f64) {
        let c = 0.5 * (self.aabb_min + self.aabb_max);
        let r = self
            .vertices
            .iter()
            .fold(0.0f64, |m, p| m.max((*p - c).length()));
        (c, r)
    }
    /// Whether `p` lies inside or on the boundary (crossing-number test).
    pub fn contains(&self, p: DVec2) -> bool {
        let mut inside = false;
        for (a, b) in self.edges() {
            if super::segment::point_segment_distance(p, a, b) <= 1e-12 {
                return true;
            }
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if x > p.x {
                    inside = !inside;
                }
            }
        }
        inside
    }
    /// The same polygon moved by `d`.
    pub fn translated(&self, d: DVec2) -> Polygon {
        Polygon {
            vertices: self.vertices.iter().map(|p| *p + d).collect(),
            convex: self.convex,
            aabb_min: self.aabb_min + d,
            aabb_max: self.aabb_max + d,
        }
    }
}

fn signed_area2(v: &[DVec2]) -> f64 {
    let n = v.len();
    (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum()
}

fn is_convex_ccw(v: &[DVec2]) -> bool {
    let n = v.len();
    (0..n).all(|i| {
        let a = v[i];
        let b = v[(i + 1) % n];
        let c = v[(i + 2) % n];
        (b - a).perp_dot(c - b) >= -1e-12 * (b - a).length() * (c - b).length()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalises_and_classifies() {
        // An L shape given clockwise with a repeated vertex.
        let l = Polygon::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(2.0, 0.0),
        ])
        .unwrap();
        assert_eq!(l.vertices().len(), 6);
        assert!((l.area() - 3.0).abs() < 1e-12);
        assert!(!l.is_convex());
        assert!(l.contains(DVec2::new(0.5, 1.5)));
        assert!(!l.contains(DVec2::new(1.5, 1.5)));
    }

    #[test]
    fn rejects_bad_input() {
        assert_eq!(
            Polygon::new(vec![DVec2::ZERO, DVec2::X]).unwrap_err(),
            PolygonError::TooFewVertices(2)
        );
        assert_eq!(
            Polygon::new(vec![DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)]).unwrap_err(),
            PolygonError::Degenerate
        );
        assert!(matches!(
            Polygon::new(vec![DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]),
            Err(PolygonError::NotFinite { index: 2, .. })
        ));
    }
}
