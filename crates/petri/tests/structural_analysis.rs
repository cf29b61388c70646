//! Structural analysis against hand computations: P/T-invariants (Farkas),
//! siphons and traps, Commoner's condition and the bounded deadlock report, on
//! nets small enough to solve on paper (random nets: structural_properties.rs).

mod common;

use std::collections::BTreeMap;

use common::{cycle_net, guarded_cycle, mutex_net, paper_3x3, producer_consumer, two_locks};
use petri::{AnalysisError, CommonerVerdict, DeadlockReport, Invariant, Marking, Net, PlaceId};

fn weights(inv: &[Invariant]) -> Vec<Vec<u64>> {
    inv.iter().map(|y| y.weights().to_vec()).collect()
}

fn ids(net: &Net, sets: &[Vec<PlaceId>]) -> Vec<Vec<String>> {
    sets.iter()
        .map(|s| {
            s.iter()
                .map(|&p| net.place(p).unwrap().id().to_string())
                .collect()
        })
        .collect()
}

fn places(net: &Net, names: &[&str]) -> Vec<PlaceId> {
    names.iter().map(|n| net.place_id(n).unwrap()).collect()
}

#[test]
fn mutex_invariants_siphons_and_commoner() {
    // Places lock, idle0, cs0, idle1, cs1; y^T W = 0 column by column:
    //   enter_k: -y(idle_k) - y(lock) + y(cs_k) = 0 (leave_k is the negation),
    // so y(cs_k) = y(idle_k) + y(lock) with y(lock), y(idle0), y(idle1) free.
    // Those three coordinates occur in one basis vector each, so y >= 0 iff all
    // three are >= 0: the cone has exactly three extreme rays,
    //   lock + cs0 + cs1, idle0 + cs0, idle1 + cs1   (sorted by support).
    let net = mutex_net();
    let y = net.p_invariants().unwrap();
    assert_eq!(
        weights(&y),
        vec![
            vec![1, 0, 1, 0, 1],
            vec![0, 1, 1, 0, 0],
            vec![0, 0, 0, 1, 1]
        ]
    );
    assert!(net.is_covered_by_p_invariants().unwrap());
    // W x = 0: row cs_k gives x(enter_k) = x(leave_k): one cycle per process.
    assert_eq!(
        weights(&net.t_invariants().unwrap()),
        vec![vec![1, 1, 0, 0], vec![0, 0, 1, 1]]
    );
    // Mutual exclusion without a search: both in their critical sections would
    // make lock + cs0 + cs1 = 2, but it is 1 at M0.
    let both = Marking::new(vec![0, 0, 1, 0, 1]);
    assert_eq!(net.violated_p_invariants(&y, &both).unwrap(), vec![0]);
    assert!(!net.satisfies_p_invariants(&both).unwrap());
    assert!(net
        .satisfies_p_invariants(&Marking::new(vec![0, 1, 0, 0, 1]))
        .unwrap());
    assert!(matches!(
        net.violated_p_invariants(&y, &Marking::new(vec![1])),
        Err(AnalysisError::Size {
            expected: 5,
            found: 1,
            ..
        })
    ));
    // The three invariant supports are siphons and traps (each transition moves
    // one token inside each of them), marked at M0; no other minimal siphon.
    let s = net.minimal_siphons();
    assert!(s.exact);
    let expected = vec![
        vec!["idle0", "cs0"],
        vec!["idle1", "cs1"],
        vec!["lock", "cs0", "cs1"],
    ];
    assert_eq!(ids(&net, &s.value), expected);
    assert_eq!(ids(&net, &net.minimal_traps().value), expected);
    // enter0 and enter1 share lock but not their other inputs: not
    // (extended) free-choice, so holding proves deadlock-freedom, not liveness.
    let r = net.commoner();
    assert_eq!(r.holds, Some(true));
    assert!(r.ordinary && !r.free_choice && !r.extended_free_choice);
    assert_eq!(r.verdict, CommonerVerdict::DeadlockFree);
    assert!(r.is_proof);
    assert_eq!(
        net.deadlock_report(100).unwrap(),
        DeadlockReport::NoDeadlock { markings: 3 }
    );
}

