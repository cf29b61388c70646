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
use crate::kernel::aisle_network::AisleNetwork;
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

/// Side of a garage floor's squares outside the aisle bands, metres: about an aisle
/// row's width, so a car on the floor holds a few of them, as it holds cells in a band.
pub const FLOOR_TILE_M: f64 = 2.5;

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
    /// A cell of a garage's declared aisle (`aisle` 1-based, as the lot net's cells).
    AisleCell {
        /// The aisle, 1-based in scenario order.
        aisle: usize,
        /// Row, as in [`AisleGrid`].
        row: u8,
        /// Column.
        col: usize,
    },
    /// A square of a garage's floor outside its aisle bands and spaces (row 1 at the
    /// drivable area's south edge, column 1 at its west edge).
    Floor {
        /// Row of squares, from 1.
        row: usize,
        /// Column of squares, from 1.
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

/// Boxes cut along one frame: columns along its x axis, bands across it.
#[derive(Debug, Clone)]
struct Tiling {
    frame: Pose,
    col_length_m: f64,
    cols: usize,
    /// (v_low, v_high) of each band, in the frame; `None` where a band is empty.
    bands: Vec<Option<(f64, f64)>>,
    /// Resource index of (band, col - 1); `None` where no box was kept.
    grid: Vec<Vec<Option<usize>>>,
}

/// The lot's resources.
#[derive(Debug, Clone)]
pub struct ResourceMap {
    /// One tiling for a lot of one aisle; one per aisle band, and the floor's, for a
    /// garage.
    tilings: Vec<Tiling>,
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

fn space_rect(s: &crate::model::space::Space) -> OrientedRect {
    OrientedRect {
        center: s.center,
        half: DVec2::new(0.5 * s.length_m, 0.5 * s.width_m),
        axis_u: DVec2::new(s.heading_rad.cos(), s.heading_rad.sin()),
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
        let mut map = ResourceMap {
            tilings: Vec::new(),
            resources: Vec::new(),
        };
        let n_bands = bands.len();
        map.add_tiling(frame, grid.col_length_m, grid.cols, bands, |b, col| {
            Some(match b {
                0 => (
                    format!("R_B_{col}"),
                    ResourceKind::Band { above: false, col },
                ),
                b if b == n_bands - 1 => (
                    format!("R_A_{col}"),
                    ResourceKind::Band { above: true, col },
                ),
                _ => {
                    let row = ROWS + 1 - b as u8;
                    (format!("R_C{row}_{col}"), ResourceKind::Cell { row, col })
                }
            })
        });
        map.add_spaces(scenario);
        map
    }

    /// The resources of a lot whose cells are `network`'s: [`new`](Self::new) for a
    /// lot of one aisle; for a garage, each aisle band's cells (a two-way aisle's band
    /// once, though the kernel cuts it for both headings), the floor outside the bands
    /// and spaces in [`FLOOR_TILE_M`] squares, and the spaces. Bands overlap at
    /// junctions; a car in a junction holds the cells of both, which costs concurrency
    /// and not soundness: the proof in the module docs needs the boxes to cover the
    /// drivable area, not to tile it.
    pub fn for_network(scenario: &Scenario, network: &AisleNetwork) -> ResourceMap {
        if let Some(one) = network.single() {
            return ResourceMap::new(scenario, one);
        }
        let mut map = ResourceMap {
            tilings: Vec::new(),
            resources: Vec::new(),
        };
        // A two-way aisle's other heading is the same band: its cells are boxes once.
        for g in network.aisles.iter().filter(|g| g.reverse_of.is_none()) {
            let rw = g.row_width_m;
            let bands = (0..ROWS)
                .map(|k| Some((f64::from(k) * rw, f64::from(k + 1) * rw)))
                .collect();
            let k = g.aisle;
            map.add_tiling(g.frame, g.col_length_m, g.cols, bands, |b, col| {
                let row = ROWS - b as u8;
                Some((
                    format!("R_A{k}_C{row}_{col}"),
                    ResourceKind::AisleCell { aisle: k, row, col },
                ))
            });
        }
        map.add_floor(scenario, network);
        map.add_spaces(scenario);
        map
    }

    /// The floor outside the aisle bands and the spaces, in world-aligned squares.
    fn add_floor(&mut self, scenario: &Scenario, network: &AisleNetwork) {
        let (lo, hi) = (scenario.drivable.aabb_min(), scenario.drivable.aabb_max());
        let cols = ((hi.x - lo.x) / FLOOR_TILE_M).ceil().max(1.0) as usize;
        let rows = ((hi.y - lo.y) / FLOOR_TILE_M).ceil().max(1.0) as usize;
        let frame = Pose::new(lo.x, lo.y, 0.0);
        let bands = (0..rows)
            .map(|r| Some((r as f64 * FLOOR_TILE_M, (r + 1) as f64 * FLOOR_TILE_M)))
            .collect();
        let in_band = |g: &AisleGrid, c: DVec2| {
            let q = Pose::new(c.x, c.y, 0.0).to_local(&g.frame);
            let e = 1e-9;
            (-e..=g.length_m + e).contains(&q.x) && (-e..=g.width_m + e).contains(&q.y)
        };
        let spaces: Vec<OrientedRect> = scenario.spaces.iter().map(space_rect).collect();
        self.add_tiling(frame, FLOOR_TILE_M, cols, bands, |b, col| {
            let u0 = (col as f64 - 1.0) * FLOOR_TILE_M;
            let v0 = b as f64 * FLOOR_TILE_M;
            let tile = boxed(&frame, u0, u0 + FLOOR_TILE_M, v0, v0 + FLOOR_TILE_M);
            let corners = tile.corners();
            // A square inside one band is covered by that band's cells, one inside a
            // space by the space's box.
            let covered = network
                .aisles
                .iter()
                .any(|g| corners.iter().all(|&c| in_band(g, c)));
            let in_space = spaces
                .iter()
                .any(|r| corners.iter().all(|&c| r.contains(c)));
            (!(covered || in_space)).then(|| {
                let row = b + 1;
                (format!("R_F{row}_{col}"), ResourceKind::Floor { row, col })
            })
        });
    }

    /// Cuts `bands` x `cols` boxes along `frame`, keeping each box `name` names.
    fn add_tiling(
        &mut self,
        frame: Pose,
        col_length_m: f64,
        cols: usize,
        bands: Vec<Option<(f64, f64)>>,
        mut name: impl FnMut(usize, usize) -> Option<(String, ResourceKind)>,
    ) {
        let mut grid = vec![vec![None; cols]; bands.len()];
        for (b, band) in bands.iter().enumerate() {
            let Some((v0, v1)) = *band else { continue };
            for col in 1..=cols {
                let Some((name, kind)) = name(b, col) else {
                    continue;
                };
                let u0 = (col as f64 - 1.0) * col_length_m;
                let rect = boxed(&frame, u0, u0 + col_length_m, v0, v1);
                grid[b][col - 1] = Some(self.resources.len());
                self.resources.push(Resource {
                    name,
                    kind,
                    polygon: rect_polygon(&rect),
                    rect,
                });
            }
        }
        self.tilings.push(Tiling {
            frame,
            col_length_m,
            cols,
            bands,
            grid,
        });
    }

    fn add_spaces(&mut self, scenario: &Scenario) {
        for s in &scenario.spaces {
            let rect = space_rect(s);
            self.resources.push(Resource {
                name: format!("R_{}", s.id),
                kind: ResourceKind::Space(s.id.clone()),
                polygon: rect_polygon(&rect),
                rect,
            });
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
        for t in &self.tilings {
            let local: Vec<DVec2> = rect
                .corners()
                .iter()
                .map(|c| Pose::new(c.x, c.y, 0.0).to_local(&t.frame).position())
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
            if t.cols == 0 || u1 < 0.0 || u0 > t.cols as f64 * t.col_length_m {
                continue;
            }
            let col_of = |u: f64| ((u / t.col_length_m).floor().max(0.0) as usize).min(t.cols - 1);
            let (c0, c1) = (col_of(u0), col_of(u1));
            for (b, band) in t.bands.iter().enumerate() {
                // The exact test is the box's; the band's extent only skips the ones
                // that cannot meet.
                let Some((lo, hi)) = *band else { continue };
                if v1 < lo || v0 > hi {
                    continue;
                }
                for c in c0..=c1 {
                    if let Some(i) = t.grid[b][c] {
                        if !exclude.contains(&i) && self.meets(i, rect) {
                            out.insert(i);
                        }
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
