//! # autopark
//!
//! The parking domain of the hybrid AI parking system of Lee, Lin & Shiu (2009),
//! extended: vehicle model, exact footprint geometry, scenarios, reference paths,
//! ready-for-parking regions, the Petri-net decision kernel, the GA path optimiser,
//! the two-stage fuzzy controller and the closed-loop simulator.
//!
//! SI units inside (metres, seconds, radians). A pose is the rear-axle centre.
#![warn(missing_docs)]

pub mod collision;
pub mod control;
pub mod geometry;
pub mod io;
pub mod kernel;
pub mod manoeuvre;
pub mod model;
pub mod planning;
pub mod sim;