#[test]
fn producer_consumer_with_a_bounded_buffer() {
    // Places p_ready, p_wait, buffer, c_ready, c_wait. y^T W = 0:
    //   produce: y(p_wait) = y(p_ready); deliver: y(p_ready) + y(buffer) = y(p_wait)
    //   -> y(buffer) = 0; take: y(c_wait) = y(buffer) + y(c_ready) = y(c_ready).
    let net = producer_consumer();
    assert_eq!(
        weights(&net.p_invariants().unwrap()),
        vec![vec![1, 1, 0, 0, 0], vec![0, 0, 0, 1, 1]]
    );
    // The buffer is in no invariant: only its capacity bounds it.
    assert!(!net.is_covered_by_p_invariants().unwrap());
    // W x = 0 chains x(produce) = x(deliver) = x(take) = x(consume).
    assert_eq!(
        weights(&net.t_invariants().unwrap()),
        vec![vec![1, 1, 1, 1]]
    );
    assert!(net.is_covered_by_t_invariants().unwrap());
    // A siphon holding the buffer needs p_wait (deliver), hence p_ready
    // (produce): it contains {p_ready, p_wait}, so only two minimal siphons.
    let s = net.minimal_siphons();
    assert_eq!(
        ids(&net, &s.value),
        vec![vec!["p_ready", "p_wait"], vec!["c_ready", "c_wait"]]
    );
    // Both are marked traps, but the buffer's capacity is a firing rule the
    // siphons do not see: no proof.
    let r = net.commoner();
    assert_eq!(r.holds, Some(true));
    assert_eq!(r.verdict, CommonerVerdict::Inconclusive);
    assert!(!r.is_proof && r.has_capacities);
    // With buffer_free (2 tokens) in place of the capacity: deliver takes from
    // it, take puts back; every place has one output transition, so the net is
    // free-choice, and {buffer, buffer_free} is a third marked trap-siphon.
    let c = net.with_complementary_places().unwrap();
    let y = c.p_invariants().unwrap();
    assert_eq!(
        weights(&y),
        vec![
            vec![1, 1, 0, 0, 0, 0],
            vec![0, 0, 1, 0, 0, 1],
            vec![0, 0, 0, 1, 1, 0]
        ]
    );
    assert!(c.is_covered_by_p_invariants().unwrap());
    let rc = c.commoner();
    assert_eq!(rc.verdict, CommonerVerdict::Live);
    assert!(rc.is_proof && rc.free_choice);
    // 2 producer states x 3 buffer fillings x 2 consumer states, none dead, in
    // both nets.
    let expected = DeadlockReport::NoDeadlock { markings: 12 };
    assert_eq!(net.deadlock_report(100).unwrap(), expected);
    assert_eq!(c.deadlock_report(100).unwrap(), expected);
}

#[test]
fn simple_cycle_is_live() {
    // p0 -> t0 -> p1 -> t1 -> p2 -> t2 -> p0: y(p_{i+1}) = y(p_i) and
    // x(t_{i-1}) = x(t_i), so one invariant each, all ones.
    let net = cycle_net(3);
    assert_eq!(weights(&net.p_invariants().unwrap()), vec![vec![1, 1, 1]]);
    assert_eq!(weights(&net.t_invariants().unwrap()), vec![vec![1, 1, 1]]);
    // A siphon with p_i holds p_{i-1} (•p_i = {t_{i-1}}): only all three.
    assert_eq!(
        ids(&net, &net.minimal_siphons().value),
        vec![vec!["p0", "p1", "p2"]]
    );
    let r = net.commoner();
    assert!(r.free_choice && r.extended_free_choice);
    assert_eq!(r.verdict, CommonerVerdict::Live);
    assert_eq!(
        net.deadlock_report(10).unwrap().to_string(),
        "no deadlock in the complete graph (3 markings)"
    );
}

