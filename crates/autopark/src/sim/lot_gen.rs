//! Seeded garages as scenario files: rows of parallel, perpendicular or angled spaces
//! along straight aisles, a share of them taken, the car entering at the west end.
//!
//! Generated rather than drawn so that the kernel's cost can be measured against the
//! lot's size (10 to 10 000 spaces) on lots that differ only in size. The spaces of a
//! row are one geometry moved along the aisle, as real garages are, which is what the
//! kernel's shared manoeuvre caches exploit.

use crate::io::scenario_toml::{ObstacleFile, PoseFile, ScenarioFile, SpaceFile};
use crate::model::settings::Family;
use crate::model::space::{Side, SpaceKind};
use crate::model::world::ObstacleKind;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Most spaces one garage may have: the kernel's cost is linear in the spaces, and 10^5
/// is about a minute of net construction.
pub const MAX_SPACES: usize = 100_000;

/// Room before the first and after the last space along the aisle, metres: the car
/// starts 4 m into it.
const END_ROOM_M: f64 = 8.0;

/// What to generate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GarageSpec {
    /// Rows of spaces: 1 (along the south side of the aisle) or 2 (both sides).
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
        if !(1..=2).contains(&self.rows) {
            return Err(bad(
                "rows",
                self.rows,
                "must be 1 or 2 (one aisle: the kernel covers one straight aisle)",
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
struct RowLayout {
    length_m: f64,
    width_m: f64,
    pitch_m: f64,
    centre_from_edge_m: f64,
    depth_m: f64,
    south_heading_deg: f64,
    south_side: Side,
    angle_deg: Option<f64>,
}

fn layout(spec: &GarageSpec) -> RowLayout {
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

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// The garage as a scenario file (checked like any other when parsed).
pub fn garage(spec: &GarageSpec) -> Result<ScenarioFile, GarageError> {
    spec.check()?;
    let row = layout(spec);
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let n = spec.spaces_per_row;
    // The first bay's centre is half a pitch in, plus the overhang an angled bay's
    // corner has along the aisle.
    let along = row.length_m * row.angle_deg.map_or(0.0, |a| a.to_radians().cos());
    let x_first = 0.5 * row.pitch_m + 0.5 * along;
    let x_end = n as f64 * row.pitch_m + along;
    let (x_min, x_max) = (-END_ROOM_M, x_end + END_ROOM_M);
    // South row from y = -depth to 0, the aisle from 0 to W, the north row above.
    let w = spec.aisle_width_m;
    let south_back = -row.depth_m;
    let north_back = if spec.rows == 2 { w + row.depth_m } else { w };
    let (y_min, y_max) = (south_back - 1.0, north_back + 1.0);
    let kind_of_back = if spec.kind == SpaceKind::Parallel {
        ObstacleKind::Kerb
    } else {
        ObstacleKind::Wall
    };
    let back = |name: &str, y0: f64, y1: f64| ObstacleFile {
        name: name.to_string(),
        kind: kind_of_back,
        polygon: rect(x_min, y0, x_max, y1),
    };
    let mut obstacles = vec![back("south side", y_min, south_back)];
    obstacles.push(back("north side", north_back, y_max));
    let mut spaces = Vec::with_capacity(spec.rows * n);
    for r in 0..spec.rows {
        let north = r == 1;
        for i in 0..n {
            let x = x_first + i as f64 * row.pitch_m;
            let (y, heading, side) = if north {
                let side = match row.south_side {
                    Side::Left => Side::Right,
                    Side::Right => Side::Left,
                };
                (w + row.centre_from_edge_m, -row.south_heading_deg, side)
            } else {
                (
                    -row.centre_from_edge_m,
                    row.south_heading_deg,
                    row.south_side,
                )
            };
            spaces.push(SpaceFile {
                id: format!("{}{}", if north { "N" } else { "S" }, i + 1),
                kind: spec.kind,
                center: [x, y],
                length_m: row.length_m,
                width_m: row.width_m,
                heading_deg: heading,
                aisle_side: side,
                occupied: rng.random_bool(spec.occupancy),
                angle_deg: row.angle_deg,
                entry: None,
            });
        }
    }
    Ok(ScenarioFile {
        name: format!(
            "garage-{}x{}-{:?}",
            spec.rows, spec.spaces_per_row, spec.kind
        )
        .to_lowercase(),
        lot: None,
        description: format!(
            "Generated: {} row(s) of {} {:?} spaces along a {} m aisle, {:.0} % taken (seed {})",
            spec.rows,
            n,
            spec.kind,
            spec.aisle_width_m,
            100.0 * spec.occupancy,
            spec.seed
        ),
        seed: spec.seed,
        vehicle: Default::default(),
        start: PoseFile {
            x: x_min + 4.0,
            y: 0.25 * w,
            theta_deg: 0.0,
        },
        drivable: rect(x_min, y_min, x_max, y_max),
        margins: Default::default(),
        planner: crate::model::settings::PlannerSettings {
            family: Family::Arcs,
            ..Default::default()
        },
        controller: Default::default(),
        plant: Default::default(),
        obstacles,
        spaces,
        events: Vec::new(),
        cars: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::scenario_toml;

    #[test]
    fn every_kind_parses_and_spaces_do_not_overlap() {
        for kind in [
            SpaceKind::Parallel,
            SpaceKind::Perpendicular,
            SpaceKind::Angled,
        ] {
            let spec = GarageSpec {
                kind,
                spaces_per_row: 5,
                ..GarageSpec::default()
            };
            let file = garage(&spec).expect("valid spec");
            let text = toml::to_string(&file).expect("serialises");
            let sc = scenario_toml::parse(&text, "gen.toml").expect("parses");
            assert_eq!(sc.spaces.len(), 10);
            // Neighbours in a row do not overlap: no corner of one, moved 1 cm
            // toward its centre, lies inside the other.
            for pair in sc.spaces[..5].windows(2) {
                let a = pair[0].polygon().unwrap();
                for c in pair[1].corners() {
                    let inward = c + (pair[1].center - c).normalize() * 0.01;
                    assert!(
                        !a.contains(inward),
                        "{kind:?}: {inward:?} inside {}",
                        pair[0].id
                    );
                }
            }
        }
    }

    #[test]
    fn bad_fields_are_named() {
        let spec = GarageSpec {
            rows: 3,
            ..GarageSpec::default()
        };
        let e = garage(&spec).unwrap_err().to_string();
        assert!(e.contains("`rows` = 3"), "{e}");
        let spec = GarageSpec {
            occupancy: 1.5,
            ..GarageSpec::default()
        };
        assert!(garage(&spec).unwrap_err().to_string().contains("occupancy"));
    }
}
