//! Firing sequences to target markings, checked against hand results, the state
//! equation M = M0 + W sigma, and an independent brute-force enumeration.

mod common;

use std::collections::BTreeSet;

use common::producer_consumer;
use petri::{Marking, Net, TransitionId};
use proptest::prelude::*;

/// A diamond: s(1) -a-> x, s -b-> y, x -c-> g, y -d-> g, plus a detour
/// x -e-> y. Simple sequences to g: a c (2), b d (2), a e d (3).
fn diamond() -> Net {
    let mut net = Net::new();
    let s = net.add_place("s", 1).unwrap();
    let x = net.add_place("x", 0).unwrap();
    let y = net.add_place("y", 0).unwrap();
    let g = net.add_place("g", 0).unwrap();
    for (id, from, to) in [
        ("a", s, x),
        ("b", s, y),
        ("c", x, g),
        ("d", y, g),
        ("e", x, y),
    ] {
        let t = net.add_transition(id).unwrap();
        net.add_arc_in(from, t, 1).unwrap();
        net.add_arc_out(t, to, 1).unwrap();
    }
    net
}

fn ids(net: &Net, seq: &[TransitionId]) -> Vec<String> {
    seq.iter()
        .map(|&t| net.transition(t).unwrap().id().to_string())
        .collect()
}

#[test]
fn diamond_sequences_by_hand() {
    let net = diamond();
    let g = net.reachability(&net.initial_marking(), 100).unwrap();
    let goal = net.place_id("g").unwrap();
    let at_goal = |m: &Marking| m.tokens(goal) == 1;
    let shortest = g.shortest_sequence(at_goal);
    assert!(shortest.exact);
    let shortest = shortest.value.unwrap();
    assert_eq!(ids(&net, &shortest.transitions), ["a", "c"]);
    assert_eq!(shortest.markings.len(), 3);
    let all = g.simple_sequences(at_goal, 3);
    assert!(all.exact);
    let got: Vec<Vec<String>> = all
        .value
        .iter()
        .map(|s| ids(&net, &s.transitions))
        .collect();
    assert_eq!(got, [vec!["a", "c"], vec!["b", "d"], vec!["a", "e", "d"]]);
    // A length bound of 2 drops the detour.
    assert_eq!(g.simple_sequences(at_goal, 2).value.len(), 2);
    // M0 itself as target: only the empty sequence.
    let s = net.place_id("s").unwrap();
    let from_start = g.simple_sequences(|m: &Marking| m.tokens(s) == 1, 5).value;
    assert_eq!(from_start.len(), 1);
    assert!(from_start[0].is_empty());
    // Unreachable target.
    assert!(g
        .shortest_sequence(|m: &Marking| m.total_tokens() == 2)
        .value
        .is_none());
}

#[test]
fn simple_sequences_avoid_repeated_markings_in_cyclic_nets() {
    // Producer/consumer: shortest way to fill the buffer is
    // produce deliver produce deliver (4 firings).
    let net = producer_consumer();
    let g = net.reachability(&net.initial_marking(), 1000).unwrap();
    let buffer = net.place_id("buffer").unwrap();
    let full = |m: &Marking| m.tokens(buffer) == 2;
    let s = g.shortest_sequence(full).value.unwrap();
    assert_eq!(
        ids(&net, &s.transitions),
        ["produce", "deliver", "produce", "deliver"]
    );
    for seq in g.simple_sequences(full, 8).value {
        let unique: BTreeSet<usize> = seq.markings.iter().copied().collect();
        assert_eq!(unique.len(), seq.markings.len());
    }
}

/// Every simple target-first sequence up to `max_len`, by firing the net
/// directly (no reachability graph): the independent oracle.
fn brute_force(
    net: &Net,
    target: &dyn Fn(&Marking) -> bool,
    max_len: usize,
) -> BTreeSet<Vec<usize>> {
    fn go(
        net: &Net,
        target: &dyn Fn(&Marking) -> bool,
        max_len: usize,
        path: &mut Vec<Marking>,
        seq: &mut Vec<usize>,
        out: &mut BTreeSet<Vec<usize>>,
    ) {
        let m = path.last().unwrap().clone();
        if target(&m) {
            out.insert(seq.clone());
            return;
        }
        if seq.len() == max_len {
            return;
        }
        for t in net.enabled(&m).unwrap() {
            let next = net.fire(&m, t).unwrap();
            if path.contains(&next) {
                continue;
            }
            path.push(next);
            seq.push(t.index());
            go(net, target, max_len, path, seq, out);
            seq.pop();
            path.pop();
        }
    }
    let mut out = BTreeSet::new();
    go(
        net,
        target,
        max_len,
        &mut vec![net.initial_marking()],
        &mut Vec::new(),
        &mut out,
    );
    out
}

