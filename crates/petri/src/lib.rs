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
//! Structural analysis, which needs no state space and so scales where the
//! reachability graph does not:
//!
//! * [`Net::p_invariants`] / [`Net::t_invariants`] (module `invariants`): the
//!   minimal-support semiflows by the Farkas algorithm (Martinez-Silva pruning),
//!   bounded by [`DEFAULT_MAX_ROWS`] intermediate rows
//!   ([`AnalysisError::TooManyRows`] past it); [`Net::is_covered_by_p_invariants`]
//!   (structural boundedness), [`Net::is_covered_by_t_invariants`]
//!   (consistency), [`Net::violated_p_invariants`] and
//!   [`Net::satisfies_p_invariants`] (a marking breaking `y . M = y . M0` is
//!   unreachable).
//! * [`Net::is_siphon`], [`Net::is_trap`], [`Net::max_siphon_in`],
//!   [`Net::max_trap_in`] (fixed-point deletion), [`Net::minimal_siphons`] and
//!   [`Net::minimal_traps`] (bounded by [`DEFAULT_MAX_SIPHON_NODES`] search
//!   nodes; a [`Finding`] says whether the list is complete) (module `siphons`).
//! * [`Net::commoner`] (module `commoner`): Commoner's condition, every minimal
//!   siphon contains a trap marked at M0, with the failing siphon as
//!   counterexample and a [`CommonerVerdict`] that says what it proves: liveness
//!   for extended free-choice nets, deadlock-freedom for ordinary ones, nothing
//!   when it fails outside free choice; [`Net::is_ordinary`],
//!   [`Net::is_free_choice`], [`Net::is_extended_free_choice`].
//!   [`Net::with_complementary_places`] (module `complement`) turns capacities
//!   into ordinary places first, so that these results apply to capacity nets.
//! * [`Net::deadlock_report`] (module `deadlock_report`): a bounded search that
//!   answers "no deadlock in the complete graph", "deadlock" with the firing
//!   sequence from M0 to the dead marking ([`DeadlockTrace`]), or "bound
//!   reached, none dead so far".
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
mod commoner;
mod complement;
mod deadlock_report;
mod dot;
mod error;
mod finding;
mod firing;
mod invariants;
mod marking;
mod matrix;
mod net;
mod pnml;
mod reachability;
mod sequences;
mod siphons;

pub use commoner::{CommonerReport, CommonerVerdict};
pub use deadlock_report::{DeadlockReport, DeadlockTrace};
pub use error::{AnalysisError, FireError, NetError, SearchError};
pub use finding::Finding;
pub use invariants::{Invariant, DEFAULT_MAX_ROWS};
pub use marking::Marking;
pub use matrix::Matrix;
pub use net::{Arc, ArcDirection, Net, Place, PlaceId, Transition, TransitionId};
pub use pnml::PnmlError;
pub use reachability::{Edge, ReachabilityGraph};
pub use sequences::FiringSequence;
pub use siphons::DEFAULT_MAX_SIPHON_NODES;
