//! Hybrid A*'s settings and their checks.

use super::PlanError;
use serde::{Deserialize, Serialize};

/// Search settings. The defaults suit a passenger car in a parking lot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HybridOptions {
    /// Cell size in x and y, metres.
    pub xy_resolution_m: f64,
    /// Number of heading bins over a full turn (72 = 5 degrees).
    pub heading_bins: usize,
    /// Arc length of one motion primitive, metres. At full lock it must turn the car by
    /// more than one heading bin, or successors fall back into their parent's cell.
    pub step_m: f64,
    /// Steering values of the primitives as fractions of the largest curvature, in
    /// [-1, 1]; each is driven forward and in reverse.
    pub steer_fractions: Vec<f64>,
    /// Fraction of [`Vehicle::kappa_max`] that planning may use, in (0, 1]; below 1
    /// leaves the tracking controller some steering in reserve.
    pub curvature_fraction: f64,
    /// Cost multiplier of a metre driven in reverse (>= 1 prefers forward driving).
    pub reverse_cost: f64,
    /// Cost of one gear change, metres-equivalent.
    pub gear_change_cost_m: f64,
    /// Cost per metre per unit of |steering fraction|.
    pub steer_cost: f64,
    /// Cost per unit change of steering fraction between consecutive primitives.
    pub steer_change_cost: f64,
    /// Try the analytic expansion at every n-th expansion (every one near the goal).
    pub analytic_every: usize,
    /// Within this Reeds-Shepp distance of the goal, try the analytic expansion at every
    /// expansion, metres.
    pub analytic_near_m: f64,
    /// Most moves of an escape from a tight goal (see the module docs); 0 disables
    /// escapes.
    pub escape_moves: usize,
    /// Escapes are tried only after this many expansions, so that a direct way in,
    /// which has fewer gear changes, is found first when there is one.
    pub escape_after_expansions: usize,
    /// Longest move of an escape, metres.
    pub escape_move_max_m: f64,
    /// Clearance over the margins at which an escape is out; goals with at least this
    /// much get no escapes, metres.
    pub escape_clearance_m: f64,
    /// Weight of the heuristic in `f = g + w h`: above 1 the search is greedier (fewer
    /// expansions, plans up to `w` times the optimal cost).
    pub heuristic_weight: f64,
    /// How many of the shortest Reeds-Shepp words each analytic expansion tries, in
    /// order of length (1 = only the shortest).
    pub analytic_candidates: usize,
    /// Spacing of the quick pose test that rejects most analytic expansions before the
    /// exact swept check, metres.
    pub coarse_check_m: f64,
    /// Sample spacing of the returned path and of sampled checks, metres.
    pub sample_spacing_m: f64,
    /// Budget: most node expansions.
    pub max_expansions: usize,
    /// Budget: most wall time, seconds.
    pub max_time_s: f64,
    /// When the world has no boundary, the search area is the bounding box of the
    /// obstacles, start and goal grown by this much, metres.
    pub unbounded_margin_m: f64,
}

impl Default for HybridOptions {
    fn default() -> Self {
        HybridOptions {
            xy_resolution_m: 0.3,
            heading_bins: 72,
            step_m: 0.5,
            steer_fractions: vec![-1.0, -0.5, 0.0, 0.5, 1.0],
            curvature_fraction: 1.0,
            reverse_cost: 1.5,
            gear_change_cost_m: 3.0,
            steer_cost: 0.2,
            steer_change_cost: 0.2,
            analytic_every: 5,
            analytic_near_m: 8.0,
            escape_moves: 16,
            escape_after_expansions: 500,
            escape_move_max_m: 1.5,
            escape_clearance_m: 0.5,
            heuristic_weight: 1.5,
            analytic_candidates: 1,
            coarse_check_m: 0.5,
            sample_spacing_m: 0.1,
            max_expansions: 200_000,
            max_time_s: 20.0,
            unbounded_margin_m: 10.0,
        }
    }
}

/// The most grid cells (`x` times `y`) the search accepts, so that a tiny resolution or
/// a huge area fails with an error instead of exhausting memory.
pub const MAX_GRID_CELLS: usize = 16_000_000;

pub(super) fn nonneg_early(field: &'static str, v: f64) -> Result<(), PlanError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidOption {
            field,
            value: v.to_string(),
            rule: "must be finite and >= 0",
        })
    }
}

pub(super) fn check_options(o: &HybridOptions) -> Result<(), PlanError> {
    let pos = |field: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(PlanError::InvalidOption {
                field,
                value: v.to_string(),
                rule: "must be finite and > 0",
            })
        }
    };
    pos("xy_resolution_m", o.xy_resolution_m)?;
    pos("step_m", o.step_m)?;
    pos("sample_spacing_m", o.sample_spacing_m)?;
    pos("max_time_s", o.max_time_s)?;
    pos("escape_move_max_m", o.escape_move_max_m)?;
    pos("coarse_check_m", o.coarse_check_m)?;
    nonneg_early("escape_clearance_m", o.escape_clearance_m)?;
    let nonneg = |field: &'static str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(PlanError::InvalidOption {
                field,
                value: v.to_string(),
                rule: "must be finite and >= 0",
            })
        }
    };
    nonneg("gear_change_cost_m", o.gear_change_cost_m)?;
    nonneg("steer_cost", o.steer_cost)?;
    nonneg("steer_change_cost", o.steer_change_cost)?;
    nonneg("analytic_near_m", o.analytic_near_m)?;
    nonneg("unbounded_margin_m", o.unbounded_margin_m)?;
    if !(o.heuristic_weight.is_finite() && o.heuristic_weight >= 1.0) {
        return Err(PlanError::InvalidOption {
            field: "heuristic_weight",
            value: o.heuristic_weight.to_string(),
            rule: "must be finite and >= 1",
        });
    }
    if !(o.reverse_cost.is_finite() && o.reverse_cost >= 1.0) {
        return Err(PlanError::InvalidOption {
            field: "reverse_cost",
            value: o.reverse_cost.to_string(),
            rule: "must be finite and >= 1",
        });
    }
    if !(o.curvature_fraction.is_finite()
        && o.curvature_fraction > 0.0
        && o.curvature_fraction <= 1.0)
    {
        return Err(PlanError::InvalidOption {
            field: "curvature_fraction",
            value: o.curvature_fraction.to_string(),
            rule: "must lie in (0, 1]",
        });
    }
    if o.heading_bins < 4 || o.heading_bins > 3600 {
        return Err(PlanError::InvalidOption {
            field: "heading_bins",
            value: o.heading_bins.to_string(),
            rule: "must lie in 4..=3600",
        });
    }
    if o.steer_fractions.is_empty()
        || o.steer_fractions
            .iter()
            .any(|f| !(f.is_finite() && f.abs() <= 1.0))
    {
        return Err(PlanError::InvalidOption {
            field: "steer_fractions",
            value: format!("{:?}", o.steer_fractions),
            rule: "must be non-empty, each in [-1, 1]",
        });
    }
    if o.analytic_every == 0 || o.max_expansions == 0 {
        return Err(PlanError::InvalidOption {
            field: "analytic_every / max_expansions",
            value: format!("{} / {}", o.analytic_every, o.max_expansions),
            rule: "must be >= 1",
        });
    }
    Ok(())
}
