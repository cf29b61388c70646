//! The CLI's file access. The domain parses text and never opens a file; these are the
//! one loader per kind of input file, so that every subcommand reports a missing or bad
//! file the same way.

use anyhow::{Context, Result};
use autopark::control::TwoStageController;
use autopark::io::scenario_toml;
use autopark::io::tpcap_csv;
use autopark::io::tpcap_csv::TpcapCase;
use autopark::model::scenario::Scenario;
use std::path::Path;

/// Reads and checks a scenario file. A controller file it names is taken relative to
/// the scenario's folder.
pub fn scenario(path: &Path) -> Result<Scenario> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("{file}: cannot read"))?;
    let mut sc = scenario_toml::parse(&text, &file)?;
    if let (Some(f), Some(dir)) = (&sc.controller.file, path.parent()) {
        sc.controller.file = Some(dir.join(f).display().to_string());
    }
    Ok(sc)
}

/// The controller: an explicit FLL file, else the scenario's, else the paper's
/// unoptimised one (built in).
pub fn controller(explicit: Option<&Path>, sc: Option<&Scenario>) -> Result<TwoStageController> {
    let from_scenario = sc.and_then(|s| s.controller.file.as_deref()).map(Path::new);
    match explicit.or(from_scenario) {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("reading controller {}", p.display()))?;
            TwoStageController::from_fll(&text).with_context(|| {
                format!(
                    "loading controller {}: not a two-stage controller",
                    p.display()
                )
            })
        }
        None => Ok(TwoStageController::paper_unoptimised()),
    }
}

/// Reads a TPCAP case file; errors name the file, the token and the line.
pub fn tpcap_case(path: &Path) -> Result<TpcapCase> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("{name}: cannot read"))?;
    Ok(tpcap_csv::parse(&name, &text)?)
}
