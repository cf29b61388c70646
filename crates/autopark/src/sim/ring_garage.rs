//! Garages of several aisles: one-way parking aisles, two rows of spaces each, joined at
//! both ends by cross aisles and closed below by a return aisle into a ring, the way
//! multi-storey garages circulate traffic (docs/design.md §4.6.8).
//!
//! ```text
//!   west cross (north)  parking aisles (east)        east cross (south)
//!   |  ^  | [row 2k+1: spaces facing south]   |  |  |
//!   |  |  | ---> aisle k ---------------->    |  v  |
//!   |  |  | [row 2k:   spaces facing north]   |     |
//!   |  |  | ====== wall between back-to-back rows == |
//!   |  |  | <---------- return aisle (west) <------- |
//! ```
//! Back-to-back rows are parted by a wall, so a car changes aisle only at a junction.
//! The car enters at the foot of the west cross aisle, heading north.

use super::garage_spec::{rect, row_of_spaces, GarageSpec, RowLayout};
use crate::io::aisle_table::AisleFile;
use crate::io::scenario_toml::{ObstacleFile, PoseFile, ScenarioFile};
use crate::model::settings::Family;
use crate::model::world::ObstacleKind;
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;

/// Room between a cross aisle and the first (or last) space of a row, metres: a car
/// turning into the aisle sweeps past the row's end.
pub const ROW_END_GAP_M: f64 = 3.0;
/// Thickness of the wall between back-to-back rows, metres.
pub const WALL_M: f64 = 0.3;
/// Open floor between the return aisle and the first row's wall, metres: a car turning
/// north out of the return aisle needs a turn's length before it can turn again into the
/// first parking aisle.
pub const JUNCTION_ROOM_M: f64 = 8.0;
/// Room between the outer aisles' edges and the drivable boundary, metres.
const OUTER_ROOM_M: f64 = 0.5;

/// The garage of `spec` (3 or more rows) with the rows laid out as `row` says.
pub(crate) fn ring(spec: &GarageSpec, row: &RowLayout) -> ScenarioFile {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let (w, d, n) = (spec.aisle_width_m, row.depth_m, spec.spaces_per_row);
    let aisles_n = spec.rows.div_ceil(2);
    let along = row.length_m * row.angle_deg.map_or(0.0, |a| a.to_radians().cos());
    let x_first = 0.5 * row.pitch_m + 0.5 * along;
    let x_end = n as f64 * row.pitch_m + along;
    // Parking aisle k's band: y_k .. y_k + W; back-to-back rows and a wall between.
    let step = w + 2.0 * d + WALL_M;
    let y_of = |k: usize| k as f64 * step;
    let last = aisles_n - 1;
    let top = y_of(last) + w + if 2 * last + 1 < spec.rows { d } else { 0.0 };
    let y_max = top + WALL_M;
    let y_ret = -(d + WALL_M + JUNCTION_ROOM_M + w);
    let x_w = -ROW_END_GAP_M - w;
    let x_e = x_end + ROW_END_GAP_M;
    let (x_lo, x_hi) = (-ROW_END_GAP_M, x_e);
    let wall = |name: String, y0: f64, y1: f64| ObstacleFile {
        name,
        kind: ObstacleKind::Wall,
        polygon: rect(x_lo, y0, x_hi, y1),
    };
    let mut obstacles = vec![wall("wall 0".into(), -d - WALL_M, -d)];
    for k in 0..last {
        let y0 = y_of(k) + w + d;
        obstacles.push(wall(format!("wall {}", k + 1), y0, y0 + WALL_M));
    }
    obstacles.push(wall(format!("wall {aisles_n}"), top, y_max));
    let mut aisles = Vec::with_capacity(aisles_n + 3);
    let mut aisle = |id: String, from: [f64; 2], to: [f64; 2]| {
        aisles.push(AisleFile {
            id,
            from,
            to,
            width_m: w,
            one_way: true,
        });
    };
    let xw_c = x_w + 0.5 * w;
    let xe_c = x_e + 0.5 * w;
    aisle("west".into(), [xw_c, y_ret], [xw_c, y_max]);
    for k in 0..aisles_n {
        let yc = y_of(k) + 0.5 * w;
        aisle(format!("P{}", k + 1), [x_lo, yc], [x_hi, yc]);
    }
    aisle("east".into(), [xe_c, y_max], [xe_c, y_ret]);
    aisle(
        "return".into(),
        [x_e, y_ret + 0.5 * w],
        [x_w + w, y_ret + 0.5 * w],
    );
    let mut spaces = Vec::with_capacity(spec.rows * n);
    for r in 0..spec.rows {
        let (k, north) = (r / 2, r % 2 == 1);
        let y_edge = if north { y_of(k) + w } else { y_of(k) };
        let id = |i: usize| format!("R{}S{}", r + 1, i + 1);
        spaces.extend(row_of_spaces(
            spec,
            row,
            (x_first, y_edge, north),
            id,
            &mut rng,
        ));
    }
    ScenarioFile {
        name: format!("garage-{}x{}-{:?}", spec.rows, n, spec.kind).to_lowercase(),
        description: format!(
            "Generated: {} rows of {} {:?} spaces along {} one-way {} m aisles in a ring, {:.0} % taken (seed {})",
            spec.rows,
            n,
            spec.kind,
            aisles_n,
            w,
            100.0 * spec.occupancy,
            spec.seed
        ),
        seed: spec.seed,
        vehicle: Default::default(),
        start: PoseFile {
            x: xw_c,
            y: y_ret + w + 1.0,
            theta_deg: 90.0,
        },
        drivable: rect(
            x_w - OUTER_ROOM_M,
            y_ret - OUTER_ROOM_M,
            x_e + w + OUTER_ROOM_M,
            y_max + OUTER_ROOM_M,
        ),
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
        aisles,
        lot: None,
        limits: None,
    }
}
