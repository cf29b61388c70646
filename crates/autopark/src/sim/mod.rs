//! The closed loop: plan, drive with the fuzzy controller on Eq. 1, apply timed events,
//! re-plan when the target space is taken or the path is blocked.
//!
//! The controller is causal and deterministic, so a plan is driven to its end in one go
//! and then read back step by step against the events ([`events`]): the first event that
//! takes the target space or blocks the rest of the path cuts the drive at that step,
//! where the car stops (the kinematic model has no inertia) and the kernel and the
//! optimiser plan again from its pose. Every recorded step is checked for contact on the
//! true footprint. Occupancy is held once, in the run's
//! [`LotState`](crate::model::lot_state::LotState).
//!
//! Also here: the simulated [`car`] (actuator dynamics, model mismatch, sensor errors),
//! seeded [`batch`] runs, and the [`tpcap`] closed loop.

pub mod batch;
pub mod car;
mod closed_loop;
mod events;
pub mod fleet;
pub mod fleet_batch;
mod fleet_plan;
pub mod garage_spec;
pub mod live;
mod live_feed;
pub mod lot_gen;
pub mod ring_garage;
mod scenario_run;
pub mod sensor_schedule;
pub mod slot_localiser;
pub mod start_plan;
pub mod tpcap;
pub mod tpcap_gen;
pub mod tpcap_score;
pub mod track_bench;

pub use closed_loop::{simulate, simulate_with_caches, SimOptions};
pub use live::{simulate_live, LiveFeed, SpaceChange, Tick};
pub use scenario_run::run_scenario;
