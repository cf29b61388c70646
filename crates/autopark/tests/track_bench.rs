//! The steering-law bench: the same plans driven by each law on the same car.

mod common;

use autopark::control::{SteeringLaw, TwoStageController};
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::sim::track_bench::{run_bench, summarise_bench, BenchConfig, LawSummary};

/// The shipped lot with the 0.2 curvature reserve the realistic car is driven with.
fn lot() -> Scenario {
    let mut sc = common::paper_lot();
    sc.set_curvature_reserve(0.2);
    sc
}

fn bench(plant: PlantParams, runs: usize) -> Vec<LawSummary> {
    let laws = vec![SteeringLaw::FuzzyFf, SteeringLaw::Ff];
    let cfg = BenchConfig {
        runs,
        seed: 1,
        plant,
        laws: laws.clone(),
        random_start: true,
        random_occupancy: Some(0.5),
    };
    let ctrl = TwoStageController::paper_unoptimised();
    let rows = run_bench(&lot(), &cfg, &ctrl, &|| ()).expect("valid config");
    assert_eq!(rows.len(), runs * laws.len());
    summarise_bench(&rows, &laws)
}

/// On the planner's own car the paths are exact for Eq. 1: feed-forward alone follows
/// them to within the sampling (millimetres) and parks, and so does fuzzy + ff, whose
/// correction is zero on the path.
#[test]
fn on_the_ideal_car_feed_forward_tracks_exactly() {
    for row in bench(PlantParams::ideal(), 4) {
        assert!(row.runs > 0);
        assert_eq!(row.parked, row.runs, "{row:?}");
        assert!(
            row.lateral_m[2] < 0.01,
            "{:?}: max {}",
            row.law,
            row.lateral_m[2]
        );
        assert_eq!(row.guard_stops, 0);
    }
}

/// On the realistic car feed-forward alone drifts (weaker steering, longer wheelbase,
/// noise); the fuzzy feedback holds the car closer to the path. Measured on 100
/// variations: lateral p95 0.078 m against 0.282 m.
#[test]
fn on_the_realistic_car_fuzzy_feedback_halves_the_lateral_deviation() {
    let rows = bench(PlantParams::realistic(), 6);
    let (fuzzy, ff) = (&rows[0], &rows[1]);
    println!("{fuzzy:?}\n{ff:?}");
    assert!(fuzzy.runs >= 4);
    assert!(
        2.0 * fuzzy.lateral_m[1] < ff.lateral_m[1],
        "p95: fuzzy-ff {} vs ff {}",
        fuzzy.lateral_m[1],
        ff.lateral_m[1]
    );
}
