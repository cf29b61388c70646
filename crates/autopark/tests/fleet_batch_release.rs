//! 1000 seeded random multi-car lots with the reservation policy: 0 contacts, 0
//! deadlocks; at most 1 % of the cars not done (a plan not found is the planner's
//! limit, not the net's: 5 of 5883 at seed 1). Release only (286 s on two shared cores);
//! `.ci/run` runs it. Prints the figures docs/fleet.md quotes.
#![cfg(not(debug_assertions))]

use autopark::kernel::reservation::Policy;
use autopark::sim::fleet_batch::{run_batch, FleetLayout, FleetRow, FleetSummary};

/// Prints the figures docs/fleet.md and the README quote.
fn report(layout: &str, rows: &[FleetRow], s: &FleetSummary, t0: std::time::Instant) {
    println!(
        "{layout}: {} runs, {} cars: {} parked, {} left ({} through the kernel's cells), {} not \
         done; {} deadlock runs, {} contact steps; {:.1} cars parked per hour; waiting p50 \
         {:.2} s, p95 {:.2} s; {:.1} s",
        rows.len(),
        s.cars,
        s.parked,
        s.left,
        s.left_through_cells,
        s.not_done,
        s.deadlocks,
        s.collisions,
        s.throughput_per_h,
        s.waited_p50_s,
        s.waited_p95_s,
        t0.elapsed().as_secs_f64()
    );
    for (why, n) in &s.reasons {
        println!("  {n} x {why}");
    }
}

#[test]
fn thousand_random_lots_without_contact_or_deadlock() {
    let t0 = std::time::Instant::now();
    let (rows, s) = run_batch(1000, 1, Policy::Reservation, FleetLayout::Aisle).expect("batch");
    report("aisle", &rows, &s, t0);
    assert_eq!(s.collisions, 0);
    assert_eq!(s.deadlocks, 0);
    assert!(s.not_done * 100 <= s.cars, "{:?}", s.reasons);
    assert!(
        s.reasons.keys().all(|k| k.starts_with("failed:")),
        "{:?}",
        s.reasons
    );
}

/// 200 random fleets in ring garages of two-way aisles (`--layout ring`), banker's
/// policy: 0 contacts, 0 deadlocks, and at most 1 % of the cars not done, each a
/// planning failure (leaving cars go out through the kernel's cells where hybrid A*
/// finds no way out).
#[test]
fn two_hundred_random_ring_garages_without_contact_or_deadlock() {
    let t0 = std::time::Instant::now();
    let (rows, s) = run_batch(200, 1, Policy::Banker, FleetLayout::Ring).expect("batch");
    report("ring", &rows, &s, t0);
    assert_eq!((s.collisions, s.deadlocks), (0, 0));
    // Without the way out through the cells: 27 of 1,198 cars (2.3 %), all "no way out".
    assert!(s.not_done * 100 <= s.cars, "{:?}", s.reasons);
    assert!(
        s.reasons.keys().all(|k| k.starts_with("failed:")),
        "{:?}",
        s.reasons
    );
}
