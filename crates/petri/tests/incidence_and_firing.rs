//! Incidence matrices computed by hand, single firings and firing vectors.

mod common;

use common::two_transition_net;
use petri::{FireError, Marking, Net};

#[test]
fn incidence_matrices_match_hand_computation() {
    let (net, _, _) = two_transition_net();
    let pre = net.pre_matrix();
    let post = net.post_matrix();
    let w = net.incidence_matrix();
    // W- (rows p1 p2 p3, columns t1 t2): t1 takes 2 from p1; t2 takes 1 from p2 and p3.
    let expect_pre = [[2, 0], [0, 1], [0, 1]];
    // W+: t1 puts 1 in p2; t2 puts 1 in p1 and gives p3 back.
    let expect_post = [[0, 1], [1, 0], [0, 1]];
    // W = W+ - W-: the self-loop on p3 cancels out.
    let expect_w = [[-2, 1], [1, -1], [0, 0]];
    assert_eq!((pre.rows(), pre.cols()), (3, 2));
    for r in 0..3 {
        for c in 0..2 {
            assert_eq!(pre.get(r, c), Some(expect_pre[r][c]), "W-({r},{c})");
            assert_eq!(post.get(r, c), Some(expect_post[r][c]), "W+({r},{c})");
            assert_eq!(w.get(r, c), Some(expect_w[r][c]), "W({r},{c})");
        }
    }
    assert_eq!(pre.get(3, 0), None);
    assert_eq!(w.get_by_label("p1", "t1"), Some(-2));
    assert_eq!(w.to_string(), "*  t1 t2\np1 -2  1\np2  1 -1\np3  0  0\n");
    assert_eq!(pre.to_string(), "*  t1 t2\np1  2  0\np2  0  1\np3  0  1\n");
}

#[test]
fn single_firing_follows_the_arcs() {
    let (net, [p1, p2, p3], [t1, t2]) = two_transition_net();
    let m0 = net.initial_marking();
    assert_eq!(m0.as_slice(), &[2, 0, 1]);
    assert_eq!(net.enabled(&m0).unwrap(), vec![t1]);
    let m1 = net.fire(&m0, t1).unwrap();
    assert_eq!(m1.as_slice(), &[0, 1, 1]);
    assert_eq!(
        net.fire(&m1, t1),
        Err(FireError::NotEnabled {
            transition: "t1".into(),
            place: "p1".into(),
            needed: 2,
            available: 0
        })
    );
    let m2 = net.fire(&m1, t2).unwrap();
    assert_eq!((m2.tokens(p1), m2.tokens(p2), m2.tokens(p3)), (1, 0, 1));
    assert_eq!(
        net.fire(&Marking::new(vec![1, 0]), t1),
        Err(FireError::MarkingSize {
            expected: 3,
            found: 2
        })
    );
}

#[test]
fn capacity_blocks_firing() {
    let mut net = Net::new();
    let src = net.add_place("src", 3).unwrap();
    let dst = net.add_place("dst", 1).unwrap();
    net.set_place_capacity(dst, Some(2)).unwrap();
    let t = net.add_transition("move").unwrap();
    net.add_arc_in(src, t, 1).unwrap();
    net.add_arc_out(t, dst, 1).unwrap();
    let m1 = net.fire(&net.initial_marking(), t).unwrap();
    assert_eq!(m1.as_slice(), &[2, 2]);
    assert!(!net.is_enabled(&m1, t).unwrap());
    assert_eq!(
        net.fire(&m1, t),
        Err(FireError::CapacityExceeded {
            transition: "move".into(),
            place: "dst".into(),
            capacity: 2,
            would_hold: 3
        })
    );
    assert!(matches!(
        net.fire_vector(&net.initial_marking(), &[2]),
        Err(FireError::CapacityExceeded { would_hold: 3, .. })
    ));
}

#[test]
fn firing_vector_equals_sequential_firings_when_step_enabled() {
    let (net, _, [t1, t2]) = two_transition_net();
    // From (4,1,1), sigma = (1,1): W- sigma = (2,1,1) <= M, so the step is enabled
    // and M' = M + W sigma = (4-2+1, 1+1-1, 1) = (3,1,1).
    let m = Marking::new(vec![4, 1, 1]);
    let step = net.fire_vector(&m, &[1, 1]).unwrap();
    assert_eq!(step.as_slice(), &[3, 1, 1]);
    let seq = net.fire(&net.fire(&m, t1).unwrap(), t2).unwrap();
    assert_eq!(step, seq);
    let seq_other_order = net.fire(&net.fire(&m, t2).unwrap(), t1).unwrap();
    assert_eq!(step, seq_other_order);
}

#[test]
fn firing_vector_refused_when_m_below_pre_times_sigma() {
    let (net, _, [t1, t2]) = two_transition_net();
    let m0 = net.initial_marking(); // (2,0,1)
                                    // Sequentially t1 then t2 is fine: (2,0,1) -> (0,1,1) -> (1,0,1) ...
    let seq = net.fire(&net.fire(&m0, t1).unwrap(), t2).unwrap();
    assert_eq!(seq.as_slice(), &[1, 0, 1]);
    // ... but as one step t2 would need the token t1 has not produced yet:
    // W- sigma = (2,1,1) and M0(p2) = 0 < 1.
    assert_eq!(
        net.fire_vector(&m0, &[1, 1]),
        Err(FireError::NotEnabled {
            transition: "step".into(),
            place: "p2".into(),
            needed: 1,
            available: 0
        })
    );
    // sigma = (2,0) needs 4 tokens in p1.
    assert!(matches!(
        net.fire_vector(&m0, &[2, 0]),
        Err(FireError::NotEnabled {
            needed: 4,
            available: 2,
            ..
        })
    ));
    assert_eq!(
        net.fire_vector(&m0, &[1]),
        Err(FireError::VectorSize {
            expected: 2,
            found: 1
        })
    );
    // The zero vector is always enabled and changes nothing.
    assert_eq!(net.fire_vector(&m0, &[0, 0]).unwrap(), m0);
}
