//! `autopark drive`: files, their headers, agreement with the library, bad arguments.

mod common;
use common::{autopark, fails_naming, is_png, repo, tmp};

use autopark::control::{seek_goal, DriveOptions, TwoStageController};
use autopark::model::path::Gear;
use autopark::model::vehicle::{Pose, Vehicle};
use std::path::Path;
use std::process::Output;

fn rows(p: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The value printed after `label` on its line of stdout.
fn printed(o: &Output, label: &str) -> f64 {
    let out = String::from_utf8_lossy(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no `{label}` in {out}"));
    line[label.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .trim_end_matches(',')
        .parse()
        .unwrap()
}

/// The paper's Fig. 19 case from the command line: the CSV is the library's run
/// step for step, the printed E is the library's Eq. 17.
#[test]
fn drive_paper_case_writes_its_files_and_matches_the_library() {
    let out = tmp("cli_drive_paper");
    let o = autopark(&[
        "drive",
        "--start",
        "20,30,-50",
        "--goal",
        "50,70,60",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = rows(&out.join("trajectory.csv"));
    assert_eq!(header, "t,x,y,theta,phi,v");
    assert!(is_png(&out.join("trajectory.png")));
    assert!(is_png(&out.join("responses.png")));

    let start = Pose::new(20.0, 30.0, (-50f64).to_radians());
    let goal = Pose::new(50.0, 70.0, 60f64.to_radians());
    let run = seek_goal(
        &mut TwoStageController::paper_unoptimised(),
        &Vehicle::camry(),
        start,
        goal,
        Gear::Forward,
        &DriveOptions::default(),
    )
    .unwrap();
    assert_eq!(rows.len(), run.steps.len());
    let first = &rows[0];
    assert_eq!(
        &first[..4],
        &[0.0, 20.0, 30.0, (-50f64.to_radians() * 1e6).round() / 1e6]
    );
    for (r, s) in rows.iter().zip(&run.steps) {
        assert!((r[1] - s.pose.x).abs() < 1e-6 && (r[2] - s.pose.y).abs() < 1e-6);
        assert!((r[4] - s.phi_rad).abs() < 1e-6 && (r[5] - s.v_mps).abs() < 1e-4);
    }
    let last = rows.last().unwrap();
    assert!(((last[1] - 50.0).hypot(last[2] - 70.0)) < 0.3, "{last:?}");
    assert_eq!(last[5], 0.0, "the final record is the stop");
    assert!((printed(&o, "E (Eq. 17)") - run.objective_e).abs() < 1e-3);
    assert!((printed(&o, "final error") - run.final_distance_m).abs() < 1e-3);
}

/// A shipped scenario in reverse: from its start to the free space's goal pose;
/// the shipped FLL file gives the built-in controller's run exactly.
#[test]
fn drive_scenario_in_reverse_with_the_shipped_controller() {
    let sc = repo("scenarios/paper-single-space.toml");
    let a = tmp("cli_drive_sc_a");
    let b = tmp("cli_drive_sc_b");
    let o = autopark(&[
        "drive",
        sc.to_str().unwrap(),
        "--reverse",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("reached      yes"), "{out}");
    assert!(out.contains("contacts"), "{out}");
    let fll = repo("controllers/paper-unoptimised.fll");
    let o = autopark(&[
        "drive",
        sc.to_str().unwrap(),
        "--reverse",
        "--controller",
        fll.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(a.join("trajectory.csv")).unwrap(),
        std::fs::read_to_string(b.join("trajectory.csv")).unwrap()
    );
    let (_, rows) = rows(&a.join("trajectory.csv"));
    assert!(
        rows.iter().take(rows.len() - 1).all(|r| r[5] < 0.0),
        "reverse: v < 0"
    );
}

#[test]
fn bad_arguments_name_the_argument() {
    let out = tmp("cli_drive_bad");
    let o = out.to_str().unwrap();
    fails_naming(
        &autopark(&["drive", "--start", "1,2", "--goal", "5,5,0", "--out", o]),
        "--start",
    );
    fails_naming(
        &autopark(&["drive", "--start", "1,2,x", "--goal", "5,5,0", "--out", o]),
        "theta_deg",
    );
    fails_naming(
        &autopark(&["drive", "--start", "0,0,0", "--goal", "5,nan,0", "--out", o]),
        "--goal",
    );
    fails_naming(
        &autopark(&["drive", "--start", "0,0,0", "--out", o]),
        "--goal",
    );
    fails_naming(&autopark(&["drive", "--out", o]), "SCENARIO");
    fails_naming(
        &autopark(&["drive", "no/such.toml", "--out", o]),
        "no/such.toml",
    );
    fails_naming(
        &autopark(&[
            "drive",
            "--start",
            "0,0,0",
            "--goal",
            "5,5,0",
            "--controller",
            "missing.fll",
            "--out",
            o,
        ]),
        "missing.fll",
    );
}
