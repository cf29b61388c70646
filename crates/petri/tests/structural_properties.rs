//! Structural analysis on random small nets: every invariant returned is a
//! semiflow and the list is complete and minimal against brute force, siphons and
//! traps match subset enumeration, y . M is constant on the reachable markings,
//! and Commoner's proofs never contradict the state-space search.

use petri::{CommonerVerdict, DeadlockReport, Invariant, Net, PlaceId};
use proptest::prelude::*;

/// A random net: 2..=5 places with 0..=2 tokens, 1..=5 transitions with up to
/// two input and two output arcs of weight 1..=`max_weight`.
fn arb_net(max_weight: u32) -> impl Strategy<Value = Net> {
    arb_net_sized(5, 5, max_weight)
}

/// A random net of 2..=`places` places and 1..=`transitions` transitions, as
/// [`arb_net`].
fn arb_net_sized(places: usize, transitions: usize, max_weight: u32) -> impl Strategy<Value = Net> {
    (2usize..=places, 1usize..=transitions).prop_flat_map(move |(np, nt)| {
        let tokens = prop::collection::vec(0u32..3, np);
        let arc = (0..np, 1u32..=max_weight);
        let arcs = prop::collection::vec(
            (
                prop::collection::vec(arc.clone(), 0..3),
                prop::collection::vec(arc, 0..3),
            ),
            nt,
        );
        (tokens, arcs).prop_map(move |(tokens, arcs)| {
            let mut net = Net::new();
            let ps: Vec<_> = tokens
                .iter()
                .enumerate()
                .map(|(i, &n)| net.add_place(&format!("p{i}"), n).unwrap())
                .collect();
            for (k, (ins, outs)) in arcs.into_iter().enumerate() {
                let t = net.add_transition(&format!("t{k}")).unwrap();
                for (p, w) in ins {
                    let _ = net.add_arc_in(ps[p], t, w); // duplicates skipped
                }
                for (p, w) in outs {
                    let _ = net.add_arc_out(t, ps[p], w);
                }
            }
            net
        })
    })
}

/// Every vector of `n` entries in 0..=2, except zero.
fn small_vectors(n: usize) -> impl Iterator<Item = Vec<i64>> {
    (1..3usize.pow(n as u32)).map(move |mut k| {
        (0..n)
            .map(|_| {
                let d = (k % 3) as i64;
                k /= 3;
                d
            })
            .collect()
    })
}

fn subset(a: &[usize], b: &[usize]) -> bool {
    a.iter().all(|i| b.contains(i))
}

