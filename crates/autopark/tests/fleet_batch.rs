//! A seeded batch of random multi-car lots (`sim::fleet_batch`): no contact, no deadlock,
//! every car done, and the same figures from the same seed. 1000 runs in
//! `fleet_batch_release.rs` (release, `.ci/run`).

use autopark::kernel::reservation::Policy;
use autopark::sim::fleet_batch::{lot, run_batch, variation, ROW_SIZES};

#[test]
fn a_small_seeded_batch_is_clean() {
    for policy in [Policy::Reservation, Policy::Banker] {
        small_batch(policy);
    }
}

fn small_batch(policy: Policy) {
    let (rows, s) = run_batch(8, 3, policy).expect("batch");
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
