//! Which manoeuvres between the lot net's places the geometry allows (docs/design.md §4.6.3).
//!
//! Everything here is geometry: the aisle's cells, the straight and lateral moves
//! between neighbouring cells that are within `kappa_max` and whose swept footprint
//! keeps the margins, and the approaches from a cell into a space's ready-for-parking
//! region (region 1). The net itself is built from the result by
//! [`LotNet`](super::LotNet), so the two costs can be measured apart.

use super::aisle::{AisleError, AisleGrid, ROWS};
use super::aisle_network::AisleNetwork;
use super::local_net::ManoeuvreKind;
pub use super::lot_move::{LotMove, MoveKind, Node, Shape, SPACING_M};
use crate::collision::World;
use crate::manoeuvre::quintic::Quintic;
use crate::manoeuvre::regions::{Grid, Manoeuvre, StartRegion};
use crate::model::path::Gear;
use crate::model::scenario::Scenario;
use crate::model::settings::Family;
use crate::model::space::Space;
use crate::model::vehicle::Pose;
use crate::model::world::ObstacleId;
use glam::DVec2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// Fractions of a column length tried, in this order, for a straight approach: the
/// first whose end lies in region 1 (and whose sweep is clear) is kept, so the
/// approach is as close to a one-cell move as the region allows. Half-column steps
/// keep the number of distinct end points (each costs a region-1 test, about 0.6 ms
/// for the arcs family) low.
const STRAIGHT_FRACTIONS: [f64; 3] = [1.0, 0.5, 1.5];
/// The same for a lateral-shift approach; below one column the quintic of a row's
/// shift would exceed kappa_max.
const LATERAL_FRACTIONS: [f64; 2] = [1.0, 1.5];

/// The fractions tried for a kind: straight or lateral.
fn fractions_of(kind: ManoeuvreKind) -> Vec<f64> {
    if kind.delta().0 == 0 {
        STRAIGHT_FRACTIONS.to_vec()
    } else {
        LATERAL_FRACTIONS.to_vec()
    }
}

/// A space's part of the lot geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpaceGeometry {
    /// The space's id.
    pub id: String,
    /// Whether it is taken in the scenario (the initial marking's `Free` token).
    pub occupied: bool,
    /// The parked rear-axle pose.
    pub goal: Pose,
    /// Why no approach was looked for, when none was.
    pub skipped: Option<String>,
}

/// The cells and every feasible manoeuvre of a lot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LotGeometry {
    /// The aisles and their cells.
    pub grid: AisleNetwork,
    /// Spaces in scenario order.
    pub spaces: Vec<SpaceGeometry>,
    /// Cell-to-cell moves, by leaving cell then kind T1..T6, then the junctions'
    /// turns by leaving cell.
    pub moves: Vec<LotMove>,
    /// Approaches, by space, then leaving cell, then kind.
    pub approaches: Vec<LotMove>,
    /// Parking manoeuvres, one per space, in space order.
    pub parks: Vec<LotMove>,
    /// The family whose region 1 the approaches end in.
    pub family: Family,
}

fn crop(world: &World, lo: DVec2, hi: DVec2, pad: f64) -> World {
    world.near(lo, hi, pad)
}

/// The world bounding box of a box given in a frame.
fn world_box(frame: &Pose, lo: DVec2, hi: DVec2) -> (DVec2, DVec2) {
    let corners = [
        DVec2::new(lo.x, lo.y),
        DVec2::new(hi.x, lo.y),
        DVec2::new(hi.x, hi.y),
        DVec2::new(lo.x, hi.y),
    ];
    corners.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), c| {
            let w = Pose::new(c.x, c.y, 0.0).to_world(frame).position();
            (a.min(w), b.max(w))
        },
    )
}

/// The world bounding box of a box given in a space's design frame (mirrored for a
/// space whose aisle is on its right).
fn design_box(
    space: &crate::model::space::Space,
    vehicle: &crate::model::vehicle::Vehicle,
    lo: DVec2,
    hi: DVec2,
) -> (DVec2, DVec2) {
    [
        DVec2::new(lo.x, lo.y),
        DVec2::new(hi.x, lo.y),
        DVec2::new(hi.x, hi.y),
        DVec2::new(lo.x, hi.y),
    ]
    .iter()
    .fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), c| {
            let w = space
                .local_to_world(vehicle, Pose::new(c.x, c.y, 0.0))
                .position();
            (a.min(w), b.max(w))
        },
    )
}

