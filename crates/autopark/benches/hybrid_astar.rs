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

// libai1943/TPCAP_benchmarks, commit aada83d, unchanged.
const CASE1: &str = "-16.0199004975124,-13.5074626865672,0.200398553825878,-11.3930348258706,-14.7512437810945,0.379494743668899,3,4,4,4,-27.4772772205217,-20.1206970670547,-13.54449831631,-14.5639289410347,-12.8250820695946,-16.3677593831667,-26.7578609738064,-21.9245275091866,-7.33140777695847,-12.0859808080382,6.60137112725331,-6.52921268201827,7.32078737396869,-8.33304312415022,-6.61199153024308,-13.8898112501702,-26.6684777172482,-22.2659643815702,6.27303390041167,-9.05522345303718,7.63848515917477,-11.2058091855891,-25.9516158063976,-23.6314156403333\r\n";
const CASE2: &str = "-8.85572139303482,0.621890547263682,-0.98971402799757,-5.57213930348259,-12.7114427860696,0.761450646475241,3,4,4,4,5.13995848718782,-25.2957187653668,-5.2096245228832,-14.4381807609364,-1.81555814269828,-11.2029011119882,8.53402486737274,-22.0604391164186,-7.27954112489741,-12.2666731600503,-17.6291241349684,-1.40913515562,-14.2350577547835,1.8261444933282,-3.88547474471248,-9.03139351110214,-17.8563390102952,-1.912209695465,1.6158082962849,-22.1293782902968,-2.95591324525998,-25.2110572553382,-21.4121224314967,-5.50185772067802\r\n";
const CASE3: &str = "-3.88059701492537,-2.2636815920398,-0.912370953011526,-1.89054726368159,-11.8159203980099,0.146591855791659,3,4,4,4,-10.8293368883947,-0.984601061110563,1.21278392036841,-9.92816446878843,-5.40447415429951,-10.9052092851823,-17.4465949630626,-1.96164587750448,4.42401613603857,-12.3131147108359,16.4661369448017,-21.2566781185137,9.84887887013376,-22.2337229349077,-2.19324193862935,-13.2901595272298,-15.6936071539831,-3.61660423903895,-5.28079017512342,-11.4012661337775,-3.3179908085013,-11.101856060903,-2.95204516387684,-13.4306010721495\r\n";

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
