//! Garages (issue #15, scale): the manoeuvre caches are built only for the kernel's
//! candidate spaces, a cache moved from a congruent space is the space's own, and the
//! lot net's size per space does not grow with the lot.

use autopark::control::TwoStageController;
use autopark::io::run_record::Outcome;
use autopark::io::scenario_toml;
use autopark::kernel::routes::KernelRoutes;
use autopark::kernel::{Kernel, LotGeometry};
use autopark::manoeuvre::cache::{CacheSource, LazyCaches};
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::model::space::SpaceKind;
use autopark::sim::lot_gen::{garage, GarageSpec};
use autopark::sim::{simulate_with_caches, SimOptions};

fn generated(spec: &GarageSpec) -> Scenario {
    let text = scenario_toml::to_text(&garage(spec).expect("spec")).expect("toml");
    scenario_toml::parse(&text, "generated.toml").expect("generated garage parses")
}

#[test]
fn moved_caches_are_the_spaces_own() {
    for kind in [SpaceKind::Parallel, SpaceKind::Perpendicular] {
        // Every space free: the spaces in the middle of a row see the same world.
        let sc = generated(&GarageSpec {
            kind,
            spaces_per_row: 14,
            occupancy: 0.0,
            ..GarageSpec::default()
        });
        let ids: Vec<String> = ["S6", "S7", "S8", "N7", "N8"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let shared = LazyCaches::new();
        let moved = shared.caches(&sc, &ids);
        let (computed, n_moved) = shared.computed_and_moved();
        // S6..S8 are one class, N7 and N8 (the mirrored row) another.
        assert_eq!((computed, n_moved), (2, 3), "{kind:?}");
        let own = LazyCaches::unshared().caches(&sc, &ids);
        for (m, o) in moved.iter().zip(&own) {
            assert_eq!(m.space, o.space);
            assert!(!o.entries.is_empty(), "{kind:?} {}: no entries", o.space);
            assert_eq!(m.entries.len(), o.entries.len(), "{kind:?} {}", o.space);
            for ((ms, mp), (os, op)) in m.entries.iter().zip(o.entries.iter()) {
                assert!(
                    (ms.position() - os.position()).length() < 1e-9,
                    "{kind:?} {}: start {ms:?} vs {os:?}",
                    o.space
                );
                assert!((mp.length_m() - op.length_m()).abs() < 1e-9);
                assert_eq!(mp.gear_runs(), op.gear_runs());
                let (me, oe) = (mp.end().unwrap(), op.end().unwrap());
                assert!((me.position() - oe.position()).length() < 1e-9);
                assert!(autopark::model::angle::wrap_pi(me.theta - oe.theta).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn different_neighbours_are_not_shared() {
    // S6's right neighbour taken, S8's not: different classes, both computed.
    let mut sc = generated(&GarageSpec {
        spaces_per_row: 14,
        occupancy: 0.0,
        ..GarageSpec::default()
    });
    if let Some(s) = sc.spaces.iter_mut().find(|s| s.id == "S7") {
        s.occupied = true;
    }
    let shared = LazyCaches::new();
    let _ = shared.caches(&sc, &["S6".into(), "S9".into(), "S10".into()]);
    // S6 and S8 both have S7 beside them, on opposite sides; S9 and S10 are far from it
    // (S9's window still reaches S7's car, S10's does not).
    let (computed, moved) = shared.computed_and_moved();
    assert_eq!(computed + moved, 3);
    assert!(computed >= 2, "{computed} computed, {moved} moved");
}

#[test]
fn a_run_builds_caches_for_the_candidates_only() {
    let sc = generated(&GarageSpec {
        spaces_per_row: 100,
        ..GarageSpec::default()
    });
    let free = sc.spaces.iter().filter(|s| !s.occupied).count();
    assert!(free > 40, "{free} free spaces");
    let mut source = KernelRoutes::new(&sc).expect("lot net");
    let mut opts = SimOptions::from_scenario(&sc);
    opts.set_plant(PlantParams::ideal());
    opts.guard = false;
    let caches = LazyCaches::new();
    let mut ctrl = TwoStageController::paper_unoptimised();
    let r = simulate_with_caches(&sc, &mut ctrl, &mut source, &opts, &caches);
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.collisions, 0);
    // One plan over the kernel's 8 nearest free spaces: 8 caches, not one per space.
    assert_eq!(r.plans.len(), 1);
    assert_eq!(caches.builds(), 8, "of {free} free spaces");
}

#[test]
fn the_kernel_enumerates_the_nearest_spaces_only() {
    let sc = generated(&GarageSpec {
        spaces_per_row: 60,
        ..GarageSpec::default()
    });
    let set = Kernel::new(&sc).expect("lot net").routes().expect("routes");
    assert_eq!(set.spaces.len(), 8);
    let free = sc.spaces.iter().filter(|s| !s.occupied).count();
    assert_eq!(
        set.spaces.len() + set.not_enumerated + set.unreachable.len(),
        free
    );
    // Nearest first: no space left out is nearer than the farthest one kept.
    let lens: Vec<usize> = set.spaces.iter().map(|s| s.shortest_len).collect();
    assert!(lens.windows(2).all(|w| w[0] <= w[1]), "{lens:?}");
}

#[test]
fn the_lot_nets_size_per_space_does_not_grow() {
    // The net's structure, not its build time (which `benches/garage.rs` measures): all
    // spaces free, so the two lots differ in length only.
    let size = |per_row| {
        let sc = generated(&GarageSpec {
            spaces_per_row: per_row,
            occupancy: 0.0,
            ..GarageSpec::default()
        });
        let g = LotGeometry::compute(&sc).expect("geometry");
        let n = sc.spaces.len() as f64;
        [
            g.grid.cells.len() as f64 / n,
            g.moves.len() as f64 / n,
            g.approaches.len() as f64 / n,
        ]
    };
    // Per space, the cells, moves and approaches of a lot three times as long are the
    // same to within the aisle's ends (8 m of end room, columns stretched to fit).
    let (a, b) = (size(20), size(60));
    for (x, y) in a.iter().zip(&b) {
        assert!((y / x - 1.0).abs() < 0.15, "per space {a:?} -> {b:?}");
    }
}
