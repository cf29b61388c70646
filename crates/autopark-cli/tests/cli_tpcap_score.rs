//! `autopark tpcap-score`: a solution scored, a bad one refused with its line.

mod common;
use common::{autopark, fails_naming, repo, tmp};

#[test]
fn a_straight_drive_is_scored_and_a_bad_row_is_refused() {
    let out = tmp("tpcap-score");
    std::fs::create_dir_all(&out).unwrap();
    let case = repo("../shared/benchmarks/tpcap/Case1.csv");
    if !case.exists() {
        eprintln!("skipped: no TPCAP case at {}", case.display());
        return;
    }
    // Two rows, 1 s apart, 1 m straight: scored whatever the case's goal.
    let good = out.join("good.csv");
    std::fs::write(&good, "t,x,y,theta\n0,0,0,0\n1,1,0,0\n").unwrap();
    let o = autopark(&[
        "tpcap-score",
        case.to_str().unwrap(),
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("score.json")).unwrap()).unwrap();
    assert_eq!(s["frames"], 1001);
    assert_eq!(s["execution_s"], 1.0);
    let bad = out.join("bad.csv");
    std::fs::write(&bad, "t,x,y,theta\n0,0,0,0\n0,1,0,0\n").unwrap();
    let o = autopark(&["tpcap-score", case.to_str().unwrap(), bad.to_str().unwrap()]);
    fails_naming(&o, "line 3");
    fails_naming(&o, "time must increase");
}
