//! The whole loop on the shipped movie scenarios.

use autopark::controller::TwoStageController;
use autopark::scenario::Scenario;
use autopark::sim::{simulate, DirectRoutes, Outcome, RunRecord, SimOptions};

fn load(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).unwrap()
}

fn run(name: &str) -> RunRecord {
    let sc = load(name);
    let mut ctrl = TwoStageController::paper_unoptimised();
    let r = simulate(
        &sc,
        &mut ctrl,
        &mut DirectRoutes,
        &SimOptions::from_scenario(&sc),
    );
    println!(
        "{name}: {:?} {} space {:?} replans {} gears {} len {:.1} coll {} err {:.3} m {:.2} deg wall {:.0} ms events {:?}",
        r.outcome, r.reason, r.space, r.replans, r.gear_changes, r.length_m, r.collisions, r.final_error_m, r.final_error_deg, r.wall_ms,
        r.events.iter().map(|e| format!("{:.1}:{}:{}", e.t, e.kind, e.detail)).collect::<Vec<_>>()
    );
    r
}

#[test]
fn paper_lot_parks() {
    let r = run("paper-lot.toml");
    assert_eq!(r.outcome, Outcome::Parked);
    assert_eq!(r.collisions, 0);
}
