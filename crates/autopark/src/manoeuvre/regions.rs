//! Ready-for-parking regions (the paper's §2.4, Figs. 6-7).
//!
//! Every start position of a grid in the aisle, heading along the space, is classified by
//! what happens when the car tries the space's manoeuvre from there (first match wins):
//! region 3, the path needs more curvature than `kappa_max`; region 4, the car starts
//! closer than W/2 to an obstacle; region 2, the swept footprint breaks a margin; region 1,
//! the manoeuvre parks the car. Region 1 is the space's ready-for-parking region.

use crate::collision::{Margins, ObstacleId, ValidityChecker, World};
use crate::manoeuvre::arcs::{ArcsFailure, ArcsPlanner};
use crate::manoeuvre::quintic::Quintic;
use crate::model::path::Path;
use crate::model::scenario::Scenario;
use crate::model::settings::Family;
use crate::model::space::{Space, SpaceKind};
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which of the paper's four regions a start pose falls in (Fig. 6); region 1 is the
/// ready-for-parking region. (The kernel's `Region` is a place P1-P9 of its 3 x 3 net.)
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum StartRegion {
    /// Feasible: the manoeuvre parks the car (ready for parking).
    Feasible = 1,
    /// The swept footprint hits an (inflated) obstacle.
    Collision = 2,
    /// The path's curvature exceeds kappa_max.
    Curvature = 3,
    /// The car starts closer than W/2 to an obstacle.
    TooClose = 4,
}

impl StartRegion {
    /// The paper's number, 1-4.
    pub fn number(self) -> u8 {
        self as u8
    }
}

/// The grid of start positions, in the space's design frame (goal at the origin, aisle
/// toward +y), metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Smallest x.
    pub x_min: f64,
    /// Largest x.
    pub x_max: f64,
    /// Smallest y.
    pub y_min: f64,
    /// Largest y.
    pub y_max: f64,
    /// Cell size.
    pub step_m: f64,
}

impl Default for Grid {
    /// 20 m along the space (from 4 m behind the goal) by 8 m toward the aisle, 0.1 m cells.
    fn default() -> Self {
        Grid {
            x_min: -4.0,
            x_max: 16.0,
            y_min: 0.0,
            y_max: 8.0,
            step_m: 0.1,
        }
    }
}

impl Grid {
    /// Cell centres along x.
    pub fn xs(&self) -> Vec<f64> {
        axis(self.x_min, self.x_max, self.step_m)
    }
    /// Cell centres along y.
    pub fn ys(&self) -> Vec<f64> {
        axis(self.y_min, self.y_max, self.step_m)
    }
}

fn axis(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).floor().max(0.0) as usize;
    (0..n).map(|i| lo + (i as f64 + 0.5) * step).collect()
}

/// One classified start position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Start position in the world.
    pub world: DVec2,
    /// Start position in the space's design frame.
    pub local: DVec2,
    /// Its region.
    pub region: StartRegion,
}

/// The classified grid of one space for one family.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegionMap {
    /// Space id.
    pub space: String,
    /// Family tried.
    pub family: Family,
    /// The grid.
    pub grid: Grid,
    /// Cells, row by row (y outer, x inner).
    pub cells: Vec<Cell>,
}

impl RegionMap {
    /// Number of cells in each region, indexed 1..=4 (index 0 unused).
    pub fn counts(&self) -> [usize; 5] {
        let mut c = [0; 5];
        for cell in &self.cells {
            c[cell.region.number() as usize] += 1;
        }
        c
    }
}

/// The world a space's manoeuvre is tried in: the scenario's, without the space's own
/// parked car.
pub fn world_for_space(scenario: &Scenario, space: &Space) -> World {
    let mut w = scenario.world();
    let own = ObstacleId::ParkedCar(space.id.clone());
    w.obstacles.retain(|o| o.id != own);
    w
}

/// Tries a space's manoeuvre from start poses; built once per space and family.
pub struct Manoeuvre<'a> {
    vehicle: Vehicle,
    margins: Margins,
    world: &'a World,
    space: &'a Space,
    family: Family,
    arcs: Option<ArcsPlanner>,
}

/// Sample spacing of quintic paths for the swept test, metres.
const QUINTIC_SPACING_M: f64 = 0.05;

impl<'a> Manoeuvre<'a> {
    /// Prepares a family for a space (the arcs family precomputes its in-space moves).
    pub fn new(
        vehicle: &Vehicle,
        margins: &Margins,
        world: &'a World,
        space: &'a Space,
        family: Family,
    ) -> Self {
        let arcs = match family {
            Family::Arcs if space.kind == SpaceKind::Parallel => {
                Some(ArcsPlanner::new(vehicle, world, margins, space))
            }
            Family::Arcs => None,
            Family::Quintic => None,
        };
        Manoeuvre {
            vehicle: *vehicle,
            margins: *margins,
            world,
            space,
            family,
            arcs,
        }
    }

