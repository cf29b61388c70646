//! Exact planar geometry for footprint collision: polygons, oriented rectangles, the
//! separating-axis test, clearance distances and the swept-footprint check along a path.
//!
//! Written here rather than taken from parry2d: parry is f32-first and heavy, and the
//! queries we need (rectangle against polygon, with a distance) are small. `parry2d-f64`
//! is used as an oracle in the property tests.

pub mod clip;
pub mod distance;
pub mod hull;
pub mod intersect;
pub mod polygon;
pub mod rect;
pub mod sat;
pub mod segment;

pub use distance::rect_polygon_distance;
pub use intersect::rect_intersects_polygon;
pub use polygon::Polygon;
pub use rect::OrientedRect;
pub use segment::segment_distance;
