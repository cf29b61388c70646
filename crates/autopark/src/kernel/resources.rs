//! The lot as resources of capacity one, for many cars (issue #15, "Many cars").
//!
//! The plane of the lot is cut into boxes: the aisle cells of [`AisleGrid`] (all
//! `ROWS x cols` of them, the blocked ones included), a band beyond each edge of the
//! aisle cut by the same columns (covering the rows of spaces and whatever else of the
//! drivable area lies there), and every space's rectangle. In the aisle's frame the
//! cells and bands tile the drivable area's bounding box; the spaces overlap the bands.
//!
//! **Why two cars that never hold a common resource cannot touch.** Let every moving car
//! hold, for the move it is making, every box that its footprint, inflated by the largest
//! displacement of any of its points over the move plus [`RESOURCE_MARGIN_M`], meets
//! ([`ResourceMap::footprint_set`]); a space box is left out only when the space was
//! occupied (a static obstacle) when the route was planned, since the planner's path then
//! keeps out of that space's rectangle. A parked car holds its space, and its footprint
//! lies inside the space's rectangle (checked when it parks). If two cars touched at a
//! point `p`, `p` lies in the drivable area, so in some tile and maybe in space boxes;
//! every such box meets both footprints, and none of them can have been left out of
//! either car's set (a car that left a space out keeps out of its rectangle, so `p`
//! would not be on it). Both would then hold one box, which has one token.
//! The exact precondition: footprints stay inside the drivable area, the path between
//! two samples is the rigid motion bounded by [`move_reach_m`], a parked car stands
//! inside its space, and a route planned with a space occupied keeps out of its
//! rectangle. The simulator checks contacts on the trajectories anyway, with zero
//! margin.

use crate::geometry::{OrientedRect, Polygon};
use crate::kernel::aisle::{AisleGrid, ROWS};
use crate::model::path::{Gear, Path};
use crate::model::scenario::Scenario;
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// Inflation of the footprint beyond the motion, metres: smaller than the default margin
/// to parked cars (0.1 m) so a route past an occupied space need not hold it, and large
/// enough to absorb rounding.
pub const RESOURCE_MARGIN_M: f64 = 0.05;

/// What a resource box is.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResourceKind {
    /// Aisle cell (row 1..=3, column from 1).
    Cell {
        /// Row, as in [`AisleGrid`].
        row: u8,
        /// Column.
        col: usize,
    },
    /// Band beyond row 1 (`above`) or beyond row 3, one column long.
    Band {
        /// Beyond row 1 when true.
        above: bool,
        /// Column.
        col: usize,
    },
    /// A parking space.
    Space(String),
}

/// One resource: a box with one token.
#[derive(Debug, Clone)]
pub struct Resource {
    /// Place name, `R_C2_3`, `R_A_3` / `R_B_3` (band above / below), `R_S4`.
    pub name: String,
    /// What it is.
    pub kind: ResourceKind,
    /// Its box in the world.
    pub rect: OrientedRect,
    polygon: Polygon,
}

/// The lot's resources.
#[derive(Debug, Clone)]
pub struct ResourceMap {
    frame: Pose,
    col_length_m: f64,
    cols: usize,
    /// (v_low, v_high) of the five horizontal bands, bottom first: band below, rows
    /// 3, 2, 1, band above; `None` where the band is empty.
    bands: Vec<Option<(f64, f64)>>,
    /// Resource index of (band 0..5, col - 1).
    grid: Vec<Vec<Option<usize>>>,
    resources: Vec<Resource>,
}

/// Largest displacement of any point of the footprint between two rear-axle poses of a
/// rigid motion along a path piece of length `ds_m`: at most the rear axle's path plus
/// the reach times the turn.
pub fn move_reach_m(vehicle: &Vehicle, a: Pose, b: Pose, ds_m: f64) -> f64 {
    let chord = (b.position() - a.position()).length();
    let turn = crate::model::angle::wrap_pi(b.theta - a.theta).abs();
    chord.max(ds_m) + vehicle.max_reach_from_rear_axle() * turn
}

fn boxed(frame: &Pose, u0: f64, u1: f64, v0: f64, v1: f64) -> OrientedRect {
    let c = Pose::new(0.5 * (u0 + u1), 0.5 * (v0 + v1), 0.0).to_world(frame);
    OrientedRect {
        center: c.position(),
        half: DVec2::new(0.5 * (u1 - u0), 0.5 * (v1 - v0)),
        axis_u: frame.heading(),
    }
}

