//! Lot net of a generated lot: 40 parallel spaces in two rows of 20 along a 146 m
//! aisle, half of them occupied. Measured apart: the geometry (cells, swept moves,
//! approaches into region 1), the net built from it plus its reachability graph,
//! both together, and the kernel's routes.

use autopark::kernel::{Kernel, LotGeometry, LotNet};
use autopark::model::settings::Family;
use criterion::{criterion_group, criterion_main, Criterion};
use std::fmt::Write;

/// Two rows of `per_row` 6.5 m x 2.5 m parallel spaces along a 6 m aisle (y in
/// [2.5, 8.5]), kerbs behind both rows; in each row every other space is taken,
/// the rows out of step. The car starts at the west end.
fn lot_toml(per_row: usize) -> String {
    let len = per_row as f64 * 6.5;
    let (x0, x1) = (-8.0, len + 8.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "name = \"generated-lot\"\ndrivable = [[{x0}, -1.0], [{x1}, -1.0], [{x1}, 12.0], [{x0}, 12.0]]"
    );
    let _ = writeln!(s, "[start]\nx = -4.0\ny = 4.0\ntheta_deg = 0.0");
    let _ = writeln!(s, "[planner]\nfamily = \"arcs\"");
    for (name, y0, y1) in [("south kerb", -1.0, 0.0), ("north kerb", 11.0, 12.0)] {
        let _ = writeln!(
            s,
            "[[obstacles]]\nname = \"{name}\"\nkind = \"kerb\"\npolygon = [[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}]]"
        );
    }
    for i in 0..per_row {
        let x = 3.25 + 6.5 * i as f64;
        let _ = writeln!(
            s,
            "[[spaces]]\nid = \"S{}\"\nkind = \"parallel\"\ncenter = [{x}, 1.25]\noccupied = {}",
            i + 1,
            i % 2 == 0
        );
        let _ = writeln!(
            s,
            "[[spaces]]\nid = \"N{}\"\nkind = \"parallel\"\ncenter = [{x}, 9.75]\naisle_side = \"right\"\noccupied = {}",
            i + 1,
            i % 2 == 1
        );
    }
    s
}

fn bench(c: &mut Criterion) {
    let sc = autopark::io::scenario_toml::parse(&lot_toml(20), "generated-lot.toml")
        .expect("generated lot is valid");
    let geometry = LotGeometry::compute(&sc).expect("geometry");
    let lot = LotNet::build(&sc).expect("lot net");
    let g = lot
        .net()
        .reachability(&lot.net().initial_marking(), 1_000_000)
        .expect("reachability");
    let (moves, approaches, parks) = lot.transition_counts();
    eprintln!(
        "generated lot: {} cells ({} blocked), {} places, {} transitions ({moves} moves, {approaches} approaches, {parks} park), {} reachable markings, {} firings",
        lot.grid().cells.len(),
        lot.grid().blocked_count(),
        lot.net().place_count(),
        lot.net().transition_count(),
        g.len(),
        g.edges().len()
    );

    let mut grp = c.benchmark_group("lot_net_40_spaces");
    grp.sample_size(10);
    grp.bench_function("geometry", |b| {
        b.iter(|| LotGeometry::compute(&sc).expect("geometry"))
    });
    // The same lot with the quintic family's region 1, whose test is much cheaper
    // than the arcs family's: it shows what the region-1 tests cost.
    grp.bench_function("geometry_quintic_family", |b| {
        b.iter(|| LotGeometry::compute_with(&sc, Family::Quintic).expect("geometry"))
    });
    grp.bench_function("net_and_reachability", |b| {
        b.iter(|| {
            let mut lot = LotNet::from_geometry(geometry.clone()).expect("net");
            let _ = lot.set_car(sc.start);
            lot.net()
                .reachability(&lot.net().initial_marking(), 1_000_000)
                .expect("reachability")
                .len()
        })
    });
    grp.bench_function("build_and_reachability", |b| {
        b.iter(|| {
            let lot = LotNet::build(&sc).expect("lot net");
            lot.net()
                .reachability(&lot.net().initial_marking(), 1_000_000)
                .expect("reachability")
                .len()
        })
    });
    let kernel = Kernel::from_lot(lot);
    grp.bench_function("kernel_routes", |b| {
        b.iter(|| kernel.routes().expect("routes").spaces.len())
    });
    grp.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
