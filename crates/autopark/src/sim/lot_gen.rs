//! Seeded garages as scenario files: rows of parallel, perpendicular or angled spaces
//! along straight aisles, a share of them taken, the car entering at the west end.
//!
//! Generated rather than drawn so that the kernel's cost can be measured against the
//! lot's size (10 to 10 000 spaces) on lots that differ only in size. The spaces of a
//! row are one geometry moved along the aisle, as real garages are, which is what the
//! kernel's shared manoeuvre caches exploit.

use super::garage_spec::{layout, rect, row_of_spaces};
pub use super::garage_spec::{GarageError, GarageSpec, MAX_ROWS, MAX_SPACES};
use crate::io::scenario_toml::{ObstacleFile, PoseFile, ScenarioFile};
use crate::model::settings::Family;
use crate::model::space::SpaceKind;
use crate::model::world::ObstacleKind;
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;

/// Room before the first and after the last space along the aisle, metres: the car
/// starts 4 m into it.
const END_ROOM_M: f64 = 8.0;

/// Sets a generated garage up for the realistic car, as `paper-lot-park-sensors.toml` is
/// paper-lot: the planner leaves 20 % of the largest curvature to the controller (the
/// true steering is weaker than the planner's model), keeps 0.2 m from parked cars (the
/// car's tracking error at its p95 is about 0.08 m), and the car has park sensors within
/// 5 m (its localisation bias, which no controller can see, is estimated from the
/// spaces). Without these the realistic car re-plans where a drive ends outside the
/// tolerance and, with the guard off, touches in the bays of a ring garage.
pub fn for_real_car(file: &mut ScenarioFile) {
    file.planner.curvature_reserve = 0.2;
    file.margins.parked_car_m = 0.2;
    file.plant.preset = Some("realistic".into());
    file.plant.slot_range_m = Some(5.0);
}

/// Makes every declared aisle of a garage two-way: the kernel then cuts each band for
/// both headings (`AisleGrid::reversed`), so cars may drive it and turn into and out of
/// it either way. A one-aisle lot declares no aisle and is left as it is (its one aisle
/// is two-way already, driven the other way in reverse).
pub fn two_way(file: &mut ScenarioFile) {
    for a in &mut file.aisles {
        a.one_way = false;
    }
    file.description = file.description.replace(" one-way ", " two-way ");
}

/// The garage as a scenario file (checked like any other when parsed).
pub fn garage(spec: &GarageSpec) -> Result<ScenarioFile, GarageError> {
    spec.check()?;
    let row = layout(spec);
    if spec.rows > 2 {
        return Ok(super::ring_garage::ring(spec, &row));
    }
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
        let (y_edge, tag) = if north { (w, "N") } else { (0.0, "S") };
        let id = |i: usize| format!("{tag}{}", i + 1);
        spaces.extend(row_of_spaces(
            spec,
            &row,
            (x_first, y_edge, north),
            id,
            &mut rng,
        ));
    }
    Ok(ScenarioFile {
        name: format!(
            "garage-{}x{}-{:?}",
            spec.rows, spec.spaces_per_row, spec.kind
        )
        .to_lowercase(),
        lot: None,
        limits: None,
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
        aisles: Vec::new(),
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
            rows: 0,
            ..GarageSpec::default()
        };
        let e = garage(&spec).unwrap_err().to_string();
        assert!(e.contains("`rows` = 0"), "{e}");
        let spec = GarageSpec {
            occupancy: 1.5,
            ..GarageSpec::default()
        };
        assert!(garage(&spec).unwrap_err().to_string().contains("occupancy"));
    }
}
