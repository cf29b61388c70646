//! # autopark
//!
//! The parking domain of the hybrid AI parking system of Lee, Lin & Shiu (2009),
//! extended: vehicle model, exact footprint geometry, scenarios, reference paths,
//! ready-for-parking regions, the Petri-net decision kernel, the GA path optimiser,
//! the two-stage fuzzy controller and the closed-loop simulator.
//!
//! SI units inside (metres, seconds, radians). A pose is the rear-axle centre.
#![warn(missing_docs)]

pub mod angle;
pub mod arcs;
pub mod batch;
pub mod bays;
pub mod connect;
pub mod controller;
pub mod drive;
pub mod feasibility;
pub mod geometry;
pub mod hybrid_astar;
pub mod kernel;
pub mod kernel_routes;
pub mod optimiser;
pub mod path;
pub mod quintic;
pub mod regions;
pub mod rs_path;
pub mod scenario;
pub mod sim;
pub mod space;
pub mod tpcap;
pub mod tuning;
pub mod vehicle;
