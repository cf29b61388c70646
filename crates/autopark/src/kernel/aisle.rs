//! The aisle of a lot cut into the cells that become the lot net's places (docs/design.md §4.6.3).
//!
//! The aisle is the band of the drivable area between the rows of spaces, along the
//! spaces' heading. It is cut into three rows (a third of the aisle wide each, so the
//! paper's 3 x 3 neighbourhood fits across it) and into columns as long as a lateral
//! shift of one row width needs within `kappa_max` (`Quintic::min_length_for_offset`),
//! stretched so that a whole number of them fills the aisle. A lateral shift between
//! two neighbouring cell centres is then always within the curvature bound.
//!
//! A cell is a place only if the car standing at its centre, heading along the aisle,
//! keeps every margin; the others are listed as blocked.

use crate::collision::swept::CONTACT_TOLERANCE_M;
use crate::collision::World;
use crate::manoeuvre::quintic::Quintic;
use crate::model::angle::wrap_pi;
use crate::model::scenario::Scenario;
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Rows across the aisle: the paper's grid is three regions wide.
pub const ROWS: u8 = 3;

/// Fraction of a cell's half size the optimiser may move a route's waypoint from the
/// cell's centre (along and across the aisle).
pub const WAYPOINT_SPREAD: f64 = 0.6;

/// Why a lot cannot be cut into cells.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AisleError {
    /// The aisle's direction is taken from the spaces, so a lot needs one.
    #[error("the scenario has no parking spaces, so there is no aisle direction")]
    NoSpaces,
    /// The band between the rows of spaces is narrower than the car.
    #[error("the aisle is {width_m:.2} m wide, narrower than the car ({needed_m:.2} m)")]
    TooNarrow {
        /// Width of the band between the rows of spaces.
        width_m: f64,
        /// The car's width.
        needed_m: f64,
    },
    /// The aisle is shorter than one column.
    #[error("the aisle is {length_m:.2} m long, shorter than one lateral shift ({needed_m:.2} m)")]
    TooShort {
        /// Length of the aisle along its direction.
        length_m: f64,
        /// Length of one column.
        needed_m: f64,
    },
    /// A declared aisle (`[[aisles]]`) that cannot be cut into cells.
    #[error("aisle {id:?}: {reason}")]
    Declared {
        /// The aisle's id.
        id: String,
        /// Why.
        reason: Box<AisleError>,
    },
    /// Every cell centre puts the car within a margin of something.
    #[error("no cell of the {rows} x {cols} aisle grid keeps the margins")]
    NoFreeCell {
        /// Rows tried.
        rows: u8,
        /// Columns tried.
        cols: usize,
    },
}

/// One cell of the aisle that is a place of the lot net.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Row, 1 (the left of a car driving along the aisle, "up" in the paper's
    /// figures) to 3.
    pub row: u8,
    /// Column, 1 at the aisle's start, growing along the aisle.
    pub col: usize,
    /// Centre of the cell in the world: where the footprint's centre stands.
    pub centre: DVec2,
    /// The rear-axle pose of the car centred in the cell, heading along the aisle.
    pub pose: Pose,
    /// The aisle: 0 for a lot's one aisle between its rows of spaces, k >= 1 for the
    /// k-th aisle of a garage's network: the declared aisles first
    /// (`scenario.aisles[k - 1]`), then the reverse headings of the two-way ones
    /// ([`AisleGrid::reverse_of`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub aisle: usize,
}

fn is_zero(k: &usize) -> bool {
    *k == 0
}

impl Cell {
    /// The place id, `C<row>_<col>`, or `A<k>_C<row>_<col>` in the k-th declared aisle.
    pub fn label(&self) -> String {
        if self.aisle == 0 {
            format!("C{}_{}", self.row, self.col)
        } else {
            format!("A{}_C{}_{}", self.aisle, self.row, self.col)
        }
    }
}

/// The cells of a lot's aisle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AisleGrid {
    /// The aisle's frame: origin at the start of the aisle on its right edge
    /// (smallest u, smallest v), x along the aisle.
    pub frame: Pose,
    /// Length along the aisle, metres.
    pub length_m: f64,
    /// Width of the band between the rows of spaces, metres.
    pub width_m: f64,
    /// Number of columns.
    pub cols: usize,
    /// Row width: a third of the aisle.
    pub row_width_m: f64,
    /// Column length: at least a lateral shift of one row width within kappa_max.
    pub col_length_m: f64,
    /// The free cells, row by row (row 1 first), columns growing.
    pub cells: Vec<Cell>,
    /// (row, col) of the cells whose centre pose breaks a margin.
    pub blocked: Vec<(u8, usize)>,
    /// The aisle, as [`Cell::aisle`] numbers it.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub aisle: usize,
    /// No cell-to-cell move is driven in reverse (a declared one-way aisle).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub one_way: bool,
    /// For the cells of a two-way aisle's other heading: the declared aisle's number
    /// (its band, cut again with the frame turned round).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reverse_of: Option<usize>,
    /// Distance from the rear axle to the footprint's centre, metres.
    centre_offset_m: f64,
}

