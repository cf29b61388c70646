//! One full tuning run at the paper's setting (population 20, 50 generations) on
//! the paper's case (20, 30, -50 deg) -> (50, 70, 60 deg), forward. Target: under
//! 10 s on a 2-core machine (the GA evaluates a generation in parallel).

use autopark::control::tuning::{tune, TuningCase, TuningOptions};
use autopark::control::TwoStageController;
use autopark::model::path::Gear;
use autopark::model::vehicle::{Pose, Vehicle};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let base = TwoStageController::paper_unoptimised();
    let vehicle = Vehicle::camry();
    let case = TuningCase {
        start: Pose::new(20.0, 30.0, (-50f64).to_radians()),
        goal: Pose::new(50.0, 70.0, 60f64.to_radians()),
        gear: Gear::Forward,
    };
    let mut opts = TuningOptions::default();
    opts.ga.population = 20;
    opts.ga.generations = 50;
    opts.ga.seed = 1;
    let mut g = c.benchmark_group("tuning");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(20));
    g.bench_function("tune paper case, population 20, 50 generations", |b| {
        b.iter(|| {
            let out = tune(black_box(&base), &vehicle, &[case], &opts);
            black_box(out.map(|o| o.after.e))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
