//! Which manoeuvres between the lot net's places the geometry allows (SPEC §5).
//!
//! Everything here is geometry: the aisle's cells, the straight and lateral moves
//! between neighbouring cells that are within `kappa_max` and whose swept footprint
//! keeps the margins, and the approaches from a cell into a space's ready-for-parking
//! region (region 1). The net itself is built from the result by
//! [`LotNet`](super::LotNet), so the two costs can be measured apart.

use super::aisle::{AisleError, AisleGrid, ROWS};
use super::local_net::ManoeuvreKind;
use crate::angle::wrap_pi;
use crate::geometry::swept::check_segment;
use crate::geometry::World;
use crate::path::{Gear, Segment};
use crate::quintic::Quintic;
use crate::regions::{world_for_space, Grid, Manoeuvre, Region};
use crate::scenario::{Family, Scenario};
use crate::vehicle::Pose;
use glam::DVec2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Sample spacing of the pieces of path that are checked, metres.
pub const SPACING_M: f64 = 0.05;

/// Fractions of a column length tried, in this order, for a straight approach: the
/// first whose end lies in region 1 (and whose sweep is clear) is kept, so the
/// approach is as close to a one-cell move as the region allows.
const STRAIGHT_FRACTIONS: [f64; 6] = [1.0, 0.75, 1.25, 0.5, 1.5, 0.25];
/// The same for a lateral-shift approach; below one column the quintic of a row's
/// shift would exceed kappa_max.
const LATERAL_FRACTIONS: [f64; 3] = [1.0, 1.25, 1.5];

/// A place of the lot net, by what it stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Node {
    /// The car in a cell of the aisle (index into [`AisleGrid::cells`]).
    Cell(usize),
    /// The car in space k's ready-for-parking region (index into the scenario's spaces).
    Ready(usize),
    /// The car parked in space k.
    Parked(usize),
}

/// What a transition of the lot net does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum MoveKind {
    /// One of the paper's six manoeuvres between two cells.
    Move(ManoeuvreKind),
    /// A manoeuvre of that shape from a cell into a ready-for-parking region.
    Approach(ManoeuvreKind),
    /// The space's parking manoeuvre, from its ready-for-parking region.
    Park,
}

impl MoveKind {
    /// `T1`..`T6` for moves and approaches, `park` for parking.
    pub fn label(self) -> &'static str {
        match self {
            MoveKind::Move(k) | MoveKind::Approach(k) => k.label(),
            MoveKind::Park => "park",
        }
    }
}

/// The shape of a piece of path, enough to rebuild it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A straight line of this length from the start pose, in the move's gear.
    Line {
        /// Length, metres.
        length_m: f64,
    },
    /// The Eq. 6 quintic from the start pose to the end pose, in the end pose's frame.
    Quintic(Quintic),
    /// The space's own parking manoeuvre (rebuilt by `regions::Manoeuvre`).
    Park,
}

/// One feasible manoeuvre between two places.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LotMove {
    /// What it is.
    pub kind: MoveKind,
    /// Gear it is driven in (reverse for parking: the space's manoeuvre starts backing).
    pub gear: Gear,
    /// Place left.
    pub from: Node,
    /// Place reached.
    pub to: Node,
    /// Rear-axle pose it starts from (the cell's centre pose; for parking, the end of
    /// the approach is not known here, so this is the space's goal pose too).
    pub start: Pose,
    /// Rear-axle pose it ends at: the waypoint an optimiser rebuilds the path through.
    pub end: Pose,
    /// How to rebuild the piece of path.
    pub shape: Shape,
}

