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

/// The corridor net made repetitive (`recycle_c`: a finished car comes back to `Out_c`),
/// so that its only dead markings are real deadlocks, not "every car done".
fn cyclic(policy: Policy) -> petri::Net {
    let fleet = corridor(policy);
    let mut net = fleet.net().clone();
    for car in ["A", "B"] {
        let done = net.place_id(&format!("Done_{car}_v0")).unwrap();
        let out = net.place_id(&format!("Out_{car}")).unwrap();
        let t = net.add_transition(&format!("recycle_{car}")).unwrap();
        net.add_arc_in(done, t, 1).unwrap();
        net.add_arc_out(t, out, 1).unwrap();
    }
    net
}

#[test]
fn the_engines_deadlock_report_and_siphons_explain_the_naive_deadlock() {
    use petri::DeadlockReport;
    // Naive: the engine's bounded search returns the firing sequence to the head-on
    // marking, and in that marking a minimal siphon is empty (an S3PR deadlocks exactly
    // when a siphon can be emptied, Ezpeleta et al. 1995): the cells' free places and
    // the cars' waiting-for-a-cell progress places.
    let naive = cyclic(Policy::Naive);
    let DeadlockReport::Deadlock { trace, .. } = naive.deadlock_report(100_000).unwrap() else {
        panic!("the naive corridor must deadlock");
    };
    assert!(trace.shortest);
    assert_eq!(trace.labels.first().map(String::as_str), Some("arrive_A"));
    let dead = trace.markings.last().unwrap();
    // The shortest: A drives in to cell 2, B enters at cell 3; each needs the other's.
    assert_eq!(
        trace.labels.join(" "),
        "arrive_A grant_A_v0 A_v0_t1 A_v0_t2 A_v0_t3 A_v0_t4 arrive_B grant_B_v0"
    );
    for k in [2, 3] {
        assert_eq!(dead.tokens(naive.place_id(&format!("R_C{k}")).unwrap()), 0);
    }
    let siphons = naive.minimal_siphons();
    assert!(siphons.exact);
    let emptied = siphons
        .value
        .iter()
        .find(|s| s.iter().all(|&p| dead.tokens(p) == 0))
        .expect("an emptied minimal siphon at the deadlock");
    assert!(naive.is_siphon(emptied));
    // Reservation: the complete graph of the cyclic net has no dead marking at all.
    let reserved = cyclic(Policy::Reservation);
    match reserved.deadlock_report(100_000).unwrap() {
        DeadlockReport::NoDeadlock { markings } => assert!(markings > 10, "{markings}"),
        other => panic!("reservation corridor: {other:?}"),
    }
}
