//! Bays entered nose first (`entry = "forward"`), through the whole pipeline on the
//! shipped `scenarios/forward-bays.toml`.

use autopark::control::TwoStageController;
use autopark::io::run_record::Outcome;
use autopark::kernel::routes::KernelRoutes;
use autopark::manoeuvre::cache::space_caches;
use autopark::model::path::Gear;
use autopark::model::scenario::{Event, EventKind, Scenario};
use autopark::model::space::Entry;
use autopark::planning::route::{ConnectScope, RouteSource};
use autopark::sim::{simulate, SimOptions};

/// The scenario's options on the planner's own car with the safety guard off: these
/// tests are about planning, the kernel and re-planning, measured on the ideal car, and
/// their zero-contact assertions must not lean on the guard.
fn unguarded(sc: &Scenario) -> SimOptions {
    let mut o = SimOptions::from_scenario(sc);
    o.set_plant(autopark::model::plant::PlantParams::ideal());
    o.guard = false;
    o
}
use std::collections::BTreeMap;

fn load() -> Scenario {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/forward-bays.toml");
    autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .unwrap()
}

#[test]
fn every_entry_of_a_forward_bay_is_one_forward_run_onto_the_goal() {
    let sc = load();
    let caches = space_caches(&sc);
    let mut bays_with_entries = 0;
    for c in &caches {
        let space = sc.space(&c.space).unwrap();
        if space.entry != Entry::Forward {
            continue;
        }
        if !c.entries.is_empty() {
            bays_with_entries += 1;
        }
        let goal = space.goal_pose(&sc.vehicle);
        for (start, path) in c.entries.iter() {
            assert_eq!(path.gear_runs(), 1, "{}", c.space);
            assert!(path.segments.iter().all(|s| s.gear == Gear::Forward));
            let s = path.start().unwrap();
            assert!((s.position() - start.position()).length() < 1e-9);
            let e = path.end().unwrap();
            assert!((e.position() - goal.position()).length() < 1e-9);
            // Parked facing into the bay: the space's heading.
            assert!(autopark::model::angle::wrap_pi(e.theta - space.heading_rad).abs() < 1e-9);
            assert!(path.max_abs_kappa() <= sc.vehicle.kappa_max() + 1e-12);
        }
    }
    // Caches hold occupied bays too (they may be freed): F2, F3 and G1-G3. F1's only
    // way in swings the car's outer front corner into the parked F2, so it has none.
    assert_eq!(bays_with_entries, 5);
    let f1 = caches.iter().find(|c| c.space == "F1").unwrap();
    assert!(f1.entries.is_empty());
}

#[test]
fn the_car_drives_into_a_forward_bay_in_one_run() {
    let sc = load();
    let mut ctrl = TwoStageController::paper_unoptimised();
    let mut kernel = KernelRoutes::new(&sc).unwrap();
    let r = simulate(&sc, &mut ctrl, &mut kernel, &unguarded(&sc));
    println!(
        "{:?} {:?} N_g {} D {:.2} err {:.4} m {:.3} deg",
        r.outcome, r.space, r.gear_changes, r.length_m, r.final_error_m, r.final_error_deg
    );
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    let space = sc.space(r.space.as_deref().unwrap()).unwrap();
    assert_eq!(space.entry, Entry::Forward);
    assert_eq!(r.gear_changes, 1, "one forward run");
    assert_eq!(r.collisions, 0);
    assert_eq!(r.touching_motions, 0);
    assert!(r.final_error_m <= 0.1 && r.final_error_deg <= 2.0);
}

/// F1 has no ready-for-parking region, so the net cannot reach it; the kernel offers a
/// connection straight to PG_F1 found by hybrid A*.
#[test]
fn a_bay_no_manoeuvre_enters_gets_a_connection_to_its_goal() {
    let sc = load();
    let caches = space_caches(&sc);
    let mut k = KernelRoutes::new(&sc).unwrap();
    let occ: BTreeMap<String, bool> = sc
        .spaces
        .iter()
        .map(|s| (s.id.clone(), s.occupied))
        .collect();
    let paper = k.routes(&sc, sc.start, &occ);
    assert!(paper.iter().all(|r| r.space != "F1"));
    let conn = k.connect_routes(
        &sc,
        &sc.world(),
        &caches,
        sc.start,
        &occ,
        ConnectScope::Unreachable,
    );
    let f1: Vec<_> = conn.iter().filter(|r| r.space == "F1").collect();
    assert_eq!(f1.len(), 1, "{conn:?}");
    assert_eq!(f1[0].transitions, vec!["connect_F1".to_string()]);
    let lead = f1[0].lead.as_ref().unwrap();
    assert!(lead.manoeuvre.is_none(), "straight to PG_F1");
    let goal = sc.space("F1").unwrap().goal_pose(&sc.vehicle);
    let end = lead.path.end().unwrap();
    assert!((end.position() - goal.position()).length() < 1e-6);
}

/// Movie 3 across space types: the forward bay the car heads for is taken while it
/// drives; it re-plans to another space without touching anything.
#[test]
fn the_target_bay_taken_while_driving_makes_it_replan() {
    let sc = load();
    let first = {
        let mut ctrl = TwoStageController::paper_unoptimised();
        let mut kernel = KernelRoutes::new(&sc).unwrap();
        simulate(&sc, &mut ctrl, &mut kernel, &unguarded(&sc))
    };
    let target = first.space.clone().unwrap();
    let mut sc2 = sc.clone();
    sc2.events.push(Event {
        at_s: 4.0,
        kind: EventKind::Occupy(target.clone()),
    });
    let mut ctrl = TwoStageController::paper_unoptimised();
    let mut kernel = KernelRoutes::new(&sc2).unwrap();
    let r = simulate(&sc2, &mut ctrl, &mut kernel, &unguarded(&sc2));
    println!(
        "{target} taken: {:?} {:?} re-plans {}",
        r.outcome, r.space, r.replans
    );
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_ne!(r.space.as_deref(), Some(target.as_str()));
    assert_eq!(r.replans, 1);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.touching_motions, 0);
}
