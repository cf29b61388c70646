//! All the aisles of a lot, their cells numbered as one list: the lot net's cell
//! places (docs/design.md §4.6.8).
//!
//! A lot without declared aisles has one, between its rows of spaces ([`AisleGrid::new`]);
//! a garage declares its aisles (`[[aisles]]`), each cut into cells on its own. Cells are
//! numbered aisle by aisle, so that a move inside an aisle and a turn between two are
//! both arcs between cell places, and the net's routes cross the whole network.
//!
//! A cell heads along its aisle, so a two-way aisle is cut twice: once as declared, and
//! once more with its frame turned round ([`AisleGrid::reversed`]), numbered after every
//! declared aisle. Cars then enter, drive and leave it heading either way, and the
//! junctions' turns connect both headings with no special case.

use super::aisle::{nearest_cell, AisleError, AisleGrid, Cell};
use crate::collision::World;
use crate::model::angle::wrap_pi;
use crate::model::scenario::Scenario;
use crate::model::space::Space;
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// How far a space's entrance may lie outside a declared aisle's band and still be
/// served by it, metres: rows of spaces start at the band's edge, give or take a kerb.
pub const ENTRANCE_TOLERANCE_M: f64 = 1.0;

/// The aisles and their cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AisleNetwork {
    /// One grid per aisle, in scenario order (the derived aisle alone when none is
    /// declared).
    pub aisles: Vec<AisleGrid>,
    /// Every free cell, aisle by aisle: index `i` is the lot net's cell `i`.
    pub cells: Vec<Cell>,
    /// Index in [`cells`](Self::cells) of each aisle's first cell.
    offsets: Vec<usize>,
}

impl AisleNetwork {
    /// The scenario's aisles cut into cells, each keeping the cells whose centre pose
    /// keeps every margin in `world`.
    pub fn new(scenario: &Scenario, world: &World) -> Result<AisleNetwork, AisleError> {
        let aisles = if scenario.aisles.is_empty() {
            vec![AisleGrid::new(scenario, world)?]
        } else {
            let declared = scenario.aisles.iter().enumerate();
            let twins = declared
                .clone()
                .filter(|(_, a)| !a.one_way)
                .enumerate()
                .map(|(j, (i, a))| (scenario.aisles.len() + j, Some(i + 1), a));
            declared
                .map(|(i, a)| (i, None, a))
                .chain(twins)
                .map(|(i, of, a)| {
                    match of {
                        None => AisleGrid::declared(scenario, world, i + 1, a),
                        Some(of) => AisleGrid::reversed(scenario, world, i + 1, of, a),
                    }
                    .map_err(|e| AisleError::Declared {
                        id: a.id.clone(),
                        reason: Box::new(e),
                    })
                })
                .collect::<Result<Vec<_>, _>>()?
        };
        Ok(AisleNetwork::from_grids(aisles))
    }

    /// The network of ready-cut grids.
    pub fn from_grids(aisles: Vec<AisleGrid>) -> AisleNetwork {
        let mut offsets = Vec::with_capacity(aisles.len());
        let mut cells = Vec::new();
        for g in &aisles {
            offsets.push(cells.len());
            cells.extend(g.cells.iter().copied());
        }
        AisleNetwork {
            aisles,
            cells,
            offsets,
        }
    }

    /// The lot's only aisle, when it has one: what single-aisle analyses (the fleet's
    /// resource map) need.
    pub fn single(&self) -> Option<&AisleGrid> {
        match self.aisles.as_slice() {
            [one] => Some(one),
            _ => None,
        }
    }

    /// The first aisle (`None` only for a network deserialised without any).
    pub fn first(&self) -> Option<&AisleGrid> {
        self.aisles.first()
    }

    /// Position in [`aisles`](Self::aisles) of the aisle that cell `i` lies in.
    pub fn aisle_position(&self, i: usize) -> Option<usize> {
        let c = self.cells.get(i)?;
        Some(c.aisle.saturating_sub(1))
    }

    /// The grid that cell `i` lies in.
    pub fn grid_of(&self, i: usize) -> Option<&AisleGrid> {
        self.aisles.get(self.aisle_position(i)?)
    }

