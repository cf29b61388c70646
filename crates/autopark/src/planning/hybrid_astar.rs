//! Hybrid A* over `(x, y, theta)` with Reeds-Shepp analytic expansion (Dolgov et al.,
//! 2008), for arbitrary polygonal worlds.
//!
//! The search keeps one continuous pose per cell of an `x, y, theta` grid and expands
//! it by short exact arcs (a few steering values, both gears). Every arc is tested with
//! the exact footprint against the margins: when the clearances at its two ends add up
//! to more than the motion of any footprint point along it, no point in between can
//! touch (conservative advancement, as in [`crate::collision::swept`]), so one slack
//! evaluation per arc suffices away from obstacles; otherwise the arc is sampled and
//! checked by [`check_segment`]. The goal is reached only through the analytic
//! expansion: the obstacle-free Reeds-Shepp path from a node to the goal, accepted when
//! [`check_path`] finds it clear. So the plan ends exactly on the goal pose.
//!
//! The heuristic is the larger of the Reeds-Shepp length (which knows the turning radius
//! but not the obstacles) and a 2-D Dijkstra distance to the goal on the grid with
//! obstacles inflated by the radius of the largest disc about the rear axle that lies in
//! the footprint (which knows the obstacles but not the turning radius). A cell that the
//! 2-D search cannot reach cannot hold the rear axle on any feasible path, so such
//! cells are pruned.
//!
//! A goal squeezed between obstacles (a parallel space little longer than the car) is
//! hard to reach with primitives longer than the room to move. So before the search,
//! [`plan`] drives out of the goal the way a driver would (full-lock moves alternating
//! gears, each as long as the margins allow) until the car is clear; the analytic
//! expansion then also tries the ends of these escapes, and a plan through one ends
//! with the escape driven backwards.
//!
//! The search is deterministic: the open list is ordered by `(f, insertion counter)`.

use crate::collision::swept::{check_segment, CONTACT_TOLERANCE_M};
use crate::collision::{check_path, Margins, World};
use crate::geometry::distance::point_segment_distance;
use crate::geometry::{OrientedRect, Polygon};
use crate::model::angle::wrap_pi;
use crate::model::path::{Gear, Path, PathPoint, Segment};
use crate::model::vehicle::{advance_arc, Pose, Vehicle};
use crate::planning::rs_path;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::f64::consts::TAU;
use std::time::Instant;
use thiserror::Error;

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

/// Why no plan was returned. Budget variants carry the counts reached.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// An option is out of its range.
    #[error("option {field} = {value}: {rule}")]
    InvalidOption {
        /// Option name.
        field: &'static str,
        /// Value given.
        value: String,
        /// What it must satisfy.
        rule: &'static str,
    },
    /// The start or goal pose is not finite.
    #[error("{which} pose {pose:?} is not finite")]
    NonFinitePose {
        /// `"start"` or `"goal"`.
        which: &'static str,
        /// The pose.
        pose: Pose,
    },
    /// The vehicle's dimensions are invalid.
    #[error("vehicle: {0}")]
    InvalidVehicle(String),
    /// The start or goal footprint breaks a margin.
    #[error("{which} pose breaks a margin: clearance {slack_m:.4} m to {}", obstacle_name(*obstacle))]
    PoseInCollision {
        /// `"start"` or `"goal"`.
        which: &'static str,
        /// Clearance over the margin there (< contact tolerance).
        slack_m: f64,
        /// Obstacle index, `None` for the boundary.
        obstacle: Option<usize>,
    },
    /// The search area (grid) would be too large.
    #[error("search grid of {nx} x {ny} cells exceeds {MAX_GRID_CELLS}")]
    GridTooLarge {
        /// Cells in x.
        nx: usize,
        /// Cells in y.
        ny: usize,
    },
    /// Start or goal lies outside the search area.
    #[error("{which} pose lies outside the search area")]
    OutsideArea {
        /// `"start"` or `"goal"`.
        which: &'static str,
    },
    /// Every reachable node was expanded without a clear analytic expansion.
    #[error("no path: search space exhausted after {expansions} expansions ({elapsed_s:.3} s)")]
    Exhausted {
        /// Expansions done.
        expansions: usize,
        /// Wall time, s.
        elapsed_s: f64,
    },
    /// The expansion budget ran out.
    #[error("expansion budget of {limit} reached ({elapsed_s:.3} s, {analytic_attempts} analytic attempts)")]
    ExpansionBudget {
        /// The limit (= expansions done).
        limit: usize,
        /// Wall time, s.
        elapsed_s: f64,
        /// Analytic expansions tried.
        analytic_attempts: usize,
    },
    /// The time budget ran out.
    #[error("time budget of {limit_s} s reached after {expansions} expansions")]
    TimeBudget {
        /// The limit, s.
        limit_s: f64,
        /// Expansions done.
        expansions: usize,
    },
    /// A Reeds-Shepp query failed (non-finite input or a path too long to sample).
    #[error("Reeds-Shepp: {0}")]
    ReedsShepp(#[from] reeds_shepp::RsError),
}