/// The end pose of `kind` from `start` when its column step is `fraction` of a column.
fn step_pose(grid: &AisleGrid, start: Pose, kind: ManoeuvreKind, fraction: f64) -> Pose {
    let (dr, dc) = kind.delta();
    // Rows count top (the car's left) to bottom, so a row step down is -v.
    let du = f64::from(dc) * fraction * grid.col_length_m;
    let dv = -f64::from(dr) * grid.row_width_m;
    let p = Pose::new(du, dv, 0.0).to_world(&start);
    Pose::new(p.x, p.y, start.theta)
}

/// The shape and gear of `kind` from `start` to `end`, if within `kappa_max`.
fn shape_between(kind: ManoeuvreKind, start: Pose, end: Pose, kappa_max: f64) -> Option<Shape> {
    let (dr, _) = kind.delta();
    if dr == 0 {
        let length_m = (end.position() - start.position()).length();
        return Some(Shape::Line { length_m });
    }
    let q = Quintic::connecting(&start, &end, 1e-6)?;
    (q.is_feasible(kappa_max) && q.gear() == kind.gear()).then_some(Shape::Quintic(q))
}

/// Whether the piece of path keeps the margins everywhere (exact swept footprint).
fn sweep_clear(scenario: &Scenario, world: &World, mv: &LotMove) -> bool {
    match mv.segment(SPACING_M) {
        Some(seg) => scenario.checker(world).check_segment(&seg, 0).is_ok(),
        None => true,
    }
}

impl LotGeometry {
    /// The lot's geometry with the scenario's manoeuvre family.
    pub fn compute(scenario: &Scenario) -> Result<LotGeometry, AisleError> {
        LotGeometry::compute_with(scenario, scenario.planner.family)
    }

    /// The lot's geometry, approaches ending in region 1 of `family`.
    pub fn compute_with(scenario: &Scenario, family: Family) -> Result<LotGeometry, AisleError> {
        let world = scenario.world();
        let grid = AisleNetwork::new(scenario, &world)?;
        let pad = crate::manoeuvre::cache::crop_pad(scenario);
        let ctx = Context {
            scenario,
            world: &world,
            grid: &grid,
            pad,
        };
        let mut moves = ctx.cell_moves();
        moves.extend(super::junction::turns(scenario, &world, &grid, pad));
        let candidates = ctx.approach_candidates();
        let per_space: Vec<(SpaceGeometry, Vec<LotMove>, LotMove)> = scenario
            .spaces
            .par_iter()
            .enumerate()
            .map(|(k, space)| ctx.space_geometry(&candidates, family, k, space))
            .collect();

        let mut spaces = Vec::with_capacity(per_space.len());
        let mut approaches = Vec::new();
        let mut parks = Vec::with_capacity(per_space.len());
        for (info, a, p) in per_space {
            spaces.push(info);
            approaches.extend(a);
            parks.push(p);
        }
        Ok(LotGeometry {
            grid,
            spaces,
            moves,
            approaches,
            parks,
            family,
        })
    }
}

/// What every part of the geometry's computation reads.
struct Context<'a> {
    scenario: &'a Scenario,
    world: &'a World,
    grid: &'a AisleNetwork,
    /// How far around a move's rear-axle box obstacles can matter, metres.
    pad: f64,
}

/// Approach candidates per cell: for every (kind, fraction), the end pose and shape when
/// the end is in the aisle, the shape within kappa_max and the sweep clear.
type Candidates = Vec<Vec<Option<(Pose, Shape)>>>;

