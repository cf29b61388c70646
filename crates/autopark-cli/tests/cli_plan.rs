//! `autopark plan` on a shipped scenario with a small GA: plan.json keys and
//! consistency, history.csv, figures, bad arguments.

mod common;
use common::{autopark, fails_naming, is_png, repo, tmp};

use serde_json::Value;
use std::collections::BTreeSet;

fn keys(v: &Value) -> BTreeSet<&str> {
    v.as_object().unwrap().keys().map(String::as_str).collect()
}

/// The small scenario (one space, kerb only) keeps the debug-build test quick.
const SCENARIO: &str = "scenarios/single-space-no-neighbours.toml";

/// `autopark plan FILE` with a small GA (population 8, 4 generations, seed 3) into `out`.
fn small_plan(
    file: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) -> std::process::Output {
    let mut args = vec![
        "plan",
        file.to_str().unwrap(),
        "--population",
        "8",
        "--generations",
        "4",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    autopark(&args)
}

#[test]
fn plan_writes_json_history_and_figures() {
    let out = tmp("cli_plan");
    let o = small_plan(&repo(SCENARIO), &out, &["--weights", "1,2,0.5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let plan: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(
        keys(&plan),
        BTreeSet::from([
            "space",
            "route",
            "length_m",
            "gear_changes",
            "steer_sum_rad",
            "fitness",
            "segments",
            "vehicle",
            "world"
        ])
    );
    assert_eq!(plan["space"], "S1");
    assert_eq!(
        keys(&plan["vehicle"]),
        BTreeSet::from([
            "length",
            "width",
            "wheelbase",
            "front_overhang",
            "rear_overhang",
            "phi_max_deg"
        ])
    );
    assert_eq!(
        plan["vehicle"]["phi_max_deg"].as_f64().unwrap().round(),
        45.0
    );
    assert_eq!(keys(&plan["world"]), BTreeSet::from(["obstacles"]));
    // The kerb, as its four corners.
    let obstacles = plan["world"]["obstacles"].as_array().unwrap();
    assert_eq!(obstacles.len(), 1);
    assert_eq!(obstacles[0].as_array().unwrap().len(), 4);
    // Segments: the polyline length of the poses is the path length (the samples
    // lie on the path, so the chords fall short of it by a hair), and the gear
    // runs are N_g.
    let segs = plan["segments"].as_array().unwrap();
    let mut chord = 0.0;
    let mut runs = 0;
    let mut last_gear = String::new();
    for s in segs {
        assert_eq!(keys(s), BTreeSet::from(["gear", "poses"]));
        let g = s["gear"].as_str().unwrap().to_string();
        if g != last_gear {
            runs += 1;
            last_gear = g;
        }
        let poses: Vec<[f64; 3]> = serde_json::from_value(s["poses"].clone()).unwrap();
        chord += poses
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum::<f64>();
    }
    let length = plan["length_m"].as_f64().unwrap();
    assert!(
        chord <= length + 1e-6 && chord > 0.99 * length,
        "{chord} vs {length}"
    );
    assert_eq!(plan["gear_changes"].as_u64().unwrap(), runs);

    let csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("generation,best,mean,worst,best_length_m,best_gear_changes,best_steer_sum_rad")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for (g, r) in rows.iter().enumerate() {
        assert_eq!(r[0], g as f64);
        assert!(r[3] <= r[2] + 1e-9 && r[2] <= r[1] + 1e-9, "{r:?}");
    }
    assert!(is_png(&out.join("plan.png")));
    assert!(is_png(&out.join("convergence.png")));
}

#[test]
fn bad_arguments_name_the_argument() {
    let out = tmp("cli_plan_bad");
    let o = out.to_str().unwrap();
    let sc = repo(SCENARIO);
    let s = sc.to_str().unwrap();
    for (w, needle) in [
        ("1,2", "--weights 1,2"),
        ("1,-1,0", "W2"),
        ("0,0,0", "--weights 0,0,0"),
        ("a,1,1", "W1"),
        ("1,1,inf", "W3"),
    ] {
        fails_naming(&autopark(&["plan", s, "--weights", w, "--out", o]), needle);
    }
    fails_naming(
        &autopark(&["plan", s, "--population", "1", "--out", o]),
        "--population 1",
    );
    fails_naming(
        &autopark(&["plan", s, "--generations", "0", "--out", o]),
        "--generations 0",
    );
    fails_naming(&autopark(&["plan", s, "--seed=-3", "--out", o]), "--seed");
    fails_naming(
        &autopark(&["plan", "no/such.toml", "--out", o]),
        "no/such.toml",
    );
}

/// `plan` writes the plan timed under the scenario's `[limits]` as `trajectory.csv`:
/// rows from rest to rest, time increasing, every bound kept within 1 %; a slower
/// `v_mps` gives a longer trajectory that keeps it.
#[test]
fn plan_writes_the_timed_trajectory_under_the_scenario_limits() {
    let run = |extra: &str, name: &str| {
        let out = tmp(name);
        let text = std::fs::read_to_string(repo(SCENARIO)).unwrap() + extra;
        let file = out.join("s.toml");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(&file, text).unwrap();
        let o = small_plan(&file, &out, &[]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("t,x,y,theta,v,phi,a,omega,gear"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').take(8).map(|x| x.parse().unwrap()).collect())
            .collect();
        assert!(rows.len() > 20);
        assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "time increases");
        assert_eq!(rows[0][4], 0.0);
        assert_eq!(rows.last().unwrap()[4], 0.0);
        let peak = |k: usize| rows.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
        (rows.last().unwrap()[0], peak(4), peak(6), peak(7))
    };
    let (t_fast, v_fast, a_fast, w_fast) = run("", "cli_plan_timed");
    assert!(v_fast <= 2.5 * 1.01 && a_fast <= 1.01 && w_fast <= 0.5 * 1.01);
    let (t_slow, v_slow, _, _) = run("\n[limits]\nv_mps = 0.5\n", "cli_plan_timed_slow");
    assert!(v_slow <= 0.5 * 1.01, "{v_slow}");
    assert!(t_slow > t_fast, "{t_slow} vs {t_fast}");
}