    /// The network index of the free cell (row, col) of the aisle at `pos`.
    pub fn index_of(&self, pos: usize, row: u8, col: usize) -> Option<usize> {
        let local = self.aisles.get(pos)?.index_of(row, col)?;
        Some(self.offsets.get(pos)? + local)
    }

    /// Network indices of the free cells of the aisle at `pos` whose column lies in
    /// `cols`.
    pub fn cells_in_columns(
        &self,
        pos: usize,
        cols: std::ops::RangeInclusive<usize>,
    ) -> Vec<usize> {
        let (Some(g), Some(&off)) = (self.aisles.get(pos), self.offsets.get(pos)) else {
            return Vec::new();
        };
        g.cells_in_columns(cols)
            .into_iter()
            .map(|i| off + i)
            .collect()
    }

    /// Network indices of every free cell of the aisle at `pos`.
    pub fn cells_of(&self, pos: usize) -> std::ops::Range<usize> {
        let from = self.offsets.get(pos).copied().unwrap_or(self.cells.len());
        let n = self.aisles.get(pos).map_or(0, |g| g.cells.len());
        from..from + n
    }

    /// Cells whose centre pose breaks a margin, over all aisles.
    pub fn blocked_count(&self) -> usize {
        self.aisles.iter().map(|g| g.blocked.len()).sum()
    }

    /// Whether some aisle's band holds the car's footprint centre.
    pub fn holds(&self, pose: Pose) -> bool {
        self.aisles.iter().any(|g| g.holds(pose))
    }

    /// The aisle whose band holds the car at `pose`, the one heading nearest the car's
    /// where bands overlap (a junction).
    pub fn holding(&self, pose: Pose) -> Option<usize> {
        self.aisles
            .iter()
            .enumerate()
            .filter(|(_, g)| g.holds(pose))
            .min_by(|(_, a), (_, b)| {
                let da = wrap_pi(pose.theta - a.frame.theta).abs();
                let db = wrap_pi(pose.theta - b.frame.theta).abs();
                da.total_cmp(&db)
            })
            .map(|(i, _)| i)
    }

    /// The free cell that holds the car at `pose`: in the aisle that holds it
    /// ([`holding`](Self::holding)), as [`AisleGrid::locate`] finds it; else the free
    /// cell with the nearest centre. `None` only for a non-finite pose.
    pub fn locate(&self, pose: Pose) -> Option<usize> {
        if !pose.is_finite() {
            return None;
        }
        if let Some(pos) = self.holding(pose) {
            let g = self.aisles.get(pos)?;
            if !g.cells.is_empty() {
                return Some(self.offsets.get(pos)? + g.locate(pose)?);
            }
        }
        let c = self.first()?.footprint_centre(pose);
        nearest_cell(&self.cells, c)
    }

    /// The aisle a space's manoeuvre starts from: one heading as the space's approach
    /// does (the car in the aisle must be able to start it), with the space's entrance
    /// at its band (within [`ENTRANCE_TOLERANCE_M`]), the nearest such by centreline.
    /// The derived single aisle serves every space whose approach it heads along.
    pub fn aisle_for_space(&self, scenario: &Scenario, space: &Space) -> Option<usize> {
        let approach = space.approach_heading_world(&scenario.vehicle);
        let heads = |g: &AisleGrid| wrap_pi(approach - g.frame.theta).abs() <= 1e-6;
        if let Some(g) = self.single().filter(|g| g.aisle == 0) {
            return heads(g).then_some(0);
        }
        let (mid, _) = space.entrance();
        self.aisles
            .iter()
            .enumerate()
            .filter(|(_, g)| heads(g))
            .filter_map(|(i, g)| {
                let local = Pose::new(mid.x, mid.y, 0.0).to_local(&g.frame).position();
                let t = ENTRANCE_TOLERANCE_M;
                let inside = (-t..=g.length_m + t).contains(&local.x)
                    && (-t..=g.width_m + t).contains(&local.y);
                inside.then(|| (i, (local.y - 0.5 * g.width_m).abs()))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}