impl LotMove {
    /// The piece of path, sampled `spacing_m` apart; `None` for parking, whose path
    /// depends on where the approach ended (use `regions::Manoeuvre`).
    pub fn segment(&self, spacing_m: f64) -> Option<Segment> {
        match self.shape {
            Shape::Line { length_m } => {
                Some(Segment::line(self.start, length_m, self.gear, spacing_m))
            }
            Shape::Quintic(q) => Some(q.segment(&self.end, spacing_m)),
            Shape::Park => None,
        }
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
    /// The aisle's cells.
    pub grid: AisleGrid,
    /// Spaces in scenario order.
    pub spaces: Vec<SpaceGeometry>,
    /// Cell-to-cell moves, by leaving cell then kind T1..T6.
    pub moves: Vec<LotMove>,
    /// Approaches, by space, then leaving cell, then kind.
    pub approaches: Vec<LotMove>,
    /// Parking manoeuvres, one per space, in space order.
    pub parks: Vec<LotMove>,
    /// The family whose region 1 the approaches end in.
    pub family: Family,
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
        Some(seg) => check_segment(&scenario.vehicle, world, &scenario.margins, &seg, 0).is_ok(),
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
        let grid = AisleGrid::new(scenario, &world)?;
        let kappa_max = scenario.vehicle.kappa_max();

        let moves: Vec<LotMove> = grid
            .cells
            .par_iter()
            .enumerate()
            .flat_map_iter(|(i, cell)| {
                let grid = &grid;
                let world = &world;
                ManoeuvreKind::ALL.into_iter().filter_map(move |kind| {
                    let (dr, dc) = kind.delta();
                    let row = u8::try_from(i16::from(cell.row) + i16::from(dr)).ok()?;
                    let col = usize::try_from(cell.col as i64 + i64::from(dc)).ok()?;
                    if row == 0 || row > ROWS {
                        return None;
                    }
                    let j = grid.index_of(row, col)?;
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
                    sweep_clear(scenario, world, &mv).then_some(mv)
                })
            })
            .collect();

        let window = Grid::default();
        let per_space: Vec<(SpaceGeometry, Vec<LotMove>, LotMove)> = scenario
            .spaces
            .par_iter()
            .enumerate()
            .map(|(k, space)| {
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
                if wrap_pi(space.heading_rad - grid.frame.theta).abs() > 1e-6 {
                    info.skipped = Some(format!(
                        "space heading {:.1} deg is not the aisle's {:.1} deg: the car in the aisle cannot start its manoeuvre",
                        space.heading_rad.to_degrees(),
                        grid.frame.theta.to_degrees()
                    ));
                    return (info, Vec::new(), park);
                }
                let space_world = world_for_space(scenario, space);
                let manoeuvre = Manoeuvre::new(
                    &scenario.vehicle,
                    &scenario.margins,
                    &space_world,
                    space,
                    family,
                );
                let mut approaches = Vec::new();
                for (i, cell) in grid.cells.iter().enumerate() {
                    for kind in ManoeuvreKind::ALL {
                        let fractions: &[f64] = if kind.delta().0 == 0 {
                            &STRAIGHT_FRACTIONS
                        } else {
                            &LATERAL_FRACTIONS
                        };
                        for &f in fractions {
                            let end = step_pose(&grid, cell.pose, kind, f);
                            // Ready-for-parking regions are in the aisle: an approach
                            // does not end over the row of spaces.
                            if !grid.holds(end) {
                                continue;
                            }
                            let local = space.world_to_local(&scenario.vehicle, end);
                            let in_window = (window.x_min..=window.x_max).contains(&local.x)
                                && (window.y_min..=window.y_max).contains(&local.y);
                            if !in_window {
                                continue;
                            }
                            let Some(shape) = shape_between(kind, cell.pose, end, kappa_max)
                            else {
                                continue;
                            };
                            if manoeuvre.classify(DVec2::new(local.x, local.y)) != Region::Feasible
                            {
                                continue;
                            }
                            let mv = LotMove {
                                kind: MoveKind::Approach(kind),
                                gear: kind.gear(),
                                from: Node::Cell(i),
                                to: Node::Ready(k),
                                start: cell.pose,
                                end,
                                shape,
                            };
                            if sweep_clear(scenario, &world, &mv) {
                                approaches.push(mv);
                                break;
                            }
                        }
                    }
                }
                (info, approaches, park)
            })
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
