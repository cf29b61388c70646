//! Debian's headless Chromium for the page tests (`.ci/run` installs it). Without a
//! browser a test says so and passes, except under CI (`CI=true`), where a missing
//! browser is a failure.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::Command;

/// The browser on PATH, if any.
pub fn chromium() -> Option<PathBuf> {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|d| d.join(name))
                    .find(|p| p.is_file())
            })
        })
}

/// The browser, or `None` (the test skips) when there is none; under CI a missing
/// browser is a failure.
pub fn browser_or_skip(test: &str) -> Option<PathBuf> {
    let b = chromium();
    if b.is_none() {
        assert!(
            std::env::var("CI").is_err(),
            "{test}: CI must have chromium installed (.ci/run installs it)"
        );
        eprintln!("{test}: skipped, no chromium on PATH");
    }
    b
}

/// The headless flags: no sandbox (root in CI), no GPU, nothing fetched by the browser
/// itself, a profile of the test's own.
pub fn args(profile: &Path) -> Vec<String> {
    [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--force-device-scale-factor=1",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("--user-data-dir={}", profile.display())])
    .collect()
}

/// The value of attribute `name` in an HTML element's text.
pub fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    element
        .split(&format!(" {name}=\""))
        .nth(1)
        .and_then(|s| s.split('"').next())
}

/// Runs the browser with `extra` arguments on `url`.
pub fn run(browser: &Path, profile: &Path, extra: &[String], url: &str) -> std::process::Output {
    Command::new(browser)
        .args(args(profile))
        .args(extra)
        .arg(url)
        .output()
        .expect("chromium runs")
}
