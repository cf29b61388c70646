//! Must-show of issue 5: GA tuning of the two-stage controller's membership
//! functions on the paper's case (20, 30, -50 deg) -> (50, 70, 60 deg), forward,
//! lowers Eq. 17's E and the tuned controller still parks at the goal.
//!
//! A small GA keeps the test quick (population 12, 10 generations, seed 1):
//! E falls from 397.84 to 326.66 (figures printed with `--nocapture`). The
//! paper's setting (population 20, 50 generations) is what `autopark tune` runs
//! by default and what `benches/tuning.rs` times.

use autopark::control::tuning::{tune, TuningCase, TuningOptions};
use autopark::control::{seek_goal, DriveOptions, StepRecord, TwoStageController};
use autopark::model::path::Gear;
use autopark::model::vehicle::{Pose, Vehicle};
use genetic::GaConfig;

fn paper_case() -> TuningCase {
    TuningCase {
        start: Pose::new(20.0, 30.0, (-50f64).to_radians()),
        goal: Pose::new(50.0, 70.0, 60f64.to_radians()),
        gear: Gear::Forward,
    }
}

/// Eq. 17 written out again from the records, independently of `objective_e`:
/// `sum_i d_e,i^2 / |goal - start|^2 + theta_e,i^2 / (theta_G - theta_0)^2` over
/// the steps that move the car.
fn eq17(steps: &[StepRecord], d0: f64, bearing0: f64) -> f64 {
    steps
        .iter()
        .filter(|s| s.v_mps != 0.0)
        .map(|s| (s.d_e_m / d0).powi(2) + (s.theta_e_rad / bearing0).powi(2))
        .sum()
}

fn drive(ctrl: &TwoStageController, case: &TuningCase) -> autopark::control::Run {
    seek_goal(
        &mut ctrl.clone(),
        &Vehicle::camry(),
        case.start,
        case.goal,
        case.gear,
        &DriveOptions::default(),
    )
    .unwrap()
}

#[test]
fn tuning_lowers_e_on_the_paper_case_and_still_parks() {
    let case = paper_case();
    let vehicle = Vehicle::camry();
    let base = TwoStageController::paper_unoptimised();

    // The normalisers of Eq. 17 by hand: a 30-40-50 triangle, and the bearing
    // atan2(40, 30) = 53.130 deg seen from a heading of -50 deg.
    let d0 = 50.0;
    let bearing0 = 40f64.atan2(30.0) + 50f64.to_radians();
    assert!((bearing0.to_degrees() - 103.130_102).abs() < 1e-5);
    let run0 = drive(&base, &case);
    assert!((run0.steps[0].d_e_m - d0).abs() < 1e-12);
    assert!((run0.steps[0].u1_rad - bearing0).abs() < 1e-12);
    assert!(run0.reached);

    let opts = TuningOptions {
        ga: GaConfig {
            population: 12,
            generations: 10,
            seed: 1,
            mutation_rate: 0.1,
            ..GaConfig::default()
        },
        ..TuningOptions::default()
    };
    let out = tune(&base, &vehicle, &[case], &opts).unwrap();
    println!(
        "E before {:.3}, after {:.3}; final errors before {:.3} m / {:.3} deg, after {:.3} m / {:.3} deg",
        out.before.e,
        out.after.e,
        out.before.cases[0].final_distance_m,
        out.before.cases[0].final_heading_error_rad.to_degrees(),
        out.after.cases[0].final_distance_m,
        out.after.cases[0].final_heading_error_rad.to_degrees()
    );
    // E before is Eq. 17 of the base run (no penalty: it reached the goal).
    assert!((out.before.e - eq17(&run0.steps, d0, bearing0)).abs() < 1e-9 * out.before.e);
    assert!((out.before.e - 397.84).abs() < 0.01, "{}", out.before.e);
    // Tuning helps.
    assert!(
        out.after.e < out.before.e,
        "{} !< {}",
        out.after.e,
        out.before.e
    );

    // The tuned controller, as the CLI writes and loads it, drives the case again:
    // it reaches the goal within 0.5 m and 5 deg, and its E is the one reported.
    let reloaded = TwoStageController::from_fll(&out.controller.to_fll()).unwrap();
    let run1 = drive(&reloaded, &case);
    assert!(run1.reached);
    assert!(run1.final_distance_m < 0.5, "{}", run1.final_distance_m);
    assert!(run1.final_heading_error_rad.to_degrees() < 5.0);
    assert!((eq17(&run1.steps, d0, bearing0) - out.after.e).abs() < 1e-6 * out.after.e);

    // Elitism: the best fitness (1/E) never falls, and ends at 1/E_after.
    assert_eq!(out.history.len(), 10);
    for w in out.history.windows(2) {
        assert!(w[1].best >= w[0].best);
    }
    let last = out.history.last().unwrap();
    assert!((last.best - 1.0 / out.after.e).abs() < 1e-12);
}
