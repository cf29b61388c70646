//! Checks of a fleet run read from its record alone, shared by the fleet scenario tests
//! (included with `#[path]`, so each test binary compiles only what it names).

use autopark::geometry::sat::rect_intersects_convex;
use autopark::geometry::Polygon;
use autopark::io::fleet_record::{CarOutcome, FleetRecord};
use autopark::kernel::resources::ResourceMap;
use autopark::model::fleet::CarKind;
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;
use autopark::sim::fleet::{simulate_fleet, FleetOptions};
use std::collections::{BTreeMap, BTreeSet};

/// A shipped scenario (`scenarios/NAME.toml`), parsed and checked.
pub fn shipped(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../scenarios/{name}.toml"));
    autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .expect("shipped scenario")
}

/// The fleet run of `sc` under `policy`.
pub fn run(sc: &Scenario, policy: autopark::kernel::reservation::Policy) -> FleetRecord {
    let mut opts = FleetOptions::from_scenario(sc);
    opts.policy = policy;
    simulate_fleet(sc, &opts).expect("fleet run")
}

/// Where every car stands at time `t` (moving, parked in the lot, waiting in its space),
/// read from the record alone.
pub fn poses_at(sc: &Scenario, r: &FleetRecord, t: f64) -> Vec<(String, Pose, bool)> {
    let mut out = Vec::new();
    for (task, car) in sc.cars.iter().zip(&r.cars) {
        let steps: Vec<_> = r.steps.iter().filter(|s| s.car == car.id).collect();
        let now = steps.iter().find(|s| (s.t - t).abs() < 1e-9);
        if let Some(s) = now {
            out.push((car.id.clone(), Pose::new(s.x, s.y, s.theta), true));
            continue;
        }
        let first = steps.first().map_or(f64::INFINITY, |s| s.t);
        match &task.kind {
            CarKind::Leave { space, .. } if t < first => {
                let home = sc.space(space).expect("space").goal_pose(&sc.vehicle);
                out.push((car.id.clone(), home, false));
            }
            CarKind::Park { .. } if car.outcome == CarOutcome::Parked => {
                if let Some(last) = steps.last().filter(|s| s.t < t) {
                    out.push((car.id.clone(), Pose::new(last.x, last.y, last.theta), false));
                }
            }
            _ => {}
        }
    }
    out
}

/// Contacts again, from the trajectories alone: every pair of cars in the lot with zero
/// margin, and every moving car against the static world (the parked cars that are not
/// in the fleet stand in their spaces). Returns the clock steps checked.
pub fn assert_no_contact_on_trajectories(sc: &Scenario, r: &FleetRecord) -> usize {
    let leaving: BTreeSet<&str> = sc
        .cars
        .iter()
        .filter_map(|c| match &c.kind {
            CarKind::Leave { space, .. } => Some(space.as_str()),
            CarKind::Park { .. } => None,
        })
        .collect();
    let world = sc.world_where(|s| s.occupied && !leaving.contains(s.id.as_str()));
    let checker = autopark::collision::ValidityChecker::contact(&sc.vehicle, &world);
    let times: BTreeSet<u64> = r.steps.iter().map(|s| (s.t * 1e6).round() as u64).collect();
    for &t in &times {
        let t = t as f64 / 1e6;
        let cars = poses_at(sc, r, t);
        for (a, (ida, pa, moving)) in cars.iter().enumerate() {
            let fa = sc.vehicle.footprint(*pa);
            if *moving {
                assert!(
                    checker.slack(*pa).distance_m > 0.0,
                    "{ida} touches the lot at {t}"
                );
            }
            for (idb, pb, _) in &cars[a + 1..] {
                let fb = Polygon::new(sc.vehicle.footprint(*pb).corners().to_vec()).unwrap();
                assert!(
                    !rect_intersects_convex(&fa, &fb),
                    "{ida} touches {idb} at {t}"
                );
            }
        }
    }
    times.len()
}

/// Every recorded footprint of a moving car meets only resources its car holds at that
/// time (the reservation's invariant, module docs of `kernel::resources`). Returns the
/// (footprint, resource) pairs checked.
pub fn assert_footprints_in_held_resources(
    map: &ResourceMap,
    sc: &Scenario,
    r: &FleetRecord,
) -> usize {
    let names: Vec<&str> = map.resources().iter().map(|r| r.name.as_str()).collect();
    assert_eq!(r.resources, names);
    let mut checked = 0;
    for s in &r.steps {
        let held: &BTreeMap<String, String> = &r
            .markings
            .iter()
            .rev()
            .find(|m| m.t <= s.t + 1e-9)
            .expect("a marking record")
            .held;
        let fp = sc.vehicle.footprint(Pose::new(s.x, s.y, s.theta));
        let meets = map.footprint_set(&fp, &BTreeSet::new());
        assert!(!meets.is_empty());
        for i in meets {
            let name = &map.resources()[i].name;
            assert_eq!(
                held.get(name),
                Some(&s.car),
                "{} at {} meets {name}",
                s.car,
                s.t
            );
            checked += 1;
        }
    }
    checked
}
