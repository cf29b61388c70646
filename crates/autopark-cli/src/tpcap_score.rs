//! `autopark tpcap-score CASE.csv SOLUTION.csv`: a TPCAP trajectory scored as the
//! competition scores it (`autopark::sim::tpcap_score`); prints and writes `score.json`.

use anyhow::{Context, Result};
use autopark::io::tpcap_csv::TpcapCase;
use autopark::sim::tpcap::tpcap_vehicle;
use autopark::sim::tpcap_score::{score, Score};
use std::path::{Path, PathBuf};

/// Arguments of `autopark tpcap-score`.
#[derive(clap::Args)]
pub struct Args {
    /// The case file (TPCAP format).
    case: PathBuf,
    /// The solution: `t,x,y,theta` rows (rear axle), an optional header.
    solution: PathBuf,
    /// Output directory for score.json.
    #[arg(long, default_value = "out/tpcap-score")]
    out: PathBuf,
    #[command(flatten)]
    limits: crate::common::LimitsArgs,
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let case = crate::files::tpcap_case(&a.case)
        .with_context(|| format!("reading case {}", a.case.display()))?;
    let text = crate::files::read_text(&a.solution, "solution")?;
    let rows = autopark::io::tpcap_solution::parse(&text, &a.solution.display().to_string())?;
    let s = score(&case, &tpcap_vehicle(), &rows, &a.limits.limits()?);
    write(&s, &a.out)?;
    print(&case, &s);
    println!("wrote         {}/score.json", a.out.display());
    Ok(())
}

/// Writes `score.json` into `out`.
pub fn write(s: &Score, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let path = out.join("score.json");
    std::fs::write(&path, serde_json::to_string_pretty(s)?)
        .with_context(|| format!("writing {}", path.display()))
}

/// Prints the score.
pub fn print(case: &TpcapCase, s: &Score) {
    println!("case          {}", case.name);
    print_lines(s);
}

/// Prints the score without the case's name.
pub fn print_lines(s: &Score) {
    println!(
        "terminal      {} ({:.4} m, {:.3} deg; within 0.01 m / 1 deg)",
        if s.reached { "reached" } else { "not reached" },
        s.terminal_error_m,
        s.terminal_error_deg
    );
    println!(
        "collisions    {} of {} frames at 1 ms ({:.3} %)",
        s.collision_frames, s.frames, s.collision_pct
    );
    println!("execution     {:.3} s", s.execution_s);
    println!(
        "integrals     effort {:.4}, steering {:.4}; gear changes {}",
        s.effort, s.steering, s.gear_changes
    );
    println!("TPCAP cost    {:.3}", s.cost);
    if s.exceeded.is_empty() {
        println!("limits        none exceeded");
    }
    for e in &s.exceeded {
        println!(
            "limit         {} {:.4} > {:.4} ({:.1} % over)",
            e.quantity, e.worst, e.limit, e.over_pct
        );
    }
}
