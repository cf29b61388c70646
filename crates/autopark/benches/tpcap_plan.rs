//! TPCAP planning as the competition scores it: hybrid A*, smoothing QP, timing and the
//! time-optimal refinement (`sim::tpcap::plan_case`), per case, release, one core. The
//! three shipped cases are embedded; `TPCAP_DIR=folder` adds every `Case*.csv` there
//! (e.g. all 20 preliminary cases, fetched beside the project).

mod common;
use autopark::io::tpcap_csv::parse;
use autopark::sim::tpcap::{plan_case, tpcap_vehicle, SolveOptions};
use common::{CASE1, CASE2, CASE3};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let car = tpcap_vehicle();
    let opts = SolveOptions::default();
    let mut cases: Vec<(String, String)> = vec![
        ("case 1".into(), CASE1.into()),
        ("case 2".into(), CASE2.into()),
        ("case 3".into(), CASE3.into()),
    ];
    if let Ok(dir) = std::env::var("TPCAP_DIR") {
        cases.clear();
        for n in 1..=100 {
            let path = std::path::Path::new(&dir).join(format!("Case{n}.csv"));
            if let Ok(text) = std::fs::read_to_string(&path) {
                cases.push((format!("case {n}"), text));
            }
        }
    }
    let mut group = c.benchmark_group("TPCAP plan");
    group.sample_size(10);
    for (name, text) in &cases {
        let Ok(case) = parse(name, text) else {
            continue;
        };
        if plan_case(&case, &car, &opts).is_err() {
            eprintln!("{name}: no plan, not timed");
            continue;
        }
        group.bench_function(name.as_str(), |b| {
            b.iter(|| black_box(plan_case(&case, &car, &opts).map(|p| p.trajectory.points.len())))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
