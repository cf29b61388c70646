//! Every validation rule of a scenario answers with an error that names the file, the
//! field, the value and the rule; never a panic.

use autopark::model::scenario::ScenarioError;

const BASE: &str = r#"
drivable = [[-6.0, -1.0], [32.0, -1.0], [32.0, 8.5], [-6.0, 8.5]]
[start]
x = 20.0
y = 4.2
theta_deg = 0.0
[[obstacles]]
name = "kerb"
kind = "kerb"
polygon = [[-6.0, -1.0], [32.0, -1.0], [32.0, 0.0], [-6.0, 0.0]]
[[spaces]]
id = "S1"
kind = "parallel"
center = [3.25, 1.25]
[[spaces]]
id = "S2"
kind = "parallel"
center = [9.75, 1.25]
"#;

/// BASE with a table inserted before `[start]` (a TOML table takes every key after it).
fn with(table: &str) -> String {
    BASE.replace("[start]", &format!("{table}\n[start]"))
}

fn err(text: &str) -> ScenarioError {
    autopark::io::scenario_toml::parse(text, "bad.toml").expect_err("must be rejected")
}

fn invalid(text: &str, field: &str, rule_part: &str) {
    match err(text) {
        ScenarioError::Invalid {
            file,
            field: f,
            value,
            rule,
        } => {
            assert_eq!(file, "bad.toml");
            assert_eq!(f, field, "rule: {rule}");
            assert!(
                rule.contains(rule_part),
                "rule `{rule}` should mention `{rule_part}`"
            );
            assert!(!value.is_empty());
        }
        other => panic!("expected Invalid for {field}, got {other}"),
    }
}

#[test]
fn base_is_valid() {
    autopark::io::scenario_toml::parse(BASE, "ok.toml").unwrap();
}

#[test]
fn space_outside_the_drivable_area() {
    invalid(
        &BASE.replace("center = [9.75, 1.25]", "center = [31.0, 1.25]"),
        "spaces[1].center",
        "inside the drivable area",
    );
}

#[test]
fn overlapping_spaces() {
    invalid(
        &BASE.replace("center = [9.75, 1.25]", "center = [6.0, 1.25]"),
        "spaces[1].center",
        "overlaps spaces[0]",
    );
}

#[test]
fn negative_width() {
    invalid(
        &BASE.replace(
            "center = [9.75, 1.25]",
            "center = [9.75, 1.25]\nwidth_m = -2.5",
        ),
        "spaces[1].width_m",
        "positive",
    );
}

#[test]
fn unknown_family_names_the_line() {
    match err(&with("[planner]\nfamily = \"spline\"")) {
        ScenarioError::Parse { file, message } => {
            assert_eq!(file, "bad.toml");
            assert!(
                message.contains("spline")
                    && message.contains("quintic")
                    && message.contains("arcs"),
                "{message}"
            );
            assert!(message.contains("line 4"), "{message}");
        }
        other => panic!("expected a parse error, got {other}"),
    }
}

#[test]
fn start_pose_inside_an_obstacle() {
    invalid(&BASE.replace("y = 4.2", "y = 0.5"), "start", "touches kerb");
}

#[test]
fn phi_max_outside_0_90() {
    for v in ["0.0", "90.0", "120.0", "-5.0"] {
        invalid(
            &with(&format!("[vehicle]\nphi_max_deg = {v}")),
            "vehicle.phi_max_deg",
            "(0, 90)",
        );
    }
}