impl Context<'_> {
    /// The moves between neighbouring aisle cells whose sweep is clear.
    fn cell_moves(&self) -> Vec<LotMove> {
        let (scenario, world, grid, pad) = (self.scenario, self.world, self.grid, self.pad);
        let kappa_max = scenario.vehicle.kappa_max();
        grid.cells
            .par_iter()
            .enumerate()
            .flat_map_iter(|(i, cell)| {
                let pos = grid.aisle_position(i).unwrap_or(0);
                let g = grid.aisles.get(pos);
                let one_way = g.is_some_and(|g| g.one_way);
                // Every move from this cell stays within a column and a row of it.
                let reach = g.map_or(DVec2::ZERO, |g| DVec2::new(g.col_length_m, g.row_width_m));
                let (lo, hi) = world_box(&cell.pose, -reach, reach);
                let local_world = crop(world, lo, hi, pad);
                ManoeuvreKind::ALL.into_iter().filter_map(move |kind| {
                    // A one-way aisle is not driven backwards.
                    if one_way && kind.gear() == Gear::Reverse {
                        return None;
                    }
                    let (dr, dc) = kind.delta();
                    let row = u8::try_from(i16::from(cell.row) + i16::from(dr)).ok()?;
                    let col = usize::try_from(cell.col as i64 + i64::from(dc)).ok()?;
                    if row == 0 || row > ROWS {
                        return None;
                    }
                    let j = grid.index_of(pos, row, col)?;
                    let to = grid.cells.get(j)?;
                    let shape = shape_between(kind, cell.pose, to.pose, kappa_max)?;
                    let mv = LotMove {
                        kind: MoveKind::Move(kind),
                        gear: kind.gear(),
                        from: Node::Cell(i),
                        to: Node::Cell(j),
                        start: cell.pose,
                        end: to.pose,
                        shape,
                    };
                    sweep_clear(scenario, &local_world, &mv).then_some(mv)
                })
            })
            .collect()
    }

    /// Every approach candidate (cell, kind, fraction). The sweep does not depend on the
    /// space, so it is computed once, not per space.
    fn approach_candidates(&self) -> Candidates {
        let (scenario, world, grid, pad) = (self.scenario, self.world, self.grid, self.pad);
        let kappa_max = scenario.vehicle.kappa_max();
        grid.cells
            .par_iter()
            .enumerate()
            .map(|(i, cell)| {
                let Some(grid) = grid.grid_of(i) else {
                    return Vec::new();
                };
                let reach = DVec2::new(
                    STRAIGHT_FRACTIONS.iter().fold(0.0f64, |m, &f| m.max(f)) * grid.col_length_m,
                    grid.row_width_m,
                );
                let (lo, hi) = world_box(&cell.pose, -reach, reach);
                let local_world = crop(world, lo, hi, pad);
                let mut out = Vec::with_capacity(6 * STRAIGHT_FRACTIONS.len());
                for kind in ManoeuvreKind::ALL {
                    for f in fractions_of(kind) {
                        let end = step_pose(grid, cell.pose, kind, f);
                        // Ready-for-parking regions are in the aisle: an approach
                        // does not end over the row of spaces.
                        let found = if grid.holds(end) {
                            shape_between(kind, cell.pose, end, kappa_max).and_then(|shape| {
                                let mv = LotMove {
                                    kind: MoveKind::Approach(kind),
                                    gear: kind.gear(),
                                    from: Node::Cell(0),
                                    to: Node::Ready(0),
                                    start: cell.pose,
                                    end,
                                    shape,
                                };
                                sweep_clear(scenario, &local_world, &mv).then_some((end, shape))
                            })
                        } else {
                            None
                        };
                        out.push(found);
                    }
                }
                out
            })
            .collect()
    }

    /// A space's geometry: its goal, its `park` move and the approaches from aisle cells
    /// that end in its region 1 (none for a space the aisle's heading cannot serve, or
    /// one occupied when the net is built).
    fn space_geometry(
        &self,
        candidates: &Candidates,
        family: Family,
        k: usize,
        space: &Space,
    ) -> (SpaceGeometry, Vec<LotMove>, LotMove) {
        let (scenario, grid, pad) = (self.scenario, self.grid, self.pad);
        let window = Grid::default();
        let goal = space.goal_pose(&scenario.vehicle);
        let park = LotMove {
            kind: MoveKind::Park,
            gear: Gear::Reverse,
            from: Node::Ready(k),
            to: Node::Parked(k),
            start: goal,
            end: goal,
            shape: Shape::Park,
        };
        let mut info = SpaceGeometry {
            id: space.id.clone(),
            occupied: space.occupied,
            goal,
            skipped: None,
        };
        let approach = space.approach_heading_world(&scenario.vehicle);
        let Some((pos, aisle)) = grid
            .aisle_for_space(scenario, space)
            .and_then(|p| Some((p, grid.aisles.get(p)?)))
        else {
            info.skipped = Some(match grid.single() {
                Some(g) => format!(
                    "space's approach heading {:.1} deg is not the aisle's {:.1} deg: the car in the aisle cannot start its manoeuvre",
                    approach.to_degrees(),
                    g.frame.theta.to_degrees()
                ),
                None => format!(
                    "no aisle heading {:.1} deg (the space's approach) has the space's entrance at its edge: the car in an aisle cannot start its manoeuvre",
                    approach.to_degrees()
                ),
            });
            return (info, Vec::new(), park);
        };
        if space.occupied {
            // The kernel only ever takes spaces (a Free token never comes
            // back), so RFP_k of a space taken at build time could only be
            // a dead end: its approaches are not computed.
            info.skipped =
                Some("occupied when the net was built: no approach computed".to_string());
            return (info, Vec::new(), park);
        }
        // Rear-axle positions of the checked paths: approach ends in the
        // window, their starts up to 1.5 columns and a row away, and the
        // parking manoeuvre from the end down into the space.
        let (lo, hi) = design_box(
            space,
            &scenario.vehicle,
            DVec2::new(
                window.x_min - 1.5 * aisle.col_length_m - space.length_m,
                -space.width_m - 1.0,
            ),
            DVec2::new(
                window.x_max + 1.5 * aisle.col_length_m,
                window.y_max + aisle.row_width_m,
            ),
        );
        // The lot's world near the space, without the space's own parked car (as
        // `world_for_space`, without copying the whole lot's world per space).
        let own = ObstacleId::ParkedCar(space.id.clone());
        let mut space_world = crop(self.world, lo, hi, pad);
        space_world.obstacles.retain(|o| o.id != own);
        // Only cells within reach of the window can start an approach ending in it: an
        // approach ends at most 1.5 columns along from its cell.
        let us = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)]
            .map(|c| Pose::new(c.x, c.y, 0.0).to_local(&aisle.frame).position().x);
        let u_lo = us.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        let u_hi = us.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        let first = (aisle.column_at(u_lo) - 2).max(1) as usize;
        let last = (aisle.column_at(u_hi) + 2).max(0) as usize;
        let near_cells = grid.cells_in_columns(pos, first..=last);
        let approaches = ready_approaches(
            scenario,
            &space_world,
            grid,
            candidates,
            &near_cells,
            family,
            (k, space),
        );
        (info, approaches, park)
    }
}

