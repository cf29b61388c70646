//! Reachability graphs whose size is known by hand, truncation, and analysis.

mod common;

use common::{mutex_net, producer_consumer};
use petri::{Edge, Marking, Net, SearchError};

#[test]
fn mutex_graph_has_three_markings_and_four_edges() {
    // Hand count: M0 = {lock, idle0, idle1}; enter0 -> M1 = {cs0, idle1};
    // enter1 -> M2 = {idle0, cs1}; leave0: M1 -> M0; leave1: M2 -> M0.
    // 3 markings, 4 edges; no deadlock; every place 1-bounded.
    let net = mutex_net();
    let g = net.reachability(&net.initial_marking(), 100).unwrap();
    assert!(g.is_complete());
    assert_eq!(g.truncated_at(), None);
    assert_eq!(g.len(), 3);
    let t = |id: &str| net.transition_id(id).unwrap();
    // Places in order: lock, idle0, cs0, idle1, cs1.
    assert_eq!(g.markings()[0].as_slice(), &[1, 1, 0, 1, 0]);
    assert_eq!(g.markings()[1].as_slice(), &[0, 0, 1, 1, 0]);
    assert_eq!(g.markings()[2].as_slice(), &[0, 1, 0, 0, 1]);
    assert_eq!(
        g.edges(),
        &[
            Edge {
                from: 0,
                transition: t("enter0"),
                to: 1
            },
            Edge {
                from: 0,
                transition: t("enter1"),
                to: 2
            },
            Edge {
                from: 1,
                transition: t("leave0"),
                to: 0
            },
            Edge {
                from: 2,
                transition: t("leave1"),
                to: 0
            },
        ]
    );
    assert_eq!(g.index_of(&Marking::new(vec![0, 1, 0, 0, 1])), Some(2));
    assert!(g.deadlocks(&net).value.is_empty());
    assert_eq!(g.place_bounds().value, vec![1, 1, 1, 1, 1]);
    assert_eq!(g.is_k_bounded(1), Some(true));
    assert_eq!(g.is_k_bounded(0), Some(false));
    assert!(g.dead_transitions(&net).value.is_empty());
}

#[test]
fn producer_consumer_graph_has_twelve_markings_and_twenty_edges() {
    // Hand count: producer {ready, wait} x consumer {ready, wait} x buffer {0,1,2}
    // = 12 markings, all reachable. Edges: produce enabled whenever the producer is
    // ready (6 states), deliver when it waits and buffer < 2 (2*2 = 4), take when the
    // consumer is ready and buffer >= 1 (2*2 = 4), consume when it waits (6): 20.
    let net = producer_consumer();
    let g = net.reachability(&net.initial_marking(), 1000).unwrap();
    assert!(g.is_complete());
    assert_eq!(g.len(), 12);
    assert_eq!(g.edges().len(), 20);
    let bounds = g.place_bounds();
    assert!(bounds.exact);
    assert_eq!(bounds.value, vec![1, 1, 2, 1, 1]);
    assert_eq!(g.is_k_bounded(2), Some(true));
    assert_eq!(g.is_k_bounded(1), Some(false));
    let dl = g.deadlocks(&net);
    assert!(dl.exact && dl.value.is_empty());
    // Edges are sorted by (from, transition).
    let mut sorted = g.edges().to_vec();
    sorted.sort();
    assert_eq!(sorted, g.edges());
    // The same net searched twice gives the same graph.
    let again = net.reachability(&net.initial_marking(), 1000).unwrap();
    assert_eq!(again.markings(), g.markings());
    assert_eq!(again.edges(), g.edges());
}

