//! `autopark serve` against a real Mosquitto on 127.0.0.1: the paper's movie 3 played
//! over the broker (issue #17's end-to-end test), refusals of other lots' and our
//! outputs' topics, a broker killed and restarted mid-run, and a flood of malformed
//! messages. Skipped with a message when Mosquitto is absent, failed under `CI=true`.

mod common;

use common::broker::{self, Broker};
use serde_json::Value;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const SCENARIO: &str = "scenarios/movie1-no-obstacle.toml";
const S5: &str = "autopark/paper-lot/space/S5/occupied";
const POSE: &str = "autopark/paper-lot/car/ego/pose";
const PLAN: &str = "autopark/paper-lot/car/ego/plan";
const STATUS: &str = "autopark/paper-lot/car/ego/status";

/// `autopark serve` of movie 1 at `speed` on the realistic car set up as
/// `paper-lot-real-car.toml` sets it up (curvature reserve 0.2, the controller tuned on
/// that car), the guard off unless `guard`. With movie 1's own settings (reserve 0, the
/// unoptimised controller) and no guard, `autopark run` of movie 3 with S5 taken at
/// 8.00 or 8.05 s touches (3 and 5 contact steps): the live tests would then test the
/// plant, not the seam.
fn serve(b: &Broker, out: &Path, speed: &str, guard: bool) -> Child {
    let scenario = common::repo(SCENARIO);
    let tuned = common::repo("controllers/tuned-realistic.fll");
    let url = b.url();
    let out_s = out.display().to_string();
    let mut args = vec![
        "serve",
        scenario.to_str().expect("utf-8 path"),
        "--broker",
        &url,
        "--speed",
        speed,
        "--exit-when-done",
        "--out",
        &out_s,
        "--plant",
        "realistic",
        "--curvature-reserve",
        "0.2",
        "--controller",
        tuned.to_str().expect("utf-8 path"),
    ];
    if !guard {
        args.push("--no-guard");
    }
    Command::new(env!("CARGO_BIN_EXE_autopark"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("autopark serve starts")
}

/// Simulated time of a pose message.
fn pose_t(payload: &str) -> f64 {
    serde_json::from_str::<Value>(payload).expect("pose is JSON")["t"]
        .as_f64()
        .expect("pose has t")
}

/// Waits for `child` to end (at most `limit`), calling `each` on every message; returns
/// the exit status and stderr.
fn drive(
    child: &mut Child,
    rx: &mpsc::Receiver<(String, String)>,
    limit: Duration,
    mut each: impl FnMut(&str, &str),
) -> (bool, String) {
    let t0 = Instant::now();
    loop {
        while let Ok((t, p)) = rx.recv_timeout(Duration::from_millis(20)) {
            each(&t, &p);
        }
        if let Some(status) = child.try_wait().expect("serve waits") {
            while let Ok((t, p)) = rx.try_recv() {
                each(&t, &p);
            }
            let mut err = String::new();
            use std::io::Read;
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            return (status.success(), err);
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            panic!("serve did not end within {limit:?}");
        }
    }
}

fn run_json(out: &Path) -> Value {
    let text = std::fs::read_to_string(out.join("run.json")).expect("run.json written");
    serde_json::from_str(&text).expect("run.json is JSON")
}

/// The checks every run that re-planned away from S5 must pass.
fn parked_elsewhere(r: &Value) {
    assert_eq!(r["outcome"], "parked", "reason: {}", r["reason"]);
    assert_ne!(r["space"], "S5");
    assert!(r["replans"].as_u64().expect("replans") >= 1);
    assert_eq!(r["collisions"], 0, "contact steps");
    assert_eq!(r["touching_motions"], 0);
    assert_eq!(r["guard_stops"], 0, "the guard is off");
    assert_eq!(
        r["plans"][0]["space"], "S5",
        "the first plan is movie 1's S5"
    );
}

#[test]
fn movie3_played_over_the_broker_replans_away_from_s5() {
    if !broker::available("movie3_played_over_the_broker") {
        return;
    }
    let dir = common::tmp("live-movie3");
    let b = Broker::start(&dir, "");
    let (rx, _sub) = b.messages(&[POSE, PLAN]);
    let mut sensor = b.publisher(S5, true);
    let mut child = serve(&b, &dir.join("out"), "10", false);
    let mut published_at = None;
    let mut plans: Vec<Value> = Vec::new();
    let mut poses = 0usize;
    let (ok, err) = drive(
        &mut child,
        &rx,
        Duration::from_secs(240),
        |topic, payload| {
            if topic == POSE {
                poses += 1;
                let t = pose_t(payload);
                if published_at.is_none() && t >= 8.0 {
                    sensor.send("1");
                    published_at = Some(t);
                }
            } else if topic == PLAN {
                plans.push(serde_json::from_str(payload).expect("plan is JSON"));
            }
        },
    );
    assert!(ok, "serve failed: {err}");
    let at = published_at.expect("the car drove 8 simulated seconds");
    let r = run_json(&dir.join("out"));
    parked_elsewhere(&r);
    // The change reached the marking at the step it was taken, in the kernel's terms.
    let ev = r["events"]
        .as_array()
        .expect("events")
        .iter()
        .find(|e| e["kind"] == "occupy")
        .expect("an occupy event");
    assert_eq!(ev["detail"], "S5 is taken (sensor)");
    let t_ev = ev["t"].as_f64().expect("event t");
    // Published at pose t >= 8.0; taken within 1 simulated s (0.1 s wall at speed 10).
    assert!(
        t_ev >= at && t_ev < at + 1.0,
        "taken at {t_ev}, published at {at}"
    );
    // The kernel plans again without S5's Free token.
    let t_replan = r["plans"][1]["t"].as_f64().expect("re-plan t");
    let at_replan = r["markings"]
        .as_array()
        .expect("markings")
        .iter()
        .find(|m| m["t"].as_f64() == Some(t_replan) && m["tokens"]["Free_S5"] == 0);
    assert!(
        at_replan.is_some(),
        "no marking without Free_S5 at the re-plan"
    );
    // Exactly what `autopark run` does with the same change as a timed event at the
    // step the sensor's message was taken: the same steps and markings.
    assert_same_as_run(&dir, &r, t_ev);
    // On the plan topic: S5 first, then the re-plan elsewhere.
    assert!(plans.len() >= 2, "plans on the topic: {}", plans.len());
    assert_eq!(plans[0]["space"], "S5");
    assert_ne!(plans[1]["space"], "S5");
    assert_eq!(plans.len(), r["plans"].as_array().expect("plans").len());
    // 10 Hz of simulated time: one pose per 0.1 s driven, give or take the stops.
    let t_end = r["steps"].as_array().and_then(|s| s.last()).expect("steps")["t"]
        .as_f64()
        .expect("t");
    assert!(
        (poses as f64) > 0.9 * t_end / 0.1,
        "{poses} poses over {t_end} s"
    );
    let live = &r["live"]["counters"];
    assert_eq!(live["applied"], 1);
    assert_eq!(live["malformed"], 0);
    assert!(
        r["live"]["replan_latency_ms"]
            .as_array()
            .expect("latency")
            .len()
            == 1
    );
}

/// Runs movie 1 with S5 taken at `t_ev` as a scenario event through `autopark run`,
/// with the live run's settings, and compares the records.
fn assert_same_as_run(dir: &Path, live: &Value, t_ev: f64) {
    let text = std::fs::read_to_string(common::repo(SCENARIO)).expect("movie 1");
    let file = dir.join("movie1-with-event.toml");
    let text = format!("{text}\n[[events]]\nat_s = {t_ev:?}\noccupy = \"S5\"\n");
    std::fs::write(&file, text).expect("scenario written");
    let out = dir.join("batch");
    let tuned = common::repo("controllers/tuned-realistic.fll");
    let o = common::autopark(&[
        "run",
        file.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
        "--no-guard",
        "--plant",
        "realistic",
        "--curvature-reserve",
        "0.2",
        "--controller",
        tuned.to_str().expect("utf-8"),
    ]);
    let r = run_json(&out);
    assert!(o.status.success() || r["outcome"] != "parked");
    for key in [
        "outcome",
        "space",
        "replans",
        "collisions",
        "steps",
        "markings",
    ] {
        assert!(
            r[key] == live[key],
            "{key} differs from `autopark run` with the event at {t_ev}"
        );
    }
}

#[test]
fn other_lots_and_our_outputs_change_nothing_and_are_counted() {
    if !broker::available("other_lots_and_our_outputs") {
        return;
    }
    let dir = common::tmp("live-refusals");
    let b = Broker::start(&dir, "");
    let (rx, _sub) = b.messages(&[POSE]);
    let mut child = serve(&b, &dir.join("out"), "20", false);
    let mut sent = false;
    let (ok, err) = drive(
        &mut child,
        &rx,
        Duration::from_secs(240),
        |topic, payload| {
            if !sent && topic == POSE && pose_t(payload) >= 2.0 {
                sent = true;
                // Another lot's sensor for a space of the same name, retained and live.
                b.publish("autopark/other-lot/space/S5/occupied", "1", true);
                b.publish("autopark/other-lot/space/S5/occupied", "1", false);
                // Our car's own output topics: a fake plan to S1 and a fake status.
                b.publish(PLAN, r#"{"space":"S1","segments":[]}"#, false);
                b.publish(STATUS, r#"{"state":"parked"}"#, false);
                // A space this lot does not have, and a topic no sensor uses.
                b.publish("autopark/paper-lot/space/S99/occupied", "1", false);
                b.publish("autopark/paper-lot/space/S5/taken", "1", false);
            }
        },
    );
    assert!(ok, "serve failed: {err}");
    assert!(sent, "the car drove 2 simulated seconds");
    let r = run_json(&dir.join("out"));
    // Nothing changed: movie 1 parks in S5, no space was taken.
    assert_eq!(r["outcome"], "parked", "reason: {}", r["reason"]);
    assert_eq!(r["space"], "S5");
    let kinds: Vec<&str> = r["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter_map(|e| e["kind"].as_str())
        .collect();
    assert!(
        !kinds.iter().any(|k| *k == "occupy" || *k == "unknown"),
        "{kinds:?}"
    );
    assert!(r["plans"]
        .as_array()
        .expect("plans")
        .iter()
        .all(|p| p["space"] == "S5"));
    let c = &r["live"]["counters"];
    assert_eq!(c["other_lot"], 2, "{c}");
    assert_eq!(c["output_topic"], 2, "{c}");
    assert_eq!(c["unknown_space"], 1, "{c}");
    assert_eq!(c["unknown_topic"], 1, "{c}");
    assert_eq!(c["applied"], 0, "{c}");
    assert_eq!(c["received"], 6, "{c}");
    assert!(err.contains("another lot's topic"), "logged once: {err}");
}

#[test]
fn broker_killed_and_restarted_mid_run_the_car_stops_resumes_and_parks() {
    if !broker::available("broker_killed_and_restarted") {
        return;
    }
    let dir = common::tmp("live-restart");
    let mut b = Broker::start(&dir, "");
    let (rx, _sub) = b.messages(&[POSE]);
    let mut child = serve(&b, &dir.join("out"), "10", true);
    let t0 = Instant::now();
    let killed_at = loop {
        let (topic, payload) = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("poses before the kill");
        if topic == POSE && pose_t(&payload) >= 5.0 {
            break pose_t(&payload);
        }
        assert!(t0.elapsed() < Duration::from_secs(60));
    };
    b.kill();
    std::thread::sleep(Duration::from_secs(2));
    b.restart();
    let (rx2, _sub2) = b.messages(&[POSE]);
    let (ok, err) = drive(&mut child, &rx2, Duration::from_secs(240), |_, _| {});
    assert!(ok, "serve failed: {err}");
    let r = run_json(&dir.join("out"));
    assert_eq!(r["outcome"], "parked", "reason: {}", r["reason"]);
    assert_eq!(r["collisions"], 0);
    assert_eq!(r["touching_motions"], 0);
    let c = &r["live"]["counters"];
    assert_eq!(c["link_losses"], 1, "{c}");
    assert_eq!(c["link_stops"], 1, "{c}");
    let event = |kind: &str| {
        r["events"]
            .as_array()
            .expect("events")
            .iter()
            .find(|e| e["kind"] == kind)
            .and_then(|e| e["t"].as_f64())
            .unwrap_or_else(|| panic!("a {kind} event"))
    };
    let (lost, stopped, back) = (event("link-lost"), event("stop"), event("link-back"));
    assert!(
        lost >= killed_at && lost < killed_at + 1.0,
        "lost at {lost}, killed at {killed_at}"
    );
    // 2 s wall without a broker is at least 20 simulated s at speed 10, standing.
    assert!(back - stopped >= 15.0, "stood from {stopped} to {back}");
    let steps = r["steps"].as_array().expect("steps");
    let moving = steps.iter().any(|s| {
        let t = s["t"].as_f64().unwrap_or(0.0);
        // After the stop (the realistic car rolls on for a while once told to stop).
        t > stopped + 1e-6 && t < back - 1e-6 && s["v"].as_f64().unwrap_or(0.0) != 0.0
    });
    assert!(!moving, "the car moved while the broker was away");
    assert!(
        steps.iter().any(|s| s["t"].as_f64().unwrap_or(0.0) > back),
        "resumed"
    );
}

/// Resident and peak memory of a process, kB (`/proc/PID/status`).
fn memory_kb(pid: u32) -> (u64, u64) {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    let field = |name: &str| {
        s.lines()
            .find(|l| l.starts_with(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

#[test]
fn ten_thousand_malformed_messages_are_counted_and_memory_stays_flat() {
    if !broker::available("ten_thousand_malformed") {
        return;
    }
    let dir = common::tmp("live-flood");
    let b = Broker::start(&dir, "max_queued_messages 20000");
    let (rx, _sub) = b.messages(&[POSE]);
    let mut child = serve(&b, &dir.join("out"), "5", false);
    let pid = child.id();
    let mut before = None;
    let mut after = None;
    let (ok, err) = drive(
        &mut child,
        &rx,
        Duration::from_secs(300),
        |topic, payload| {
            if topic != POSE || after.is_some() || pose_t(payload) < 2.0 {
                return;
            }
            before = Some(memory_kb(pid));
            let lines: String = (0..10_000)
                .map(|i| match i % 4 {
                    0 => format!("garbage {i}\n"),
                    1 => format!("{{\"occupied\": {}}}\n", i + 2),
                    2 => "{not json\n".to_string(),
                    _ => format!("{}\n", i + 2),
                })
                .collect();
            b.publish_lines(S5, &lines);
            std::thread::sleep(Duration::from_secs(1));
            after = Some(memory_kb(pid));
        },
    );
    assert!(ok, "serve failed: {err}");
    let (before, after) = (before.expect("measured"), after.expect("measured"));
    let r = run_json(&dir.join("out"));
    assert_eq!(r["outcome"], "parked", "reason: {}", r["reason"]);
    assert_eq!(r["space"], "S5", "nothing was taken");
    let c = &r["live"]["counters"];
    assert_eq!(c["malformed"], 10_000, "{c}");
    assert_eq!(c["applied"], 0, "{c}");
    let grown_kb = after.0 as i64 - before.0 as i64;
    eprintln!(
        "flood: RSS {} kB before, {} kB after 10,000 malformed messages ({grown_kb:+} kB); peak {} kB",
        before.0, after.0, after.1
    );
    // Measured: +16 to +24 kB. A payload kept per message (a leak) grows it by ~500 kB.
    assert!(grown_kb < 256, "RSS grew by {grown_kb} kB");
    assert_eq!(
        err.matches("payload must be").count(),
        1,
        "logged once: {err}"
    );
}

#[test]
fn stale_out_of_order_repeated_and_oversized_reports_are_counted_and_not_planned_into() {
    if !broker::available("stale_out_of_order_repeated_and_oversized") {
        return;
    }
    let dir = common::tmp("live-faults");
    let b = Broker::start(&dir, "");
    // S5 reported free before the start: the net is built on it and the car plans for
    // it; no report follows, so after the time to live it is unknown.
    b.publish(S5, "0", true);
    let (rx, _sub) = b.messages(&[POSE]);
    let scenario = common::repo(SCENARIO);
    let tuned = common::repo("controllers/tuned-realistic.fll");
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_autopark"))
        .args([
            "serve",
            scenario.to_str().expect("utf-8"),
            "--broker",
            &b.url(),
            "--speed",
            "10",
            "--exit-when-done",
            "--no-guard",
            "--out",
            out.to_str().expect("utf-8"),
            "--plant",
            "realistic",
            "--curvature-reserve",
            "0.2",
            "--controller",
            tuned.to_str().expect("utf-8"),
            "--ttl-s",
            "0.5",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("serve starts");
    let s7 = "autopark/paper-lot/space/S7/occupied";
    let mut sent = false;
    let (ok, err) = drive(
        &mut child,
        &rx,
        Duration::from_secs(240),
        |topic, payload| {
            if !sent && topic == POSE && pose_t(payload) >= 1.0 {
                sent = true;
                b.publish(s7, r#"{"occupied":1,"seq":3}"#, false);
                b.publish(s7, r#"{"occupied":0,"seq":2}"#, false);
                b.publish(s7, r#"{"occupied":1,"seq":4}"#, false);
                b.publish(S5, &"0".repeat(5000), false);
            }
        },
    );
    assert!(ok, "serve failed: {err}");
    let r = run_json(&out);
    let c = &r["live"]["counters"];
    assert_eq!(r["live"]["initial_reports"]["S5"], false, "{}", r["live"]);
    assert_eq!(c["out_of_order"], 1, "{c}");
    assert_eq!(c["duplicate"], 1, "{c}");
    assert_eq!(c["oversized"], 1, "{c}");
    assert_eq!(c["applied"], 2, "S5 at the start, S7 seq 3: {c}");
    assert_eq!(c["expired"], 2, "S5 and S7: {c}");
    let events = r["events"].as_array().expect("events");
    let t_of = |kind: &str, detail: &str| {
        events
            .iter()
            .find(|e| {
                e["kind"] == kind && e["detail"].as_str().is_some_and(|d| d.starts_with(detail))
            })
            .and_then(|e| e["t"].as_f64())
    };
    let unknown_s5 = t_of("unknown", "S5").expect("S5 became unknown");
    let taken_s7 = t_of("occupy", "S7 is taken").expect("S7 taken at seq 3");
    let unknown_s7 = t_of("unknown", "S7").expect("S7 became unknown");
    assert!(unknown_s7 > taken_s7);
    // Never planned into once unknown: the first plan (on the fresh report) is for S5;
    // S5 expires within 0.2 s of wall time into the run (0.5 s after its report, which
    // came before the 0.3 s settle and the first plan), before any other plan, and
    // every later plan targets another space.
    let spaces: Vec<&str> = r["plans"]
        .as_array()
        .expect("plans")
        .iter()
        .filter_map(|p| p["space"].as_str())
        .collect();
    assert_eq!(spaces.first(), Some(&"S5"), "{spaces:?}");
    assert!(
        spaces.len() >= 2,
        "no re-plan after S5 became unknown: {spaces:?}"
    );
    assert!(
        spaces[1..].iter().all(|s| *s != "S5" && *s != "S7"),
        "{spaces:?}"
    );
    let t_second = r["plans"][1]["t"].as_f64().expect("t");
    assert!(
        unknown_s5 <= t_second,
        "S5 unknown at {unknown_s5}, re-plan at {t_second}"
    );
    assert_eq!(r["collisions"], 0);
}

#[test]
fn an_unreachable_broker_is_a_clear_error_and_retry_backs_off() {
    // No broker needed: a port nobody listens on.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    let url = format!("mqtt://127.0.0.1:{port}");
    let scenario = common::repo(SCENARIO);
    let sc = scenario.to_str().expect("utf-8");
    let o = common::autopark(&["serve", sc, "--broker", &url, "--exit-when-done"]);
    common::fails_naming(&o, "cannot reach the broker at");
    common::fails_naming(&o, "after 1 attempt(s)");
    let t0 = Instant::now();
    let o = common::autopark(&["serve", sc, "--broker", &url, "--retry", "3"]);
    common::fails_naming(&o, "after 3 attempt(s)");
    // Backoff 0.25 s then 0.5 s between the three attempts.
    assert!(
        t0.elapsed() >= Duration::from_millis(700),
        "{:?}",
        t0.elapsed()
    );
    for (bad, rule) in [
        ("http://127.0.0.1:1883", "must start with mqtt://"),
        ("mqtt://127.0.0.1:0", "must be 1-65535"),
        ("mqtt://:1883", "expected mqtt://HOST:PORT"),
        ("mqtts://127.0.0.1:8883", "--tls-ca FILE"),
    ] {
        let o = common::autopark(&["serve", sc, "--broker", bad]);
        common::fails_naming(&o, rule);
    }
    let o = common::autopark(&["serve", sc, "--broker", &url, "--speed", "0"]);
    common::fails_naming(&o, "--speed 0: must be in (0, 1000]");
}

#[test]
fn sensor_sim_publishes_the_lots_occupancy_retained_then_seeded_changes() {
    let lot = common::repo("scenarios/paper-lot.toml");
    let lot = lot.to_str().expect("utf-8");
    let dry = |seed: &str| {
        let o = common::autopark(&[
            "sensor-sim",
            lot,
            "--broker",
            "mqtt://127.0.0.1:1",
            "--seed",
            seed,
            "--changes-per-min",
            "30",
            "--duration-s",
            "600",
            "--dry-run",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).expect("utf-8")
    };
    let a = dry("3");
    assert_eq!(a, dry("3"), "same seed, same schedule");
    assert_ne!(a, dry("4"));
    // paper-lot: S1, S3, S6, S8 taken at the start, S2, S4, S5, S7 free.
    let start: Vec<&str> = a.lines().take(8).collect();
    for (line, (id, occ)) in start.iter().zip([
        ("S1", 1),
        ("S2", 0),
        ("S3", 1),
        ("S4", 0),
        ("S5", 0),
        ("S6", 1),
        ("S7", 0),
        ("S8", 1),
    ]) {
        assert_eq!(
            *line,
            format!("0.000 autopark/paper-lot/space/{id}/occupied {occ}")
        );
    }
    assert!(
        a.lines().count() > 8 + 200,
        "about 300 changes in 10 min at 30/min"
    );
    if !broker::available("sensor_sim_publishes") {
        return;
    }
    let dir = common::tmp("live-sensor-sim");
    let b = Broker::start(&dir, "");
    let o = common::autopark(&[
        "sensor-sim",
        lot,
        "--broker",
        &b.url(),
        "--changes-per-min",
        "0",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A subscriber arriving later gets the retained occupancy of every space.
    let got = Command::new("mosquitto_sub")
        .args([
            "-h",
            "127.0.0.1",
            "-p",
            &b.port.to_string(),
            "-t",
            "autopark/paper-lot/space/+/occupied",
            "-v",
            "-C",
            "8",
            "-W",
            "10",
        ])
        .output()
        .expect("mosquitto_sub runs");
    let mut lines: Vec<String> = String::from_utf8_lossy(&got.stdout)
        .lines()
        .map(str::to_string)
        .collect();
    lines.sort();
    let want: Vec<String> = start
        .iter()
        .map(|l| l.trim_start_matches("0.000 ").to_string())
        .collect();
    assert_eq!(lines, want);
}

#[test]
fn broker_credentials_are_sent_and_a_refusal_is_a_clear_error() {
    if !broker::available("broker_credentials") {
        return;
    }
    let dir = common::tmp("live-auth");
    std::fs::create_dir_all(&dir).expect("dir");
    let pw = dir.join("passwd");
    let made = Command::new("mosquitto_passwd")
        .arg("-c")
        .arg("-b")
        .arg(&pw)
        .args(["serve", "s3cret"])
        .status()
        .expect("mosquitto_passwd runs");
    assert!(made.success());
    let b = Broker::start(
        &dir,
        &format!("allow_anonymous false\npassword_file {}", pw.display()),
    );
    let scenario = common::repo(SCENARIO);
    let out = dir.join("out");
    let run = |user: Option<&str>, pass: &str| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_autopark"));
        cmd.args([
            "serve",
            scenario.to_str().expect("utf-8"),
            "--broker",
            &b.url(),
        ])
        .args([
            "--speed",
            "100",
            "--exit-when-done",
            "--plant",
            "ideal",
            "--settle-ms",
            "50",
        ])
        .arg("--out")
        .arg(&out)
        .env("AUTOPARK_MQTT_PASSWORD", pass);
        if let Some(u) = user {
            cmd.args(["--username", u]);
        }
        cmd.output().expect("serve runs")
    };
    common::fails_naming(&run(None, ""), "cannot reach the broker");
    common::fails_naming(&run(Some("serve"), "wrong"), "cannot reach the broker");
    let o = run(Some("serve"), "s3cret");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(run_json(&out)["outcome"], "parked");
}
