//! Bad `[[cars]]` tables are refused with the file, the field, the value and the rule.

use autopark::model::scenario::ScenarioError;

fn base() -> String {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/garage-swap.toml");
    let text = std::fs::read_to_string(path).expect("readable");
    // The lot without its cars.
    text.split("[[cars]]").next().unwrap().to_string()
}

fn err(cars: &str) -> (String, String, String) {
    let text = format!("{}{cars}", base());
    match autopark::io::scenario_toml::parse(&text, "x.toml") {
        Err(ScenarioError::Invalid {
            file,
            field,
            value,
            rule,
        }) => {
            assert_eq!(file, "x.toml");
            (field, value, rule)
        }
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

const A: &str =
    "[[cars]]\nid = \"A\"\narrive_s = 0.0\nstart = { x = -6.0, y = 4.0, theta_deg = 0.0 }\n";

#[test]
fn good_cars_parse() {
    let sc = autopark::io::scenario_toml::parse(&format!("{}{A}", base()), "x.toml").unwrap();
    assert_eq!(sc.cars.len(), 1);
    let plain = autopark::io::scenario_toml::parse(&base(), "x.toml").unwrap();
    assert!(plain.cars.is_empty());
}

#[test]
fn duplicate_ids() {
    let (f, v, r) = err(&format!("{A}{A}"));
    assert_eq!((f.as_str(), v.as_str()), ("cars[1].id", "\"A\""));
    assert!(r.contains("unique"), "{r}");
}

#[test]
fn negative_and_non_finite_times() {
    let (f, v, r) = err(&A.replace("arrive_s = 0.0", "arrive_s = -1.0"));
    assert_eq!((f.as_str(), v.as_str()), ("cars[0].arrive_s", "-1"));
    assert!(r.contains(">= 0"), "{r}");
    let (f, v, _) = err(&A.replace("arrive_s = 0.0", "arrive_s = nan"));
    assert_eq!((f.as_str(), v.as_str()), ("cars[0].arrive_s", "NaN"));
    let leave = "[[cars]]\nid = \"L\"\nleave = \"S2\"\ndepart_s = inf\nexit = { x = -3.0, y = 7.0, theta_deg = 180.0 }\n";
    let (f, _, _) = err(leave);
    assert_eq!(f, "cars[0].depart_s");
}

#[test]
fn leaving_spaces_must_exist_be_occupied_and_be_left_once() {
    let leave = |s: &str, id: &str| {
        format!("[[cars]]\nid = \"{id}\"\nleave = \"{s}\"\ndepart_s = 1.0\nexit = {{ x = -3.0, y = 7.0, theta_deg = 180.0 }}\n")
    };
    let (f, v, r) = err(&leave("S99", "L"));
    assert_eq!((f.as_str(), v.as_str()), ("cars[0].leave", "\"S99\""));
    assert!(r.contains("must name a space"), "{r}");
    let (f, _, r) = err(&leave("S3", "L"));
    assert_eq!(f, "cars[0].leave");
    assert!(r.contains("occupied"), "{r}");
    let (f, _, r) = err(&format!("{}{}", leave("S2", "L"), leave("S2", "M")));
    assert_eq!(f, "cars[1].leave");
    assert!(r.contains("already leaves"), "{r}");
}

#[test]
fn poses_must_be_where_a_car_can_stand() {
    // In the kerb, outside the lot, not finite.
    for start in [
        "x = 5.0, y = -0.5",
        "x = 100.0, y = 4.0",
        "x = nan, y = 4.0",
    ] {
        let (f, _, _) = err(&A.replace("x = -6.0, y = 4.0", start));
        assert_eq!(f, "cars[0].start", "{start}");
    }
    let (f, v, _) = err("[[cars]]\nid = \"A\"\narrive_s = 1.0\n");
    assert_eq!((f.as_str(), v.as_str()), ("cars[0].start", "(missing)"));
}

#[test]
fn one_kind_per_car_and_ids_not_empty() {
    let both = format!("{A}leave = \"S2\"\n");
    let (f, _, r) = err(&both);
    assert_eq!(f, "cars[0]");
    assert!(r.contains("not both"), "{r}");
    let (f, _, _) = err(&A.replace("id = \"A\"", "id = \" \""));
    assert_eq!(f, "cars[0].id");
}

#[test]
fn unknown_fields_are_refused() {
    let text = format!("{}{A}speed = 3\n", base());
    let e = autopark::io::scenario_toml::parse(&text, "x.toml").unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
}
