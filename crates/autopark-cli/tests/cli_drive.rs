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
    // Goal seeking does not avoid obstacles: the printed count of touching steps must
    // be the count found here, independently, on the written trajectory.
    let printed: usize = out
        .lines()
        .find_map(|l| l.strip_prefix("contacts"))
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no contacts line: {out}"));
    let counted = brute_force_contacts(&sc, &a.join("trajectory.csv"));
    assert_eq!(printed, counted, "{out}");
    assert!(
        counted > 0,
        "this run drives through the kerb or a parked car"
    );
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

/// Steps of `trajectory.csv` whose footprint overlaps an obstacle of the scenario or
/// leaves its drivable area, by brute force: every edge pair tested for crossing, and
/// every vertex for containment (crossing number), with none of autopark's geometry.
fn brute_force_contacts(scenario: &Path, csv: &Path) -> usize {
    let text = std::fs::read_to_string(scenario).unwrap();
    let sc = autopark::io::scenario_toml::parse(&text, "s.toml").unwrap();
    let world = sc.world();
    let poly = |p: &autopark::geometry::Polygon| -> Vec<(f64, f64)> {
        p.vertices().iter().map(|v| (v.x, v.y)).collect()
    };
    let obstacles: Vec<Vec<(f64, f64)>> =
        world.obstacles.iter().map(|o| poly(&o.polygon)).collect();
    let area = world.boundary.as_ref().map(poly).unwrap_or_default();
    let (_, rows) = rows(csv);
    rows.iter()
        .filter(|r| {
            let car: Vec<(f64, f64)> = sc
                .vehicle
                .corners(Pose::new(r[1], r[2], r[3]))
                .iter()
                .map(|c| (c.x, c.y))
                .collect();
            obstacles.iter().any(|o| overlap(&car, o))
                || car
                    .iter()
                    .any(|&c| !inside(c, &area) || on_boundary(c, &area))
        })
        .count()
}

fn edges(p: &[(f64, f64)]) -> impl Iterator<Item = ((f64, f64), (f64, f64))> + '_ {
    (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()]))
}

fn cross(o: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

fn segments_meet(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    let within = |p: (f64, f64), q: (f64, f64), r: (f64, f64)| {
        r.0 >= p.0.min(q.0) && r.0 <= p.0.max(q.0) && r.1 >= p.1.min(q.1) && r.1 <= p.1.max(q.1)
    };
    (d1 * d2 < 0.0 && d3 * d4 < 0.0)
        || (d1 == 0.0 && within(a, b, c))
        || (d2 == 0.0 && within(a, b, d))
        || (d3 == 0.0 && within(c, d, a))
        || (d4 == 0.0 && within(c, d, b))
}

fn inside(p: (f64, f64), poly: &[(f64, f64)]) -> bool {
    let mut c = false;
    for (a, b) in edges(poly) {
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) / (b.1 - a.1) * (b.0 - a.0) {
            c = !c;
        }
    }
    c
}

fn on_boundary(p: (f64, f64), poly: &[(f64, f64)]) -> bool {
    edges(poly).any(|(a, b)| segments_meet(a, b, p, p))
}

fn overlap(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
    edges(a).any(|(p, q)| edges(b).any(|(r, s)| segments_meet(p, q, r, s)))
        || a.iter().any(|&v| inside(v, b))
        || b.iter().any(|&v| inside(v, a))
}
