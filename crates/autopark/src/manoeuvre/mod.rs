//! How a car gets into a space from near it: the paper's quintic (Eq. 6), the arcs family,
//! bays, the first leg that joins a start to a ready-for-parking pose, the ready-for-parking
//! regions (Figs. 6-7), the per-space caches of those manoeuvres and the lot check (Eq. 7).

pub mod arcs;
pub mod bays;
pub mod cache;
pub mod cache_key;
pub mod feasibility;
pub mod fillet;
pub mod join;
pub mod quintic;
pub mod regions;