#[test]
fn two_locks_in_opposite_order_deadlock() {
    // Places a0 a1 a2 b0 b1 b2 l1 l2 (indices 0..7). P-invariants: each process
    // holds one token (a0+a1+a2, b0+b1+b2); l1 is free or held by A in a1/a2 or
    // by B in b2 (l1+a1+a2+b2); l2 likewise (l2+a2+b1+b2). Checked column by
    // column, e.g. for l1+a1+a2+b2: tA1 -l1+a1, tA2 -a1+a2, tA3 -a2+l1,
    // tB2 -b1... -l1+b2, tB3 -b2+l1: all 0. rank W = 4 (kernel: the two
    // process cycles), so the left kernel has dimension 8 - 4 = 4, spanned by
    // these four; a0, b0, l1, l2 each occur in one only, so they are the
    // extreme rays of the semiflow cone.
    let net = two_locks();
    assert_eq!(
        weights(&net.p_invariants().unwrap()),
        vec![
            vec![1, 1, 1, 0, 0, 0, 0, 0],
            vec![0, 1, 1, 0, 0, 1, 1, 0],
            vec![0, 0, 1, 0, 1, 1, 0, 1],
            vec![0, 0, 0, 1, 1, 1, 0, 0],
        ]
    );
    assert_eq!(
        weights(&net.t_invariants().unwrap()),
        vec![vec![1, 1, 1, 0, 0, 0], vec![0, 0, 0, 1, 1, 1]]
    );
    // The deadlock siphon S = {a2, b2, l1, l2}: •S = {tA2, tA3, tB2, tB3} and
    // S• = {tA1, tA2, tA3, tB1, tB2, tB3}. Its largest trap is empty: l1 goes
    // (tA1 puts into a1 only), l2 goes (tB1 into b1), then a2 (tA3 puts into
    // a0, l1, l2, none left), then b2. The four invariant supports are the
    // other minimal siphons, and they are marked traps.
    let s = net.minimal_siphons();
    assert!(s.exact);
    assert_eq!(
        ids(&net, &s.value),
        vec![
            vec!["a0", "a1", "a2"],
            vec!["b0", "b1", "b2"],
            vec!["a1", "a2", "b2", "l1"],
            vec!["a2", "b1", "b2", "l2"],
            vec!["a2", "b2", "l1", "l2"],
        ]
    );
    let deadly = places(&net, &["a2", "b2", "l1", "l2"]);
    assert!(net.is_siphon(&deadly) && !net.is_trap(&deadly));
    assert!(net.max_trap_in(&deadly).is_empty());
    let r = net.commoner();
    assert_eq!(r.holds, Some(false));
    assert_eq!(r.counterexample, Some(deadly.clone()));
    assert_eq!(r.failing, vec![deadly.clone()]);
    // l1 feeds tA1 and tB2, whose other inputs differ: not free-choice, so
    // the failure alone proves nothing ...
    assert_eq!(r.verdict, CommonerVerdict::Inconclusive);
    assert!(!r.is_proof);
    // ... but the search does: A takes l1, B takes l2, and each waits for the
    // other's lock. BFS from M0 (tA1 before tB1): M1 = a1 l2 b0, M2 = a0 l1 b1,
    // M3 = a2 b0 (from M1 by tA2, not dead: tA3), M4 = a1 b1 (from M1 by tB1),
    // dead; M5 = a0 b2. Six markings, one dead.
    let report = net.deadlock_report(100).unwrap();
    let DeadlockReport::Deadlock {
        trace,
        dead_markings,
        explored,
        complete,
    } = &report
    else {
        panic!("expected a deadlock, got {report}");
    };
    assert_eq!(trace.labels, vec!["tA1", "tB1"]);
    assert_eq!(
        trace.dead_marking(),
        Some(&Marking::new(vec![0, 1, 0, 0, 1, 0, 0, 0]))
    );
    assert_eq!(trace.markings.len(), 3);
    assert!(trace.shortest && *complete);
    assert_eq!((*dead_markings, *explored), (1, 6));
    // The places empty at the dead marking form a siphon holding S, as the
    // proof of the sound direction says.
    let empty = places(&net, &["a0", "a2", "b0", "b2", "l1", "l2"]);
    assert!(net.is_siphon(&empty));
    assert_eq!(net.max_siphon_in(&empty), empty);
    // Replaying the trace with the firing rule reaches the dead marking.
    let mut m = net.initial_marking();
    for &t in &trace.transitions {
        m = net.fire(&m, t).unwrap();
    }
    assert!(net.enabled(&m).unwrap().is_empty());
    assert_eq!(
        report.to_string(),
        "deadlock found: tA1 tB1 -> (0, 1, 0, 0, 1, 0, 0, 0) (1 dead of 6 markings, complete graph)"
    );
    // A search cut at 3 markings has not reached M4 yet.
    assert_eq!(
        net.deadlock_report(3).unwrap(),
        DeadlockReport::BoundReached { explored: 3 }
    );
}

