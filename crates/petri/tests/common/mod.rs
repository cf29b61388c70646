//! Small nets shared by the integration tests (included with `mod`).
#![allow(dead_code)]

use petri::{Net, PlaceId, TransitionId};

/// p1 (2 tokens), p2 (0), p3 (1);
/// t1: p1 --2--> t1 --> p2;  t2: p2 + p3 --> t2 --> p1 + p3 (self-loop on p3).
pub fn two_transition_net() -> (Net, [PlaceId; 3], [TransitionId; 2]) {
    let mut net = Net::new();
    let p1 = net.add_place("p1", 2).unwrap();
    let p2 = net.add_place("p2", 0).unwrap();
    let p3 = net.add_place("p3", 1).unwrap();
    let t1 = net.add_transition("t1").unwrap();
    let t2 = net.add_transition("t2").unwrap();
    net.add_arc_in(p1, t1, 2).unwrap();
    net.add_arc_out(t1, p2, 1).unwrap();
    net.add_arc_in(p2, t2, 1).unwrap();
    net.add_arc_in(p3, t2, 1).unwrap();
    net.add_arc_out(t2, p1, 1).unwrap();
    net.add_arc_out(t2, p3, 1).unwrap();
    (net, [p1, p2, p3], [t1, t2])
}

/// Two processes sharing one lock: places lock, idle0, cs0, idle1, cs1;
/// transitions enter0, leave0, enter1, leave1.
pub fn mutex_net() -> Net {
    let mut net = Net::new();
    let lock = net.add_place("lock", 1).unwrap();
    for k in 0..2 {
        let idle = net.add_place(&format!("idle{k}"), 1).unwrap();
        let cs = net.add_place(&format!("cs{k}"), 0).unwrap();
        let enter = net.add_transition(&format!("enter{k}")).unwrap();
        let leave = net.add_transition(&format!("leave{k}")).unwrap();
        net.add_arc_in(idle, enter, 1).unwrap();
        net.add_arc_in(lock, enter, 1).unwrap();
        net.add_arc_out(enter, cs, 1).unwrap();
        net.add_arc_in(cs, leave, 1).unwrap();
        net.add_arc_out(leave, idle, 1).unwrap();
        net.add_arc_out(leave, lock, 1).unwrap();
    }
    net
}

/// Producer / consumer through a buffer of capacity 2.
/// Places: p_ready(1), p_wait, buffer (cap 2), c_ready(1), c_wait.
/// produce: p_ready -> p_wait; deliver: p_wait -> p_ready + buffer;
/// take: buffer + c_ready -> c_wait; consume: c_wait -> c_ready.
pub fn producer_consumer() -> Net {
    let mut net = Net::new();
    let pr = net.add_place("p_ready", 1).unwrap();
    let pw = net.add_place("p_wait", 0).unwrap();
    let buf = net.add_place("buffer", 0).unwrap();
    net.set_place_capacity(buf, Some(2)).unwrap();
    let cr = net.add_place("c_ready", 1).unwrap();
    let cw = net.add_place("c_wait", 0).unwrap();
    let produce = net.add_transition("produce").unwrap();
    let deliver = net.add_transition("deliver").unwrap();
    let take = net.add_transition("take").unwrap();
    let consume = net.add_transition("consume").unwrap();
    net.add_arc_in(pr, produce, 1).unwrap();
    net.add_arc_out(produce, pw, 1).unwrap();
    net.add_arc_in(pw, deliver, 1).unwrap();
    net.add_arc_out(deliver, pr, 1).unwrap();
    net.add_arc_out(deliver, buf, 1).unwrap();
    net.add_arc_in(buf, take, 1).unwrap();
    net.add_arc_in(cr, take, 1).unwrap();
    net.add_arc_out(take, cw, 1).unwrap();
    net.add_arc_in(cw, consume, 1).unwrap();
    net.add_arc_out(consume, cr, 1).unwrap();
    net
}

