//! The whole loop on the shipped movie scenarios.

use autopark::control::TwoStageController;
use autopark::io::run_record::{Outcome, RunRecord};
use autopark::kernel::routes::KernelRoutes;
use autopark::model::scenario::Scenario;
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

fn load(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .unwrap()
}

fn run(name: &str) -> RunRecord {
    let sc = load(name);
    let mut ctrl = TwoStageController::paper_unoptimised();
    let mut kernel = KernelRoutes::new(&sc).unwrap();
    let r = simulate(&sc, &mut ctrl, &mut kernel, &unguarded(&sc));
    println!(
        "{name}: {:?} {} space {:?} replans {} gears {} len {:.1} coll {} err {:.3} m {:.2} deg wall {:.0} ms events {:?}",
        r.outcome, r.reason, r.space, r.replans, r.gear_changes, r.length_m, r.collisions, r.final_error_m, r.final_error_deg, r.wall_ms,
        r.events.iter().map(|e| format!("{:.1}:{}:{}", e.t, e.kind, e.detail)).collect::<Vec<_>>()
    );
    r
}

fn check_no_contact(r: &RunRecord) {
    assert_eq!(r.collisions, 0, "{:?}", r.events);
    assert_eq!(r.touching_motions, 0);
}

#[test]
fn movie1_parks_in_the_planned_space_without_replanning() {
    let r = run("movie1-no-obstacle.toml");
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.replans, 0);
    assert_eq!(r.plans.len(), 1);
    assert_eq!(r.space.as_deref(), Some(r.plans[0].space.as_str()));
    assert!(r.final_error_m <= 0.1 && r.final_error_deg <= 2.0);
    check_no_contact(&r);
}

#[test]
fn movie2_never_targets_the_occupied_space() {
    let r = run("movie2-space-occupied-at-start.toml");
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert!(r.plans.iter().all(|p| p.space != "S5"));
    assert_ne!(r.space.as_deref(), Some("S5"));
    check_no_contact(&r);
}

#[test]
fn movie3_replans_once_and_parks_elsewhere() {
    let r = run("movie3-space-taken-while-driving.toml");
    assert_eq!(
        r.plans[0].space, "S5",
        "movie 3 assumes the first plan targets S5"
    );
    assert_eq!(r.replans, 1);
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_ne!(r.space.as_deref(), Some("S5"));
    assert!(r
        .events
        .iter()
        .any(|e| e.kind == "occupy" && (e.t - 8.0).abs() < 0.06));
    check_no_contact(&r);
}

#[test]
fn same_seed_same_run_json() {
    let strip = |mut r: RunRecord| {
        r.wall_ms = 0.0;
        for p in &mut r.plans {
            p.plan_ms = 0.0;
        }
        serde_json::to_string(&r).unwrap()
    };
    let a = strip(run("movie3-space-taken-while-driving.toml"));
    let b = strip(run("movie3-space-taken-while-driving.toml"));
    assert_eq!(a, b);
}

#[test]
fn paper_lot_parks() {
    let r = run("paper-lot.toml");
    assert_eq!(r.outcome, Outcome::Parked);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.touching_motions, 0);
}

#[test]
fn mixed_lot_bays_have_ready_regions_and_movie3_crosses_space_types() {
    use autopark::manoeuvre::regions::{region_map, Grid};
    use autopark::model::settings::Family;
    use autopark::model::space::SpaceKind;
    let sc = load("mixed-lot.toml");
    let grid = Grid {
        step_m: 0.5,
        ..Grid::default()
    };
    for id in ["B1", "A1"] {
        let c = region_map(&sc, sc.space(id).unwrap(), Family::Arcs, &grid).counts();
        assert!(c[1] > 0, "{id}: {c:?}");
    }
    let r = run("mixed-lot.toml");
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    check_no_contact(&r);
    let r = run("mixed-movie3-bay-taken.toml");
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.replans, 1);
    check_no_contact(&r);
    let kind = |id: &str| sc.space(id).unwrap().kind;
    assert_eq!(kind(&r.plans[0].space), SpaceKind::Perpendicular);
    let last = r.space.clone().unwrap();
    assert_ne!(
        kind(&last),
        SpaceKind::Perpendicular,
        "re-planned to {last}"
    );
    assert!(r.final_error_m <= 0.1 && r.final_error_deg <= 2.0);
}
