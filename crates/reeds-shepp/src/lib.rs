//! Reeds-Shepp shortest paths for a car that drives both forwards and backwards with a
//! bounded turning radius (Reeds & Shepp, 1990).
//!
//! The optimal path between two poses is one of 48 words of at most five segments,
//! each a full-lock arc or a straight line, driven forward or in reverse. This crate
//! evaluates all of them in closed form and returns the shortest ([`solve`],
//! [`shortest_path`]) or all that exist ([`all_paths`]), then places the result in the
//! plane exactly ([`RsPath::end_pose`], [`RsPath::sample`], [`RsPath::gear_runs`]).
//!
//! Poses are `(x, y, theta)` in metres and radians, theta counter-clockwise from +x.
//! Segment lengths are metres, negative in reverse. Nothing here panics on user input.
//!
//! ```
//! use reeds_shepp::{shortest_path, Steer};
//! // Parallel shift 2 m to the left of a car with a 5 m turning radius.
//! let start = (0.0, 0.0, 0.0);
//! let goal = (0.0, 2.0, 0.0);
//! let path = shortest_path(start, goal, 5.0).unwrap();
//! let end = path.end_pose(start, 5.0).unwrap();
//! assert!((end.0 - goal.0).abs() < 1e-9 && (end.1 - goal.1).abs() < 1e-9);
//! assert!(path.cusps() >= 1, "a sideways shift needs a gear change");
//! assert!(path.segments.iter().all(|s| s.kind != Steer::Straight || s.length.abs() > 0.0));
//! ```
#![warn(missing_docs)]

mod arc;
mod error;
mod formulas;
mod path;
mod sample;
mod segment;
mod solve;
mod words;

pub use error::RsError;
pub use path::RsPath;
pub use sample::{GearRun, Sample, MAX_SAMPLES};
pub use segment::{RsSegment, Steer};
pub use solve::{all_paths, shortest_path, solve};
