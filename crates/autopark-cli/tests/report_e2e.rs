//! End to end: `autopark demo` writes a report that a real browser opens from disk, runs
//! without errors and draws the car. Uses Debian's headless Chromium (`.ci/run` installs
//! it). Without a browser the test says so and passes, except under CI (`CI=true`), where
//! a missing browser is a failure. The screenshot is kept in `target/report-e2e.png`.

use std::path::PathBuf;
use std::process::Command;

mod common;

use common::browser;

/// The shared headless flags, and the two a report opened from disk needs: file access
/// for the page's own directory, and virtual time for its animation to run.
fn browser_args(profile: &std::path::Path) -> Vec<String> {
    let mut a = browser::args(profile);
    a.extend([
        "--allow-file-access-from-files".to_string(),
        "--virtual-time-budget=4000".to_string(),
    ]);
    a
}

fn browser_or_skip() -> Option<PathBuf> {
    browser::browser_or_skip("report_e2e")
}

/// The page's DOM after its script ran, and its `#status` line, which must report no
/// error.
fn dom_and_status(
    browser: &std::path::Path,
    profile: &std::path::Path,
    url: &str,
) -> (String, String) {
    let dom = Command::new(browser)
        .args(browser_args(profile))
        .arg("--dump-dom")
        .arg(url)
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&dom.stdout).to_string();
    let status_div = dom
        .lines()
        .find(|l| l.contains("id=\"status\""))
        .unwrap_or_else(|| panic!("status element in the DOM: {}", &dom[..dom.len().min(2000)]))
        .to_string();
    assert!(
        status_div.contains("data-error=\"\""),
        "page raised an error: {status_div}"
    );
    (dom, status_div)
}

/// [`dom_and_status`] of a one-car report, which must also have drawn the car.
fn rendered(browser: &std::path::Path, profile: &std::path::Path, url: &str) -> (String, String) {
    let (dom, status_div) = dom_and_status(browser, profile, url);
    assert!(
        status_div.contains("data-car-drawn=\"yes\""),
        "car not drawn: {status_div}"
    );
    (dom, status_div)
}

#[test]
fn demo_report_opens_in_headless_chromium_and_draws_the_car() {
    let out = std::env::temp_dir().join(format!("autopark-e2e-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_autopark"))
        .args(["demo", "--out"])
        .arg(&out)
        .status()
        .expect("autopark runs");
    assert!(status.success());
    let report = out.join("report.html");
    let html = std::fs::read_to_string(&report).expect("report written");
    assert!(!html.contains("/*RUN_DATA*/"), "data inlined");
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "no network references"
    );
    assert!(!html.contains("<script src"), "no external scripts");

    let Some(browser) = browser_or_skip() else {
        return;
    };
    let url = format!("file://{}", report.display());
    let profile = out.join("profile");
    let (dom, status_div) = rendered(&browser, &profile, &url);
    assert!(status_div.contains("drew car at t ="), "{status_div}");
    // The summary shows the safety guard's stops (incidents, not safety), rendered: the
    // script's own text has the label but not a count after it.
    assert!(
        dom.contains("<td>guard stops</td>") && dom.contains("(motions that touched: 0)"),
        "no rendered guard-stop row in the summary"
    );

    let shot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/report-e2e.png");
    let ok = Command::new(&browser)
        .args(browser_args(&profile))
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1280,1000")
        .arg(&url)
        .status()
        .expect("chromium screenshot");
    assert!(ok.success());
    assert!(
        std::fs::metadata(&shot)
            .map(|m| m.len() > 10_000)
            .unwrap_or(false),
        "screenshot written"
    );
}

#[test]
fn tpcap_report_draws_the_trajectory_its_speed_and_steering_and_the_score() {
    let case = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/benchmarks/tpcap/Case2.csv");
    if !case.exists() {
        eprintln!("skipped: no TPCAP case at {}", case.display());
        return;
    }
    let out = std::env::temp_dir().join(format!("autopark-e2e-tpcap-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_autopark"))
        .arg("tpcap")
        .arg(&case)
        .args(["--plant", "ideal", "--out"])
        .arg(&out)
        .status()
        .expect("autopark runs");
    assert!(status.success());
    let report = out.join("report.html");
    let html = std::fs::read_to_string(&report).expect("report written");
    assert!(!html.contains("/*RUN_DATA*/"), "data inlined");
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let profile = out.join("profile");
    let (dom, status_div) = rendered(&browser, &profile, &format!("file://{}", report.display()));
    assert!(
        status_div.contains("data-trajectory-drawn=\"yes\""),
        "{status_div}"
    );
    // The score, rendered in the summary: the script holds the labels, not the values.
    let score: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("score.json")).unwrap()).unwrap();
    let cost = format!(
        "<td>TPCAP cost</td><td>{:.1}</td>",
        score["cost"].as_f64().unwrap()
    );
    assert!(dom.contains(&cost), "no rendered {cost}");
    assert!(
        dom.contains("<td>limits exceeded</td><td>none</td>"),
        "no rendered limits row"
    );
}

#[test]
fn fleet_report_draws_every_car_its_reservation_and_the_table() {
    let sc = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/garage-swap.toml");
    let out = std::env::temp_dir().join(format!("autopark-e2e-fleet-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_autopark"))
        .arg("run")
        .arg(&sc)
        .arg("--out")
        .arg(&out)
        .status()
        .expect("autopark runs");
    assert!(status.success());
    let report = out.join("report.html");
    let html = std::fs::read_to_string(&report).expect("report written");
    assert!(!html.contains("/*FLEET_DATA*/null"), "data inlined");
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let profile = out.join("profile");
    let (dom, status_div) =
        dom_and_status(&browser, &profile, &format!("file://{}", report.display()));
    // The page opens at the busiest moment: the first car's whole route reserved.
    let held: usize = status_div
        .split("data-held-drawn=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    assert!(held >= 10, "{status_div}");
    assert!(
        !status_div.contains("data-cars-drawn=\"0\""),
        "{status_div}"
    );
    // Every car of the record in the table, with its outcome.
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    for c in record["cars"].as_array().unwrap() {
        let id = c["id"].as_str().unwrap();
        let outcome = c["outcome"].as_str().unwrap();
        assert!(
            dom.contains(&format!("</span>{id}</td>"))
                && dom.contains(&format!("<td>{outcome}</td>")),
            "car {id} ({outcome}) not in the rendered table"
        );
    }
}
