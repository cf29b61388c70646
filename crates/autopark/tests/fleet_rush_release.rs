//! The shipped garage-rush-hour scenario (20 cars arriving within 60 s at a 200-space
//! garage), release builds only (`.ci/run` runs it): under the reservation policy and
//! under the banker's policy every car parks, with no contact and no deadlock, and the
//! banker's policy, which lets cars follow one another into the aisle, ends sooner.

// This test reads no held resources: the module's check of them goes unused here.
#[cfg(not(debug_assertions))]
#[allow(dead_code)]
#[path = "common/fleet_checks.rs"]
mod fleet_checks;

#[cfg(not(debug_assertions))]
mod release {
    use autopark::io::fleet_record::{CarOutcome, FleetRecord};
    use autopark::kernel::reservation::Policy;

    fn run(policy: Policy) -> FleetRecord {
        let sc = super::fleet_checks::shipped("garage-rush-hour");
        let r = super::fleet_checks::run(&sc, policy);
        // Contacts again from the trajectories alone, every car's footprint, no guard.
        let steps = super::fleet_checks::assert_no_contact_on_trajectories(&sc, &r);
        assert!(steps > 1000, "{steps} steps");
        r
    }

    #[test]
    fn both_policies_park_every_car_and_the_banker_ends_sooner() {
        let whole = run(Policy::Reservation);
        let banker = run(Policy::Banker);
        for r in [&whole, &banker] {
            assert_eq!(r.cars.len(), 20);
            assert!(r.all_done, "{:?}", r.policy);
            assert_eq!((r.deadlocks, r.collisions), (0, 0), "{:?}", r.policy);
            assert!(r.cars.iter().all(|c| c.outcome == CarOutcome::Parked));
            println!(
                "{:?}: end {:.1} s, {:.0} cars/h, waiting p50 {:.1} s, p95 {:.1} s",
                r.policy, r.end_s, r.throughput_per_h, r.waited_p50_s, r.waited_p95_s
            );
        }
        // Session 6: 703.25 s whole routes, 306.20 s banker.
        assert!(
            banker.end_s < 0.6 * whole.end_s,
            "banker {:.1} s, reservation {:.1} s",
            banker.end_s,
            whole.end_s
        );
    }
}
