//! The decision kernel: Petri nets over the regions of the aisle (paper §3.1-3.2).
//!
//! The net engine is the general `petri` crate; this module only decides what the
//! places and transitions *mean* for a car: a place per region, a transition per
//! manoeuvre between neighbouring regions, a parked place and a free-space
//! resource per space. Routes are read off the engine's reachability graph.

pub mod local_net;

pub use local_net::{Goal, KindView, LocalNet, ManoeuvreKind, Region, RegionMove, Route};
