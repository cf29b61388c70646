//! # petri
//!
//! General place/transition Petri nets, as the decision kernel of the parking
//! system uses them (Lee, Lin & Shiu 2009, §3.1-3.2), with nothing specific to
//! parking: places with optional capacities, transitions, weighted arcs; the
//! incidence matrices W-, W+ and W = W+ - W- (places x transitions); firing of a
//! transition and of a firing vector (M' = M + W sigma); the reachability graph
//! by breadth-first search with an explicit bound; firing sequences to target
//! markings; deadlocks, bounds and dead transitions; PNML (ISO/IEC 15909-2) import
//! and export; Graphviz DOT export.
//!
//! ```
//! use petri::Net;
//! // Mutual exclusion: two processes share one lock.
//! let mut net = Net::new();
//! let lock = net.add_place("lock", 1)?;
//! let mut crit = Vec::new();
//! for k in 0..2 {
//!     let idle = net.add_place(&format!("idle{k}"), 1)?;
//!     let cs = net.add_place(&format!("cs{k}"), 0)?;
//!     let enter = net.add_transition(&format!("enter{k}"))?;
//!     let leave = net.add_transition(&format!("leave{k}"))?;
//!     net.add_arc_in(idle, enter, 1)?;
//!     net.add_arc_in(lock, enter, 1)?;
//!     net.add_arc_out(enter, cs, 1)?;
//!     net.add_arc_in(cs, leave, 1)?;
//!     net.add_arc_out(leave, idle, 1)?;
//!     net.add_arc_out(leave, lock, 1)?;
//!     crit.push(cs);
//! }
//! let g = net.reachability(&net.initial_marking(), 1000)?;
//! assert!(g.is_complete());
//! assert_eq!(g.len(), 3); // both idle, 0 in its critical section, 1 in its
//! let both = g.markings().iter().any(|m| m.tokens(crit[0]) + m.tokens(crit[1]) > 1);
//! assert!(!both);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod analysis;
mod dot;
mod error;
mod finding;
mod firing;
mod marking;
mod matrix;
mod net;
mod pnml;
mod reachability;
mod sequences;

pub use error::{FireError, NetError, SearchError};
pub use finding::Finding;
pub use marking::Marking;
pub use matrix::Matrix;
pub use net::{Arc, ArcDirection, Net, Place, PlaceId, Transition, TransitionId};
pub use pnml::PnmlError;
pub use reachability::{Edge, ReachabilityGraph};
pub use sequences::FiringSequence;