/// A random net: `places` places with 0..=2 tokens, transitions with up to two
/// input and two output arcs of weight 1..=2.
fn arb_net() -> impl Strategy<Value = Net> {
    (2usize..5, 1usize..5).prop_flat_map(|(np, nt)| {
        let tokens = prop::collection::vec(0u32..3, np);
        let arcs = prop::collection::vec(
            (
                prop::collection::vec((0..np, 1u32..3), 0..3),
                prop::collection::vec((0..np, 1u32..3), 0..3),
            ),
            nt,
        );
        (tokens, arcs).prop_map(move |(tokens, arcs)| {
            let mut net = Net::new();
            let places: Vec<_> = tokens
                .iter()
                .enumerate()
                .map(|(i, &n)| net.add_place(&format!("p{i}"), n).unwrap())
                .collect();
            for (k, (ins, outs)) in arcs.into_iter().enumerate() {
                let t = net.add_transition(&format!("t{k}")).unwrap();
                for (p, w) in ins {
                    let _ = net.add_arc_in(places[p], t, w); // duplicates skipped
                }
                for (p, w) in outs {
                    let _ = net.add_arc_out(t, places[p], w);
                }
            }
            net
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn sequences_satisfy_the_state_equation(net in arb_net(), place in 0usize..5, k in 1u32..4) {
        let g = net.reachability(&net.initial_marking(), 300).unwrap();
        let w = net.incidence_matrix();
        let m0: Vec<i64> = net.initial_marking().as_slice().iter().map(|&n| i64::from(n)).collect();
        let p = net.places().nth(place % net.place_count()).unwrap().0;
        let target = move |m: &Marking| m.tokens(p) >= k;
        let found = g.simple_sequences(target, 4);
        for seq in &found.value {
            let sigma: Vec<i64> = seq.parikh(net.transition_count()).iter().map(|&n| i64::from(n)).collect();
            let delta = w.mul_vec(&sigma).unwrap();
            let expect: Vec<i64> = m0.iter().zip(&delta).map(|(a, b)| a + b).collect();
            let reached: Vec<i64> = g.marking(seq.end()).unwrap().as_slice().iter().map(|&n| i64::from(n)).collect();
            prop_assert_eq!(&reached, &expect, "M = M0 + W sigma");
            prop_assert!(target(g.marking(seq.end()).unwrap()));
            // Replaying with single firings visits exactly the recorded markings.
            let mut m = net.initial_marking();
            for (i, &t) in seq.transitions.iter().enumerate() {
                m = net.fire(&m, t).unwrap();
                prop_assert_eq!(Some(&m), g.marking(seq.markings[i + 1]));
            }
        }
        // Sorted by length, then transitions.
        for pair in found.value.windows(2) {
            prop_assert!((pair[0].len(), &pair[0].transitions) <= (pair[1].len(), &pair[1].transitions));
        }
        if g.is_complete() {
            let oracle = brute_force(&net, &target, 4);
            let got: BTreeSet<Vec<usize>> = found
                .value
                .iter()
                .map(|s| s.transitions.iter().map(|t| t.index()).collect())
                .collect();
            prop_assert_eq!(got, oracle);
            let shortest = g.shortest_sequence(target).value;
            if let (Some(s), Some(first)) = (shortest, found.value.first()) {
                // A shortest sequence is simple and stops at its first target, so
                // the first of the sorted simple ones is it (same length, and the
                // lexicographically first transitions).
                prop_assert_eq!(&s.transitions, &first.transitions);
                let sigma: Vec<i64> = s.parikh(net.transition_count()).iter().map(|&n| i64::from(n)).collect();
                let delta = w.mul_vec(&sigma).unwrap();
                let reached: Vec<i64> = g.marking(s.end()).unwrap().as_slice().iter().map(|&n| i64::from(n)).collect();
                let expect: Vec<i64> = m0.iter().zip(&delta).map(|(a, b)| a + b).collect();
                prop_assert_eq!(reached, expect);
            }
        }
    }

    #[test]
    fn enabled_firing_vector_equals_sequential_firing(net in arb_net(), sigma in prop::collection::vec(0u32..3, 4)) {
        let m0 = net.initial_marking();
        let sigma: Vec<u32> = sigma.into_iter().cycle().take(net.transition_count()).collect();
        // Only vectors that fire as one step are compared; proptest fails the test when
        // it cannot find enough of them, so the comparison cannot be skipped silently.
        let fired = net.fire_vector(&m0, &sigma);
        prop_assume!(fired.is_ok());
        if let Ok(step) = fired {
            let mut m = m0.clone();
            for (t, &times) in net.transitions().map(|(t, _)| t).zip(&sigma) {
                for _ in 0..times {
                    m = net.fire(&m, t).unwrap();
                }
            }
            prop_assert_eq!(step, m);
        }
    }
}
