//! `autopark fleet-batch`: seeded random multi-car lots (`sim::fleet_batch`), with
//! throughput, waiting percentiles, deadlocks and contacts.

use anyhow::{Context, Result};
use autopark::kernel::reservation::Policy;
use autopark::sim::fleet_batch::{run_batch, FleetLayout, MAX_FLEET_RUNS};
use std::path::PathBuf;

/// Arguments of `autopark fleet-batch`.
#[derive(clap::Args)]
pub struct Args {
    /// Runs (1 to 10^7).
    #[arg(long, default_value_t = 100)]
    runs: usize,
    /// Batch seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Take resources step by step (the naive policy) instead of whole routes.
    #[arg(long)]
    no_reservation: bool,
    /// Step by step with the banker's safety check (deadlock-free).
    #[arg(long, conflicts_with = "no_reservation")]
    banker: bool,
    /// The lots: `aisle` (one two-way aisle of parallel spaces) or `ring` (a ring garage
    /// of two-way aisles, perpendicular bays).
    #[arg(long, default_value = "aisle", value_parser = parse_layout)]
    layout: FleetLayout,
    /// Output directory.
    #[arg(long, default_value = "out/fleet-batch")]
    out: PathBuf,
}

fn parse_layout(s: &str) -> Result<FleetLayout, String> {
    match s {
        "aisle" => Ok(FleetLayout::Aisle),
        "ring" => Ok(FleetLayout::Ring),
        _ => Err(format!("`{s}` is not a fleet layout: aisle or ring")),
    }
}

/// `autopark fleet-batch`: writes `fleet_batch.csv` (a row per run) and `summary.json`.
pub fn run(args: Args) -> Result<()> {
    if !(1..=MAX_FLEET_RUNS).contains(&args.runs) {
        anyhow::bail!("--runs {}: must lie in 1..={MAX_FLEET_RUNS}", args.runs);
    }
    let policy = if args.banker {
        Policy::Banker
    } else if args.no_reservation {
        Policy::Naive
    } else {
        Policy::Reservation
    };
    let t0 = std::time::Instant::now();
    let (rows, summary) =
        run_batch(args.runs, args.seed, policy, args.layout).context("fleet batch")?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let csv_path = args.out.join("fleet_batch.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .with_context(|| format!("writing {}", csv_path.display()))?;
    for r in &rows {
        w.serialize(r)?;
    }
    w.flush()?;
    let json = args.out.join("summary.json");
    std::fs::write(&json, serde_json::to_string_pretty(&summary)?)
        .with_context(|| format!("writing {}", json.display()))?;
    println!(
        "runs {} ({:?}), cars {}: parked {}, left {}, not done {}",
        summary.runs, summary.policy, summary.cars, summary.parked, summary.left, summary.not_done
    );
    println!(
        "deadlocks {} runs, contact steps {}; left through the kernel's cells (hybrid A* found no way out) {}",
        summary.deadlocks, summary.collisions, summary.left_through_cells
    );
    println!(
        "throughput {:.1} cars parked per hour; waiting p50 {:.2} s, p95 {:.2} s",
        summary.throughput_per_h, summary.waited_p50_s, summary.waited_p95_s
    );
    for (why, n) in &summary.reasons {
        println!("  {n} x {why}");
    }
    println!(
        "{:.1} s; wrote {}/fleet_batch.csv, summary.json",
        t0.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}