/// Checks one family of semiflows of `a` (rows: objects, columns: constraints):
/// each is one, gcd 1, with supports pairwise incomparable, and every small
/// brute-force semiflow contains one of their supports.
fn check_semiflows(found: &[Invariant], a: &[Vec<i64>], cols: usize) {
    let n = a.len();
    // v^T a, one entry per constraint column.
    let image = |v: &[i64]| -> Vec<i64> {
        let mut out = vec![0i64; cols];
        for (vi, row) in v.iter().zip(a) {
            for (o, x) in out.iter_mut().zip(row) {
                *o += vi * x;
            }
        }
        out
    };
    for y in found {
        assert_eq!(y.weights().len(), n);
        assert!(y.weights().iter().any(|&w| w > 0));
        let v: Vec<i64> = y.weights().iter().map(|&w| w as i64).collect();
        assert!(
            image(&v).iter().all(|&x| x == 0),
            "{:?} is not a semiflow",
            y.weights()
        );
        let g = y.weights().iter().fold(0, |g, &w| gcd(g, w));
        assert_eq!(g, 1);
    }
    for (i, y) in found.iter().enumerate() {
        for (j, z) in found.iter().enumerate() {
            if i != j {
                assert!(!subset(&y.support(), &z.support()), "{y:?} inside {z:?}");
            }
        }
    }
    for v in small_vectors(n) {
        if image(&v).iter().all(|&x| x == 0) {
            let sup: Vec<usize> = (0..n).filter(|&i| v[i] != 0).collect();
            assert!(
                found.iter().any(|y| subset(&y.support(), &sup)),
                "semiflow {v:?} holds no returned support"
            );
        }
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Every non-empty set of places, each sorted.
fn place_subsets(net: &Net) -> Vec<Vec<PlaceId>> {
    let ids: Vec<PlaceId> = net.places().map(|(p, _)| p).collect();
    (1..1usize << ids.len())
        .map(|mask| {
            ids.iter()
                .enumerate()
                .filter(|(i, _)| mask & (1 << i) != 0)
                .map(|(_, &p)| p)
                .collect()
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn invariants_are_semiflows_and_complete(net in arb_net_sized(7, 8, 2)) {
        let w = net.incidence_matrix();
        let rows: Vec<Vec<i64>> = (0..w.rows()).map(|r| w.row(r).unwrap().to_vec()).collect();
        let cols: Vec<Vec<i64>> = (0..w.cols())
            .map(|c| (0..w.rows()).map(|r| w.get(r, c).unwrap()).collect())
            .collect();
        let y = net.p_invariants().unwrap();
        check_semiflows(&y, &rows, w.cols());
        check_semiflows(&net.t_invariants().unwrap(), &cols, w.rows());
        // y . M is the same on every marking found.
        let g = net.reachability(&net.initial_marking(), 300).unwrap();
        for m in g.markings() {
            prop_assert!(net.violated_p_invariants(&y, m).unwrap().is_empty());
        }
    }

    #[test]
    fn siphons_and_traps_match_brute_force(net in arb_net(2)) {
        let all = place_subsets(&net);
        for (found, is) in [
            (net.minimal_siphons(), Net::is_siphon as fn(&Net, &[PlaceId]) -> bool),
            (net.minimal_traps(), Net::is_trap),
        ] {
            prop_assert!(found.exact);
            let brute: Vec<&Vec<PlaceId>> = all.iter().filter(|s| is(&net, s)).collect();
            let minimal: Vec<Vec<PlaceId>> = brute
                .iter()
                .filter(|s| !brute.iter().any(|t| t.len() < s.len() && t.iter().all(|p| s.contains(p))))
                .map(|s| (*s).clone())
                .collect();
            let mut got = found.value.clone();
            got.sort();
            let mut want = minimal;
            want.sort();
            prop_assert_eq!(got, want);
        }
        // The largest siphon / trap inside each subset is the union of those inside it.
        for s in &all {
            for (largest, is) in [
                (net.max_siphon_in(s), Net::is_siphon as fn(&Net, &[PlaceId]) -> bool),
                (net.max_trap_in(s), Net::is_trap),
            ] {
                let mut union: Vec<PlaceId> = all
                    .iter()
                    .filter(|t| t.iter().all(|p| s.contains(p)) && is(&net, t))
                    .flatten()
                    .copied()
                    .collect();
                union.sort();
                union.dedup();
                prop_assert_eq!(largest, union);
            }
        }
    }

    #[test]
    fn commoner_proofs_agree_with_the_search(net in arb_net(1)) {
        let r = net.commoner();
        let report = net.deadlock_report(2000).unwrap();
        if matches!(r.verdict, CommonerVerdict::DeadlockFree | CommonerVerdict::Live) {
            prop_assert_ne!(report.has_deadlock(), Some(true), "{:?}", r);
        }
        if r.verdict == CommonerVerdict::Live {
            // Live: every transition fires somewhere (checked when the graph is whole).
            let g = net.reachability(&net.initial_marking(), 2000).unwrap();
            if g.is_complete() {
                prop_assert!(g.dead_transitions(&net).value.is_empty());
            }
        }
        if let DeadlockReport::Deadlock { trace, .. } = &report {
            let mut m = net.initial_marking();
            for &t in &trace.transitions {
                m = net.fire(&m, t).unwrap();
            }
            prop_assert_eq!(Some(&m), trace.dead_marking());
            prop_assert!(net.enabled(&m).unwrap().is_empty());
        }
    }
}
