//! `autopark run` on a scenario with `[[cars]]`: the fleet simulation (many cars, one
//! clock, the reservation net), its `run.json`, `trajectory.csv` (with a `car` column)
//! and a per-car summary.

use anyhow::{bail, Context, Result};
use autopark::io::fleet_record::FleetRecord;
use autopark::kernel::reservation::Policy;
use autopark::model::scenario::Scenario;
use autopark::sim::fleet::{simulate_fleet, FleetOptions};
use std::path::Path;

/// Runs the fleet of `sc` with `policy` and writes its record.
pub fn run_fleet(sc: &Scenario, out: &Path, policy: Policy) -> Result<FleetRecord> {
    let mut opts = FleetOptions::from_scenario(sc);
    opts.policy = policy;
    let record = simulate_fleet(sc, &opts).context("fleet simulation")?;
    write_fleet(&record, out)?;
    crate::fleet_report::write(sc, &record, out)?;
    Ok(record)
}

/// Writes `run.json` and `trajectory.csv` (`t,car,x,y,theta,v,gear`).
pub fn write_fleet(record: &FleetRecord, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let json = out.join("run.json");
    std::fs::write(&json, serde_json::to_string_pretty(record)?)
        .with_context(|| format!("writing {}", json.display()))?;
    let csv_path = out.join("trajectory.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .with_context(|| format!("writing {}", csv_path.display()))?;
    w.write_record(["t", "car", "x", "y", "theta", "v", "gear"])?;
    for s in &record.steps {
        w.write_record([
            format!("{:.3}", s.t),
            s.car.clone(),
            format!("{:.6}", s.x),
            format!("{:.6}", s.y),
            format!("{:.6}", s.theta),
            format!("{:.4}", s.v),
            s.gear.to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

fn word<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Prints the per-car summary.
pub fn print_fleet(r: &FleetRecord, out: &Path) {
    println!(
        "scenario    {} ({} cars, policy {})",
        r.scenario,
        r.cars.len(),
        word(&r.policy)
    );
    println!("car       outcome     space  waited_s  replans  gear_runs  length_m  collisions");
    for c in &r.cars {
        println!(
            "{:<9} {:<11} {:<6} {:>8.2} {:>8} {:>10} {:>9.2} {:>11}",
            c.id,
            word(&c.outcome),
            c.space.as_deref().unwrap_or("-"),
            c.waited_s,
            c.replans,
            c.gear_changes,
            c.length_m,
            c.collisions
        );
    }
    println!("deadlocks   {}", r.deadlocks);
    println!("collisions  {}", r.collisions);
    let through = r.out_through_cells();
    if !through.is_empty() {
        println!(
            "way out     through the kernel's cells (hybrid A* found none): {}",
            through.join(", ")
        );
    }
    println!(
        "waiting     p50 {:.2} s, p95 {:.2} s; throughput {:.1} cars parked per hour; ended at {:.2} s",
        r.waited_p50_s, r.waited_p95_s, r.throughput_per_h, r.end_s
    );
    println!("wall time   {:.0} ms", r.wall_ms);
    println!(
        "wrote       {}/run.json, trajectory.csv, report.html",
        out.display()
    );
}

/// `autopark run` for a fleet: exit status 1 unless every car parked or left without
/// contact.
pub fn run(sc: &Scenario, out: &Path, policy: Policy) -> Result<()> {
    let r = run_fleet(sc, out, policy)?;
    print_fleet(&r, out);
    if !r.all_done {
        bail!(
            "not every car parked or left without contact ({} deadlocks, {} contact steps)",
            r.deadlocks,
            r.collisions
        );
    }
    Ok(())
}
