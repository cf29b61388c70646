//! One two-stage evaluation of the paper-unoptimised controller (both stages,
//! exact centroid), and one full steering decision (Eqs. 12-15 + both stages).

use autopark::control::TwoStageController;
use autopark::model::path::Gear;
use autopark::model::vehicle::Pose;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut ctrl = TwoStageController::paper_unoptimised();
    let mut k = 0u32;
    c.bench_function("two-stage evaluation (u1, u2, d_e) -> phi", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let u1 = -170.0 + f64::from(k % 340);
            let u2 = 150.0 - f64::from(k.wrapping_mul(7) % 300);
            let d = f64::from(k % 40) * 0.5;
            black_box(
                ctrl.evaluate_deg(black_box(u1), black_box(u2), black_box(d))
                    .map(|o| o.phi_deg),
            )
        })
    });
    let car = Pose::new(3.0, 1.0, 0.2);
    let goal = Pose::new(0.0, 0.0, 0.0);
    c.bench_function("steer in reverse (pose, goal) -> phi", |b| {
        b.iter(|| {
            black_box(
                ctrl.steer(black_box(car), black_box(goal), Gear::Reverse)
                    .map(|s| s.phi_rad),
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
