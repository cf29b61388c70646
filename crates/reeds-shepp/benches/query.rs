//! One shortest-path query, the unit cost a sampling planner (hybrid A*, RRT*) pays per
//! edge or heuristic evaluation. Target: under 2 microseconds in release.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn queries(c: &mut Criterion) {
    // A typical parking manoeuvre: 6 m back and 2.5 m across, a quarter turn, r = 5.3 m.
    c.bench_function("shortest_path parking query", |b| {
        b.iter(|| {
            reeds_shepp::shortest_path(
                black_box((0.0, 0.0, 0.0)),
                black_box((-6.0, -2.5, 1.2)),
                black_box(5.3),
            )
        })
    });
    // A spread of 64 fixed queries, so that branch prediction does not flatter one case.
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let goals: Vec<(f64, f64, f64)> = (0..64)
        .map(|_| {
            (
                20.0 * next() - 10.0,
                20.0 * next() - 10.0,
                6.0 * next() - 3.0,
            )
        })
        .collect();
    c.bench_function("shortest_path 64 mixed queries (per batch)", |b| {
        b.iter(|| {
            for g in &goals {
                black_box(reeds_shepp::shortest_path(
                    (0.0, 0.0, 0.0),
                    black_box(*g),
                    2.0,
                ));
            }
        })
    });
}

criterion_group!(benches, queries);
criterion_main!(benches);