fn rect_polygon(r: &OrientedRect) -> Polygon {
    // Four distinct corners of a positive-area box always make a polygon; a degenerate
    // one falls back to a tiny box around the centre.
    Polygon::new(r.corners().to_vec()).unwrap_or_else(|_| {
        Polygon::rect(r.center - DVec2::splat(1e-6), r.center + DVec2::splat(1e-6))
            .unwrap_or_else(|_| unreachable!("a 2e-6 m square is a polygon"))
    })
}

impl ResourceMap {
    /// The resources of a lot cut as `grid` (normally the lot net's).
    pub fn new(scenario: &Scenario, grid: &AisleGrid) -> ResourceMap {
        let frame = grid.frame;
        let (mut v_min, mut v_max) = (0.0f64, grid.width_m);
        for &p in scenario.drivable.vertices() {
            let q = Pose::new(p.x, p.y, 0.0).to_local(&frame);
            v_min = v_min.min(q.y);
            v_max = v_max.max(q.y);
        }
        let rw = grid.row_width_m;
        let mut bands = vec![(v_min < -1e-9).then_some((v_min, 0.0))];
        for k in 0..ROWS {
            bands.push(Some((f64::from(k) * rw, f64::from(k + 1) * rw)));
        }
        bands.push((v_max > grid.width_m + 1e-9).then_some((grid.width_m, v_max)));
        let mut resources = Vec::new();
        let mut cells = vec![vec![None; grid.cols]; bands.len()];
        for (b, band) in bands.iter().enumerate() {
            let Some((v0, v1)) = *band else { continue };
            for col in 1..=grid.cols {
                let u0 = (col as f64 - 1.0) * grid.col_length_m;
                let rect = boxed(&frame, u0, u0 + grid.col_length_m, v0, v1);
                let (name, kind) = match b {
                    0 => (
                        format!("R_B_{col}"),
                        ResourceKind::Band { above: false, col },
                    ),
                    4 => (
                        format!("R_A_{col}"),
                        ResourceKind::Band { above: true, col },
                    ),
                    _ => {
                        let row = ROWS + 1 - b as u8;
                        (format!("R_C{row}_{col}"), ResourceKind::Cell { row, col })
                    }
                };
                cells[b][col - 1] = Some(resources.len());
                resources.push(Resource {
                    name,
                    kind,
                    polygon: rect_polygon(&rect),
                    rect,
                });
            }
        }
        for s in &scenario.spaces {
            let rect = OrientedRect {
                center: s.center,
                half: DVec2::new(0.5 * s.length_m, 0.5 * s.width_m),
                axis_u: DVec2::new(s.heading_rad.cos(), s.heading_rad.sin()),
            };
            resources.push(Resource {
                name: format!("R_{}", s.id),
                kind: ResourceKind::Space(s.id.clone()),
                polygon: rect_polygon(&rect),
                rect,
            });
        }
        ResourceMap {
            frame,
            col_length_m: grid.col_length_m,
            cols: grid.cols,
            bands,
            grid: cells,
            resources,
        }
    }

    /// Every resource, in a stable order (bands and cells bottom band first, column by
    /// column; then the spaces in file order).
    pub fn resources(&self) -> &[Resource] {
        &self.resources
    }

    /// The index of a space's resource.
    pub fn space(&self, id: &str) -> Option<usize> {
        self.resources
            .iter()
            .position(|r| r.kind == ResourceKind::Space(id.to_string()))
    }

