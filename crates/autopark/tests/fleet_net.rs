//! The fleet net on a hand-made corridor of four cells (no lot): two cars head-on, A
//! from cell 0 to cell 3 and B from cell 3 to cell 0, each step holding the cells its
//! footprint covers. By the engine's reachability graph, the naive policy (each step
//! takes its own cells) has a reachable deadlock (A in 0-1, B in 2-3, each needing the
//! other's cell) and the reservation policy (the whole route at the grant) has none.

use autopark::kernel::reservation::{FleetNet, Policy, RouteRequest};
use autopark::kernel::resources::{ResourceRoute, RouteSample, RouteStep};
use autopark::model::path::Gear;
use autopark::model::vehicle::Pose;
use std::collections::BTreeSet;

fn route(sets: &[&[usize]]) -> ResourceRoute {
    let samples = (0..=sets.len())
        .map(|k| RouteSample {
            pose: Pose::new(k as f64, 0.0, 0.0),
            gear: Gear::Forward,
            s_m: k as f64,
        })
        .collect();
    ResourceRoute {
        samples,
        move_step: (0..sets.len()).collect(),
        steps: sets
            .iter()
            .enumerate()
            .map(|(k, s)| RouteStep {
                first_move: k,
                end_move: k + 1,
                set: s.to_vec(),
            })
            .collect(),
        end_set: sets.last().map_or_else(Vec::new, |s| s.to_vec()),
    }
}

fn corridor(policy: Policy) -> FleetNet {
    let names = (0..4).map(|k| format!("R_C{k}")).collect();
    let mut net = FleetNet::with_resources(names, &BTreeSet::new(), policy).unwrap();
    let none = BTreeSet::new();
    let a = route(&[&[0], &[0, 1], &[1], &[1, 2], &[2], &[2, 3], &[3]]);
    let b = route(&[&[3], &[2, 3], &[2], &[1, 2], &[1], &[0, 1], &[0]]);
    for (car, r) in [("A", a), ("B", b)] {
        let (_, wait) = net.add_car(car).unwrap();
        let req = RouteRequest {
            car,
            version: 0,
            from: wait,
            held: &none,
            keep_during: &none,
            keep_end: &none,
        };
        net.add_route(&req, &r).unwrap();
    }
    net
}

#[test]
fn naive_corridor_has_a_reachable_deadlock() {
    let (dead, complete) = corridor(Policy::Naive)
        .reachable_deadlocks(100_000)
        .unwrap();
    assert!(complete);
    assert!(!dead.is_empty());
}

#[test]
fn reservation_corridor_has_none() {
    let net = corridor(Policy::Reservation);
    let (dead, complete) = net.reachable_deadlocks(100_000).unwrap();
    assert!(complete);
    assert!(dead.is_empty(), "{} dead markings", dead.len());
}

#[test]
fn grant_takes_the_whole_route_and_steps_give_back() {
    let mut net = corridor(Policy::Reservation);
    let t = |net: &FleetNet, name: &str| net.net().transition_id(name).unwrap();
    assert!(net.fire(t(&net, "arrive_A")));
    assert!(net.fire(t(&net, "arrive_B")));
    assert!(net.fire(t(&net, "grant_A_v0")));
    assert!((0..4).all(|r| !net.is_free(r)));
    let grant_b = t(&net, "grant_B_v0");
    assert!(!net.is_enabled(grant_b));
    assert_eq!(net.missing(grant_b), vec![0, 1, 2, 3]);
    // A's moves give its cells back one by one; B gets in only when all four are free.
    for j in 1..7 {
        assert!(!net.is_enabled(grant_b));
        assert!(net.fire(t(&net, &format!("A_v0_t{j}"))), "step {j}");
    }
    assert!(net.fire(t(&net, "finish_A_v0")));
    assert!(net.is_enabled(grant_b));
}
