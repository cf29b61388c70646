//! DOT export: exact text for a small net, and the reachability graph drawing.

mod common;

use common::{mutex_net, two_transition_net};

#[test]
fn net_dot_draws_marking_shapes_and_weights() {
    let (net, _, [t1, _]) = two_transition_net();
    let m1 = net.fire(&net.initial_marking(), t1).unwrap();
    let expected = "digraph \"net\" {
  rankdir=LR;
  node [fontname=\"Helvetica\"];
  \"p1\" [shape=circle, label=\"p1\\n0\"];
  \"p2\" [shape=circle, label=\"p2\\n1\"];
  \"p3\" [shape=circle, label=\"p3\\n1\"];
  \"t1\" [shape=box, label=\"t1\"];
  \"t2\" [shape=box, label=\"t2\"];
  \"p1\" -> \"t1\" [label=\"2\"];
  \"t1\" -> \"p2\";
  \"p2\" -> \"t2\";
  \"p3\" -> \"t2\";
  \"t2\" -> \"p1\";
  \"t2\" -> \"p3\";
}
";
    assert_eq!(net.to_dot(&m1), expected);
}

#[test]
fn reachability_dot_has_one_node_per_marking_and_one_edge_per_firing() {
    let net = mutex_net();
    let g = net.reachability(&net.initial_marking(), 100).unwrap();
    let dot = g.to_dot(&net);
    assert!(dot.contains("m0 [label=\"M0: lock=1 idle0=1 idle1=1\"]"));
    assert!(dot.contains("m1 -> m0 [label=\"leave0\"]"));
    assert_eq!(dot.matches(" -> ").count(), 4);
    assert_eq!(dot.matches("[label=\"M").count(), 3);
}
