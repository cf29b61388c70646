//! Engine overhead: 50 generations x population 20 (the paper's defaults) on
//! fitnesses that cost almost nothing, so the time measured is the engine's.

use criterion::{criterion_group, criterion_main, Criterion};
use genetic::{
    BinaryCrossover, BinaryLayout, BinarySpace, Bounds, Coding, Field, Ga, GaConfig, RealSpace,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let config = GaConfig {
        population: 20,
        generations: 50,
        seed: 7,
        ..GaConfig::default()
    };
    let onemax = match BinaryLayout::new(vec![Field::Integer { bits: 30 }], Coding::Binary) {
        Ok(layout) => BinarySpace::new(layout, BinaryCrossover::OnePoint),
        Err(e) => panic!("layout: {e}"),
    };
    let ga_bin = match Ga::new(onemax, config.clone()) {
        Ok(ga) => ga,
        Err(e) => panic!("config: {e}"),
    };
    c.bench_function("onemax30_pop20_gen50", |b| {
        b.iter(|| {
            ga_bin
                .run(|g: &Vec<bool>| g.iter().filter(|&&x| x).count() as f64)
                .map(|o| black_box(o.best.fitness))
        })
    });

    let sphere = match Bounds::new(-10.0, 10.0).and_then(|b| RealSpace::new(vec![b; 5])) {
        Ok(s) => s,
        Err(e) => panic!("space: {e}"),
    };
    let ga_real = match Ga::new(sphere, config) {
        Ok(ga) => ga,
        Err(e) => panic!("config: {e}"),
    };
    c.bench_function("sphere5_pop20_gen50", |b| {
        b.iter(|| {
            ga_real
                .run(|g: &Vec<f64>| 1.0 / (1.0 + g.iter().map(|x| x * x).sum::<f64>()))
                .map(|o| black_box(o.best.fitness))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
