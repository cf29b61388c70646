//! Inputs past a documented bound (README, "Limits") are refused at once with an error
//! naming the argument, the value and the rule; exit status 1 or 2, no panic or abort, and
//! no output folder left behind.

mod common;
use common::{autopark, fails_naming, repo, tmp};

fn refused(args: &[&str], out: &std::path::Path, needles: &[&str]) {
    let o = autopark(args);
    let code = o.status.code();
    assert!(
        matches!(code, Some(1) | Some(2)),
        "exit status {code:?} (a signal, or success): {}",
        String::from_utf8_lossy(&o.stderr)
    );
    for n in needles {
        fails_naming(&o, n);
    }
    assert!(!out.exists(), "{} was written", out.display());
}

#[test]
fn a_billion_batch_runs_are_refused() {
    let out = tmp("cli_limits_batch");
    let lot = repo("scenarios/paper-lot.toml");
    refused(
        &[
            "batch",
            lot.to_str().unwrap(),
            "--runs",
            "1000000000",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &["--runs", "1000000000", "at most 10000000"],
    );
}

#[test]
fn a_goal_beyond_the_coordinate_bound_is_refused() {
    let out = tmp("cli_limits_drive");
    refused(
        &[
            "drive",
            "--start",
            "0,0,0",
            "--goal",
            "1e308,0,0",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &["--goal", "1e308", "within 1000000 m"],
    );
}

#[test]
fn a_ga_past_its_evaluation_budget_is_refused() {
    let out = tmp("cli_limits_plan");
    let lot = repo("scenarios/paper-lot.toml");
    refused(
        &[
            "plan",
            lot.to_str().unwrap(),
            "--population",
            "100000",
            "--generations",
            "1000000",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &[
            "--population 100000",
            "--generations 1000000",
            "at most 1000000",
        ],
    );
}

#[test]
fn a_centroid_resolution_past_its_bound_is_refused() {
    let out = tmp("cli_limits_fuzzy");
    for (file, needles) in [
        (
            "tests/malformed/fll/huge-resolution.fll",
            &["line 56", "2000000000", "[2, 1000000]"][..],
        ),
        (
            "tests/malformed/fcl/resolution-is-not-fcl.fcl",
            &["line 66", "RESOLUTION"][..],
        ),
    ] {
        let f = repo(file);
        refused(
            &[
                "fuzzy",
                "eval",
                f.to_str().unwrap(),
                "--input",
                "u1=30",
                "--input",
                "u2=-10",
                "--input",
                "d_e=5",
                "--input",
                "theta_e_in=20",
            ],
            &out,
            needles,
        );
    }
}

#[test]
fn with_a_time_limit_a_large_ga_runs_and_stops_by_it() {
    let out = tmp("cli_limits_plan_time");
    let lot = repo("scenarios/single-space-no-neighbours.toml");
    let o = autopark(&[
        "plan",
        lot.to_str().unwrap(),
        "--population",
        "20",
        "--generations",
        "1000000",
        "--time-limit-s",
        "0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("stopped      by --time-limit-s after"),
        "{stdout}"
    );
    assert!(out.join("plan.json").exists());
    fails_naming(
        &autopark(&["plan", lot.to_str().unwrap(), "--time-limit-s", "nan"]),
        "--time-limit-s",
    );
}

/// Output into a pipe whose reader stops early (`autopark net ... | head -1`) ends the
/// program by SIGPIPE, as any Unix tool, and never with a panic.
#[cfg(unix)]
#[test]
fn a_closed_output_pipe_is_no_panic() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let out = tmp("cli_limits_pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_autopark"))
        .args([
            "net",
            repo("scenarios/paper-lot.toml").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the autopark binary runs");
    let mut first = [0u8; 16];
    let mut stdout = child.stdout.take().expect("piped stdout");
    stdout.read_exact(&mut first).expect("some output");
    drop(stdout);
    let o = child.wait_with_output().expect("the process ends");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_tuning_past_its_run_budget_is_refused() {
    let out = tmp("cli_limits_tune");
    refused(
        &[
            "tune",
            "--population",
            "100000",
            "--generations",
            "1000000",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        &["--population 100000", "at most 50000"],
    );
}

#[test]
fn a_file_past_the_size_bound_is_refused_unread() {
    let dir = tmp("cli_limits_file");
    std::fs::create_dir_all(&dir).unwrap();
    let huge = dir.join("huge.toml");
    // A sparse file: 65 MiB long, no disk written.
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    let o = autopark(&["check", huge.to_str().unwrap()]);
    fails_naming(&o, "huge.toml");
    fails_naming(&o, "at most 67108864 bytes");
}

#[test]
fn with_a_time_limit_a_large_tuning_runs_and_stops_by_it() {
    let out = tmp("cli_limits_tune_time");
    let o = autopark(&[
        "tune",
        "--population",
        "4",
        "--generations",
        "1000000",
        "--time-limit-s",
        "0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("stopped       by --time-limit-s after"),
        "{stdout}"
    );
}

#[test]
fn lot_gen_writes_a_garage_run_can_park_in_and_refuses_bad_sizes() {
    let dir = tmp("cli_lot_gen");
    let file = dir.join("g.toml");
    let o = autopark(&[
        "lot-gen",
        "--spaces-per-row",
        "30",
        "--kind",
        "perpendicular",
        "--occupancy",
        "0.5",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&file).expect("written");
    assert_eq!(text.matches("[[spaces]]").count(), 60);
    let o = autopark(&["check", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    // Past the bound, and more rows than a garage may have: refused, nothing written.
    let big = dir.join("big.toml");
    refused(
        &[
            "lot-gen",
            "--spaces-per-row",
            "60000",
            "--out",
            big.to_str().unwrap(),
        ],
        &big,
        &["spaces_per_row", "60000", "at most 100000"],
    );
    refused(
        &["lot-gen", "--rows", "201", "--out", big.to_str().unwrap()],
        &big,
        &["`rows` = 201", "must lie in 1..=200"],
    );
    refused(
        &[
            "lot-gen",
            "--rows",
            "2",
            "--two-way",
            "--out",
            big.to_str().unwrap(),
        ],
        &big,
        &["--two-way", "--rows 2", "--rows 3 or more"],
    );
    // A two-way ring: every declared aisle says so.
    let ring = dir.join("ring.toml");
    let o = autopark(&[
        "lot-gen",
        "--rows",
        "4",
        "--spaces-per-row",
        "10",
        "--two-way",
        "--out",
        ring.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&ring).expect("written");
    assert_eq!(text.matches("one_way = false").count(), 5);
    assert_eq!(text.matches("one_way = true").count(), 0);
}