fn obstacle_name(o: Option<usize>) -> String {
    o.map_or_else(
        || "the boundary".to_string(),
        |i| format!("obstacle index {i}"),
    )
}

/// What a search did.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlanStats {
    /// Nodes expanded.
    pub expansions: usize,
    /// Nodes put on the open list.
    pub generated: usize,
    /// Analytic expansions tried.
    pub analytic_attempts: usize,
    /// Primitives that needed the sampled check (the end-clearance test was not enough).
    pub sampled_checks: usize,
    /// Wall time of the 2-D heuristic grid, ms.
    pub heuristic_ms: f64,
    /// Wall time of the whole search, ms.
    pub elapsed_ms: f64,
    /// Search cost of the plan (length with the reverse, gear and steering terms).
    pub cost: f64,
    /// Smallest clearance over the margins along the plan, metres.
    pub min_clearance_m: f64,
}

/// A plan: the path from start to goal and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridPlan {
    /// The path, one segment per gear run, ending exactly at the goal.
    pub path: Path,
    /// Search statistics.
    pub stats: PlanStats,
}

type Key = (i32, i32, i32);

#[derive(Debug, Clone, Copy)]
struct Node {
    pose: Pose,
    g: f64,
    parent: Option<usize>,
    /// Primitive that led here: gear and steering fraction.
    gear: Option<Gear>,
    steer: f64,
    slack: f64,
}

#[derive(Debug, Clone, Copy)]
struct QItem {
    f: f64,
    seq: u64,
    node: usize,
}

