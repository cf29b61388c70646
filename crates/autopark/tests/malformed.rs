//! Every file of the malformed-input corpus (`tests/malformed/<reader>/`) through its
//! reader: each must give an error, never a panic and never `Ok`, and the error must say
//! where: the file (for readers that take a path) and the line or the field.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

fn corpus(reader: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/malformed")
        .join(reader)
}

/// Runs `read` on every file of a reader's folder; returns file name -> error message.
/// Fails the test for a panic or an `Ok`, naming the file.
fn run_all(reader: &str, read: &dyn Fn(&Path) -> Result<(), String>) -> BTreeMap<String, String> {
    let dir = corpus(reader);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} is empty", dir.display());
    let mut out = BTreeMap::new();
    let mut problems = Vec::new();
    for f in files {
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        match catch_unwind(AssertUnwindSafe(|| read(&f))) {
            Err(_) => problems.push(format!("{name}: the reader panicked")),
            Ok(Ok(())) => problems.push(format!("{name}: the reader accepted it")),
            Ok(Err(msg)) => {
                out.insert(name, msg);
            }
        }
    }
    assert!(problems.is_empty(), "{reader}: {problems:#?}");
    out
}

/// Checks each message against the expected pieces; every file needs an entry and every
/// entry a file, so a new corpus file cannot go unchecked.
fn expect(reader: &str, got: &BTreeMap<String, String>, table: &[(&str, &[&str])]) {
    let mut problems = Vec::new();
    for (file, pieces) in table {
        match got.get(*file) {
            None => problems.push(format!("{file}: in the table but not in the corpus")),
            Some(msg) => {
                for p in *pieces {
                    if !msg.contains(p) {
                        problems.push(format!("{file}: message lacks {p:?}: {msg}"));
                    }
                }
            }
        }
    }
    for file in got.keys() {
        if !table.iter().any(|(f, _)| f == file) {
            problems.push(format!("{file}: no expectation (message: {})", got[file]));
        }
    }
    assert!(problems.is_empty(), "{reader}: {problems:#?}");
}