#[test]
fn commoner_fails_without_deadlock_outside_free_choice() {
    // a(1) -t-> b -u-> a and w: a + b -> c. y: t, u give y(a) = y(b), w gives
    // y(c) = y(a) + y(b): the one invariant a + b + 2c (= 1 at M0), so a and b
    // are never marked together and w never fires. x: row c gives x(w) = 0,
    // row a gives x(t) = x(u).
    let net = guarded_cycle();
    assert_eq!(weights(&net.p_invariants().unwrap()), vec![vec![1, 1, 2]]);
    assert_eq!(weights(&net.t_invariants().unwrap()), vec![vec![1, 1, 0]]);
    // {a, b}: •S = {t, u} ⊆ S• = {t, u, w}; neither alone is a siphon. Its largest
    // trap is empty (w takes from a and puts into c only; then u has no output
    // left). {c} is the only minimal trap (nothing leaves c).
    let ab = places(&net, &["a", "b"]);
    assert_eq!(net.minimal_siphons().value, vec![ab.clone()]);
    assert_eq!(ids(&net, &net.minimal_traps().value), vec![vec!["c"]]);
    let r = net.commoner();
    assert_eq!(r.holds, Some(false));
    assert_eq!(r.counterexample, Some(ab));
    assert!(!r.free_choice && !r.extended_free_choice);
    assert_eq!(r.verdict, CommonerVerdict::Inconclusive);
    assert!(!r.is_proof);
    assert!(r.reason.starts_with("not a proof"));
    // Yet the token goes round a <-> b forever: two markings, none dead.
    assert_eq!(
        net.deadlock_report(100).unwrap(),
        DeadlockReport::NoDeadlock { markings: 2 }
    );
}

#[test]
fn weights_and_empty_nets_get_no_proof() {
    // p(1) -t, weight 2-> q -u-> 2 p: y(q) = 2 y(p), so y = p + 2q; {p, q} is a
    // marked trap-siphon, yet t needs two tokens and M0 is already dead.
    let mut net = Net::new();
    let p = net.add_place("p", 1).unwrap();
    let q = net.add_place("q", 0).unwrap();
    let t = net.add_transition("t").unwrap();
    let u = net.add_transition("u").unwrap();
    net.add_arc_in(p, t, 2).unwrap();
    net.add_arc_out(t, q, 1).unwrap();
    net.add_arc_in(q, u, 1).unwrap();
    net.add_arc_out(u, p, 2).unwrap();
    assert_eq!(weights(&net.p_invariants().unwrap()), vec![vec![1, 2]]);
    let r = net.commoner();
    assert_eq!(r.holds, Some(true));
    assert!(!r.ordinary);
    assert_eq!(r.verdict, CommonerVerdict::Inconclusive);
    let DeadlockReport::Deadlock { trace, .. } = net.deadlock_report(10).unwrap() else {
        panic!("M0 is dead");
    };
    assert!(trace.transitions.is_empty());
    // No transitions at all: every singleton is a marked trap-siphon, and M0 is dead.
    let mut empty = Net::new();
    empty.add_place("p", 1).unwrap();
    assert_eq!(empty.commoner().holds, Some(true));
    assert_eq!(empty.commoner().verdict, CommonerVerdict::Inconclusive);
    assert_eq!(
        empty.deadlock_report(10).unwrap().has_deadlock(),
        Some(true)
    );
}

