//! `autopark run` on a scenario with `[[cars]]`: the fleet run, its run.json (`cars`,
//! `deadlocks`, the policy) and trajectory.csv with a `car` column; `--no-reservation`
//! deadlocks garage-swap and exits 1; `autopark fleet-batch` writes its figures.

mod common;
use common::{autopark, repo, tmp};

#[test]
fn garage_swap_runs_with_and_without_reservation() {
    let out = tmp("fleet-swap");
    let sc = repo("scenarios/garage-swap.toml");
    let o = autopark(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("deadlocks   0"), "{stdout}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(r["policy"], "reservation");
    assert_eq!(r["deadlocks"], 0);
    let cars = r["cars"].as_array().unwrap();
    assert_eq!(cars.len(), 4);
    for c in cars {
        for k in [
            "id",
            "outcome",
            "space",
            "waited_s",
            "replans",
            "gear_changes",
            "length_m",
            "collisions",
        ] {
            assert!(c.get(k).is_some(), "{k} missing in {c}");
        }
        assert_eq!(c["collisions"], 0);
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(csv.starts_with("t,car,x,y,theta,v,gear\n"));
    assert!(csv
        .lines()
        .skip(1)
        .any(|l| l.split(',').nth(1) == Some("L1")));

    let naive = tmp("fleet-swap-naive");
    let o = autopark(&[
        "run",
        sc.to_str().unwrap(),
        "--no-reservation",
        "--out",
        naive.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(naive.join("run.json")).unwrap()).unwrap();
    assert_eq!(r["policy"], "naive");
    assert_eq!(r["deadlocks"], 1);
}

#[test]
fn no_reservation_is_for_fleets_only() {
    let sc = repo("scenarios/paper-lot.toml");
    let o = autopark(&[
        "run",
        sc.to_str().unwrap(),
        "--no-reservation",
        "--out",
        tmp("fleet-single").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("[[cars]]"));
}

#[test]
fn fleet_batch_writes_its_figures() {
    let out = tmp("fleet-batch");
    let o = autopark(&[
        "fleet-batch",
        "--runs",
        "3",
        "--seed",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["runs"], 3);
    assert_eq!(s["deadlocks"], 0);
    assert_eq!(s["collisions"], 0);
    let rows = std::fs::read_to_string(out.join("fleet_batch.csv")).unwrap();
    assert_eq!(rows.lines().count(), 4);
    let o = autopark(&["fleet-batch", "--runs", "0", "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
}
