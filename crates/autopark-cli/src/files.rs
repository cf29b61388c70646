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

/// Largest input file read, bytes: the shipped files are a few kB, and a reader holds a
/// file in memory whole.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// A text file, refused before it is read when it is larger than [`MAX_FILE_BYTES`];
/// `what` names it in errors ("controller", or nothing).
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    let name = path.display();
    let label = if what.is_empty() {
        format!("{name}")
    } else {
        format!("{what} {name}")
    };
    let len = std::fs::metadata(path)
        .with_context(|| format!("{label}: cannot read"))?
        .len();
    if len > MAX_FILE_BYTES {
        anyhow::bail!(
            "{label}: {len} bytes: an input file must be at most {MAX_FILE_BYTES} bytes (64 MiB)"
        );
    }
    std::fs::read_to_string(path).with_context(|| format!("{label}: cannot read"))
}

/// Reads and checks a scenario file. A controller file it names is taken relative to
/// the scenario's folder.
pub fn scenario(path: &Path) -> Result<Scenario> {
    let file = path.display().to_string();
    let text = read_text(path, "")?;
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
            let text = read_text(p, "reading controller")?;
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
    let text = read_text(path, "")?;
    Ok(tpcap_csv::parse(&name, &text)?)
}