/// A band to cut into cells: its frame (origin at the start on the right edge), size,
/// and what [`AisleGrid::aisle`] and [`AisleGrid::one_way`] record.
struct Band {
    frame: Pose,
    length_m: f64,
    width_m: f64,
    aisle: usize,
    one_way: bool,
    reverse_of: Option<usize>,
}

/// The rear-axle offset behind the footprint centre.
fn centre_offset(vehicle: &Vehicle) -> f64 {
    0.5 * (vehicle.wheelbase + vehicle.front_overhang - vehicle.rear_overhang)
}

impl AisleGrid {
    /// Cuts the scenario's aisle into cells and keeps those whose centre pose keeps
    /// every margin in `world` (normally `scenario.world()`).
    pub fn new(scenario: &Scenario, world: &World) -> Result<AisleGrid, AisleError> {
        let vehicle = &scenario.vehicle;
        let first = scenario.spaces.first().ok_or(AisleError::NoSpaces)?;
        // Along the aisle: the heading a car has when it starts the first space's
        // manoeuvre (the space's own heading for a parallel space, turned by the bay
        // angle for a bay).
        let alpha = first.approach_heading_world(vehicle);
        let axis = Pose::new(0.0, 0.0, wrap_pi(alpha));
        let to_aisle = |p: DVec2| Pose::new(p.x, p.y, 0.0).to_local(&axis).position();
        let mut u_min = f64::INFINITY;
        let mut u_max = f64::NEG_INFINITY;
        let mut v_lo = f64::INFINITY;
        let mut v_hi = f64::NEG_INFINITY;
        for &p in scenario.drivable.vertices() {
            let q = to_aisle(p);
            u_min = u_min.min(q.x);
            u_max = u_max.max(q.x);
            v_lo = v_lo.min(q.y);
            v_hi = v_hi.max(q.y);
        }
        // The rows of spaces bound the aisle: a space whose entrance faces +v lies
        // below it, one facing -v above it.
        for s in &scenario.spaces {
            let (_, n) = s.entrance();
            let n_local = Pose::new(n.x, n.y, 0.0).to_local(&axis).position();
            let vs = s.corners().map(|c| to_aisle(c).y);
            let (lo, hi) = vs
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            if n_local.y > 0.5 {
                v_lo = v_lo.max(hi);
            } else if n_local.y < -0.5 {
                v_hi = v_hi.min(lo);
            }
        }
        let origin = Pose::new(u_min, v_lo, 0.0).to_world(&axis);
        let frame = Pose::new(origin.x, origin.y, axis.theta);
        let band = Band {
            frame,
            length_m: u_max - u_min,
            width_m: v_hi - v_lo,
            aisle: 0,
            one_way: false,
            reverse_of: None,
        };
        AisleGrid::from_band(scenario, world, band)
    }

    /// The cells of a declared aisle (`scenario.aisles[k - 1]` for `k >= 1`).
    pub fn declared(
        scenario: &Scenario,
        world: &World,
        k: usize,
        aisle: &crate::model::aisle::Aisle,
    ) -> Result<AisleGrid, AisleError> {
        let band = Band {
            frame: aisle.frame(),
            length_m: aisle.length_m(),
            width_m: aisle.width_m,
            aisle: k,
            one_way: aisle.one_way,
            reverse_of: None,
        };
        AisleGrid::from_band(scenario, world, band)
    }

    /// The cells of a two-way declared aisle (`scenario.aisles[of - 1]`) driven the
    /// other way, numbered `k`: the same band, its frame turned round (the origin moves
    /// to the far end of the left edge), so that cars can enter it, and turn out of it,
    /// heading either way.
    pub fn reversed(
        scenario: &Scenario,
        world: &World,
        k: usize,
        of: usize,
        aisle: &crate::model::aisle::Aisle,
    ) -> Result<AisleGrid, AisleError> {
        let twin = crate::model::aisle::Aisle {
            from: aisle.to,
            to: aisle.from,
            ..aisle.clone()
        };
        let band = Band {
            frame: twin.frame(),
            length_m: twin.length_m(),
            width_m: twin.width_m,
            aisle: k,
            one_way: false,
            reverse_of: Some(of),
        };
        AisleGrid::from_band(scenario, world, band)
    }

