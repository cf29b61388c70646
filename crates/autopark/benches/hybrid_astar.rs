//! Hybrid A* on the TPCAP preliminary cases (target for case 1: < 50 ms in release), and
//! on `scenarios/paper-single-space.toml` (start to space S2), the problem that
//! `scripts/ompl_rrtconnect.py` gives OMPL's RRTConnect for the ratio in the README.
//! Only the planning is timed: each case is parsed and moved to its local frame once.

use autopark::collision::Margins;
use autopark::io::tpcap_csv::parse;
use autopark::planning::hybrid_astar::{search, HybridOptions};
use autopark::sim::tpcap::tpcap_vehicle;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

mod common;
use common::{CASE1, CASE2, CASE3};

fn bench(c: &mut Criterion) {
    let car = tpcap_vehicle();
    let margins = Margins::uniform(0.1);
    let opts = HybridOptions::default();
    let mut group = c.benchmark_group("hybrid A*");
    group.sample_size(20);
    for (name, text) in [
        ("TPCAP case 1", CASE1),
        ("TPCAP case 2", CASE2),
        ("TPCAP case 3", CASE3),
    ] {
        let Ok(case) = parse(name, text) else {
            continue;
        };
        let Ok(local) = case.local(&car, 5.0) else {
            continue;
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    search(&local.world, &car, &margins, local.start, local.goal, &opts)
                        .map(|p| p.stats.expansions),
                )
            })
        });
    }
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-single-space.toml"
    );
    let text = std::fs::read_to_string(file).unwrap_or_default();
    match autopark::io::scenario_toml::parse(&text, file) {
        Ok(sc) => match sc.space("S2").map(|s| s.goal_pose(&sc.vehicle)) {
            Some(goal) => {
                let world = sc.world();
                group.bench_function("paper-single-space", |b| {
                    b.iter(|| {
                        black_box(
                            search(&world, &sc.vehicle, &sc.margins, sc.start, goal, &opts)
                                .map(|p| p.stats.expansions),
                        )
                    })
                });
            }
            None => eprintln!("{file}: no space S2, bench skipped"),
        },
        Err(e) => eprintln!("{e}: bench skipped"),
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
