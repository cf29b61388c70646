//! `autopark run` and `autopark demo`: the whole loop, its record and its report.

use crate::report;
use anyhow::{Context, Result};
use autopark::control::TwoStageController;
use autopark::io::run_record::RunRecord;
use autopark::model::scenario::Scenario;
use std::path::{Path, PathBuf};

/// The demo scenario (the paper's movie 3), built in so `demo` runs from anywhere.
const DEMO_SCENARIO: &str =
    include_str!("../../../scenarios/movie3-space-taken-while-driving.toml");

/// Arguments of `autopark run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Seed (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    /// Controller FLL file (default: the scenario's, else the shipped unoptimised one).
    #[arg(long)]
    controller: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out/run")]
    out: PathBuf,
    #[command(flatten)]
    plant: crate::common::PlantArgs,
    /// Fleet scenarios (`[[cars]]`): take resources step by step instead of reserving
    /// a car's whole route (the naive policy, which can deadlock).
    #[arg(long)]
    no_reservation: bool,
    /// Fleet scenarios: take resources step by step, each step granted only when the
    /// state stays safe (Dijkstra's banker's algorithm; deadlock-free).
    #[arg(long, conflicts_with = "no_reservation")]
    banker: bool,
}

/// Arguments of `autopark demo`.
#[derive(clap::Args)]
pub struct DemoArgs {
    /// Output directory.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    #[command(flatten)]
    plant: crate::common::PlantArgs,
}

/// Runs a scenario (with the safety guard when `guard`) and writes `run.json`,
/// `trajectory.csv` and `report.html`.
pub fn run_scenario(
    sc: &Scenario,
    ctrl: &mut TwoStageController,
    out: &Path,
    guard: bool,
) -> Result<RunRecord> {
    let record = autopark::sim::run_scenario(sc, ctrl, guard)
        .with_context(|| format!("building the Petri net kernel of {}", sc.name))?;
    write_outputs(sc, &record, &serde_json::to_string_pretty(&record)?, out)?;
    Ok(record)
}

/// Writes `json` as `run.json`, the record's `trajectory.csv` and `report.html` into
/// `out`; each file is written beside its name and renamed into place, so none is left
/// half written.
pub fn write_outputs(sc: &Scenario, record: &RunRecord, json: &str, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    write_whole(&out.join("run.json"), json.as_bytes())?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["t", "x", "y", "theta", "phi", "v", "gear"])?;
    for s in &record.steps {
        w.write_record([
            format!("{:.3}", s.t),
            format!("{:.6}", s.x),
            format!("{:.6}", s.y),
            format!("{:.6}", s.theta),
            format!("{:.6}", s.phi),
            format!("{:.4}", s.v),
            s.gear.to_string(),
        ])?;
    }
    let csv_bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("trajectory.csv: {e}"))?;
    write_whole(&out.join("trajectory.csv"), &csv_bytes)?;
    write_whole(
        &out.join("report.html"),
        report::render(sc, record)?.as_bytes(),
    )?;
    Ok(())
}

/// Writes `bytes` to `path` through a temporary file beside it and a rename.
pub fn write_whole(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".part");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))
}

/// Prints the short summary of a run.
pub fn print_summary(r: &RunRecord, out: &Path) {
    print_outcome(r);
    println!(
        "wrote       {}/run.json, trajectory.csv, report.html",
        out.display()
    );
}

/// Prints what a run came to.
pub fn print_outcome(r: &RunRecord) {
    println!("scenario    {}", r.scenario);
    println!(
        "outcome     {}{}",
        serde_json::to_value(r.outcome)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default(),
        if r.reason.is_empty() {
            String::new()
        } else {
            format!(" ({})", r.reason)
        }
    );
    println!("space       {}", r.space.as_deref().unwrap_or("-"));
    println!("re-plans    {}", r.replans);
    println!("gear runs    {}", r.gear_changes);
    println!("length      {:.2} m", r.length_m);
    println!("collisions  {}", r.collisions);
    println!(
        "guard stops {} (motions that touched: {})",
        r.guard_stops, r.touching_motions
    );
    println!("rest caps   {} (cut at 20 s)", r.rest_caps);
    println!(
        "final error {:.3} m, {:.2} deg",
        r.final_error_m, r.final_error_deg
    );
    println!("wall time   {:.0} ms", r.wall_ms);
}

/// `autopark run`.
pub fn run(args: RunArgs) -> Result<()> {
    let mut sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("loading {}", args.scenario.display()))?;
    if let Some(s) = args.seed {
        sc.seed = s;
    }
    args.plant.apply(&mut sc)?;
    if !sc.cars.is_empty() {
        let policy = if args.banker {
            autopark::kernel::reservation::Policy::Banker
        } else if args.no_reservation {
            autopark::kernel::reservation::Policy::Naive
        } else {
            autopark::kernel::reservation::Policy::Reservation
        };
        return crate::fleet::run(&sc, &args.out, policy);
    }
    if args.no_reservation || args.banker {
        anyhow::bail!("--no-reservation and --banker are for scenarios with [[cars]]");
    }
    let mut ctrl = crate::files::controller(args.controller.as_deref(), Some(&sc))?;
    let r = run_scenario(&sc, &mut ctrl, &args.out, !args.plant.no_guard)?;
    print_summary(&r, &args.out);
    Ok(())
}

/// `autopark demo`: the paper's movie 3.
pub fn demo(args: DemoArgs) -> Result<()> {
    let mut sc = autopark::io::scenario_toml::parse(
        DEMO_SCENARIO,
        "scenarios/movie3-space-taken-while-driving.toml (built in)",
    )?;
    args.plant.apply(&mut sc)?;
    let mut ctrl = TwoStageController::paper_unoptimised();
    let r = run_scenario(&sc, &mut ctrl, &args.out, !args.plant.no_guard)?;
    print_summary(&r, &args.out);
    Ok(())
}