#[test]
fn deadlock_report_gives_the_shortest_trace() {
    // p(1) -a-> q (dead) or p -b-> r -c-> s (dead): BFS finds M0, q, r, s, so two
    // dead markings and the shortest trace is `a` alone.
    let mut net = Net::new();
    let [p, q, r, s] =
        ["p", "q", "r", "s"].map(|id| net.add_place(id, u32::from(id == "p")).unwrap());
    for (id, from, to) in [("a", p, q), ("b", p, r), ("c", r, s)] {
        let t = net.add_transition(id).unwrap();
        net.add_arc_in(from, t, 1).unwrap();
        net.add_arc_out(t, to, 1).unwrap();
    }
    let DeadlockReport::Deadlock {
        trace,
        dead_markings,
        ..
    } = net.deadlock_report(10).unwrap()
    else {
        panic!("q and s are dead");
    };
    assert_eq!(trace.labels, vec!["a"]);
    assert_eq!(
        trace.markings,
        vec![
            Marking::new(vec![1, 0, 0, 0]),
            Marking::new(vec![0, 1, 0, 0])
        ]
    );
    assert_eq!(dead_markings, 2);
}

#[test]
fn bounds_are_reported() {
    let net = paper_3x3();
    let err = net.t_invariants_bounded(10).unwrap_err();
    assert!(matches!(err, AnalysisError::TooManyRows { bound: 10, .. }));
    assert!(err.to_string().contains("more than 10 rows"));
    // One search node finds one minimal siphon of the mutex net but cannot know
    // it has them all, so Commoner's condition is undecided.
    let r = mutex_net().commoner_bounded(1);
    assert_eq!(r.holds, None);
    assert!(!r.siphons_complete);
    assert_eq!(r.verdict, CommonerVerdict::Inconclusive);
}

