//! The scenario's settings: which manoeuvre family enters the spaces, the planner's GA
//! and Eq. 7 settings, the controller's step and time limit. Plain data; a scenario file
//! writes them as its `[planner]` and `[controller]` tables.

use serde::{Deserialize, Serialize};

/// Which manoeuvre family enters a space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    /// The paper's single reverse quintic, Eq. 6.
    Quintic,
    /// Maximum-curvature arcs and lines with corrections inside the space.
    Arcs,
}

impl std::str::FromStr for Family {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "quintic" => Ok(Family::Quintic),
            "arcs" => Ok(Family::Arcs),
            other => Err(format!(
                "unknown family `{other}`: expected `quintic` or `arcs`"
            )),
        }
    }
}

impl std::fmt::Display for Family {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Family::Quintic => "quintic",
            Family::Arcs => "arcs",
        })
    }
}

/// Planner settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Family that enters the spaces.
    pub family: Family,
    /// eps_safe of Eq. 7, m.
    pub eps_safe_m: f64,
    /// GA population.
    pub population: usize,
    /// GA generations.
    pub generations: usize,
    /// Eq. 11 weights W1 (distance), W2 (gear changes), W3 (steering).
    pub weights: [f64; 3],
    /// Share of the largest curvature the planner leaves unused, so that a car whose
    /// steering is weaker or wheelbase longer than believed can still follow a full-lock
    /// plan and correct it: the planner's lock is `atan((1 - r) tan(lock))`, the car
    /// keeps the whole lock. In [0, 0.5).
    pub curvature_reserve: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            family: Family::Arcs,
            eps_safe_m: 0.3,
            population: 20,
            generations: 50,
            weights: [1.0, 1.0, 1.0],
            curvature_reserve: 0.0,
        }
    }
}

/// Controller and simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSettings {
    /// FLL file of the two-stage controller, relative to the scenario; the shipped
    /// unoptimised controller when absent.
    pub file: Option<String>,
    /// Simulation step, s.
    pub dt_s: f64,
    /// Longest simulated time, s.
    pub max_time_s: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        ControllerSettings {
            file: None,
            dt_s: 0.05,
            max_time_s: 300.0,
        }
    }
}
