//! The decision kernel: Petri nets over the regions of the aisle (paper §3.1-3.2).
//!
//! The net engine is the general `petri` crate; this module only decides what the
//! places and transitions *mean* for a car: a place per region, a transition per
//! manoeuvre between neighbouring regions, a parked place and a free-space
//! resource per space. Routes are read off the engine's reachability graph.
//!
//! [`LocalNet`] is the paper's 3 x 3 net around one space (the demonstrative case);
//! [`LotNet`] cuts a whole lot's aisle into such regions ([`AisleGrid`]), keeps the
//! manoeuvres the geometry allows ([`LotGeometry`]) and [`Kernel`] answers with the
//! routes to the free spaces from the current marking.

pub mod aisle;
pub mod aisle_network;
pub mod banker;
pub mod connection;
pub mod decision;
pub mod junction;
pub mod local_net;
pub mod lot_geometry;
pub mod lot_move;
pub mod lot_net;
pub mod reservation;
pub mod resources;
pub mod routes;

pub use aisle::{AisleError, AisleGrid, Cell};
pub use aisle_network::AisleNetwork;
pub use connection::{ConnectEnd, Connection};
pub use decision::{
    gear_runs, GearRun, Kernel, KernelError, LotRoute, RouteLimits, RouteSet, SpaceRoutes,
};
pub use local_net::{Goal, KindView, LocalNet, ManoeuvreKind, Region, RegionMove, Route};
pub use lot_geometry::{LotGeometry, LotMove, MoveKind, Node, Shape, SpaceGeometry};
pub use lot_net::{LotError, LotNet, LotTransition, SpacePlaces};
