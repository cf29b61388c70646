//! Latency of the live seam (release only, `.ci/run` runs it): from an occupancy message
//! taking the car's target to the new plan on the plan topic, over 100 runs of `autopark
//! serve` against Mosquitto on 127.0.0.1. Each run: movie 1 on the ideal car (which
//! stops at once, so the figure is the software's: the broker both ways, the feed, the
//! drive cut and re-driven, and the kernel and GA planning again); when the first plan
//! (S5) arrives, a connected `mosquitto_pub` sets S5 to 1, and the time to the next plan
//! message is taken. Prints p50 and p95 (the README's figures).
#![cfg(not(debug_assertions))]

mod common;

use common::broker::{self, Broker};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const RUNS: usize = 100;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    // Nearest rank.
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

#[test]
fn occupancy_to_new_plan_latency_over_100_runs() {
    if !broker::available("occupancy_to_new_plan_latency") {
        return;
    }
    let dir = common::tmp("live-latency");
    let b = Broker::start(&dir, "");
    let scenario = common::repo("scenarios/movie1-no-obstacle.toml");
    let s5 = "autopark/paper-lot/space/S5/occupied";
    let plan = "autopark/paper-lot/car/ego/plan";
    let mut ms = Vec::with_capacity(RUNS);
    let mut inside = Vec::with_capacity(RUNS);
    let mut planning = Vec::with_capacity(RUNS);
    // A run whose message lands after the car has entered S5 (the take is refused: our car
    // stands in it) or parked has no re-plan to time: counted as missed, at most 20.
    let mut missed = 0usize;
    let mut run = 0usize;
    while ms.len() < RUNS {
        run += 1;
        assert!(missed <= 20, "{missed} runs without a re-plan");
        // Not retained, so the next run starts with S5 free.
        let mut sensor = b.publisher(s5, false);
        let (rx, _sub) = b.messages(&[plan]);
        let out = dir.join(format!("run{run}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_autopark"))
            .args([
                "serve",
                scenario.to_str().expect("utf-8"),
                "--broker",
                &b.url(),
                "--speed",
                "100",
                "--exit-when-done",
                "--plant",
                "ideal",
                "--settle-ms",
                "50",
                "--out",
                out.to_str().expect("utf-8"),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("serve starts");
        let (_, first) = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("first plan");
        assert!(first.contains("\"space\":\"S5\""), "run {run}: {first}");
        let t0 = Instant::now();
        sensor.send("1");
        let Ok((_, second)) = rx.recv_timeout(Duration::from_secs(10)) else {
            missed += 1;
            let _ = child.kill();
            let _ = child.wait();
            continue;
        };
        let elapsed = t0.elapsed().as_secs_f64() * 1e3;
        assert!(
            !second.contains("\"space\":\"S5\""),
            "run {run}: re-planned into S5"
        );
        ms.push(elapsed);
        assert!(child.wait().expect("serve ends").success(), "run {run}");
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).expect("run.json"))
                .expect("JSON");
        inside.push(
            r["live"]["replan_latency_ms"][0]
                .as_f64()
                .expect("a latency sample"),
        );
        planning.push(
            r["plans"][1]["plan_ms"]
                .as_f64()
                .expect("the re-plan's time"),
        );
        let _ = std::fs::remove_dir_all(&out);
    }
    ms.sort_by(f64::total_cmp);
    inside.sort_by(f64::total_cmp);
    planning.sort_by(f64::total_cmp);
    let (p50, p95) = (percentile(&ms, 50.0), percentile(&ms, 95.0));
    eprintln!(
        "latency, occupancy message to new plan on the topic, {RUNS} runs: p50 {p50:.1} ms, p95 {p95:.1} ms, max {:.1} ms ({missed} runs missed); inside serve (arrival to publication): p50 {:.1} ms, p95 {:.1} ms; of which planning: p50 {:.1} ms, p95 {:.1} ms",
        ms[RUNS - 1],
        percentile(&inside, 50.0),
        percentile(&inside, 95.0),
        percentile(&planning, 50.0),
        percentile(&planning, 95.0)
    );
    // A regression guard well above the 50 ms goal, so a loaded CI machine passes; the
    // measured figure is the README's.
    assert!(p95 < 250.0, "p95 {p95:.1} ms");
}