#[test]
fn paper_3x3_demonstrative_net() {
    // Places P1..P9 (cells), Free, PG; 28 moves Pi -> Pj and park: P5 + Free -> PG.
    let net = paper_3x3();
    assert_eq!((net.place_count(), net.transition_count()), (11, 29));
    // y^T W = 0: a move gives y(Pj) = y(Pi), and the moves connect all nine cells,
    // so y(P1) = ... = y(P9) = a; park gives y(PG) = a + y(Free) with
    // y(Free) = b. The cone a, b >= 0 has two rays: the car (P1..P9 + PG = 1,
    // the car is in one cell or parked) and the space (Free + PG = 1).
    let y = net.p_invariants().unwrap();
    assert_eq!(
        weights(&y),
        vec![
            vec![1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 1],
            vec![0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1],
        ]
    );
    let m0 = net.initial_marking();
    assert_eq!(y[0].weighted_sum(&m0), Some(1));
    assert_eq!(y[1].weighted_sum(&m0), Some(1));
    assert!(net.is_covered_by_p_invariants().unwrap());
    // W x = 0: row Free gives x(park) = 0; the rest is the state machine of the
    // cells, whose minimal T-invariants are its elementary directed cycles.
    // Every move has its reverse, so the cells form an undirected graph of 14
    // edges: hubs P2, P5, P8; P1 and P3 join P2-P5, P7 and P9 join P5-P8, P4 and
    // P6 join all three hubs. Undirected cycles: through two hubs, two distinct
    // connectors between them, C(4,2) + C(4,2) + C(2,2) = 13 (length 4); through
    // all three, one connector per pair, all distinct: P2-P8 via P4 leaves
    // {P1,P3,P6} x {P7,P9,P6} minus (P6,P6) = 8, via P6 another 8: 16 (length 6).
    // Directed: 14 two-cycles + 2 x 13 + 2 x 16 = 72.
    let x = net.t_invariants().unwrap();
    assert_eq!(x.len(), 72);
    let park = net.transition_id("park").unwrap().index();
    let mut by_len: BTreeMap<usize, usize> = BTreeMap::new();
    for xi in &x {
        assert!(xi.weights().iter().all(|&w| w <= 1));
        assert_eq!(xi.weights()[park], 0);
        *by_len.entry(xi.support().len()).or_default() += 1;
        // An elementary cycle: each cell entered and left at most once.
        let mut into = vec![0; net.place_count()];
        let mut out = vec![0; net.place_count()];
        for t in xi.support() {
            let tr = net.transitions().nth(t).unwrap().1;
            for &(p, _) in tr.inputs() {
                out[p.index()] += 1;
            }
            for &(p, _) in tr.outputs() {
                into[p.index()] += 1;
            }
        }
        assert_eq!(into, out);
        assert!(into.iter().all(|&n| n <= 1));
    }
    assert_eq!(by_len, BTreeMap::from([(2, 14), (4, 26), (6, 32)]));
    assert!(!net.is_covered_by_t_invariants().unwrap());
    // Siphons: {Free} (nothing puts into it) and the nine cells (a siphon with
    // one cell holds all cells with a move into it, hence all nine). {PG} is
    // the only minimal trap (nothing leaves it).
    assert_eq!(
        ids(&net, &net.minimal_siphons().value),
        vec![
            vec!["Free"],
            vec!["P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8", "P9"]
        ]
    );
    assert_eq!(ids(&net, &net.minimal_traps().value), vec![vec!["PG"]]);
    let r = net.commoner();
    assert_eq!(r.counterexample, Some(places(&net, &["Free"])));
    assert_eq!(r.verdict, CommonerVerdict::Inconclusive);
    // Parking is the net's one dead marking: the car reaches P5 in two moves
    // (first in transition order: T3_P8_P4, then T5_P4_P5) and parks.
    let report = net.deadlock_report(1000).unwrap();
    let DeadlockReport::Deadlock {
        trace,
        dead_markings,
        explored,
        complete,
    } = report
    else {
        panic!("parking is a dead marking");
    };
    assert_eq!(trace.labels, vec!["T3_P8_P4", "T5_P4_P5", "park"]);
    let pg = net.place_id("PG").unwrap();
    let dead = trace.dead_marking().unwrap();
    assert_eq!((dead.tokens(pg), dead.total_tokens()), (1, 1));
    assert_eq!((dead_markings, explored, complete), (1, 10, true));
}

/// One token moving between `n` places, one transition per ordered pair.
fn complete_state_machine(n: usize) -> Net {
    let mut net = Net::new();
    let ps: Vec<PlaceId> = (0..n)
        .map(|i| net.add_place(&format!("q{i}"), u32::from(i == 0)).unwrap())
        .collect();
    for i in 0..n {
        for j in 0..n {
            if i != j {
                let t = net.add_transition(&format!("m{i}_{j}")).unwrap();
                net.add_arc_in(ps[i], t, 1).unwrap();
                net.add_arc_out(t, ps[j], 1).unwrap();
            }
        }
    }
    net
}

#[test]
fn state_machine_cycles_are_the_t_invariants() {
    // The minimal T-invariants of a state machine are its elementary cycles. On
    // the complete digraph with n nodes: C(n,k) (k-1)! cycles of length k.
    // n = 3: 3 + 2 = 5; n = 4: 6 + 8 + 6 = 20; n = 5: 10 + 20 + 30 + 24 = 84.
    for (n, cycles) in [(3, 5), (4, 20), (5, 84)] {
        let net = complete_state_machine(n);
        let x = net.t_invariants().unwrap();
        assert_eq!(x.len(), cycles, "n = {n}");
        assert!(x.iter().all(|xi| xi.weights().iter().all(|&w| w <= 1)));
        // P: the token is conserved, sum of all places.
        assert_eq!(weights(&net.p_invariants().unwrap()), vec![vec![1; n]]);
    }
}