    /// Classifies a start position given in the space's design frame.
    pub fn classify(&self, local: DVec2) -> StartRegion {
        self.try_from(local).err().unwrap_or(StartRegion::Feasible)
    }

    /// The manoeuvre from a start in the design frame (heading along the space), or the
    /// region that says why not.
    pub fn try_from(&self, local: DVec2) -> Result<Path, StartRegion> {
        let heading = self.space.approach_heading_local();
        let start = self
            .space
            .local_to_world(&self.vehicle, Pose::new(local.x, local.y, heading));
        if self.space.kind != SpaceKind::Parallel {
            // Bays have their own family whatever the one asked for (the quintic and the
            // arcs are parallel-parking families).
            return match crate::manoeuvre::bays::plan(
                &self.vehicle,
                &self.margins,
                self.world,
                self.space,
                Pose::new(local.x, local.y, heading),
            ) {
                Ok(_) if self.too_close(start) => Err(StartRegion::TooClose),
                Ok(p) => Ok(p),
                Err(ArcsFailure::Curvature) => Err(StartRegion::Curvature),
                Err(ArcsFailure::Collision) if self.too_close(start) => Err(StartRegion::TooClose),
                Err(ArcsFailure::Collision) => Err(StartRegion::Collision),
            };
        }
        match self.family {
            Family::Quintic => {
                if local.x <= 1e-3 {
                    return Err(StartRegion::Curvature);
                }
                let q = Quintic {
                    x_e: local.x,
                    y_e: local.y,
                };
                if !q.is_feasible(self.vehicle.kappa_max()) {
                    return Err(StartRegion::Curvature);
                }
                if self.too_close(start) {
                    return Err(StartRegion::TooClose);
                }
                let goal = self.space.goal_pose(&self.vehicle);
                let mut seg = q.segment(&goal, QUINTIC_SPACING_M);
                if self.space.mirror_sign() < 0.0 {
                    seg = Quintic {
                        x_e: local.x,
                        y_e: local.y,
                    }
                    .segment_mirrored(&goal, QUINTIC_SPACING_M);
                }
                ValidityChecker::new(&self.vehicle, self.world, self.margins)
                    .check_segment(&seg, 0)
                    .map_err(|_| StartRegion::Collision)?;
                Ok(Path::new(vec![seg]))
            }
            Family::Arcs => {
                let Some(arcs) = &self.arcs else {
                    return Err(StartRegion::Curvature);
                };
                match arcs.plan(self.world, start, self.space) {
                    Ok(p) => {
                        if self.too_close(start) {
                            Err(StartRegion::TooClose)
                        } else {
                            Ok(p)
                        }
                    }
                    Err(ArcsFailure::Curvature) => Err(StartRegion::Curvature),
                    Err(ArcsFailure::Collision) => {
                        if self.too_close(start) {
                            Err(StartRegion::TooClose)
                        } else {
                            Err(StartRegion::Collision)
                        }
                    }
                }
            }
        }
    }

    /// Region 4: the car's centre line (rear bumper to front bumper) is closer than W/2 to
    /// an obstacle or the boundary.
    fn too_close(&self, start: Pose) -> bool {
        let mut line = self.vehicle.footprint(start);
        line.half.y = 0.0;
        self.world.slack(&line, &Margins::ZERO).distance_m < 0.5 * self.vehicle.width
    }
}

/// The region map of one space for one family.
pub fn region_map(scenario: &Scenario, space: &Space, family: Family, grid: &Grid) -> RegionMap {
    let world = world_for_space(scenario, space);
    let m = Manoeuvre::new(&scenario.vehicle, &scenario.margins, &world, space, family);
    let xs = grid.xs();
    let ys = grid.ys();
    let cells: Vec<Cell> = ys
        .par_iter()
        .flat_map_iter(|&y| {
            let m = &m;
            xs.iter().map(move |&x| {
                let local = DVec2::new(x, y);
                let w = space.local_to_world(
                    &scenario.vehicle,
                    Pose::new(x, y, space.approach_heading_local()),
                );
                Cell {
                    world: w.position(),
                    local,
                    region: m.classify(local),
                }
            })
        })
        .collect();
    RegionMap {
        space: space.id.clone(),
        family,
        grid: *grid,
        cells,
    }
}
