//! Issue #18's target on the realistic car: paper-lot with a random start, half the spaces
//! taken at random and events (`--random-start --random-occupancy 0.5 --events-rate 0.3`),
//! the guard off, 1,000 runs: 0 contacts and at least 97 % parked within 0.1 m / 2 deg.
//!
//! The car is `scenarios/paper-lot-park-sensors.toml`: `paper-lot-real-car.toml` (the
//! realistic plant, the 0.2 curvature reserve, 0.2 m from parked cars, the tuned
//! controller) whose car also sees mapped spaces relative to itself within 5 m and
//! estimates its localisation bias from them (`sim::slot_localiser`). The same batch
//! without the sensors (the real-car file itself) must park clearly fewer: the bias it
//! cannot see is what the sensors remove. The harsh car with the sensors is printed as a
//! figure, not asserted.
//!
//! Release only (about a minute there): `.ci/run` runs
//! `cargo test --release -p autopark --test park_sensors_release -- --nocapture`.
#![cfg(not(debug_assertions))]

use autopark::control::TwoStageController;
use autopark::io::run_record::Outcome;
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::sim::batch::{run_batch, wilson_95, BatchConfig, BatchRow};
use std::path::Path;

fn repo(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

fn scenario(rel: &str) -> Scenario {
    let path = repo(rel);
    let text = std::fs::read_to_string(&path).expect("readable scenario file");
    autopark::io::scenario_toml::parse(&text, &path.display().to_string())
        .expect("shipped scenario")
}

fn tuned() -> TwoStageController {
    let text = std::fs::read_to_string(repo("controllers/tuned-realistic.fll"))
        .expect("shipped controller");
    TwoStageController::from_fll(&text).expect("valid FLL")
}

/// (parked, runs with contact, guard stops) of the 1,000-run batch on `plant`.
fn batch(sc: &Scenario, plant: PlantParams) -> (usize, usize, usize) {
    let cfg = BatchConfig {
        runs: 1000,
        seed: 0,
        plant: Some(plant),
        guard: false,
        random_start: true,
        random_occupancy: Some(0.5),
        events_rate: 0.3,
        ..BatchConfig::default()
    };
    let rows: Vec<BatchRow> = run_batch(sc, &cfg, &tuned(), &|| ())
        .expect("valid config")
        .0;
    assert_eq!(rows.len(), 1000);
    (
        rows.iter().filter(|r| r.outcome == Outcome::Parked).count(),
        rows.iter().filter(|r| r.collisions > 0).count(),
        rows.iter().map(|r| r.guard_stops).sum(),
    )
}

fn show(name: &str, (parked, touched, stops): (usize, usize, usize)) {
    let (lo, hi) = wilson_95(parked, 1000);
    println!(
        "{name}: parked {parked}/1000 ({:.1} %, 95 % Wilson {:.1}-{:.1} %), runs with contact {touched}, guard stops {stops}",
        parked as f64 / 10.0,
        lo * 100.0,
        hi * 100.0
    );
}

#[test]
fn with_park_sensors_the_realistic_car_parks_97_percent_untouched() {
    let sc = scenario("scenarios/paper-lot-park-sensors.toml");
    assert!(
        sc.plant.slot_range_m > 0.0,
        "the scenario's car has park sensors"
    );
    let with = batch(&sc, sc.plant);
    show("realistic, park sensors", with);
    let mut without = sc.plant;
    without.slot_range_m = 0.0;
    let without = batch(&sc, without);
    show("realistic, no park sensors", without);
    let mut harsh = PlantParams::harsh();
    harsh.slot_range_m = sc.plant.slot_range_m;
    show("harsh, park sensors (a figure)", batch(&sc, harsh));

    assert_eq!(with.1, 0, "runs with contact, guard off");
    assert_eq!(with.2, 0, "the guard is off");
    assert!(with.0 >= 970, "parked {} of 1000, target 970", with.0);
    // Measured: 980 against 779. Without the sensors the bias alone leaves ~20 % of the
    // runs more than 0.1 m from the goal.
    assert!(
        without.0 + 100 < with.0,
        "the sensors must be what parks: {} without, {} with",
        without.0,
        with.0
    );
}
