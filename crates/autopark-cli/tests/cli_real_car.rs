//! The real-car options: `--plant`, `--no-guard`, `track-bench`.

mod common;
use common::{autopark, fails_naming, repo, tmp};

#[test]
fn track_bench_writes_its_table_and_figure() {
    let out = tmp("track-bench");
    let sc = repo("scenarios/paper-lot.toml");
    let o = autopark(&[
        "track-bench",
        sc.to_str().unwrap(),
        "--runs",
        "2",
        "--controllers",
        "fuzzy-ff,rear-wheel",
        "--curvature-reserve",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("track_bench.csv")).expect("track_bench.csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[1].starts_with("fuzzy-ff,") && lines[2].starts_with("rear-wheel,"));
    let png = std::fs::read(out.join("tracking.png")).expect("tracking.png");
    assert!(png.starts_with(b"\x89PNG") && png.len() > 10_000);
}

#[test]
fn bad_plant_and_controller_names_are_refused() {
    let sc = repo("scenarios/paper-lot.toml");
    let s = sc.to_str().unwrap();
    let out = tmp("bad-plant");
    let o = autopark(&[
        "run",
        s,
        "--plant",
        "sporty",
        "--out",
        out.to_str().unwrap(),
    ]);
    fails_naming(&o, "--plant");
    let o = autopark(&["track-bench", s, "--controllers", "mpc", "--runs", "1"]);
    fails_naming(&o, "unknown controller `mpc`");
    let o = autopark(&["batch", s, "--runs", "1", "--law", "lqr"]);
    fails_naming(&o, "--law");
    let o = autopark(&[
        "run",
        s,
        "--curvature-reserve",
        "0.7",
        "--out",
        out.to_str().unwrap(),
    ]);
    fails_naming(&o, "--curvature-reserve");
}

/// The guard's stops are counted and `--no-guard` turns it off: on the ideal car the
/// shipped lot parks with neither guard stops nor touching motions.
#[test]
fn run_reports_guard_stops() {
    let out = tmp("run-ideal");
    let sc = repo("scenarios/paper-lot.toml");
    let o = autopark(&[
        "run",
        sc.to_str().unwrap(),
        "--plant",
        "ideal",
        "--no-guard",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("guard stops 0 (motions that touched: 0)"),
        "{stdout}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(r["outcome"], "parked");
    assert_eq!(r["guard_stops"], 0);
    assert_eq!(r["touching_motions"], 0);
}