    /// The resources whose box meets `rect`, without the resources in `exclude`.
    pub fn footprint_set(&self, rect: &OrientedRect, exclude: &BTreeSet<usize>) -> BTreeSet<usize> {
        let mut out = BTreeSet::new();
        let local: Vec<DVec2> = rect
            .corners()
            .iter()
            .map(|c| Pose::new(c.x, c.y, 0.0).to_local(&self.frame).position())
            .collect();
        let (u0, u1) = local
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(p.x), a.1.max(p.x))
            });
        let (v0, v1) = local
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(p.y), a.1.max(p.y))
            });
        let col_of =
            |u: f64| ((u / self.col_length_m).floor().max(0.0) as usize).min(self.cols - 1);
        let (c0, c1) = (col_of(u0), col_of(u1));
        for (b, band) in self.bands.iter().enumerate() {
            let Some((lo, hi)) = *band else { continue };
            // Bands at the edges reach past the drivable area: anything beyond it is
            // in the outer band too.
            let lo = if b == 0 { f64::NEG_INFINITY } else { lo };
            let hi = if b == self.bands.len() - 1 {
                f64::INFINITY
            } else {
                hi
            };
            if v1 < lo || v0 > hi {
                continue;
            }
            for c in c0..=c1 {
                if let Some(i) = self.grid[b][c] {
                    if !exclude.contains(&i) && self.meets(i, rect) {
                        out.insert(i);
                    }
                }
            }
        }
        for (i, r) in self.resources.iter().enumerate() {
            if matches!(r.kind, ResourceKind::Space(_))
                && !exclude.contains(&i)
                && (r.rect.center - rect.center).length() <= r.rect.radius() + rect.radius()
                && self.meets(i, rect)
            {
                out.insert(i);
            }
        }
        out
    }

    fn meets(&self, i: usize, rect: &OrientedRect) -> bool {
        crate::geometry::sat::rect_intersects_convex(rect, &self.resources[i].polygon)
    }

    /// Whether the footprint at `pose` lies inside the box of resource `i`.
    pub fn inside(&self, vehicle: &Vehicle, pose: Pose, i: usize) -> bool {
        let r = &self.resources[i].rect;
        vehicle
            .footprint(pose)
            .corners()
            .iter()
            .all(|c| r.contains(*c))
    }

    /// A path cut into the steps of a route: the resources of every move between two
    /// samples (see the module docs), consecutive moves with the same set merged.
    pub fn route(
        &self,
        vehicle: &Vehicle,
        path: &Path,
        exclude: &BTreeSet<usize>,
    ) -> ResourceRoute {
        let mut samples: Vec<RouteSample> = Vec::new();
        let mut s_m = 0.0;
        for seg in &path.segments {
            let mut last_s = None;
            for p in &seg.points {
                let ds = last_s.map_or(0.0, |l: f64| (p.s - l).abs());
                last_s = Some(p.s);
                if let Some(prev) = samples.last() {
                    let same = (prev.pose.position() - p.pose.position()).length() < 1e-9
                        && (prev.pose.theta - p.pose.theta).abs() < 1e-9;
                    if same {
                        continue;
                    }
                }
                s_m += ds;
                samples.push(RouteSample {
                    pose: p.pose,
                    gear: seg.gear,
                    s_m,
                });
            }
        }
        let mut steps: Vec<RouteStep> = Vec::new();
        let mut move_step = Vec::new();
        for k in 0..samples.len().saturating_sub(1) {
            let (a, b) = (samples[k], samples[k + 1]);
            let grow = move_reach_m(vehicle, a.pose, b.pose, b.s_m - a.s_m) + RESOURCE_MARGIN_M;
            let mut rect = vehicle.footprint(a.pose);
            rect.half += DVec2::splat(grow);
            let set: Vec<usize> = self.footprint_set(&rect, exclude).into_iter().collect();
            match steps.last_mut() {
                Some(last) if last.set == set => last.end_move = k + 1,
                _ => steps.push(RouteStep {
                    first_move: k,
                    end_move: k + 1,
                    set,
                }),
            }
            move_step.push(steps.len() - 1);
        }
        let end_set = samples.last().map_or_else(Vec::new, |s| {
            let mut rect = vehicle.footprint(s.pose);
            rect.half += DVec2::splat(RESOURCE_MARGIN_M);
            self.footprint_set(&rect, exclude).into_iter().collect()
        });
        ResourceRoute {
            samples,
            move_step,
            steps,
            end_set,
        }
    }
}

/// A sample of a route.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteSample {
    /// Rear-axle pose.
    pub pose: Pose,
    /// Gear of the move that reaches it (of the first move at the start).
    pub gear: Gear,
    /// Path length from the route's start, metres.
    pub s_m: f64,
}

/// Consecutive moves that need the same resources.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RouteStep {
    /// First move (from sample `first_move` to the next).
    pub first_move: usize,
    /// One past the last move.
    pub end_move: usize,
    /// The resources, sorted.
    pub set: Vec<usize>,
}

/// A path as a sequence of resource steps.
#[derive(Debug, Clone, PartialEq)]
pub struct ResourceRoute {
    /// The samples, consecutive duplicates dropped.
    pub samples: Vec<RouteSample>,
    /// The step of each move.
    pub move_step: Vec<usize>,
    /// The steps.
    pub steps: Vec<RouteStep>,
    /// The resources the footprint at the last sample meets (inflated by
    /// [`RESOURCE_MARGIN_M`] only: the car stands still there).
    pub end_set: Vec<usize>,
}