/// A token going round `n` places: p0 (1 token) -t0-> p1 -t1-> ... -> p0.
pub fn cycle_net(n: usize) -> Net {
    let mut net = Net::new();
    let places: Vec<PlaceId> = (0..n)
        .map(|i| net.add_place(&format!("p{i}"), u32::from(i == 0)).unwrap())
        .collect();
    for i in 0..n {
        let t = net.add_transition(&format!("t{i}")).unwrap();
        net.add_arc_in(places[i], t, 1).unwrap();
        net.add_arc_out(t, places[(i + 1) % n], 1).unwrap();
    }
    net
}

/// Two processes taking two locks in opposite order (the textbook deadlock).
/// Places a0(1) a1 a2 b0(1) b1 b2 l1(1) l2(1); transitions
/// tA1: a0 + l1 -> a1, tA2: a1 + l2 -> a2, tA3: a2 -> a0 + l1 + l2,
/// tB1: b0 + l2 -> b1, tB2: b1 + l1 -> b2, tB3: b2 -> b0 + l1 + l2.
pub fn two_locks() -> Net {
    let mut net = Net::new();
    let ids = ["a0", "a1", "a2", "b0", "b1", "b2", "l1", "l2"];
    let marked = ["a0", "b0", "l1", "l2"];
    for id in ids {
        net.add_place(id, u32::from(marked.contains(&id))).unwrap();
    }
    let p = |net: &Net, id: &str| net.place_id(id).unwrap();
    let spec: [(&str, &[&str], &[&str]); 6] = [
        ("tA1", &["a0", "l1"], &["a1"]),
        ("tA2", &["a1", "l2"], &["a2"]),
        ("tA3", &["a2"], &["a0", "l1", "l2"]),
        ("tB1", &["b0", "l2"], &["b1"]),
        ("tB2", &["b1", "l1"], &["b2"]),
        ("tB3", &["b2"], &["b0", "l1", "l2"]),
    ];
    for (t, ins, outs) in spec {
        let t = net.add_transition(t).unwrap();
        for i in ins {
            let q = p(&net, i);
            net.add_arc_in(q, t, 1).unwrap();
        }
        for o in outs {
            let q = p(&net, o);
            net.add_arc_out(t, q, 1).unwrap();
        }
    }
    net
}

/// Not free-choice, Commoner fails, yet no deadlock: one token goes round
/// a(1) -t-> b -u-> a, and w: a + b -> c would need both at once, which the
/// P-invariant a + b + 2c = 1 never allows. {a, b} is a siphon whose largest trap
/// is empty (w takes from it and puts into c).
pub fn guarded_cycle() -> Net {
    let mut net = Net::new();
    let a = net.add_place("a", 1).unwrap();
    let b = net.add_place("b", 0).unwrap();
    let c = net.add_place("c", 0).unwrap();
    let t = net.add_transition("t").unwrap();
    let u = net.add_transition("u").unwrap();
    let w = net.add_transition("w").unwrap();
    net.add_arc_in(a, t, 1).unwrap();
    net.add_arc_out(t, b, 1).unwrap();
    net.add_arc_in(b, u, 1).unwrap();
    net.add_arc_out(u, a, 1).unwrap();
    net.add_arc_in(a, w, 1).unwrap();
    net.add_arc_in(b, w, 1).unwrap();
    net.add_arc_out(w, c, 1).unwrap();
    net
}

/// The paper's 3 x 3 demonstrative net (car in P8, one free space), as written
/// by `autopark net --demo-case` into tests/data/paper-3x3.pnml.
pub fn paper_3x3() -> Net {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/paper-3x3.pnml");
    let xml = std::fs::read_to_string(path).unwrap();
    Net::from_pnml(&xml).unwrap()
}

/// Every net the structural tests use, by name (the cross-check script reads
/// them as PNML through `examples/structure.rs --dump`).
pub fn structural_nets() -> Vec<(&'static str, Net)> {
    vec![
        ("mutex", mutex_net()),
        ("producer-consumer", producer_consumer()),
        ("cycle3", cycle_net(3)),
        ("two-locks", two_locks()),
        ("guarded-cycle", guarded_cycle()),
        ("paper-3x3", paper_3x3()),
    ]
}
