//! Two processes sharing a lock: prints W-, W+, W and the reachability graph,
//! and writes the net's DOT drawing to the path given as first argument (or to
//! stdout when none is given).
//!
//! `cargo run -p petri --example mutex -- mutex.dot`

use std::error::Error;

use petri::Net;

fn build() -> Result<Net, petri::NetError> {
    let mut net = Net::new();
    net.set_id("mutex");
    let lock = net.add_place("lock", 1)?;
    for k in 0..2 {
        let idle = net.add_place(&format!("idle{k}"), 1)?;
        let cs = net.add_place(&format!("cs{k}"), 0)?;
        let enter = net.add_transition(&format!("enter{k}"))?;
        let leave = net.add_transition(&format!("leave{k}"))?;
        net.add_arc_in(idle, enter, 1)?;
        net.add_arc_in(lock, enter, 1)?;
        net.add_arc_out(enter, cs, 1)?;
        net.add_arc_in(cs, leave, 1)?;
        net.add_arc_out(leave, idle, 1)?;
        net.add_arc_out(leave, lock, 1)?;
    }
    Ok(net)
}

fn main() -> Result<(), Box<dyn Error>> {
    let net = build()?;
    let m0 = net.initial_marking();
    let graph = net.reachability(&m0, 10_000)?;
    // With the DOT on stdout, the report goes to stderr so the two do not mix.
    let mut report = String::new();
    report.push_str(&format!("W- (input)\n{}\n", net.pre_matrix()));
    report.push_str(&format!("W+ (output)\n{}\n", net.post_matrix()));
    report.push_str(&format!("W = W+ - W-\n{}\n", net.incidence_matrix()));
    report.push_str(&format!(
        "reachability graph: {} markings, {} edges, complete: {}\n",
        graph.len(),
        graph.edges().len(),
        graph.is_complete()
    ));
    for (i, m) in graph.markings().iter().enumerate() {
        report.push_str(&format!("  M{i} = {m}  {}\n", net.describe_marking(m)));
    }
    for e in graph.edges() {
        let t = net.transition(e.transition).map(|t| t.id()).unwrap_or("?");
        report.push_str(&format!("  M{} -{t}-> M{}\n", e.from, e.to));
    }
    let deadlocks = graph.deadlocks(&net);
    report.push_str(&format!(
        "deadlocks: {:?} (exact: {}), place bounds: {:?}\n",
        deadlocks.value,
        deadlocks.exact,
        graph.place_bounds().value
    ));
    let dot = net.to_dot(&m0);
    match std::env::args().nth(1) {
        Some(path) => {
            print!("{report}");
            std::fs::write(&path, dot)?;
            println!("DOT written to {path}");
        }
        None => {
            eprint!("{report}");
            print!("{dot}");
        }
    }
    Ok(())
}
