//! `autopark tpcap CASE.csv`: solve a TPCAP case (hybrid A*, then the controller) and
//! write the run, the trajectory and the competition's solution file.

use anyhow::{Context, Result};
use autopark::collision::Margins;
use autopark::control::TwoStageController;
use autopark::io::run_record::Outcome;
use autopark::sim::tpcap::{solve, tpcap_vehicle, SolveOptions, Solved};
use clap::Parser;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `autopark tpcap`.
#[derive(Parser)]
pub struct Args {
    /// The case file (TPCAP format: start, goal, obstacle count, vertex counts, vertices).
    pub case: PathBuf,
    /// Output directory for run.json, trajectory.csv and solution.csv.
    #[arg(long, default_value = "out/tpcap")]
    pub out: PathBuf,
    /// Clearance the plan keeps from every obstacle and the area's edge, metres.
    #[arg(long, default_value_t = 0.1)]
    pub margin: f64,
    /// Wall-time budget of each search, seconds (smaller fallback margins are tried
    /// when a search fails).
    #[arg(long, default_value_t = 10.0)]
    pub max_time: f64,
    /// The car driven: `ideal`, `realistic` (default) or `harsh`.
    #[arg(long, default_value = "realistic")]
    pub plant: String,
    /// Seed of the plant's noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let case = crate::files::tpcap_case(&a.case)
        .with_context(|| format!("reading case {}", a.case.display()))?;
    let car = tpcap_vehicle();
    let mut opts = SolveOptions {
        margins: Margins::uniform(a.margin),
        ..SolveOptions::default()
    };
    opts.search.max_time_s = a.max_time;
    opts.plant = crate::common::PlantArgs {
        plant: Some(a.plant.clone()),
        no_guard: false,
        curvature_reserve: None,
    }
    .plant_or(opts.plant)?;
    opts.plant_seed = a.seed;
    let mut ctrl = TwoStageController::paper_unoptimised();
    let solved = solve(&case, &car, &mut ctrl, &opts)
        .with_context(|| format!("solving {}", a.case.display()))?;
    write_outputs(&solved, &case, &a.out)?;
    print_summary(&solved, &a.out);
    // A run that did not park is a failure for scripts, after its files are written.
    if solved.record.outcome != Outcome::Parked {
        anyhow::bail!("{}: not parked: {}", a.case.display(), solved.record.reason);
    }
    Ok(())
}

fn write_outputs(s: &Solved, case: &autopark::io::tpcap_csv::TpcapCase, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let json = out.join("run.json");
    std::fs::write(&json, serde_json::to_string_pretty(&s.record)?)
        .with_context(|| format!("writing {}", json.display()))?;

    let traj = out.join("trajectory.csv");
    let mut w =
        csv::Writer::from_path(&traj).with_context(|| format!("writing {}", traj.display()))?;
    w.write_record(["t", "x", "y", "theta", "phi", "v", "gear"])?;
    for st in &s.record.steps {
        w.write_record([
            format!("{:.3}", st.t),
            format!("{:.6}", st.x),
            format!("{:.6}", st.y),
            format!("{:.6}", st.theta),
            format!("{:.6}", st.phi),
            format!("{:.4}", st.v),
            st.gear.to_string(),
        ])?;
    }
    w.flush()
        .with_context(|| format!("writing {}", traj.display()))?;

    let sol = out.join("solution.csv");
    let file = std::fs::File::create(&sol).with_context(|| format!("writing {}", sol.display()))?;
    let mut f = std::io::BufWriter::new(file);
    writeln!(f, "t,x,y,theta")?;
    for [t, x, y, th] in s.solution_rows() {
        // Absolute coordinates can be ~1e9 m: print enough digits for 1e-6 m.
        writeln!(f, "{t:.3},{x:.6},{y:.6},{th:.6}")?;
    }
    f.flush()
        .with_context(|| format!("writing {}", sol.display()))?;
    // The submission scored as TPCAP scores it (the rows as written, read back).
    let text = crate::files::read_text(&sol, "solution")?;
    let rows = autopark::io::tpcap_solution::parse(&text, &sol.display().to_string())?;
    let score =
        autopark::sim::tpcap_score::score(case, &tpcap_vehicle(), &rows, &Default::default());
    crate::tpcap_score::write(&score, out)?;
    Ok(())
}

fn print_summary(s: &Solved, out: &Path) {
    let r = &s.record;
    let outcome = serde_json::to_value(r.outcome)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    println!("case          {}", r.scenario);
    if r.reason.is_empty() {
        println!("outcome       {outcome}");
    } else {
        println!("outcome       {outcome} ({})", r.reason);
    }
    println!(
        "plan          {:.2} m, {} gear runs, {} expansions, {:.1} ms",
        s.plan.path.length_m(),
        s.plan.path.gear_runs(),
        s.plan.stats.expansions,
        s.plan.stats.elapsed_ms
    );
    println!("margin        {:.3} m", s.margins.other_m);
    for (m, why) in &s.failed_attempts {
        println!("fallback      margin {:.3} m failed: {why}", m.other_m);
    }
    println!("driven        {:.2} m", r.length_m);
    println!(
        "final error   {:.4} m, {:.3} deg",
        r.final_error_m, r.final_error_deg
    );
    println!("collisions    {}", r.collisions);
    for t in &s.local.thickened {
        println!(
            "note          obstacle {} kept as a thin rectangle ({})",
            t.index + 1,
            t.reason
        );
    }
    println!(
        "wrote         {}/run.json, trajectory.csv, solution.csv (local frame origin {:.3}, {:.3})",
        out.display(),
        s.local.origin[0],
        s.local.origin[1]
    );
}
