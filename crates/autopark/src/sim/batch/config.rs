//! What a batch varies and how many runs, checked before the first run.

use crate::model::plant::{Noise, PlantParams};
use serde::{Deserialize, Serialize};

/// Most runs a batch takes: at about 37 runs a second on two cores, 10^7 runs take three
/// days; far more is a typo, not an experiment.
pub const MAX_RUNS: usize = 10_000_000;

/// Why a batch cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// A setting is out of its range.
    #[error("batch setting `{field}` = {value}: {rule}")]
    Invalid {
        /// The [`BatchConfig`] field, dotted (`noise.pose_m`).
        field: String,
        /// The value given.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
}

fn bad(field: &str, value: impl ToString, rule: &str) -> BatchError {
    BatchError::Invalid {
        field: field.to_string(),
        value: value.to_string(),
        rule: rule.to_string(),
    }
}

/// How runs share the per-space manoeuvre caches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CacheStrategy {
    /// One cache set for the lot with every space free, shared by every run: the fewest
    /// cache builds, but manoeuvres that a parked neighbour blocks are only found out (and
    /// discarded) when decoded, so fewer usable ready-for-parking points remain.
    AllFree,
    /// Each space's cache keyed by the occupancy of the spaces whose centres lie within
    /// `radius_m` of its own: at most `2^neighbours` builds a space, each with exactly the
    /// neighbours a manoeuvre can reach.
    Neighbours {
        /// Centre distance below which a space counts as a neighbour, metres.
        radius_m: f64,
    },
}

impl Default for CacheStrategy {
    fn default() -> Self {
        // 7 m takes the adjacent spaces of a row of 6.5 m parallel spaces and leaves the
        // other row, across a 6 m aisle, out.
        CacheStrategy::Neighbours { radius_m: 7.0 }
    }
}

/// What to vary and how many runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchConfig {
    /// Number of runs.
    pub runs: usize,
    /// Batch seed; run `i` draws from `(seed, i)`.
    pub seed: u64,
    /// Faults laid over the plant, the same settings for every run (each run its own
    /// draws).
    pub noise: Noise,
    /// The car driven (`None`: the scenario's `[plant]`).
    #[serde(default)]
    pub plant: Option<PlantParams>,
    /// The steering law (`None`: the simulator's, fuzzy with feed-forward).
    #[serde(default)]
    pub law: Option<crate::control::SteeringLaw>,
    /// The safety guard on (see [`crate::sim::SimOptions::guard`]).
    #[serde(default = "guard_on")]
    pub guard: bool,
    /// Draw the start pose in the aisle (else the scenario's start).
    pub random_start: bool,
    /// Probability that each space is occupied at the start (`None`: the scenario's).
    pub random_occupancy: Option<f64>,
    /// Probability (0..=1) that a run gets one occupancy event while driving.
    pub events_rate: f64,
    /// How caches are shared.
    pub cache: CacheStrategy,
    /// Stop starting runs after this many seconds (`None`: run them all). Runs go in
    /// chunks of consecutive indices, so the runs done are always `0..k`, the same
    /// prefix whatever the thread count.
    #[serde(default)]
    pub time_limit_s: Option<f64>,
}

fn guard_on() -> bool {
    true
}

impl Default for BatchConfig {
    /// One run of the scenario as it is: its start and occupancy, no events, no faults.
    fn default() -> Self {
        BatchConfig {
            runs: 1,
            seed: 0,
            noise: Noise::default(),
            plant: None,
            law: None,
            guard: true,
            random_start: false,
            random_occupancy: None,
            events_rate: 0.0,
            cache: CacheStrategy::default(),
            time_limit_s: None,
        }
    }
}

impl BatchConfig {
    /// Checks the ranges, naming the field and the value that breaks them.
    pub fn validate(&self) -> Result<(), BatchError> {
        if self.runs > MAX_RUNS {
            return Err(bad(
                "runs",
                self.runs,
                &format!("must be at most {MAX_RUNS} (about three days of runs on two cores)"),
            ));
        }
        if self.runs == 0 {
            return Err(bad("runs", self.runs, "must be at least 1"));
        }
        if let Some(p) = self.random_occupancy {
            if !(0.0..=1.0).contains(&p) {
                return Err(bad(
                    "random_occupancy",
                    p,
                    "must be a probability in [0, 1]",
                ));
            }
        }
        if !(0.0..=1.0).contains(&self.events_rate) {
            return Err(bad(
                "events_rate",
                self.events_rate,
                "must be a probability in [0, 1] (at most one event a run)",
            ));
        }
        if let Some(t) = self.time_limit_s {
            if !(t.is_finite() && t > 0.0) {
                return Err(bad("time_limit_s", t, "must be finite and > 0"));
            }
        }
        if let CacheStrategy::Neighbours { radius_m } = self.cache {
            if !(radius_m.is_finite() && radius_m >= 0.0) {
                return Err(bad("cache.radius_m", radius_m, "must be finite and >= 0"));
            }
        }
        if let Some(p) = &self.plant {
            p.check()
                .map_err(|(field, v, rule)| bad(&format!("plant.{field}"), v, rule))?;
        }
        let n = &self.noise;
        for (name, v) in [
            ("noise.pose_m", n.pose_m),
            ("noise.heading_rad", n.heading_rad),
            ("noise.steer_rad", n.steer_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(name, v, "must be finite and >= 0"));
            }
        }
        if let Some(r) = n.steer_rate_limit_rad_s {
            if !(r.is_finite() && r > 0.0) {
                return Err(bad(
                    "noise.steer_rate_limit_rad_s",
                    r,
                    "must be finite and > 0",
                ));
            }
        }
        Ok(())
    }
}
