//! `autopark fuzzy eval` and `autopark fuzzy export` on the shipped controller.

mod common;
use common::{autopark, fails_naming, repo};

use autopark::control::TwoStageController;
use std::path::PathBuf;
use std::process::Output;

fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Parses `NAME=VALUE` lines in order.
fn outputs(o: &Output) -> Vec<(String, f64)> {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| {
            let (n, v) = l
                .split_once('=')
                .unwrap_or_else(|| panic!("not NAME=VALUE: {l}"));
            (n.to_string(), v.parse().unwrap())
        })
        .collect()
}

const FLL: &str = "controllers/paper-unoptimised.fll";

/// The combined FLL engine evaluated by the CLI agrees with the controller's own
/// split stages: theta_e from stage 1, and phi from stage 2 fed that theta_e.
#[test]
fn eval_matches_the_two_stage_controller() {
    let fll = repo(FLL);
    let mut ctrl = TwoStageController::from_fll(&std::fs::read_to_string(&fll).unwrap()).unwrap();
    for (u1, u2, d) in [(40.0, 0.0, 30.0), (-75.0, 20.0, 3.0), (10.0, -130.0, 0.7)] {
        let want = ctrl.evaluate_deg(u1, u2, d).unwrap();
        let o = autopark(&[
            "fuzzy",
            "eval",
            fll.to_str().unwrap(),
            "--input",
            &format!("u1={u1}"),
            "--input",
            &format!("u2={u2}"),
            "--input",
            &format!("d_e={d}"),
            "--input",
            &format!("theta_e_in={}", want.theta_e_deg),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let got = outputs(&o);
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].0, "theta_e");
        assert_eq!(got[1].0, "phi");
        assert!(
            (got[0].1 - want.theta_e_deg).abs() < 1e-9,
            "{got:?} vs {want:?}"
        );
        assert!(
            (got[1].1 - want.phi_deg).abs() < 1e-9,
            "{got:?} vs {want:?}"
        );
    }
}

/// Goal dead ahead with the final heading along the line of sight: both tables
/// are antisymmetric, so the aggregate is symmetric and its centroid is 0.
#[test]
fn eval_on_the_symmetry_axis_is_zero() {
    let o = autopark(&[
        "fuzzy",
        "eval",
        repo(FLL).to_str().unwrap(),
        "--input",
        "u1=0",
        "--input",
        "u2=0",
        "--input",
        "d_e=30",
        "--input",
        "theta_e_in=0",
    ]);
    assert!(o.status.success());
    for (n, v) in outputs(&o) {
        assert!(v.abs() < 1e-9, "{n}={v}");
    }
}

#[test]
fn export_round_trips_through_fll_and_fcl() {
    let d = tmp("cli_fuzzy_export");
    let fll = repo(FLL);
    let original = fuzzy::fll::from_fll(&std::fs::read_to_string(&fll).unwrap()).unwrap();
    let out_fll = d.join("again.fll");
    let out_fcl = d.join("again.fcl");
    for (fmt, path) in [("fll", &out_fll), ("fcl", &out_fcl)] {
        let o = autopark(&[
            "fuzzy",
            "export",
            fll.to_str().unwrap(),
            "--format",
            fmt,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let again = fuzzy::fll::from_fll(&std::fs::read_to_string(&out_fll).unwrap()).unwrap();
    assert_eq!(again, original);
    let fcl_text = std::fs::read_to_string(&out_fcl).unwrap();
    assert!(fcl_text.starts_with("FUNCTION_BLOCK"));
    // To standard output without --out: the same text.
    let o = autopark(&["fuzzy", "export", fll.to_str().unwrap(), "--format", "fcl"]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), fcl_text);
    // The FCL file evaluates like the FLL one.
    let args = [
        "--input",
        "u1=35",
        "--input",
        "u2=-50",
        "--input",
        "d_e=4",
        "--input",
        "theta_e_in=25",
    ];
    let a = autopark(&[&["fuzzy", "eval", fll.to_str().unwrap()][..], &args].concat());
    let b = autopark(&[&["fuzzy", "eval", out_fcl.to_str().unwrap()][..], &args].concat());
    assert!(
        a.status.success() && b.status.success(),
        "{}",
        String::from_utf8_lossy(&b.stderr)
    );
    for ((na, va), (nb, vb)) in outputs(&a).into_iter().zip(outputs(&b)) {
        assert_eq!(na, nb);
        assert!((va - vb).abs() < 1e-9, "{na}: {va} vs {vb}");
    }
}

#[test]
fn bad_arguments_name_the_argument() {
    let fll = repo(FLL);
    let f = fll.to_str().unwrap();
    let all = |extra: &str| {
        let mut v = vec![
            "fuzzy",
            "eval",
            f,
            "--input",
            "u2=0",
            "--input",
            "d_e=1",
            "--input",
            "theta_e_in=0",
        ];
        v.extend(["--input", extra]);
        v.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |v: Vec<String>| autopark(&v.iter().map(String::as_str).collect::<Vec<_>>());
    fails_naming(&run(all("u1=abc")), "u1=abc");
    fails_naming(&run(all("u1=inf")), "u1=inf");
    fails_naming(&run(all("speed=3")), "speed");
    fails_naming(&run(all("u1")), "NAME=VALUE");
    fails_naming(&run(all("u2=1")), "twice");
    fails_naming(&autopark(&["fuzzy", "eval", f, "--input", "u1=0"]), "u2");
    fails_naming(
        &autopark(&["fuzzy", "eval", "no/such/file.fll"]),
        "no/such/file.fll",
    );
    fails_naming(
        &autopark(&["fuzzy", "export", f, "--format", "xml"]),
        "--format",
    );
    // A broken file: the error names the file and the line.
    let d = tmp("cli_fuzzy_bad");
    let bad = d.join("broken.fll");
    let text = std::fs::read_to_string(&fll).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.insert(3, "  range: 0 banana");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let o = autopark(&["fuzzy", "eval", bad.to_str().unwrap(), "--input", "u1=0"]);
    fails_naming(&o, "broken.fll");
    fails_naming(&o, "line 4");
}