    /// Cuts a band into cells and keeps those whose centre pose keeps every margin.
    fn from_band(scenario: &Scenario, world: &World, band: Band) -> Result<AisleGrid, AisleError> {
        let vehicle = &scenario.vehicle;
        let Band {
            frame,
            length_m,
            width_m,
            aisle,
            one_way,
            reverse_of,
        } = band;
        if width_m.is_nan() || width_m < vehicle.width {
            return Err(AisleError::TooNarrow {
                width_m,
                needed_m: vehicle.width,
            });
        }
        let row_width_m = width_m / f64::from(ROWS);
        let min_col = Quintic::min_length_for_offset(row_width_m, vehicle.kappa_max());
        if length_m.is_nan() || length_m < min_col {
            return Err(AisleError::TooShort {
                length_m,
                needed_m: min_col,
            });
        }
        let cols = ((length_m / min_col).floor() as usize).max(1);
        let col_length_m = length_m / cols as f64;
        let mut grid = AisleGrid {
            frame,
            length_m,
            width_m,
            cols,
            row_width_m,
            col_length_m,
            cells: Vec::new(),
            blocked: Vec::new(),
            aisle,
            one_way,
            reverse_of,
            centre_offset_m: centre_offset(vehicle),
        };
        for row in 1..=ROWS {
            for col in 1..=cols {
                let centre = grid.centre(row, col);
                let pose = grid.pose_at_centre(centre);
                let slack = scenario.checker(world).slack(pose);
                if slack.slack_m >= CONTACT_TOLERANCE_M {
                    grid.cells.push(Cell {
                        row,
                        col,
                        centre,
                        pose,
                        aisle,
                    });
                } else {
                    grid.blocked.push((row, col));
                }
            }
        }
        if grid.cells.is_empty() {
            return Err(AisleError::NoFreeCell { rows: ROWS, cols });
        }
        Ok(grid)
    }

    /// World centre of the cell at (row, col), whether or not it is free; rows and
    /// columns outside the grid extrapolate.
    pub fn centre(&self, row: u8, col: usize) -> DVec2 {
        let u = (col as f64 - 0.5) * self.col_length_m;
        let v = (f64::from(ROWS) - f64::from(row) + 0.5) * self.row_width_m;
        Pose::new(u, v, 0.0).to_world(&self.frame).position()
    }

    /// The rear-axle pose that puts the footprint's centre on `centre`, heading along
    /// the aisle.
    pub fn pose_at_centre(&self, centre: DVec2) -> Pose {
        let p = centre - self.frame.heading() * self.centre_offset_m;
        Pose::new(p.x, p.y, self.frame.theta)
    }

    /// The footprint centre of a car at a rear-axle pose.
    pub fn footprint_centre(&self, pose: Pose) -> DVec2 {
        pose.position() + pose.heading() * self.centre_offset_m
    }

    /// Whether a car at rear-axle pose `pose` has its footprint centre inside the
    /// aisle band (between the rows of spaces, along the aisle's length).
    pub fn holds(&self, pose: Pose) -> bool {
        let c = self.footprint_centre(pose);
        let local = Pose::new(c.x, c.y, 0.0).to_local(&self.frame).position();
        (0.0..=self.length_m).contains(&local.x) && (0.0..=self.width_m).contains(&local.y)
    }

    /// Index into [`cells`](Self::cells) of the free cell at (row, col).
    pub fn index_of(&self, row: u8, col: usize) -> Option<usize> {
        // The cells are sorted by row, then column (`new`).
        self.cells
            .binary_search_by_key(&(row, col), |c| (c.row, c.col))
            .ok()
    }

    /// Indices of the free cells whose column lies in `cols` (any row), in cell order:
    /// what a query about one stretch of the aisle needs, without a pass over the
    /// whole aisle.
    pub fn cells_in_columns(&self, cols: std::ops::RangeInclusive<usize>) -> Vec<usize> {
        let mut out = Vec::new();
        for row in 1..=ROWS {
            let from = self
                .cells
                .partition_point(|c| (c.row, c.col) < (row, *cols.start()));
            out.extend((from..self.cells.len()).take_while(|&i| {
                self.cells
                    .get(i)
                    .is_some_and(|c| c.row == row && c.col <= *cols.end())
            }));
        }
        out
    }

    /// The column (1-based, possibly outside 1..=cols) over the aisle-frame coordinate
    /// `u` along the aisle, metres.
    pub fn column_at(&self, u: f64) -> i64 {
        (u / self.col_length_m).floor() as i64 + 1
    }

    /// The free cell that holds the car at `pose`: the cell whose box contains the
    /// footprint's centre if that cell is free, else the free cell with the nearest
    /// centre. `None` only for a non-finite pose.
    ///
    /// The car's heading is not looked at: cells stand for positions, and the lot net
    /// assumes the car heads along the aisle.
    pub fn locate(&self, pose: Pose) -> Option<usize> {
        if !pose.is_finite() {
            return None;
        }
        let c = self.footprint_centre(pose);
        let local = Pose::new(c.x, c.y, 0.0).to_local(&self.frame).position();
        let col = (local.x / self.col_length_m).floor() + 1.0;
        let row_from_bottom = (local.y / self.row_width_m).floor();
        let row = f64::from(ROWS) - row_from_bottom;
        if (1.0..=self.cols as f64).contains(&col) && (1.0..=f64::from(ROWS)).contains(&row) {
            if let Some(i) = self.index_of(row as u8, col as usize) {
                return Some(i);
            }
        }
        nearest_cell(&self.cells, c)
    }
}

/// The index of the cell whose centre is nearest `c` (the first of equals): where a pose
/// outside every cell's rectangle is placed, in one aisle or in the whole network.
pub(crate) fn nearest_cell(cells: &[Cell], c: DVec2) -> Option<usize> {
    cells
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| {
            a.centre
                .distance_squared(c)
                .total_cmp(&b.centre.distance_squared(c))
        })
        .map(|(i, _)| i)
}
