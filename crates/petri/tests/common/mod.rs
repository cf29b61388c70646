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