#[test]
fn unbounded_net_stops_at_the_bound_and_says_so() {
    let mut net = Net::new();
    let p = net.add_place("p", 0).unwrap();
    let q = net.add_place("q", 1).unwrap();
    let produce = net.add_transition("produce").unwrap();
    net.add_arc_out(produce, p, 1).unwrap();
    let never = net.add_transition("never").unwrap();
    net.add_arc_in(q, never, 2).unwrap();
    let g = net.reachability(&net.initial_marking(), 50).unwrap();
    assert!(!g.is_complete());
    assert_eq!(g.truncated_at(), Some(50));
    assert_eq!(g.len(), 50);
    // Markings p = 0..49 in discovery order; the last one could not be expanded
    // because its successor (p = 50) would be the 51st marking.
    assert_eq!(g.markings()[49].tokens(p), 49);
    assert_eq!(g.expanded_count(), 49);
    assert_eq!(g.edges().len(), 49);
    assert!(g.successors(49).is_empty());
    // No deadlock (produce is always enabled), even at the unexpanded marking.
    let dl = g.deadlocks(&net);
    assert!(dl.value.is_empty() && !dl.exact);
    // 49 tokens seen: not 10-bounded for sure; 100-bounded unknown.
    assert_eq!(g.is_k_bounded(10), Some(false));
    assert_eq!(g.is_k_bounded(100), None);
    let dead = g.dead_transitions(&net);
    assert_eq!(dead.value, vec![never]);
    assert!(!dead.exact);
    // p = 5 is 5 firings away, well inside the explored depth: exact even though
    // the graph is truncated. p = 100 lies beyond it: not found, and not exact.
    let near = g.shortest_sequence(|m: &Marking| m.tokens(p) == 5);
    assert!(near.exact);
    assert_eq!(near.value.unwrap().transitions, vec![produce; 5]);
    let far = g.shortest_sequence(|m: &Marking| m.tokens(p) == 100);
    assert!(far.value.is_none() && !far.exact);
    assert!(!g.simple_sequences(|m: &Marking| m.tokens(p) == 5, 10).exact);
    assert_eq!(
        net.reachability(&net.initial_marking(), 0).unwrap_err(),
        SearchError::ZeroBound
    );
    assert_eq!(
        net.reachability(&Marking::new(vec![0]), 5).unwrap_err(),
        SearchError::MarkingSize {
            expected: 2,
            found: 1
        }
    );
}

#[test]
fn deadlock_and_dead_transition_found() {
    // a(1) -go-> b; b has no way out; stuck needs c, which is never marked.
    // Graph: {a} -go-> {b}: 2 markings, 1 edge, deadlock {b}, dead {stuck}.
    let mut net = Net::new();
    let a = net.add_place("a", 1).unwrap();
    let b = net.add_place("b", 0).unwrap();
    let c = net.add_place("c", 0).unwrap();
    let go = net.add_transition("go").unwrap();
    let stuck = net.add_transition("stuck").unwrap();
    net.add_arc_in(a, go, 1).unwrap();
    net.add_arc_out(go, b, 1).unwrap();
    net.add_arc_in(c, stuck, 1).unwrap();
    net.add_arc_out(stuck, a, 1).unwrap();
    let g = net.reachability(&net.initial_marking(), 10).unwrap();
    assert_eq!((g.len(), g.edges().len()), (2, 1));
    let dl = g.deadlocks(&net);
    assert_eq!(dl.value, vec![1]);
    assert!(dl.exact);
    assert_eq!(g.markings()[1].tokens(b), 1);
    assert_eq!(g.dead_transitions(&net).value, vec![stuck]);
}

/// A token walking a chain of 1,000 places beside 9,000 places that hold a token each
/// (a lot's car token among its spaces' `Free` tokens): every marking but M0 differs
/// from M0 in exactly two places, so the graph stores two entries per marking, not
/// 10,000; `tokens` and `for_each_marking` read what `markings()` holds, and the graph
/// is the same chain as a hand count gives (1,000 markings, 999 edges).
#[test]
fn markings_are_stored_as_their_difference_from_m0() {
    let mut net = Net::new();
    let chain: Vec<_> = (0..1000)
        .map(|i| net.add_place(&format!("c{i}"), u32::from(i == 0)).unwrap())
        .collect();
    let others: Vec<_> = (0..9000)
        .map(|i| net.add_place(&format!("f{i}"), 1).unwrap())
        .collect();
    for w in chain.windows(2) {
        let t = net.add_transition(&format!("t_{}", w[1].index())).unwrap();
        net.add_arc_in(w[0], t, 1).unwrap();
        net.add_arc_out(t, w[1], 1).unwrap();
    }
    let g = net.reachability(&net.initial_marking(), 10_000).unwrap();
    assert!(g.is_complete());
    assert_eq!((g.len(), g.edges().len()), (1000, 999));
    assert_eq!(g.stored_entries(), 2 * 999);
    for i in [0, 1, 500, 999] {
        assert_eq!(g.tokens(i, chain[i]), Some(1));
        assert_eq!(g.tokens(i, others[4321]), Some(1));
        if i > 0 {
            assert_eq!(g.tokens(i, chain[0]), Some(0));
        }
    }
    assert_eq!(g.tokens(1000, chain[0]), None);
    let mut seen = 0;
    g.for_each_marking(|i, m| {
        assert_eq!(m, &g.markings()[i]);
        assert_eq!(m.tokens(chain[i]), 1);
        seen += 1;
        true
    });
    assert_eq!(seen, 1000);
    assert_eq!(g.index_of(&g.markings()[777].clone()), Some(777));
}
