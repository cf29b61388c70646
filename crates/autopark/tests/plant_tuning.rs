//! Tuning under the realistic car (Eqs. 16-18 with a tracking objective): the tuned
//! controller beats the untuned one on variations it was not tuned on.
//!
//! Release only (about 10 s there, minutes at the test profile's opt-level 1):
//! `.ci/run` runs `cargo test --release -p autopark --test plant_tuning`.
#![cfg(not(debug_assertions))]

use autopark::control::tuning::{tune_by, TuningOptions};
use autopark::control::{SteeringLaw, TwoStageController};
use autopark::sim::track_bench::{BenchConfig, TrackingObjective};

#[test]
fn tuned_on_four_variations_it_tracks_better_on_four_others() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-lot-real-car.toml");
    let sc = autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .expect("shipped scenario");
    let cfg = BenchConfig {
        runs: 8,
        seed: 1,
        plant: sc.plant,
        laws: vec![SteeringLaw::FuzzyFf],
        random_start: true,
        random_occupancy: Some(0.5),
    };
    let train = TrackingObjective::new(&sc, &cfg, 0, 4);
    let held = TrackingObjective::new(&sc, &cfg, 4, 4);
    assert_eq!((train.len(), held.len()), (4, 4));
    let base = TwoStageController::paper_unoptimised();
    let mut opts = TuningOptions::default();
    opts.ga.population = 6;
    opts.ga.generations = 4;
    opts.ga.seed = 1;
    let cost = |c: &TwoStageController| train.cost(c);
    let out = tune_by(&base, &cost, &opts).expect("tuning runs");
    let before = held.cost(&base).expect("held out").e;
    let after = held.cost(&out.controller).expect("held out").e;
    println!(
        "tuned on {} -> {}; held out {before} -> {after}",
        out.before.e, out.after.e
    );
    // Measured: tuned on 114.1 -> 71.6, held out 87.0 -> 62.2.
    assert!(out.after.e < out.before.e);
    assert!(after < 0.9 * before, "held out: {before} -> {after}");
}