fn text(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn scenario(p: &Path) -> Result<(), String> {
    autopark::io::scenario_toml::parse(&text(p), &p.display().to_string())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// The scenario reader takes a path: every message names the file, then the TOML line or
/// the dotted field.
#[test]
fn scenario_files() {
    let got = run_all("scenario", &scenario);
    for (file, msg) in &got {
        assert!(
            msg.contains(file.as_str()),
            "{file}: message does not name the file: {msg}"
        );
    }
    let line = "line ";
    expect(
        "scenario",
        &got,
        &[
            (
                "drivable-two-points.toml",
                &["field `drivable`", "at least 3"],
            ),
            ("duplicate-key.toml", &[line, "7", "duplicate key"]),
            (
                "duplicate-space-id.toml",
                &["field `spaces[1].id`", "unique"],
            ),
            ("empty.toml", &[line, "missing field `start`"]),
            (
                "ga-budget.toml",
                &[
                    "field `planner.generations`",
                    "100000000000",
                    "at most 1000000",
                ],
            ),
            ("event-nan-time.toml", &["field `events[0].at_s`", "NaN"]),
            (
                "event-negative-time.toml",
                &["field `events[0].at_s`", "-1"],
            ),
            (
                "event-unknown-space.toml",
                &["field `events[0].occupy`", "S99"],
            ),
            (
                "inf-max-time.toml",
                &["field `controller.max_time_s`", "inf"],
            ),
            (
                "inf-space-length.toml",
                &["field `spaces[1].length_m`", "inf"],
            ),
            ("nan-margin.toml", &["field `margins.wall_m`", "NaN"]),
            ("nan-start-x.toml", &["field `start`", "NaN"]),
            ("negative-dt.toml", &["field `controller.dt_s`", "-0.05"]),
            ("not-toml.toml", &[line, "1"]),
            (
                "obstacle-nan-vertex.toml",
                &["field `obstacles[0].polygon`", "not finite"],
            ),
            ("overflow-population.toml", &[line, "17", "population"]),
            ("phi-max-90.toml", &["field `vehicle.phi_max_deg`", "90"]),
            ("truncated.toml", &[line, "41"]),
            ("unknown-field.toml", &[line, "7", "unknown field `colour`"]),
            (
                "unknown-space-field.toml",
                &[line, "38", "unknown field `depth`"],
            ),
            ("wrong-type-seed.toml", &[line, "6", "expected u64"]),
        ],
    );
}

/// PNML is read from text: every message starts with the line.
#[test]
fn pnml_files() {
    let got = run_all("pnml", &|p: &Path| {
        petri::Net::from_pnml(&text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    expect(
        "pnml",
        &got,
        &[
            ("arc-unknown-target.pnml", &["line 241", "'NOPE'"]),
            ("arc-without-source.pnml", &["line 241", "'source'"]),
            ("coloured-net.pnml", &["line 3", "symmetricnet"]),
            ("duplicate-arc-id.pnml", &["line 246", "'arc0'", "line 241"]),
            ("duplicate-place-id.pnml", &["line 16", "'P1'", "line 8"]),
            ("empty.pnml", &["line 1", "no <net>"]),
            ("fractional-weight.pnml", &["line 243", "'1.5'"]),
            ("huge-capacity.pnml", &["line 13", "<capacity>", "'1e400'"]),
            ("huge-marking.pnml", &["line 12", "too large"]),
            ("huge-weight.pnml", &["line 243", "too large"]),
            ("nan-marking.pnml", &["line 12", "'NaN'"]),
            ("nan-weight.pnml", &["line 243", "'NaN'"]),
            ("negative-marking.pnml", &["line 12", "negative"]),
            ("negative-weight.pnml", &["line 243", "negative"]),
            ("no-net.pnml", &["line 4", "no <net>"]),
            ("not-xml.pnml", &["line 1", "not well-formed"]),
            ("place-without-id.pnml", &["line 24", "'id'"]),
            ("truncated.pnml", &["line 277", "not well-formed"]),
            ("two-nets.pnml", &["line 538", "second <net>"]),
            ("zero-weight.pnml", &["line 243", "weight 0"]),
        ],
    );
}

/// FLL is read from text: every message names the line, and the variable or term.
#[test]
fn fll_files() {
    let got = run_all("fll", &|p: &Path| {
        fuzzy::fll::from_fll(&text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    expect(
        "fll",
        &got,
        &[
            ("duplicate-term.fll", &["line 3", "duplicate term `NB`"]),
            (
                "huge-resolution.fll",
                &["line 56", "`2000000000`", "[2, 1000000]"],
            ),
            // The second `u1` replaces nothing and `u2` is never declared: the reader
            // reports the rule that uses `u2`, not the duplicate (see the report).
            ("duplicate-variable.fll", &["line 86", "`u2`"]),
            ("inf-range.fll", &["line 30", "inf"]),
            ("nan-range.fll", &["line 6", "NaN"]),
            ("nan-term.fll", &["line 10", "`NS`", "NaN"]),
            ("not-a-number.fll", &["line 10", "`abc`"]),
            ("reversed-range.fll", &["line 30", "100 0"]),
            ("too-many-params.fll", &["line 10", "`NS`", "5003"]),
            ("truncated.fll", &["line 9", "`NM`"]),
            ("unknown-key.fll", &["line 5", "`colour`"]),
            ("unknown-shape.fll", &["line 10", "`Hexagon`"]),
            ("unknown-term-in-rule.fll", &["line 86", "`XX`"]),
        ],
    );
}

/// FCL is read from text: every message names the line.
#[test]
fn fcl_files() {
    let got = run_all("fcl", &|p: &Path| {
        fuzzy::fcl::from_fcl(&text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    expect(
        "fcl",
        &got,
        &[
            ("duplicate-input.fcl", &["line 26", "`u2`"]),
            ("duplicate-term.fcl", &["line 15", "duplicate term `NB`"]),
            ("empty.fcl", &["line 1", "FUNCTION_BLOCK"]),
            ("huge-points.fcl", &["line 19", "`NS`", "point 5001"]),
            ("inf-point.fcl", &["line 19", "`inf`"]),
            ("membership-above-one.fcl", &["line 19", "(-60, 7)"]),
            ("nan-range.fcl", &["line 16", "`nan`"]),
            ("no-end.fcl", &["line 171", "end of file"]),
            ("not-a-number.fcl", &["line 19", "`abc`"]),
            ("truncated.fcl", &["line 88", "end of file"]),
            (
                "resolution-is-not-fcl.fcl",
                &["line 66", "unexpected `RESOLUTION`"],
            ),
            ("unknown-variable-in-rule.fcl", &["line 87", "`zz`"]),
        ],
    );
}

/// The TPCAP reader takes a path: every message names the file, the token and the line.
#[test]
fn tpcap_files() {
    let got = run_all("tpcap", &|p: &Path| {
        autopark::io::tpcap_csv::parse(&p.display().to_string(), &text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    for (file, msg) in &got {
        assert!(
            msg.contains(file.as_str()),
            "{file}: message does not name the file: {msg}"
        );
    }
    expect(
        "tpcap",
        &got,
        &[
            ("empty-field.csv", &["token 3 (line 1)", "empty field"]),
            ("empty.csv", &["token 1 (line 1)", "0 numbers"]),
            ("fractional-count.csv", &["token 7 (line 1)", "1.5"]),
            ("header-row.csv", &["token 1 (line 1)", "\"x0\""]),
            (
                "huge-obstacle-count.csv",
                &["token 7 (line 1)", "1000000000"],
            ),
            (
                "huge-vertex-count.csv",
                &["token 8 (line 1)", "999999999999"],
            ),
            ("infinite.csv", &["token 6 (line 1)", "\"inf\""]),
            ("nan.csv", &["token 4 (line 1)", "\"NaN\""]),
            ("negative-count.csv", &["token 7 (line 1)", "-1"]),
            ("not-a-number.csv", &["token 3 (line 1)", "\"abc\""]),
            ("too-few-vertices.csv", &["token 8 (line 1)", "at least 3"]),
            ("trailing-junk.csv", &["token 8 (line 1)", "trailing junk"]),
            (
                "truncated.csv",
                &["token 14 (line 1)", "13 numbers", "16 are needed"],
            ),
        ],
    );
}

/// Inputs the readers once accepted (found while building this corpus): a population of
/// 10^12 or u64::MAX generations, which would only fail when planning (out of memory, or
/// never ending), and an empty FLL file. The readers refuse them now.
#[test]
fn known_gaps_are_refused() {
    run_all("known-gaps/scenario", &scenario);
    run_all("known-gaps/fll", &|p: &Path| {
        fuzzy::fll::from_fll(&text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
}

/// Crashes found by fuzzing (scripts/fuzz.sh): the FLL and FCL rule parser recursed once
/// per `(` and per `not`, so a rule nested 100000 deep overflowed the stack (SIGSEGV).
/// The parser now refuses nesting deeper than `fuzzy::rule::MAX_RULE_NESTING` with an
/// error naming the line; this regression test keeps it so.
#[test]
fn known_crashes_are_errors() {
    let got = run_all("known-crashes/fll", &|p: &Path| {
        fuzzy::fll::from_fll(&text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    assert!(got.values().all(|m| m.contains("line ")), "{got:?}");
    let got = run_all("known-crashes/fcl", &|p: &Path| {
        fuzzy::fcl::from_fcl(&text(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    assert!(got.values().all(|m| m.contains("line ")), "{got:?}");
}
