//! End to end: a fleet run's `report.html` opened from disk by headless Chromium at 35 s
//! runs without error and draws the cars and the resources they hold. Without a browser
//! the test says so and passes, except under CI (`CI=true`).

mod common;
use common::{autopark, repo, tmp};
use std::process::Command;

#[test]
fn the_fleet_report_draws_cars_and_held_resources() {
    let Some(browser) = ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|n| {
            std::env::var_os("PATH").and_then(|ps| {
                std::env::split_paths(&ps)
                    .map(|d| d.join(n))
                    .find(|p| p.is_file())
            })
        })
    else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "no browser under CI"
        );
        eprintln!("skipped: no headless browser");
        return;
    };
    let out = tmp("fleet-report");
    let sc = repo("scenarios/garage-swap.toml");
    let o = autopark(&[
        "run",
        sc.to_str().unwrap(),
        "--banker",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let profile = tmp("fleet-report-profile");
    let url = format!("file://{}#35", out.join("report.html").display());
    let dom = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--allow-file-access-from-files",
            "--virtual-time-budget=4000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&dom.stdout);
    let status = dom
        .lines()
        .find(|l| l.contains("id=\"status\""))
        .unwrap_or_else(|| panic!("no status in {}", &dom[..dom.len().min(2000)]));
    assert!(status.contains("data-state=\"ok\""), "{status}");
    assert!(dom.contains("35.00 s"));
    // At 35 s L1 and L2 drive out together (the banker lets them), each in boxes
    // filled with its colour: some box is drawn held.
    assert!(
        dom.contains("fill-opacity=\"0.25\""),
        "no held resource drawn"
    );
    for id in [">L1<", ">L2<", ">A<"] {
        assert!(dom.contains(id), "{id} not drawn");
    }
}
