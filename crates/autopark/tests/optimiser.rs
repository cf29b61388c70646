//! The GA path optimiser on the shipped lot.

use autopark::collision::{Margins, ValidityChecker};
use autopark::manoeuvre::cache::space_caches;
use autopark::model::scenario::Scenario;
use autopark::planning::optimiser::{Optimiser, OptimiserConfig};
use autopark::planning::route::RouteSpec;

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

fn direct_routes(sc: &Scenario) -> Vec<RouteSpec> {
    sc.spaces
        .iter()
        .filter(|s| !s.occupied)
        .map(|s| RouteSpec {
            space: s.id.clone(),
            transitions: vec![],
            waypoints: vec![],
            lead: None,
        })
        .collect()
}

#[test]
fn plans_a_collision_free_path_to_a_free_space() {
    let sc = load("paper-lot.toml");
    let world = sc.world();
    let caches = space_caches(&sc);
    let opt = Optimiser::new(&sc.vehicle, &sc.margins, &world, &caches);
    let routes = direct_routes(&sc);
    let t = std::time::Instant::now();
    let plan = opt
        .optimise(sc.start, &routes, &OptimiserConfig::from_scenario(&sc))
        .unwrap();
    println!(
        "plan {} in {:?}: D {:.2} Ng {} phi {:.2} fitness {:.3}",
        plan.space,
        t.elapsed(),
        plan.objectives.length_m,
        plan.objectives.gear_changes,
        plan.objectives.steer_sum_rad,
        plan.fitness
    );
    assert!(sc.space(&plan.space).is_some_and(|s| !s.occupied));
    ValidityChecker::new(&sc.vehicle, &world, sc.margins)
        .check_path(&plan.path)
        .unwrap();
    ValidityChecker::new(&sc.vehicle, &world, Margins::ZERO)
        .check_path(&plan.path)
        .unwrap();
    assert!(plan.path.max_abs_kappa() <= sc.vehicle.kappa_max() + 1e-9);
    assert_eq!(plan.history.len(), 50);
}
