//! Issue-5 behaviour of the path optimiser on the shipped lot (docs/design.md §4.7, paper Figs. 25-28).

use autopark::collision::{Margins, ValidityChecker};
use autopark::kernel::routes::KernelRoutes;
use autopark::manoeuvre::cache::{space_caches, SpaceCache};
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;
use autopark::planning::optimiser::{Optimiser, OptimiserConfig, Plan};
use autopark::planning::route::RouteSource;
use autopark::planning::route::RouteSpec;
use std::collections::BTreeMap;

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

fn occupancy(sc: &Scenario) -> BTreeMap<String, bool> {
    sc.spaces
        .iter()
        .map(|s| (s.id.clone(), s.occupied))
        .collect()
}

fn plan_with(
    sc: &Scenario,
    caches: &[SpaceCache],
    start: Pose,
    routes: &[RouteSpec],
    weights: [f64; 3],
) -> Plan {
    let world = sc.world();
    let opt = Optimiser::new(&sc.vehicle, &sc.margins, &world, caches);
    let mut cfg = OptimiserConfig::from_scenario(sc);
    cfg.weights = weights;
    let plan = opt.optimise(start, routes, &cfg).unwrap();
    // Every plan re-checks clear of every margin, without contact, within kappa_max.
    ValidityChecker::new(&sc.vehicle, &world, sc.margins)
        .check_path(&plan.path)
        .unwrap();
    ValidityChecker::new(&sc.vehicle, &world, Margins::ZERO)
        .check_path(&plan.path)
        .unwrap();
    assert!(plan.path.max_abs_kappa() <= sc.vehicle.kappa_max() + 1e-9);
    plan
}

#[test]
fn kernel_routes_then_ga_weights_and_a_taken_space() {
    let sc = load("paper-lot.toml");
    let caches = space_caches(&sc);
    let mut kernel = KernelRoutes::new(&sc).unwrap();
    let routes = kernel.routes(&sc, sc.start, &occupancy(&sc));
    assert!(!routes.is_empty());
    let equal = plan_with(&sc, &caches, sc.start, &routes, [1.0, 1.0, 1.0]);
    assert!(sc.space(&equal.space).is_some_and(|s| !s.occupied));
    // Emphasising N_g (the paper's Fig. 26) never gives more gear runs; weighted ten
    // times it changes the choice here: S5 with N_g 3 becomes S4 with N_g 2, a longer
    // path (measured: 19.07 m and 37.34 m).
    let gears = plan_with(&sc, &caches, sc.start, &routes, [1.0, 4.0, 1.0]);
    assert!(gears.objectives.gear_changes <= equal.objectives.gear_changes);
    let tenfold = plan_with(&sc, &caches, sc.start, &routes, [1.0, 10.0, 1.0]);
    assert_eq!(
        (equal.space.as_str(), equal.objectives.gear_changes),
        ("S5", 3)
    );
    assert_eq!(
        (tenfold.space.as_str(), tenfold.objectives.gear_changes),
        ("S4", 2)
    );
    assert!(tenfold.objectives.length_m > equal.objectives.length_m);
    // With the chosen (nearest) space taken, the kernel and the GA go to another one.
    let mut taken = sc.clone();
    if let Some(s) = taken.spaces.iter_mut().find(|s| s.id == equal.space) {
        s.occupied = true;
    }
    let mut kernel = KernelRoutes::new(&taken).unwrap();
    let routes = kernel.routes(&taken, taken.start, &occupancy(&taken));
    assert!(routes.iter().all(|r| r.space != equal.space));
    let other = plan_with(
        &taken,
        &space_caches(&taken),
        taken.start,
        &routes,
        [1.0, 1.0, 1.0],
    );
    assert_ne!(other.space, equal.space);
    println!(
        "equal weights: {} D {:.2} N_g {}; N_g x4: {} N_g {}; {} taken: {}",
        equal.space,
        equal.objectives.length_m,
        equal.objectives.gear_changes,
        gears.space,
        gears.objectives.gear_changes,
        equal.space,
        other.space
    );
}

/// A start inside a space's ready-for-parking region from which one manoeuvre (a single
/// reverse run) parks: the paper's Figs. 27-28, one gear change.
#[test]
fn from_inside_region_one_the_plan_is_one_reverse_run() {
    let sc = load("paper-lot.toml");
    let caches = space_caches(&sc);
    // S4: the space the car ends up facing is open (the lot's east end), so the car can
    // swing its nose out there and enter in one reverse run. (For reverse parking it is
    // the neighbour ahead of the parked car that limits a single manoeuvre.)
    let cache = caches.iter().find(|c| c.space == "S4").unwrap();
    let (start, _) = cache
        .entries
        .iter()
        .find(|(_, p)| p.gear_runs() == 1)
        .expect("a one-run start of S4");
    let routes = vec![RouteSpec {
        space: "S4".into(),
        transitions: vec!["park_S4".into()],
        waypoints: vec![],
        lead: None,
    }];
    let plan = plan_with(&sc, &caches, *start, &routes, [1.0, 1.0, 1.0]);
    assert_eq!(plan.space, "S4");
    assert_eq!(
        plan.objectives.gear_changes, 1,
        "D {:.2}",
        plan.objectives.length_m
    );
}

/// Beside S2, between two parked cars, the plan enters with the arcs family; the number of
/// gear changes it takes is measured here (two: reverse in, one forward correction).
#[test]
fn beside_a_space_between_parked_cars_the_arcs_family_enters() {
    let sc = load("paper-lot.toml");
    let caches = space_caches(&sc);
    let start = Pose::new(14.5, 4.0, 0.0);
    let routes = vec![RouteSpec {
        space: "S2".into(),
        transitions: vec!["park_S2".into()],
        waypoints: vec![],
        lead: None,
    }];
    let plan = plan_with(&sc, &caches, start, &routes, [1.0, 1.0, 1.0]);
    assert_eq!(plan.space, "S2");
    let goal = sc.space("S2").unwrap().goal_pose(&sc.vehicle);
    assert!((plan.path.end().unwrap().position() - goal.position()).length() < 1e-6);
    println!(
        "S2 between parked cars: N_g {} D {:.2}",
        plan.objectives.gear_changes, plan.objectives.length_m
    );
    assert!(
        plan.objectives.gear_changes >= 2,
        "a 6.5 m space between parked cars needs a correction"
    );
    assert!(plan.objectives.gear_changes <= 4);
}
