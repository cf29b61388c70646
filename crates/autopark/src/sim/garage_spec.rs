//! What `lot-gen` generates: the garage's size, layout and occupancy, checked against
//! the documented ranges, and the rows' geometry both garage shapes share
//! ([`super::lot_gen`] for one aisle, [`super::ring_garage`] for several).

use crate::model::space::{Side, SpaceKind};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Most spaces one garage may have: the kernel's cost is linear in the spaces, and 10^5
/// is about a minute of net construction.
pub const MAX_SPACES: usize = 100_000;

/// Most rows of spaces: 3 or more make a garage of several aisles
/// ([`super::ring_garage`]), one aisle per two rows, and 200 rows are 100 aisles.
pub const MAX_ROWS: usize = 200;

/// What to generate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GarageSpec {
    /// Rows of spaces: 1 (along the south side of the aisle) or 2 (both sides) along
    /// one aisle; 3 or more, two per aisle, in a garage of several one-way aisles joined
    /// by cross aisles into a ring ([`super::ring_garage`]).
    pub rows: usize,
    /// Spaces in each row.
    pub spaces_per_row: usize,
    /// Layout of every space.
    pub kind: SpaceKind,
    /// Bay angle to the aisle for angled bays, degrees (15 to 89).
    pub angle_deg: f64,
    /// Width of the aisle between the rows, metres.
    pub aisle_width_m: f64,
    /// Probability that a space is taken at the start, 0 to 1.
    pub occupancy: f64,
    /// Seed of the occupancy draw.
    pub seed: u64,
}

impl Default for GarageSpec {
    /// Two rows of 16 parallel spaces along a 6 m aisle, 70 % taken.
    fn default() -> Self {
        GarageSpec {
            rows: 2,
            spaces_per_row: 16,
            kind: SpaceKind::Parallel,
            angle_deg: 60.0,
            aisle_width_m: 6.0,
            occupancy: 0.7,
            seed: 1,
        }
    }
}

/// A spec that cannot be generated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GarageError {
    /// A field out of its range.
    #[error("`{field}` = {value}: {rule}")]
    Field {
        /// The field.
        field: &'static str,
        /// Its value.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
}

fn bad(field: &'static str, value: impl ToString, rule: impl Into<String>) -> GarageError {
    GarageError::Field {
        field,
        value: value.to_string(),
        rule: rule.into(),
    }
}

impl GarageSpec {
    /// Checks every field against its documented range.
    pub fn check(&self) -> Result<(), GarageError> {
        if !(1..=MAX_ROWS).contains(&self.rows) {
            return Err(bad(
                "rows",
                self.rows,
                format!("must lie in 1..={MAX_ROWS}"),
            ));
        }
        let total = self.rows.saturating_mul(self.spaces_per_row);
        if self.spaces_per_row == 0 || total > MAX_SPACES {
            return Err(bad(
                "spaces_per_row",
                self.spaces_per_row,
                format!("must be at least 1, with rows x spaces_per_row at most {MAX_SPACES}"),
            ));
        }
        if !(self.angle_deg.is_finite() && (15.0..=89.0).contains(&self.angle_deg)) {
            return Err(bad("angle_deg", self.angle_deg, "must lie in 15..=89"));
        }
        if !(self.aisle_width_m.is_finite() && (3.0..=30.0).contains(&self.aisle_width_m)) {
            return Err(bad(
                "aisle_width_m",
                self.aisle_width_m,
                "must lie in 3..=30 m",
            ));
        }
        if !(self.occupancy.is_finite() && (0.0..=1.0).contains(&self.occupancy)) {
            return Err(bad("occupancy", self.occupancy, "must lie in 0..=1"));
        }
        Ok(())
    }
}

/// One row's layout: the space size, the pitch along the aisle, how far the space's
/// centre lies from the aisle edge, and its heading and aisle side for the south row
/// (the north row is the mirror image).
pub(crate) struct RowLayout {
    pub(crate) length_m: f64,
    pub(crate) width_m: f64,
    pub(crate) pitch_m: f64,
    pub(crate) centre_from_edge_m: f64,
    pub(crate) depth_m: f64,
    pub(crate) south_heading_deg: f64,
    pub(crate) south_side: Side,
    pub(crate) angle_deg: Option<f64>,
}

pub(crate) fn layout(spec: &GarageSpec) -> RowLayout {
    match spec.kind {
        // The paper's 6.5 m x 2.5 m spaces, kerb behind.
        SpaceKind::Parallel => RowLayout {
            length_m: 6.5,
            width_m: 2.5,
            pitch_m: 6.5,
            centre_from_edge_m: 1.25,
            depth_m: 2.5,
            south_heading_deg: 0.0,
            south_side: Side::Left,
            angle_deg: None,
        },
        // 5.5 m x 2.7 m bays backed into (the heading points out, to the aisle).
        SpaceKind::Perpendicular => RowLayout {
            length_m: 5.5,
            width_m: 2.7,
            pitch_m: 2.7,
            centre_from_edge_m: 2.75,
            depth_m: 5.5,
            south_heading_deg: 90.0,
            south_side: Side::Right,
            angle_deg: None,
        },
        SpaceKind::Angled => {
            let a = spec.angle_deg.to_radians();
            let (l, w) = (5.5, 2.7);
            let depth = l * a.sin() + w * a.cos();
            RowLayout {
                length_m: l,
                width_m: w,
                // Neighbouring bays touch along their long sides.
                pitch_m: w / a.sin(),
                centre_from_edge_m: depth / 2.0,
                depth_m: depth,
                south_heading_deg: spec.angle_deg,
                south_side: Side::Right,
                angle_deg: Some(spec.angle_deg),
            }
        }
    }
}

/// One row of `n` spaces beside an aisle, the first centred at `x_first`: south of the
/// aisle (`north` false) its edge is at `y_edge` and the spaces lie below it, north of it
/// above. Each space is taken with the spec's occupancy, drawn from `rng` in row order
/// (so both garage shapes draw as they always did); `id(i)` names the i-th space.
pub(crate) fn row_of_spaces(
    spec: &GarageSpec,
    row: &RowLayout,
    (x_first, y_edge, north): (f64, f64, bool),
    id: impl Fn(usize) -> String,
    rng: &mut rand::rngs::ChaCha8Rng,
) -> Vec<crate::io::scenario_toml::SpaceFile> {
    use rand::RngExt;
    let (y, heading, side) = if north {
        let side = match row.south_side {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        };
        (
            y_edge + row.centre_from_edge_m,
            -row.south_heading_deg,
            side,
        )
    } else {
        (
            y_edge - row.centre_from_edge_m,
            row.south_heading_deg,
            row.south_side,
        )
    };
    (0..spec.spaces_per_row)
        .map(|i| crate::io::scenario_toml::SpaceFile {
            id: id(i),
            kind: spec.kind,
            center: [x_first + i as f64 * row.pitch_m, y],
            length_m: row.length_m,
            width_m: row.width_m,
            heading_deg: heading,
            aisle_side: side,
            occupied: rng.random_bool(spec.occupancy),
            angle_deg: row.angle_deg,
            entry: None,
        })
        .collect()
}

pub(crate) fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}