/// The approaches from the aisle cells `near_cells` (those that can reach the space's
/// window) that end in region 1 of `space`: per cell and kind, the first fraction whose
/// end the space's manoeuvre enters.
fn ready_approaches(
    scenario: &Scenario,
    space_world: &World,
    grid: &AisleNetwork,
    candidates: &Candidates,
    near_cells: &[usize],
    family: Family,
    (k, space): (usize, &Space),
) -> Vec<LotMove> {
    let window = Grid::default();
    let mut region1: HashMap<(i64, i64), bool> = HashMap::new();
    // Built on first use: its in-space moves cost about 0.3 ms.
    let mut manoeuvre: Option<Manoeuvre> = None;
    let mut approaches = Vec::new();
    for &i in near_cells {
        let (Some(cell), Some(cands)) = (grid.cells.get(i), candidates.get(i)) else {
            continue;
        };
        let mut slot = 0usize;
        for kind in ManoeuvreKind::ALL {
            let fractions = fractions_of(kind);
            let first = slot;
            slot += fractions.len();
            for c in first..slot {
                let Some(&Some((end, shape))) = cands.get(c) else {
                    continue;
                };
                let local = space.world_to_local(&scenario.vehicle, end);
                let in_window = (window.x_min..=window.x_max).contains(&local.x)
                    && (window.y_min..=window.y_max).contains(&local.y);
                if !in_window {
                    continue;
                }
                // Ends from different cells and fractions often coincide.
                let key = ((end.x * 1e3).round() as i64, (end.y * 1e3).round() as i64);
                let feasible = *region1.entry(key).or_insert_with(|| {
                    manoeuvre
                        .get_or_insert_with(|| {
                            Manoeuvre::new(
                                &scenario.vehicle,
                                &scenario.margins,
                                space_world,
                                space,
                                family,
                            )
                        })
                        .classify(DVec2::new(local.x, local.y))
                        == StartRegion::Feasible
                });
                if feasible {
                    approaches.push(LotMove {
                        kind: MoveKind::Approach(kind),
                        gear: kind.gear(),
                        from: Node::Cell(i),
                        to: Node::Ready(k),
                        start: cell.pose,
                        end,
                        shape,
                    });
                    break;
                }
            }
        }
    }
    approaches
}
