//! `autopark tune` with a small GA: files, headers, the written controller loads
//! and reproduces the printed E, bad arguments.

mod common;
use common::{autopark, fails_naming, is_png, tmp};

/// The number after `E = ` on the line starting with `label`.
fn e_of(out: &str, label: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no `{label}` in {out}"));
    let rest = &line[line.find("E = ").unwrap() + 4..];
    rest.split(',').next().unwrap().trim().parse().unwrap()
}

#[test]
fn tune_small_ga_on_the_paper_case() {
    let out = tmp("cli_tune");
    let o = autopark(&[
        "tune",
        "--population",
        "6",
        "--generations",
        "3",
        "--seed",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("(20.00, 30.00, -50.0 deg) -> (50.00, 70.00, 60.0 deg)"),
        "{stdout}"
    );
    for f in ["trajectories.png", "membership.png", "responses.png"] {
        assert!(is_png(&out.join(f)), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("tuning.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("generation,best,mean,worst,best_e"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    for (g, r) in rows.iter().enumerate() {
        assert_eq!(r[0], g as f64);
        assert!(r[3] <= r[2] && r[2] <= r[1], "worst <= mean <= best: {r:?}");
        assert!(
            (r[1] * r[4] - 1.0).abs() < 1e-6,
            "best fitness is 1/E of the best: {r:?}"
        );
    }
    let before = e_of(&stdout, "before");
    let after = e_of(&stdout, "after");
    // `tune` returns the base controller unless the GA is strictly better, so `<=`
    // would always hold. With seed 2 even this small GA improves the paper's case
    // (E 397.844 -> 391.07, measured), and the base's E is the paper's unoptimised one.
    assert!((before - 397.844).abs() < 1e-3, "{stdout}");
    assert!(after < before - 1.0, "the GA did not improve E: {stdout}");
    // The written controller loads and gives the printed E.
    let drive_out = tmp("cli_tune_drive");
    let fll = out.join("controller.fll");
    let o = autopark(&[
        "drive",
        "--start",
        "20,30,-50",
        "--goal",
        "50,70,60",
        "--controller",
        fll.to_str().unwrap(),
        "--out",
        drive_out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = String::from_utf8_lossy(&o.stdout).to_string();
    let line = d.lines().find(|l| l.starts_with("E (Eq. 17)")).unwrap();
    let e: f64 = line.rsplit(' ').next().unwrap().parse().unwrap();
    assert!((e - after).abs() < 1e-2, "{e} vs {after}");
}

#[test]
fn bad_arguments_name_the_argument() {
    let out = tmp("cli_tune_bad");
    let o = out.to_str().unwrap();
    fails_naming(
        &autopark(&["tune", "--population", "1", "--out", o]),
        "--population",
    );
    fails_naming(
        &autopark(&["tune", "--generations", "0", "--out", o]),
        "--generations",
    );
    fails_naming(
        &autopark(&["tune", "--population", "many", "--out", o]),
        "--population",
    );
    fails_naming(
        &autopark(&["tune", "--start", "1,2,3,4", "--out", o]),
        "--start",
    );
    fails_naming(
        &autopark(&[
            "tune",
            "--start",
            "0,0,0",
            "--population",
            "2",
            "--generations",
            "1",
            "--out",
            o,
        ]),
        "--goal",
    );
}