impl PartialEq for QItem {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for QItem {}
impl PartialOrd for QItem {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for QItem {
    /// Reversed, so that `BinaryHeap` pops the smallest `(f, seq)`.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.seq.cmp(&self.seq))
    }
}

/// The 2-D grid: cell geometry and the obstacle-aware distance to the goal.
struct Grid {
    origin: DVec2,
    res: f64,
    nx: usize,
    ny: usize,
    dist: Vec<f64>,
}

impl Grid {
    fn cell(&self, p: DVec2) -> Option<(usize, usize)> {
        let q = (p - self.origin) / self.res;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (ix, iy) = (q.x as usize, q.y as usize);
        (ix < self.nx && iy < self.ny).then_some((ix, iy))
    }
    fn centre(&self, ix: usize, iy: usize) -> DVec2 {
        self.origin + DVec2::new(ix as f64 + 0.5, iy as f64 + 0.5) * self.res
    }
    fn dist_at(&self, p: DVec2) -> f64 {
        self.cell(p)
            .and_then(|(ix, iy)| self.dist.get(iy * self.nx + ix).copied())
            .unwrap_or(f64::INFINITY)
    }
}

fn nonneg_early(field: &'static str, v: f64) -> Result<(), PlanError> {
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

fn check_options(o: &HybridOptions) -> Result<(), PlanError> {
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

/// Radius of the largest disc about the rear axle that lies inside the footprint: a
/// rear axle closer than this (plus the margin) to an obstacle is infeasible.
fn inner_radius(v: &Vehicle) -> f64 {
    (0.5 * v.width)
        .min(v.rear_overhang)
        .min(v.wheelbase + v.front_overhang)
}

/// The search area: the boundary's box, or the box of everything grown by a margin.
fn search_area(world: &World, start: Pose, goal: Pose, margin: f64) -> (DVec2, DVec2) {
    if let Some(b) = &world.boundary {
        return (b.aabb_min(), b.aabb_max());
    }
    let mut lo = start.position().min(goal.position());
    let mut hi = start.position().max(goal.position());
    for ob in &world.obstacles {
        lo = lo.min(ob.polygon.aabb_min());
        hi = hi.max(ob.polygon.aabb_max());
    }
    (lo - DVec2::splat(margin), hi + DVec2::splat(margin))
}

fn polygon_distance(p: DVec2, poly: &Polygon) -> f64 {
    if poly.contains(p) {
        return 0.0;
    }
    poly.edges().fold(f64::INFINITY, |m, (a, b)| {
        m.min(point_segment_distance(p, a, b))
    })
}

#[allow(clippy::too_many_arguments)]
fn build_grid(
    world: &World,
    vehicle: &Vehicle,
    margins: &Margins,
    lo: DVec2,
    hi: DVec2,
    res: f64,
    goal: DVec2,
) -> Result<Grid, PlanError> {
    let span = (hi - lo) / res;
    let (nxf, nyf) = (span.x.ceil().max(1.0), span.y.ceil().max(1.0));
    if !(nxf * nyf).is_finite() || nxf * nyf > MAX_GRID_CELLS as f64 {
        return Err(PlanError::GridTooLarge {
            nx: nxf.min(usize::MAX as f64) as usize,
            ny: nyf.min(usize::MAX as f64) as usize,
        });
    }
    let (nx, ny) = (nxf as usize, nyf as usize);
    let mut grid = Grid {
        origin: lo,
        res,
        nx,
        ny,
        dist: vec![f64::INFINITY; nx * ny],
    };
    // A cell is blocked when no point of it can hold the rear axle: its centre is closer
    // than the inner radius plus the margin, less half the cell diagonal.
    let slack = 0.5 * res * std::f64::consts::SQRT_2;
    let r_in = inner_radius(vehicle);
    let mut blocked = vec![false; nx * ny];
    for ob in &world.obstacles {
        let reach = r_in + margins.for_kind(ob.kind) - slack;
        if reach <= 0.0 {
            continue;
        }
        let (a, b) = (ob.polygon.aabb_min(), ob.polygon.aabb_max());
        let c0 = ((a.x - reach - lo.x) / res).floor().max(0.0) as usize;
        let r0 = ((a.y - reach - lo.y) / res).floor().max(0.0) as usize;
        let c1 = (((b.x + reach - lo.x) / res).ceil().max(0.0) as usize).min(nx);
        let r1 = (((b.y + reach - lo.y) / res).ceil().max(0.0) as usize).min(ny);
        for iy in r0..r1 {
            for ix in c0..c1 {
                if polygon_distance(grid.centre(ix, iy), &ob.polygon) < reach {
                    if let Some(bl) = blocked.get_mut(iy * nx + ix) {
                        *bl = true;
                    }
                }
            }
        }
    }
    if let Some(bound) = &world.boundary {
        let reach = r_in + margins.wall_m - slack;
        for iy in 0..ny {
            for ix in 0..nx {
                let c = grid.centre(ix, iy);
                let out = !bound.contains(c)
                    || bound
                        .edges()
                        .any(|(a, b)| point_segment_distance(c, a, b) < reach);
                if out {
                    if let Some(bl) = blocked.get_mut(iy * nx + ix) {
                        *bl = true;
                    }
                }
            }
        }
    }
    let Some((gx, gy)) = grid.cell(goal) else {
        return Err(PlanError::OutsideArea { which: "goal" });
    };
    // The goal cell is the source even if the inflation covers it: the goal footprint
    // has been checked exactly.
    let src = gy * nx + gx;
    if let Some(b) = blocked.get_mut(src) {
        *b = false;
    }
    #[derive(PartialEq)]
    struct Item(f64, usize);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> Ordering {
            o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
        }
    }
    let mut heap = BinaryHeap::new();
    let d0 = (goal - grid.centre(gx, gy)).length();
    if let Some(d) = grid.dist.get_mut(src) {
        *d = d0;
    }
    heap.push(Item(grid.dist.get(src).copied().unwrap_or(0.0), src));
    let diag = res * std::f64::consts::SQRT_2;
    let moves: [(i64, i64, f64); 8] = [
        (1, 0, res),
        (-1, 0, res),
        (0, 1, res),
        (0, -1, res),
        (1, 1, diag),
        (1, -1, diag),
        (-1, 1, diag),
        (-1, -1, diag),
    ];
    while let Some(Item(d, i)) = heap.pop() {
        if grid.dist.get(i).is_some_and(|&di| d > di) {
            continue;
        }
        let (ix, iy) = ((i % nx) as i64, (i / nx) as i64);
        for (dx, dy, c) in moves {
            let (jx, jy) = (ix + dx, iy + dy);
            if jx < 0 || jy < 0 || jx >= nx as i64 || jy >= ny as i64 {
                continue;
            }
            let j = jy as usize * nx + jx as usize;
            if blocked.get(j).copied().unwrap_or(true) {
                continue;
            }
            let nd = d + c;
            if let Some(dj) = grid.dist.get_mut(j) {
                if nd < *dj {
                    *dj = nd;
                    heap.push(Item(nd, j));
                }
            }
        }
    }
    Ok(grid)
}

/// Plans a path from `start` to `goal` that keeps `margins` from every obstacle and the
/// boundary of `world`.
///
/// ```
/// use autopark::collision::{Margins, World};
/// use autopark::planning::hybrid_astar::{plan, HybridOptions};
/// use autopark::model::vehicle::{Pose, Vehicle};
/// let car = Vehicle::camry();
/// // Open ground: the analytic expansion from the start solves it at once.
/// let goal = Pose::new(10.0, 3.0, 0.0);
/// let p = plan(&World::default(), &car, &Margins::uniform(0.1), Pose::default(), goal,
///              &HybridOptions::default()).unwrap();
/// let end = p.path.end().unwrap();
/// assert!((end.x - 10.0).abs() < 1e-9 && (end.y - 3.0).abs() < 1e-9);
/// assert_eq!(p.stats.expansions, 1);
/// ```
pub fn plan(
    world: &World,
    vehicle: &Vehicle,
    margins: &Margins,
    start: Pose,
    goal: Pose,
    opts: &HybridOptions,
) -> Result<HybridPlan, PlanError> {
    let t0 = Instant::now();
    check_options(opts)?;
    vehicle.validate().map_err(PlanError::InvalidVehicle)?;
    for (which, p) in [("start", start), ("goal", goal)] {
        if !p.is_finite() {
            return Err(PlanError::NonFinitePose { which, pose: p });
        }
    }
    let start = Pose::new(start.x, start.y, wrap_pi(start.theta));
    let goal = Pose::new(goal.x, goal.y, wrap_pi(goal.theta));
    let slack_of = |p: Pose| world.slack(&OrientedRect::footprint(vehicle, p), margins);
    for (which, p) in [("start", start), ("goal", goal)] {
        let s = slack_of(p);
        if s.slack_m < CONTACT_TOLERANCE_M {
            return Err(PlanError::PoseInCollision {
                which,
                slack_m: s.slack_m,
                obstacle: s.obstacle,
            });
        }
    }
    let res = opts.xy_resolution_m;
    let (lo, hi) = search_area(world, start, goal, opts.unbounded_margin_m);
    let grid = build_grid(world, vehicle, margins, lo, hi, res, goal.position())?;
    if grid.cell(start.position()).is_none() {
        return Err(PlanError::OutsideArea { which: "start" });
    }
    let heuristic_ms = t0.elapsed().as_secs_f64() * 1e3;

    let kappa = vehicle.kappa_max() * opts.curvature_fraction;
    let radius = 1.0 / kappa;
    let reach = vehicle.max_reach_from_rear_axle();
    let bin = TAU / opts.heading_bins as f64;
    let key_of = |p: Pose| -> Key {
        let q = (p.position() - lo) / res;
        let th = (p.theta.rem_euclid(TAU) / bin) as i32 % opts.heading_bins as i32;
        (q.x.floor() as i32, q.y.floor() as i32, th)
    };
    let rs_len = |p: Pose| -> f64 {
        reeds_shepp::solve((p.x, p.y, p.theta), (goal.x, goal.y, goal.theta), radius)
            .map_or(0.0, |r| r.length)
    };

    let mut stats = PlanStats {
        heuristic_ms,
        ..PlanStats::default()
    };
    let mut nodes: Vec<Node> = vec![Node {
        pose: start,
        g: 0.0,
        parent: None,
        gear: None,
        steer: 0.0,
        slack: slack_of(start).slack_m,
    }];
    let mut best: HashMap<Key, f64> = HashMap::new();
    let mut closed: HashSet<Key> = HashSet::new();
    let mut open = BinaryHeap::new();
    let mut seq = 0u64;
    open.push(QItem {
        f: opts.heuristic_weight * rs_len(start).max(grid.dist_at(start.position())),
        seq,
        node: 0,
    });
    best.insert(key_of(start), 0.0);
    let escapes = escapes(world, vehicle, margins, goal, kappa, opts);
    let mut since_try = usize::MAX;
    let gears = [Gear::Forward, Gear::Reverse];

    while let Some(item) = open.pop() {
        let Some(node) = nodes.get(item.node).copied() else {
            continue;
        };
        let key = key_of(node.pose);
        if !closed.insert(key) {
            continue;
        }
        if stats.expansions >= opts.max_expansions {
            return Err(PlanError::ExpansionBudget {
                limit: opts.max_expansions,
                elapsed_s: t0.elapsed().as_secs_f64(),
                analytic_attempts: stats.analytic_attempts,
            });
        }
        if stats.expansions % 64 == 0 && t0.elapsed().as_secs_f64() > opts.max_time_s {
            return Err(PlanError::TimeBudget {
                limit_s: opts.max_time_s,
                expansions: stats.expansions,
            });
        }
        stats.expansions += 1;

        // Analytic expansion.
        let h_rs = rs_len(node.pose);
        since_try = since_try.saturating_add(1);
        if h_rs <= opts.analytic_near_m || since_try >= opts.analytic_every {
            since_try = 0;
            stats.analytic_attempts += 1;
            // The goal itself first, then the ends of the escapes from a tight goal.
            let use_escapes = stats.expansions > opts.escape_after_expansions;
            let targets = std::iter::once((goal, None)).chain(
                escapes
                    .iter()
                    .filter(|_| use_escapes)
                    .map(|e| (e.end, Some(e))),
            );
            for (target, escape) in targets {
                let Some(mut tail) =
                    clear_tail(world, vehicle, margins, node.pose, target, radius, opts)?
                else {
                    continue;
                };
                if let Some(e) = escape {
                    tail.segments.extend(e.back.iter().cloned());
                }
                stats.cost =
                    node.g + segments_cost(&tail.segments, node.gear, node.steer, kappa, opts);
                let path = assemble(&nodes, item.node, tail, kappa, opts);
                stats.min_clearance_m =
                    check_path(vehicle, world, margins, &path).unwrap_or_else(|c| c.slack_m);
                stats.elapsed_ms = t0.elapsed().as_secs_f64() * 1e3;
                return Ok(HybridPlan { path, stats });
            }
        }

        for gear in gears {
            for &frac in &opts.steer_fractions {
                let k = frac * kappa;
                let ds = gear.sign() * opts.step_m;
                let end = advance_arc(node.pose, ds, k * ds);
                let end = Pose::new(end.x, end.y, wrap_pi(end.theta));
                let ckey = key_of(end);
                if closed.contains(&ckey) {
                    continue;
                }
                let gd = grid.dist_at(end.position());
                if !gd.is_finite() {
                    continue;
                }
                let mut cost = opts.step_m
                    * if gear == Gear::Reverse {
                        opts.reverse_cost
                    } else {
                        1.0
                    }
                    + opts.steer_cost * frac.abs() * opts.step_m
                    + opts.steer_change_cost * (frac - node.steer).abs();
                if node.gear.is_some_and(|g| g != gear) {
                    cost += opts.gear_change_cost_m;
                }
                let g = node.g + cost;
                if best.get(&ckey).is_some_and(|&b| b <= g) {
                    continue;
                }
                let s1 = slack_of(end).slack_m;
                if s1 < CONTACT_TOLERANCE_M {
                    continue;
                }
                let motion = opts.step_m + reach * (k * opts.step_m).abs();
                if node.slack + s1 <= motion + 2.0 * CONTACT_TOLERANCE_M {
                    stats.sampled_checks += 1;
                    let seg = Segment::arc(node.pose, k, opts.step_m, gear, opts.sample_spacing_m);
                    if check_segment(vehicle, world, margins, &seg, 0).is_err() {
                        continue;
                    }
                }
                best.insert(ckey, g);
                nodes.push(Node {
                    pose: end,
                    g,
                    parent: Some(item.node),
                    gear: Some(gear),
                    steer: frac,
                    slack: s1,
                });
                seq += 1;
                stats.generated += 1;
                open.push(QItem {
                    f: g + opts.heuristic_weight * rs_len(end).max(gd),
                    seq,
                    node: nodes.len() - 1,
                });
            }
        }
    }
    Err(PlanError::Exhausted {
        expansions: stats.expansions,
        elapsed_s: t0.elapsed().as_secs_f64(),
    })
}

/// The first of the `analytic_candidates` shortest Reeds-Shepp paths from `from` to
/// `to` that keeps the margins, if any.
fn clear_tail(
    world: &World,
    vehicle: &Vehicle,
    margins: &Margins,
    from: Pose,
    to: Pose,
    radius: f64,
    o: &HybridOptions,
) -> Result<Option<Path>, PlanError> {
    let a = (from.x, from.y, from.theta);
    let b = (to.x, to.y, to.theta);
    let words = if o.analytic_candidates <= 1 {
        vec![reeds_shepp::solve(a, b, radius)?]
    } else {
        let mut all = reeds_shepp::all_paths(a, b, radius);
        all.sort_by(|p, q| p.length.total_cmp(&q.length));
        all.dedup_by(|p, q| (p.length - q.length).abs() < 1e-9 && p.word() == q.word());
        all.truncate(o.analytic_candidates);
        all
    };
    for rs in &words {
        let tail = rs_path::to_path(rs, from, radius, o.sample_spacing_m)?;
        if !coarse_contact(world, vehicle, margins, &tail, o.coarse_check_m)
            && check_path(vehicle, world, margins, &tail).is_ok()
        {
            return Ok(Some(tail));
        }
    }
    Ok(None)
}

/// Whether a sample of `path` every `spacing` metres (and its end) breaks a margin.
/// Most analytic expansions fail, and usually at a pose that plainly overlaps an
/// obstacle; this finds those with a few slack evaluations, before the exact swept
/// check (which creeps along in steps of the clearance) is run on the rest.
fn coarse_contact(
    world: &World,
    vehicle: &Vehicle,
    margins: &Margins,
    path: &Path,
    spacing: f64,
) -> bool {
    for seg in &path.segments {
        let mut next = 0.0;
        let n = seg.points.len();
        for (i, p) in seg.points.iter().enumerate() {
            if p.s + 1e-12 < next && i + 1 != n {
                continue;
            }
            next = p.s + spacing;
            let sl = world.slack(&OrientedRect::footprint(vehicle, p.pose), margins);
            if sl.slack_m < CONTACT_TOLERANCE_M {
                return true;
            }
        }
    }
    false
}

/// Search cost of driving `segs` after a primitive of `gear` and steering `steer`, with
/// the primitives' terms (steering read from each sample's curvature).
fn segments_cost(
    segs: &[Segment],
    mut gear: Option<Gear>,
    mut steer: f64,
    kappa: f64,
    o: &HybridOptions,
) -> f64 {
    let mut c = 0.0;
    for seg in segs {
        if gear.is_some_and(|g| g != seg.gear) {
            c += o.gear_change_cost_m;
        }
        gear = Some(seg.gear);
        let mult = if seg.gear == Gear::Reverse {
            o.reverse_cost
        } else {
            1.0
        };
        for w in seg.points.windows(2) {
            if let [a, b] = w {
                let ds = (b.s - a.s).abs();
                let frac = a.kappa / kappa;
                c += ds * (mult + o.steer_cost * frac.abs())
                    + o.steer_change_cost * (frac - steer).abs();
                steer = frac;
            }
        }
    }
    c
}

/// A way out of a tight goal: full-lock moves alternating gears, each as long as the
/// margins allow, until the footprint has `escape_clearance_m` of clearance.
struct Escape {
    /// Where the escape ends (clear of the tight spot).
    end: Pose,
    /// The escape driven backwards: from `end` to the goal, in driving order.
    back: Vec<Segment>,
}

/// Escapes from the goal, turning either way and starting in either gear. Forward with
/// left lock and reverse with right lock both turn the car left, so the heading keeps
/// growing (or, mirrored, shrinking) while the car wiggles out of a space that is too
/// short to leave in one move, the way a driver leaves a tight parallel space.
fn escapes(
    world: &World,
    vehicle: &Vehicle,
    margins: &Margins,
    goal: Pose,
    kappa: f64,
    o: &HybridOptions,
) -> Vec<Escape> {
    let clear = |p: Pose| {
        world
            .slack(&OrientedRect::footprint(vehicle, p), margins)
            .slack_m
    };
    let mut out = Vec::new();
    if o.escape_moves == 0 || clear(goal) >= o.escape_clearance_m {
        return out;
    }
    for (fwd_turn, rev_turn) in [(1.0, -1.0), (-1.0, 1.0), (1.0, 1.0), (-1.0, -1.0)] {
        for first in [Gear::Forward, Gear::Reverse] {
            let mut pose = goal;
            let mut gear = first;
            let mut moves: Vec<Segment> = Vec::new();
            for _ in 0..o.escape_moves {
                let k = kappa
                    * if gear == Gear::Forward {
                        fwd_turn
                    } else {
                        rev_turn
                    };
                let probe = Segment::arc(pose, k, o.escape_move_max_m, gear, o.sample_spacing_m);
                let d = match check_segment(vehicle, world, margins, &probe, 0) {
                    Ok(_) => o.escape_move_max_m,
                    Err(c) => (c.s_m - 0.01).max(0.0),
                };
                if d < 0.02 {
                    break;
                }
                let seg = Segment::arc(pose, k, d, gear, o.sample_spacing_m);
                let Some(end) = seg.end() else { break };
                if check_segment(vehicle, world, margins, &seg, 0).is_err() {
                    break;
                }
                moves.push(seg);
                pose = Pose::new(end.x, end.y, wrap_pi(end.theta));
                if clear(pose) >= o.escape_clearance_m {
                    out.push(Escape {
                        end: pose,
                        back: moves.iter().rev().map(Segment::reversed).collect(),
                    });
                    break;
                }
                gear = gear.flip();
            }
        }
    }
    out
}

/// The primitives from the start to `last`, then the analytic tail, merged into one
/// segment per gear run with continuous heading.
fn assemble(nodes: &[Node], last: usize, tail: Path, kappa: f64, o: &HybridOptions) -> Path {
    let mut chain = Vec::new();
    let mut at = Some(last);
    while let Some(i) = at {
        let Some(n) = nodes.get(i) else { break };
        chain.push(*n);
        at = n.parent;
    }
    chain.reverse();
    let mut pieces: Vec<Segment> = Vec::new();
    for w in chain.windows(2) {
        if let [a, b] = w {
            let gear = b.gear.unwrap_or(Gear::Forward);
            pieces.push(Segment::arc(
                a.pose,
                b.steer * kappa,
                o.step_m,
                gear,
                o.sample_spacing_m,
            ));
        }
    }
    pieces.extend(tail.segments);
    let mut out: Vec<Segment> = Vec::new();
    let mut last_theta: Option<f64> = None;
    for mut seg in pieces {
        for p in &mut seg.points {
            if let Some(prev) = last_theta {
                p.pose.theta = prev + wrap_pi(p.pose.theta - prev);
            }
            last_theta = Some(p.pose.theta);
        }
        match out.last_mut() {
            Some(prev) if prev.gear == seg.gear => {
                let offset = prev.length_m();
                prev.points
                    .extend(seg.points.iter().skip(1).map(|p| PathPoint {
                        pose: p.pose,
                        kappa: p.kappa,
                        s: p.s + offset,
                    }));
            }
            _ => out.push(seg),
        }
    }
    Path::new(out)
}
