//! The kernel's free-space connections (`connect_k`, hybrid A*): a car where no paper
//! move starts still gets routes from the Petri net, and the whole loop parks it.

use autopark::collision::ValidityChecker;
use autopark::control::TwoStageController;
use autopark::io::run_record::Outcome;
use autopark::kernel::routes::KernelRoutes;
use autopark::kernel::MoveKind;
use autopark::manoeuvre::cache::space_caches;
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;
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

/// Facing away from every space, in the middle of the aisle.
fn facing_away() -> Pose {
    Pose::new(12.0, 5.5, std::f64::consts::PI)
}

#[test]
fn off_the_aisle_the_net_gets_connections_from_off() {
    let sc = load("paper-lot.toml");
    let caches = space_caches(&sc);
    let world = sc.world();
    let mut k = KernelRoutes::new(&sc).unwrap();
    let pose = facing_away();
    assert!(k.is_off_aisle(pose));
    assert!(
        !k.is_off_aisle(sc.start),
        "the scenario's start is on the aisle"
    );
    let routes = k.connect_routes(
        &sc,
        &world,
        &caches,
        pose,
        &occupancy(&sc),
        ConnectScope::All,
    );
    assert!(!routes.is_empty());
    let net = k.kernel().lot().net();
    assert!(net.place_id("Off").is_some());
    let free: Vec<String> = k.kernel().free_spaces();
    for r in &routes {
        assert!(free.contains(&r.space), "{} is not free", r.space);
        let first = r.transitions.first().unwrap();
        assert_eq!(first, &format!("connect_{}", r.space));
        let lead = r.lead.as_ref().unwrap();
        // Ends in RFP_k with park_k following, or straight in PG_k.
        match &lead.manoeuvre {
            Some(m) => {
                assert_eq!(r.transitions.len(), 2);
                assert_eq!(r.transitions[1], format!("park_{}", r.space));
                let (a, b) = (lead.path.end().unwrap(), m.start().unwrap());
                assert!((a.position() - b.position()).length() < 1e-6);
            }
            None => assert_eq!(r.transitions.len(), 1),
        }
        let full = lead.full_path();
        let start = full.start().unwrap();
        assert!((start.position() - pose.position()).length() < 1e-9);
        let goal = sc.space(&r.space).unwrap().goal_pose(&sc.vehicle);
        assert!((full.end().unwrap().position() - goal.position()).length() < 1e-6);
        assert!(full.max_abs_kappa() <= sc.vehicle.kappa_max() + 1e-9);
        assert!(ValidityChecker::new(&sc.vehicle, &world, sc.margins)
            .check_path(&full)
            .is_ok());
    }
    // The connect transitions are in the side table with their kind.
    let connects = k
        .kernel()
        .lot()
        .transitions()
        .iter()
        .filter(|t| t.step.kind == MoveKind::Connect)
        .count();
    assert_eq!(connects, routes.len());
    // The recorded marking has the car in Off.
    let m = k.marking(&sc, pose, &occupancy(&sc));
    assert_eq!(m.get("Off"), Some(&1));
}

#[test]
fn a_taken_space_gets_no_connection() {
    let sc = load("paper-lot.toml");
    let caches = space_caches(&sc);
    let world = sc.world();
    let mut k = KernelRoutes::new(&sc).unwrap();
    let pose = facing_away();
    let all = k.connect_routes(
        &sc,
        &world,
        &caches,
        pose,
        &occupancy(&sc),
        ConnectScope::All,
    );
    let taken = all.first().unwrap().space.clone();
    let mut occ = occupancy(&sc);
    occ.insert(taken.clone(), true);
    let rest = k.connect_routes(&sc, &world, &caches, pose, &occ, ConnectScope::All);
    assert!(
        rest.iter().all(|r| r.space != taken),
        "{taken} still offered"
    );
}

#[test]
fn a_car_facing_away_parks_through_a_connection() {
    let mut sc = load("paper-lot.toml");
    sc.start = facing_away();
    let mut ctrl = TwoStageController::paper_unoptimised();
    let mut kernel = KernelRoutes::new(&sc).unwrap();
    let r = simulate(&sc, &mut ctrl, &mut kernel, &unguarded(&sc));
    println!(
        "{:?} {} {:?} route {:?} N_g {} D {:.2} err {:.3} m {:.2} deg plan {:.0} ms",
        r.outcome,
        r.reason,
        r.space,
        r.plans.first().map(|p| p.route.clone()),
        r.gear_changes,
        r.length_m,
        r.final_error_m,
        r.final_error_deg,
        r.plans.first().map_or(0.0, |p| p.plan_ms)
    );
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.touching_motions, 0);
    assert!(r.plans[0].route[0].starts_with("connect_"));
    assert!(r.final_error_m <= 0.1 && r.final_error_deg <= 2.0);
}

/// Across the aisle (heading 90 deg) and part-way out of a space: both need connections.
#[test]
fn across_the_aisle_and_part_way_out_of_a_space_park_too() {
    for start in [
        Pose::new(14.0, 4.5, std::f64::consts::FRAC_PI_2),
        // Nose 0.5 rad out of S4 towards the aisle, rear in the space.
        Pose::new(21.5, 1.9, 0.5),
    ] {
        let mut sc = load("paper-lot.toml");
        sc.start = start;
        let mut ctrl = TwoStageController::paper_unoptimised();
        let mut kernel = KernelRoutes::new(&sc).unwrap();
        assert!(kernel.is_off_aisle(start));
        let r = simulate(&sc, &mut ctrl, &mut kernel, &unguarded(&sc));
        println!(
            "{start:?}: {:?} {} {:?} route {:?} N_g {} D {:.2}",
            r.outcome,
            r.reason,
            r.space,
            r.plans.first().map(|p| p.route.clone()),
            r.gear_changes,
            r.length_m
        );
        assert_eq!(r.outcome, Outcome::Parked, "{start:?}: {}", r.reason);
        assert_eq!(r.collisions, 0);
        assert_eq!(r.touching_motions, 0);
        assert!(r.final_error_m <= 0.1 && r.final_error_deg <= 2.0);
    }
}

