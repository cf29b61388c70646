//! The arcs family enters standard 6.5 m spaces between parked cars.

use autopark::collision::{Margins, ValidityChecker};
use autopark::manoeuvre::arcs::ArcsPlanner;
use autopark::model::path::Gear;
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;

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

#[test]
fn arcs_enter_the_single_space_between_parked_cars() {
    let sc = load("paper-single-space.toml");
    let world = sc.world();
    let space = sc.space("S2").unwrap();
    let planner = ArcsPlanner::new(&sc.vehicle, &world, &sc.margins, space);
    let start = space.local_to_world(&sc.vehicle, Pose::new(9.0, 2.9, 0.0));
    let path = planner.plan(&world, start, space).unwrap();
    ValidityChecker::new(&sc.vehicle, &world, sc.margins)
        .check_path(&path)
        .unwrap();
    ValidityChecker::new(&sc.vehicle, &world, Margins::ZERO)
        .check_path(&path)
        .unwrap();
    assert!(path.max_abs_kappa() <= sc.vehicle.kappa_max() + 1e-9);
    let end = path.end().unwrap();
    let goal = space.goal_pose(&sc.vehicle);
    assert!((end.position() - goal.position()).length() < 1e-6);
    println!(
        "gear runs {} length {:.2} moves {}",
        path.gear_runs(),
        path.length_m(),
        planner.in_space_moves()
    );
    // The README's claim: reverse in, then one forward correction.
    let gears: Vec<_> = path.segments.iter().map(|s| s.gear).collect();
    assert_eq!(gears, [Gear::Reverse, Gear::Forward], "{gears:?}");
}
