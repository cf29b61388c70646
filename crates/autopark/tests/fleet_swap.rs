//! The shipped garage-swap scenario (issue #15, "Many cars"): with the reservation policy
//! every car parks or leaves, with no contact (checked here again on the trajectories
//! with every car's footprint, no guard) and no deadlock, and every moving car's
//! footprint lies in resources it alone holds; with the naive policy
//! (`--no-reservation`) the cars lock head-on.

#[path = "common/fleet_checks.rs"]
mod fleet_checks;

use autopark::io::fleet_record::CarOutcome;
use autopark::kernel::reservation::Policy;
use autopark::kernel::resources::ResourceMap;
use autopark::kernel::routes::KernelRoutes;
use autopark::model::scenario::Scenario;

fn swap() -> Scenario {
    fleet_checks::shipped("garage-swap")
}

#[test]
fn reservation_parks_and_leaves_every_car_without_contact_or_deadlock() {
    clean_run(Policy::Reservation);
}

#[test]
fn banker_parks_and_leaves_every_car_without_contact_or_deadlock() {
    clean_run(Policy::Banker);
}

fn clean_run(policy: Policy) {
    let sc = swap();
    let r = fleet_checks::run(&sc, policy);
    assert_eq!(r.deadlocks, 0);
    assert_eq!(r.collisions, 0);
    assert!(r.all_done, "{:#?}", r.cars);
    for c in &r.cars {
        let want = if c.id.starts_with('L') {
            CarOutcome::Left
        } else {
            CarOutcome::Parked
        };
        assert_eq!(c.outcome, want, "{c:?}");
        assert_eq!(c.collisions, 0);
        assert!(c.length_m > 5.0, "{c:?}");
    }
    // Re-planning still works, now when another car takes the space or the way: B's
    // first route needs S3's box, where A parks; B plans again and parks elsewhere.
    let b = r.cars.iter().find(|c| c.id == "B").unwrap();
    assert!(b.replans >= 1, "{b:?}");
    assert_ne!(b.space.as_deref(), Some("S3"));
    assert!(r
        .events
        .iter()
        .any(|e| e.kind == "replan" && e.detail.starts_with("B:")));
    // Contacts again, from the trajectories alone.
    let steps = fleet_checks::assert_no_contact_on_trajectories(&sc, &r);
    assert!(steps > 500, "{steps} steps");
}

#[test]
fn every_moving_footprint_lies_in_resources_its_car_alone_holds() {
    for policy in [Policy::Reservation, Policy::Banker] {
        footprints_in_held_resources(policy);
    }
}

fn footprints_in_held_resources(policy: Policy) {
    let sc = swap();
    let r = fleet_checks::run(&sc, policy);
    let mut free = sc.clone();
    free.spaces.iter_mut().for_each(|s| s.occupied = false);
    free.cars.clear();
    let kernel = KernelRoutes::new(&free).expect("kernel");
    let map = ResourceMap::new(&sc, kernel.kernel().lot().grid().single().unwrap());
    let checked = fleet_checks::assert_footprints_in_held_resources(&map, &sc, &r);
    assert!(checked > 1000, "{checked}");
}

#[test]
fn naive_policy_deadlocks_head_on() {
    let sc = swap();
    let r = fleet_checks::run(&sc, Policy::Naive);
    assert!(
        r.deadlocks >= 1 || r.collisions > 0,
        "the naive policy neither deadlocked nor collided"
    );
    assert_eq!(r.deadlocks, 1);
    assert!(!r.all_done);
    let stuck: Vec<&str> = r
        .cars
        .iter()
        .filter(|c| c.outcome == CarOutcome::Deadlock)
        .map(|c| c.id.as_str())
        .collect();
    assert!(stuck.contains(&"A") && stuck.contains(&"L1"), "{stuck:?}");
    assert!(r.events.iter().any(|e| e.kind == "deadlock"));
}

#[test]
fn the_banker_lets_cars_in_earlier_than_whole_route_reservation() {
    let sc = swap();
    let whole = fleet_checks::run(&sc, Policy::Reservation);
    let banker = fleet_checks::run(&sc, Policy::Banker);
    assert!(
        banker.end_s < whole.end_s,
        "{} vs {}",
        banker.end_s,
        whole.end_s
    );
    assert!(banker.waited_p95_s < whole.waited_p95_s);
}

#[test]
fn same_seed_same_record() {
    let sc = swap();
    let mut a = fleet_checks::run(&sc, Policy::Reservation);
    let mut b = fleet_checks::run(&sc, Policy::Reservation);
    a.wall_ms = 0.0;
    b.wall_ms = 0.0;
    assert_eq!(a, b);
}

#[test]
fn a_waiting_car_is_granted_at_the_first_step_its_whole_route_is_free() {
    let sc = swap();
    let r = fleet_checks::run(&sc, Policy::Reservation);
    let dt = sc.controller.dt_s;
    // L1 sets off at 0 s while A, first served, drives in: L1 waits in S2 until A has
    // given back every resource of L1's route.
    let l1 = r.cars.iter().find(|c| c.id == "L1").unwrap();
    let grants: Vec<f64> = r
        .events
        .iter()
        .filter(|e| e.kind == "grant" && e.detail.starts_with("L1:"))
        .map(|e| e.t)
        .collect();
    assert_eq!(grants.len(), 1);
    let t_grant = grants[0];
    assert!(t_grant > 0.0);
    // Waited from its departure time to its grant, and never on its route.
    assert!(
        (l1.waited_s - (t_grant - l1.arrive_s)).abs() < 0.5 * dt,
        "{} vs {}",
        l1.waited_s,
        t_grant
    );
    let at = |t: f64| {
        &r.markings
            .iter()
            .rev()
            .find(|m| m.t <= t + 1e-9)
            .unwrap()
            .held
    };
    let mine: Vec<&String> = at(t_grant)
        .iter()
        .filter(|(_, c)| *c == "L1")
        .map(|(n, _)| n)
        .collect();
    // One step earlier another car held one of them; at the grant none.
    let before = at(t_grant - dt);
    assert!(mine
        .iter()
        .any(|n| before.get(*n).is_some_and(|c| c != "L1")));
}
