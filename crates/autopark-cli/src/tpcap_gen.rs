//! `autopark tpcap-gen`: seeded random hard cases in the TPCAP file format, for
//! `autopark tpcap --all`.

use anyhow::{Context, Result};
use autopark::sim::tpcap::tpcap_vehicle;
use autopark::sim::tpcap_gen::{hard_case, to_text};
use std::path::PathBuf;

/// Most cases one call writes.
pub const MAX_COUNT: u64 = 100_000;

/// Arguments of `autopark tpcap-gen`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folder for `hard-<seed>-<i>.csv` and `cases.tsv` (kind, slack, angle).
    #[arg(long, default_value = "out/tpcap-hard")]
    out: PathBuf,
    /// How many cases (parallel, perpendicular and angled in turn), at most 100000.
    #[arg(long, default_value_t = 200)]
    count: u64,
    /// Seed of the set.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    if a.count == 0 || a.count > MAX_COUNT {
        anyhow::bail!(
            "argument `--count` = {}: must lie in 1..={MAX_COUNT}",
            a.count
        );
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let car = tpcap_vehicle();
    let index = a.out.join("cases.tsv");
    let mut w = csv::WriterBuilder::new()
        .delimiter(b'\t')
        .from_path(&index)
        .with_context(|| format!("writing {}", index.display()))?;
    w.write_record(["case", "kind", "slack_m", "angle_deg"])?;
    for i in 0..a.count {
        let h = hard_case(&car, a.seed, i);
        let path = a.out.join(format!("{}.csv", h.case.name));
        std::fs::write(&path, to_text(&h.case))
            .with_context(|| format!("writing {}", path.display()))?;
        w.write_record([
            h.case.name.clone(),
            serde_json::to_value(h.kind)?
                .as_str()
                .unwrap_or_default()
                .to_string(),
            format!("{:.3}", h.slack_m),
            format!("{:.0}", h.angle_deg),
        ])?;
    }
    w.flush()
        .with_context(|| format!("writing {}", index.display()))?;
    println!(
        "wrote         {} cases to {} (and cases.tsv)",
        a.count,
        a.out.display()
    );
    Ok(())
}
