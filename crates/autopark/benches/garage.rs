//! Garages of 10, 100 and 1,000 spaces (and 10,000 with `GARAGE_10K=1`): two rows of
//! parallel spaces along one aisle (group `garage`), and ring garages of several one-way
//! aisles with perpendicular bays (group `ring`: 5 x 2, 4 x 25, 10 x 100, 20 x 500 rows x
//! spaces, as `LAYOUT=ring scripts/garage-scale.sh`), 70 % taken (seed 1). Measured apart:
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
    parse(&GarageSpec {
        spaces_per_row: spaces / 2,
        ..GarageSpec::default()
    })
}

fn ring(spaces: usize) -> Scenario {
    let rows = match spaces {
        10 => 5,
        100 => 4,
        10_000 => 20,
        _ => 10,
    };
    parse(&GarageSpec {
        rows,
        spaces_per_row: spaces / rows,
        kind: autopark::model::space::SpaceKind::Perpendicular,
        ..GarageSpec::default()
    })
}

fn parse(spec: &GarageSpec) -> Scenario {
    let text = scenario_toml::to_text(&garage(spec).expect("spec")).expect("toml");
    scenario_toml::parse(&text, "garage").expect("garage")
}

fn garages(c: &mut Criterion) {
    for (group, make) in [("garage", lot as fn(usize) -> Scenario), ("ring", ring)] {
        bench_group(c, group, make);
    }
}

fn bench_group(c: &mut Criterion, group: &str, make: fn(usize) -> Scenario) {
    let mut sizes = vec![10, 100, 1000];
    if std::env::var_os("GARAGE_10K").is_some() {
        sizes.push(10_000);
    }
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    for n in sizes {
        let sc = make(n);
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
