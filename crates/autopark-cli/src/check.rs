//! `autopark check`: validation and the Eq. 7 report.

use anyhow::{Context, Result};
use autopark::manoeuvre::feasibility::eq7;
use std::path::PathBuf;

/// Arguments of `autopark check`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML).
    scenario: PathBuf,
}

/// Runs the check; fails (exit 1) when the file is invalid or a space fails Eq. 7.
pub fn run(args: Args) -> Result<()> {
    let sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("checking {}", args.scenario.display()))?;
    println!(
        "{}: valid; {} spaces ({} occupied), {} obstacles, {} events",
        args.scenario.display(),
        sc.spaces.len(),
        sc.spaces.iter().filter(|s| s.occupied).count(),
        sc.obstacles.len(),
        sc.events.len()
    );
    println!(
        "Eq. 7 (h + 2d + eps >= sqrt(L^2+W^2) sin(phi_max + atan(W/L));  d + eps >= W/sqrt(2)):"
    );
    println!(
        "{:<6} {:>7} {:>8} {:>7} {:>16} {:>16} {:>6}",
        "space", "h [m]", "2d [m]", "d [m]", "h+2d+eps >= rhs", "d+eps >= W/√2", "ok"
    );
    let reports = eq7(&sc);
    let mut failed = Vec::new();
    for r in &reports {
        println!(
            "{:<6} {:>7.3} {:>8.3} {:>7.3} {:>7.3} >= {:<6.3} {:>6.3} >= {:<6.3} {:>4}",
            r.space,
            r.h_m,
            r.aisle_width_m,
            r.d_m,
            r.first_lhs_m,
            r.first_rhs_m,
            r.second_lhs_m,
            r.second_rhs_m,
            if r.passes() { "yes" } else { "NO" }
        );
        if !r.passes() {
            failed.push(r.space.clone());
        }
    }
    if !failed.is_empty() {
        anyhow::bail!(
            "{}: Eq. 7 fails for space(s) {}",
            args.scenario.display(),
            failed.join(", ")
        );
    }
    Ok(())
}
