//! Shared by the integration tests that drive the shipped lot.

use autopark::model::scenario::Scenario;

/// `scenarios/paper-lot.toml`, parsed and checked.
pub fn paper_lot() -> Scenario {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-lot.toml");
    autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .expect("shipped scenario")
}