#[test]
fn more_rules() {
    invalid(
        &BASE.replace("id = \"S2\"", "id = \"S1\""),
        "spaces[1].id",
        "unique",
    );
    invalid(
        &with("[vehicle]\nlength = 5.5"),
        "vehicle.length",
        "must equal",
    );
    invalid(
        &with("[vehicle]\nwidth = nan"),
        "vehicle.width",
        "positive finite",
    );
    invalid(
        &with("[margins]\nkerb_m = -1.0"),
        "margins.kerb_m",
        "margin",
    );
    invalid(
        &with("[planner]\npopulation = 1"),
        "planner.population",
        "at least 2",
    );
    invalid(
        &with("[planner]\nweights = [0.0, 0.0, 0.0]"),
        "planner.weights",
        "positive",
    );
    invalid(
        &with("[controller]\ndt_s = 0.0"),
        "controller.dt_s",
        "positive",
    );
    invalid(
        &format!("{BASE}\n[[events]]\nat_s = 3.0\noccupy = \"S9\"\n"),
        "events[0].occupy",
        "name a space",
    );
    invalid(
        &format!("{BASE}\n[[events]]\nat_s = -1.0\noccupy = \"S1\"\n"),
        "events[0].at_s",
        ">= 0",
    );
    invalid(
        &format!("{BASE}\n[[events]]\nat_s = 1.0\n"),
        "events[0]",
        "exactly one",
    );
    invalid(
        &BASE.replace(
            "polygon = [[-6.0, -1.0], [32.0, -1.0], [32.0, 0.0], [-6.0, 0.0]]",
            "polygon = [[0.0, 0.0], [1.0, 0.0]]",
        ),
        "obstacles[0].polygon",
        "at least 3",
    );
    invalid(
        &BASE.replace(
            "drivable = [[-6.0, -1.0], [32.0, -1.0], [32.0, 8.5], [-6.0, 8.5]]",
            "drivable = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]",
        ),
        "drivable",
        "zero area",
    );
}

#[test]
fn unknown_fields_and_wrong_types_are_parse_errors_with_lines() {
    for text in [
        format!("colour = \"red\"\n{BASE}"),
        format!("seed = \"seven\"\n{BASE}"),
    ] {
        match err(&text) {
            ScenarioError::Parse { file, message } => {
                assert_eq!(file, "bad.toml");
                assert!(message.contains("line 1"), "{message}");
            }
            other => panic!("expected a parse error, got {other}"),
        }
    }
}

#[test]
fn forward_entry_is_only_for_bays() {
    invalid(
        &BASE.replace(
            "center = [9.75, 1.25]",
            "center = [9.75, 1.25]\nentry = \"forward\"",
        ),
        "spaces[1].entry",
        "perpendicular and angled bays",
    );
    // An unknown entry is a parse error naming the line.
    let e = err(&BASE.replace(
        "center = [9.75, 1.25]",
        "center = [9.75, 1.25]\nentry = \"sideways\"",
    ));
    assert!(e.to_string().contains("line"), "{e}");
}

/// The `[limits]` table: each bound finite and positive, the steering below a quarter
/// turn, unknown keys refused with their line; missing bounds take TPCAP's, and the
/// steering the car's own lock.
#[test]
fn limits_table() {
    invalid(
        &with("[limits]\nv_mps = -1.0"),
        "limits.v_mps",
        "finite and > 0",
    );
    invalid(
        &with("[limits]\nomega_rad_s = nan"),
        "limits.omega_rad_s",
        "finite and > 0",
    );
    invalid(
        &with("[limits]\nphi_rad = 2.0"),
        "limits.phi_rad",
        "below pi/2",
    );
    match err(&with("[limits]\njerk = 1.0")) {
        ScenarioError::Parse { message, .. } => {
            assert!(
                message.contains("jerk") && message.contains("line"),
                "{message}"
            );
        }
        other => panic!("expected a parse error, got {other}"),
    }
    let sc = autopark::io::scenario_toml::parse(&with("[limits]\nv_mps = 1.5"), "ok.toml").unwrap();
    assert_eq!(sc.limits.v_mps, 1.5);
    assert_eq!((sc.limits.a_mps2, sc.limits.omega_rad_s), (1.0, 0.5));
    assert_eq!(sc.limits.phi_rad, sc.vehicle.phi_max_rad);
    let plain = autopark::io::scenario_toml::parse(BASE, "ok.toml").unwrap();
    assert_eq!(plain.limits.v_mps, 2.5);
}
