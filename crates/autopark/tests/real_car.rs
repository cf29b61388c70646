//! The controller must earn the parking on a car that is not the planner's model: on the
//! realistic plant (rate-limited, lagging steering and speed, 3 % longer wheelbase, 5 %
//! weaker steering, noisy and biased localisation), with the safety guard off and the
//! planner's 20 % curvature reserve, the paper's fuzzy feedback on top of curvature
//! feed-forward parks as often and touches less than feed-forward alone on the same
//! seeds (paper-lot's 0.1 m parked-car margin, where a drift shows as contact).
//!
//! Feed-forward alone is also what the fuzzy-with-feed-forward law reduces to when the
//! fuzzy controller always answers 0 (its correction is its answer for the car minus its
//! answer for the reference), so this test fails if the fuzzy controller is removed or
//! silenced. The README's closed-loop table (paper-lot-real-car, 200 runs with events):
//! 0 runs with contact against 15.

mod common;

use autopark::control::{SteeringLaw, TwoStageController};
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::sim::batch::{run_batch, BatchConfig, BatchRow};

/// The shipped lot with the 0.2 curvature reserve the realistic car is driven with.
fn lot() -> Scenario {
    let mut sc = common::paper_lot();
    sc.set_curvature_reserve(0.2);
    sc
}

fn batch(law: SteeringLaw) -> Vec<BatchRow> {
    let cfg = BatchConfig {
        runs: 24,
        seed: 5,
        plant: Some(PlantParams::realistic()),
        law: Some(law),
        guard: false,
        random_start: true,
        random_occupancy: Some(0.5),
        ..BatchConfig::default()
    };
    let ctrl = TwoStageController::paper_unoptimised();
    run_batch(&lot(), &cfg, &ctrl, &|| ())
        .expect("valid config")
        .0
}

#[test]
fn fuzzy_feedback_beats_feed_forward_alone_on_the_realistic_car() {
    let score = |rows: &[BatchRow]| {
        let parked = rows
            .iter()
            .filter(|r| r.outcome == autopark::io::run_record::Outcome::Parked)
            .count();
        let touched = rows.iter().filter(|r| r.collisions > 0).count();
        assert!(rows.iter().all(|r| r.guard_stops == 0), "the guard is off");
        (parked, touched)
    };
    let fuzzy = score(&batch(SteeringLaw::FuzzyFf));
    let ff = score(&batch(SteeringLaw::Ff));
    println!("fuzzy-ff (parked, runs with contact) {fuzzy:?}, ff {ff:?}");
    // Measured: fuzzy-ff (18, 0), ff (18, 4).
    assert!(fuzzy.0 >= ff.0, "parked: fuzzy-ff {fuzzy:?} vs ff {ff:?}");
    assert!(
        fuzzy.1 < ff.1,
        "runs with contact: fuzzy-ff {fuzzy:?} vs ff {ff:?}"
    );
    assert_eq!(fuzzy.1, 0, "fuzzy-ff touched in {} runs", fuzzy.1);
}
