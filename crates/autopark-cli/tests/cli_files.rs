//! The CLI's file loaders (the domain reads no files): a missing scenario, TPCAP case or
//! controller file is an error naming the path, from every subcommand that takes one; a
//! controller named in a scenario is found relative to the scenario.

mod common;
use common::{autopark, fails_naming, repo, tmp};

#[test]
fn missing_files_are_errors_naming_the_path() {
    let missing = "/nonexistent/x.toml";
    for args in [
        &["check", missing][..],
        &["run", missing],
        &["plan", missing],
        &["net", missing],
        &["regions", missing],
        &["batch", missing, "--runs", "2"],
    ] {
        let o = autopark(args);
        fails_naming(&o, missing);
        fails_naming(&o, "cannot read");
    }
    let o = autopark(&["tpcap", "/nonexistent/case.csv"]);
    fails_naming(&o, "/nonexistent/case.csv");
    fails_naming(&o, "cannot read");
    let o = autopark(&[
        "run",
        repo("scenarios/paper-single-space.toml").to_str().unwrap(),
        "--controller",
        "/nonexistent/c.fll",
    ]);
    fails_naming(&o, "reading controller /nonexistent/c.fll");
}

#[test]
fn a_scenarios_controller_is_relative_to_the_scenario() {
    let dir = tmp("cli_files_relative");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let mut text =
        std::fs::read_to_string(repo("scenarios/single-space-no-neighbours.toml")).unwrap();
    assert!(!text.contains("[controller]"));
    text.push_str("\n[controller]\nfile = \"sub/bad.fll\"\n");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    std::fs::write(dir.join("sub/bad.fll"), "Engine: x\n").unwrap();
    // Run from elsewhere: the file is found next to the scenario, and refused as not a
    // two-stage controller (so the path was resolved, not missing).
    let o = autopark(&[
        "run",
        dir.join("s.toml").to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    fails_naming(&o, "not a two-stage controller");
    fails_naming(&o, &dir.join("sub/bad.fll").display().to_string());
}
