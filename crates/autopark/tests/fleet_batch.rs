//! A seeded batch of random multi-car lots (`sim::fleet_batch`): no contact, no deadlock,
//! every car done, and the same figures from the same seed. 1000 runs in
//! `fleet_batch_release.rs` (release, `.ci/run`).

use autopark::kernel::reservation::Policy;
use autopark::sim::fleet_batch::{lot, run_batch, variation, FleetLayout, ROW_SIZES};

#[test]
fn a_small_seeded_batch_is_clean() {
    for policy in [Policy::Reservation, Policy::Banker] {
        small_batch(policy);
    }
}

fn small_batch(policy: Policy) {
    let (rows, s) = run_batch(8, 3, policy, FleetLayout::Aisle).expect("batch");
    assert_eq!(rows.len(), 8);
    assert_eq!(s.collisions, 0);
    assert_eq!(s.deadlocks, 0);
    assert_eq!(s.parked + s.left, s.cars, "{:?}", s.reasons);
    assert!(s.throughput_per_h > 0.0);
    assert!(s.waited_p95_s >= s.waited_p50_s);
}

#[test]
fn variations_are_seeded() {
    let lots: Vec<_> = ROW_SIZES.iter().map(|&n| lot(n).unwrap()).collect();
    let a = variation(&lots, 5, 17);
    let b = variation(&lots, 5, 17);
    assert_eq!(a, b);
    let (_, sc) = &a;
    assert!((2..=10).contains(&sc.cars.len()));
    assert!((8..=40).contains(&sc.spaces.len()));
    assert!(sc.cars.iter().all(|c| (0.0..60.0).contains(&c.arrive_s)));
}

/// Random fleets in ring garages of two-way aisles: no contact, no deadlock, and the
/// cars go into every parking aisle of a garage through its junctions.
#[test]
fn a_small_seeded_ring_batch_is_clean() {
    let (rows, s) = run_batch(15, 1, Policy::Reservation, FleetLayout::Ring).expect("batch");
    assert_eq!(s.layout, FleetLayout::Ring);
    assert_eq!(rows.len(), 15);
    assert_eq!((s.collisions, s.deadlocks), (0, 0), "{:?}", s.reasons);
    assert!(s.parked > 10, "{s:?}");
    // A car not done is a leaving car whose way out hybrid A* did not find.
    assert!(
        s.reasons
            .keys()
            .all(|k| k.starts_with("failed: no way out")),
        "{:?}",
        s.reasons
    );
    let lots = autopark::sim::fleet_batch::lots(FleetLayout::Ring).unwrap();
    assert_eq!(
        lots.iter().map(|l| l.spaces.len()).collect::<Vec<_>>(),
        [24, 40, 48]
    );
    assert!(lots.iter().all(|l| l.aisles.iter().all(|a| !a.one_way)));
    let (which, sc) = variation(&lots, 1, 8);
    let exit = autopark::sim::fleet_batch::exit_of(&lots[which]);
    for c in &sc.cars {
        match &c.kind {
            autopark::model::fleet::CarKind::Park { start } => assert_eq!(*start, sc.start),
            autopark::model::fleet::CarKind::Leave { exit: e, .. } => assert_eq!(*e, exit),
        }
    }
}
