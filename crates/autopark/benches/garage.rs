//! Garages of 10, 100 and 1,000 spaces (and 10,000 with `GARAGE_10K=1`): two rows of
//! parallel spaces along one aisle, 70 % taken (`sim::lot_gen`, seed 1). Measured apart:
//! the lot net (geometry, net, M0), and a whole run from the start to parked on the
//! ideal car (the kernel's routes, the candidate spaces' caches built lazily, the GA,
//! the drive), each iteration with an empty cache store.

use autopark::control::TwoStageController;
use autopark::io::scenario_toml;
use autopark::kernel::routes::KernelRoutes;
use autopark::manoeuvre::cache::LazyCaches;
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::sim::lot_gen::{garage, GarageSpec};
use autopark::sim::{simulate_with_caches, SimOptions};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

fn lot(spaces: usize) -> Scenario {
    let spec = GarageSpec {
        spaces_per_row: spaces / 2,
        ..GarageSpec::default()
    };
    let text = scenario_toml::to_text(&garage(&spec).expect("spec")).expect("toml");
    scenario_toml::parse(&text, "garage").expect("garage")
}

fn garages(c: &mut Criterion) {
    let mut sizes = vec![10, 100, 1000];
    if std::env::var_os("GARAGE_10K").is_some() {
        sizes.push(10_000);
    }
    let mut g = c.benchmark_group("garage");
    g.sample_size(10);
    for n in sizes {
        let sc = lot(n);
        g.bench_with_input(BenchmarkId::new("lot_net", n), &sc, |b, sc| {
            b.iter(|| KernelRoutes::new(sc).expect("lot net"))
        });
        let mut opts = SimOptions::from_scenario(&sc);
        opts.set_plant(PlantParams::ideal());
        g.bench_with_input(BenchmarkId::new("run_to_parked", n), &sc, |b, sc| {
            b.iter(|| {
                let mut source = KernelRoutes::new(sc).expect("lot net");
                let mut ctrl = TwoStageController::paper_unoptimised();
                let r = simulate_with_caches(sc, &mut ctrl, &mut source, &opts, &LazyCaches::new());
                assert_eq!(r.outcome, autopark::io::run_record::Outcome::Parked);
                r
            })
        });
    }
    g.finish();
}

criterion_group!(benches, garages);
criterion_main!(benches);
