//! Region map of one space at 0.1 m over 20 m x 8 m, per family, on one core.

use autopark::manoeuvre::regions::{region_map, Grid};
use autopark::model::settings::Family;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-single-space.toml");
    let sc = autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .expect("shipped scenario loads");
    let space = sc.space("S2").expect("S2 exists").clone();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("one-thread pool");
    let grid = Grid::default();
    let mut g = c.benchmark_group("region_map_20x8m_0.1m_one_core");
    g.sample_size(10);
    for family in [Family::Quintic, Family::Arcs] {
        g.bench_function(family.to_string(), |b| {
            b.iter(|| pool.install(|| region_map(&sc, &space, family, &grid)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
