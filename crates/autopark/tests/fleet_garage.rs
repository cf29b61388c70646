//! Many cars in a garage of several aisles (issue #15): the resource map covers the
//! whole network (every aisle band's cells, each band once, the floor between them, and
//! the spaces), and the shipped `garage-ring-fleet.toml`, ten arrivals and three
//! departures in a ring of two-way aisles, ends with every car parked or gone, no
//! contact (checked again here on the trajectories with every car's footprint) and no
//! deadlock under both deadlock-free policies; with the naive policy it deadlocks. L3
//! leaves from the second parking aisle, where hybrid A* finds no way out on its own:
//! it goes through the kernel's cells.

#[path = "common/fleet_checks.rs"]
mod fleet_checks;

use autopark::io::fleet_record::CarOutcome;
use autopark::kernel::reservation::Policy;
use autopark::kernel::resources::{ResourceKind, ResourceMap, FLOOR_TILE_M};
use autopark::kernel::routes::KernelRoutes;
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::Pose;
use glam::DVec2;
use std::collections::BTreeSet;

fn garage() -> Scenario {
    fleet_checks::shipped("garage-ring-fleet")
}

/// The map the fleet cuts: from the lot with every space free.
fn map_of(sc: &Scenario) -> ResourceMap {
    let mut free = sc.clone();
    free.spaces.iter_mut().for_each(|s| s.occupied = false);
    free.cars.clear();
    let kernel = KernelRoutes::new(&free).expect("kernel");
    ResourceMap::for_network(sc, kernel.kernel().lot().grid())
}

#[test]
fn the_resources_cover_the_garage_and_cut_each_band_once() {
    let sc = garage();
    assert_eq!(sc.aisles.len(), 5);
    assert!(sc.aisles.iter().all(|a| !a.one_way));
    let map = map_of(&sc);
    let res = map.resources();
    // Five bands of 3 rows: west and east 8 columns, P1, P2 and return 5 (`autopark
    // net`; the curvature reserve lengthens the columns); the kernel's five reverse
    // headings add no boxes.
    let cells = res
        .iter()
        .filter(|r| matches!(r.kind, ResourceKind::AisleCell { .. }))
        .count();
    assert_eq!(cells, 3 * (8 + 5 + 5 + 8 + 5));
    let spaces = res
        .iter()
        .filter(|r| matches!(r.kind, ResourceKind::Space(_)))
        .count();
    assert_eq!(spaces, 40);
    let floor = res
        .iter()
        .filter(|r| matches!(r.kind, ResourceKind::Floor { .. }))
        .count();
    let (lo, hi) = (sc.drivable.aabb_min(), sc.drivable.aabb_max());
    let all_squares = ((hi.x - lo.x) / FLOOR_TILE_M).ceil() * ((hi.y - lo.y) / FLOOR_TILE_M).ceil();
    assert!(
        floor > 0 && (floor as f64) < all_squares,
        "{floor} of {all_squares}"
    );
    // The cover the soundness argument needs: every point of the drivable area lies in
    // some box (a 0.1 m grid, edges included).
    let mut points = 0;
    let (nx, ny) = (
        ((hi.x - lo.x) / 0.1) as usize,
        ((hi.y - lo.y) / 0.1) as usize,
    );
    for i in 0..=nx {
        for j in 0..=ny {
            let p = DVec2::new(lo.x + i as f64 * 0.1, lo.y + j as f64 * 0.1).min(hi);
            assert!(
                res.iter().any(|r| r.rect.contains(p)),
                "({:.2}, {:.2}) is in no resource",
                p.x,
                p.y
            );
            points += 1;
        }
    }
    assert!(points > 200_000, "{points}");
    // A car turning from the west aisle into P1 holds cells of both bands.
    let fp = sc.vehicle.footprint(Pose::new(-5.0, 1.5, 0.6));
    let held: BTreeSet<usize> = map
        .footprint_set(&fp, &BTreeSet::new())
        .into_iter()
        .collect();
    let aisles: BTreeSet<usize> = held
        .iter()
        .filter_map(|&i| match res[i].kind {
            ResourceKind::AisleCell { aisle, .. } => Some(aisle),
            _ => None,
        })
        .collect();
    assert_eq!(
        aisles,
        [1, 2].into(),
        "{:?}",
        held.iter().map(|&i| &res[i].name).collect::<Vec<_>>()
    );
}

fn clean_run(policy: Policy) {
    let sc = garage();
    let r = fleet_checks::run(&sc, policy);
    assert_eq!((r.deadlocks, r.collisions), (0, 0), "{policy:?}");
    assert!(r.all_done, "{policy:?}: {:#?}", r.cars);
    assert_eq!(r.cars.len(), 13);
    for c in &r.cars {
        let want = if c.id.starts_with('L') {
            CarOutcome::Left
        } else {
            CarOutcome::Parked
        };
        assert_eq!(c.outcome, want, "{c:?}");
        assert_eq!((c.collisions, c.car_contacts), (0, 0), "{c:?}");
    }
    let l3 = r.cars.iter().find(|c| c.id == "L3").expect("L3");
    assert_eq!(l3.space.as_deref(), Some("R3S9"));
    // The fallback is counted: L3 alone went out through the cells.
    assert_eq!(r.out_through_cells(), ["L3"]);
    // Cars go up the west aisle and into both parking aisles through the junctions.
    let aisles: BTreeSet<&str> = r
        .cars
        .iter()
        .filter_map(|c| c.space.as_deref())
        .map(|s| {
            if s.starts_with("R1") || s.starts_with("R2") {
                "P1"
            } else {
                "P2"
            }
        })
        .collect();
    assert_eq!(aisles, ["P1", "P2"].into());
    let steps = fleet_checks::assert_no_contact_on_trajectories(&sc, &r);
    assert!(steps > 1000, "{steps} steps");
    let checked = fleet_checks::assert_footprints_in_held_resources(&map_of(&sc), &sc, &r);
    assert!(checked > 10_000, "{checked}");
    println!(
        "{policy:?}: end {:.1} s, {:.0} cars/h, waiting p50 {:.1} s, p95 {:.1} s",
        r.end_s, r.throughput_per_h, r.waited_p50_s, r.waited_p95_s
    );
}

#[test]
fn reservation_parks_and_leaves_every_car_of_the_garage() {
    clean_run(Policy::Reservation);
}

#[test]
fn banker_parks_and_leaves_every_car_of_the_garage() {
    clean_run(Policy::Banker);
}

#[test]
fn naive_policy_deadlocks_in_the_garage() {
    let sc = garage();
    let r = fleet_checks::run(&sc, Policy::Naive);
    assert!(r.deadlocks > 0 || r.collisions > 0, "{:#?}", r.cars);
    assert!(!r.all_done);
}