/// Regressions from batches (seed 0). Runs 44 and 59: only S2 free, or only S5-S7; the caches'
/// manoeuvres were checked against each space's neighbours, not the row across the aisle,
/// and a connection ending at such an entry was offered although its manoeuvre touched a
/// car across the aisle, so the plan failed. Entries are now checked in the world as it
/// stands.
#[test]
fn connections_end_only_at_entries_clear_in_the_world_as_it_stands() {
    use autopark::sim::batch::{run_one, BatchConfig, CacheStore, CacheStrategy};
    let base = load("paper-lot.toml");
    let cfg = BatchConfig {
        runs: 100,
        seed: 0,
        noise: Default::default(),
        plant: Some(autopark::model::plant::PlantParams::ideal()),
        law: None,
        guard: false,
        random_start: true,
        random_occupancy: Some(0.5),
        events_rate: 0.3,
        cache: CacheStrategy::default(),
        time_limit_s: None,
    };
    let kernel = autopark::kernel::Kernel::new(&base).ok();
    let store = CacheStore::new(&base, CacheStrategy::default());
    let ctrl = TwoStageController::paper_unoptimised();
    for index in [44, 59] {
        let row = run_one(&base, &cfg, index, &ctrl, &store, kernel.as_ref());
        assert_eq!(row.outcome, Outcome::Parked, "run {index}: {}", row.reason);
        assert_eq!(row.collisions, 0);
        assert_eq!(row.touching_motions, 0);
    }
    // Run 9554 of the 10000-run batch: tracking into S2 stopped 0.232 m from the goal,
    // and the car planned again from there (connect_S2 -> park_S2) and parked. Since
    // the start-slope join refuses a quintic that turns between its samples (session 4),
    // the GA's first plan differs and the car parks at the first try.
    let row = run_one(&base, &cfg, 9554, &ctrl, &store, kernel.as_ref());
    assert_eq!(row.outcome, Outcome::Parked, "{}", row.reason);
    assert!(row.reason.is_empty());
    assert!(row.replans <= 1, "{} re-plans", row.replans);
    assert_eq!(row.collisions, 0);
    assert!(row.final_error_m <= 0.1);
}

/// Starts anywhere in paper-lot with any heading (inside free spaces, across the aisle,
/// facing a wall), seeded; each clear of the margins. Every one parks without contact:
/// where no paper move starts, the kernel connects. 40 here; 300 of the same generator
/// (and 300 with starts in the aisle only) parked by hand in release, 0 contact steps.
#[test]
fn starts_anywhere_with_any_heading_park_without_contact() {
    use rand::{RngExt, SeedableRng};
    let base = load("paper-lot.toml");
    let caches = space_caches(&base);
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
    let mut n = 0;
    while n < 40 {
        let mut sc = base.clone();
        sc.start = Pose::new(
            rng.random_range(-6.0..32.0),
            rng.random_range(0.5..10.5),
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        );
        let fp = sc.vehicle.footprint(sc.start);
        if !sc.world().is_clear(&fp, &sc.margins) {
            continue;
        }
        n += 1;
        let mut ctrl = TwoStageController::paper_unoptimised();
        let mut k = KernelRoutes::new(&sc).unwrap();
        let r =
            autopark::sim::simulate_with_caches(&sc, &mut ctrl, &mut k, &unguarded(&sc), &caches);
        assert_eq!(r.outcome, Outcome::Parked, "{:?}: {}", sc.start, r.reason);
        assert_eq!(r.collisions, 0, "{:?}", sc.start);
        assert_eq!(r.touching_motions, 0);
    }
}

/// Margins: a start clear of the scenario's margins keeps them; a start closer than
/// them to something (here 0.2 m from the kerb, whose margin is 0.3 m) is planned with
/// margins capped at half its clearance, and the route says so.
#[test]
fn only_a_start_inside_the_margins_gets_smaller_ones() {
    let sc = load("paper-lot.toml");
    let caches = space_caches(&sc);
    let world = sc.world();
    let k = KernelRoutes::new(&sc).unwrap();
    let free = k.kernel().free_spaces();
    let wide = k.connections(&sc, &world, &caches, facing_away(), &free);
    assert!(!wide.is_empty());
    assert!(wide.iter().all(|(_, _, m)| m.is_none()));
    // S4's goal moved toward the kerb until the footprint is 0.2 m from it.
    let goal = sc.space("S4").unwrap().goal_pose(&sc.vehicle);
    let fp = sc.vehicle.footprint(goal);
    let to_kerb = world
        .slack(&fp, &autopark::collision::Margins::ZERO)
        .distance_m;
    let near = Pose::new(goal.x, goal.y - (to_kerb - 0.2), goal.theta);
    let tight = k.connections(&sc, &world, &caches, near, &free);
    assert!(!tight.is_empty(), "no connection from {near:?}");
    for (c, _, m) in &tight {
        let m = m.expect("smaller margins");
        assert!((m.kerb_m - 0.1).abs() < 1e-6, "{m:?}");
        assert!(m.parked_car_m <= sc.margins.parked_car_m);
        assert!(ValidityChecker::new(&sc.vehicle, &world, m)
            .check_path(&c.path)
            .is_ok());
    }
}
