//! `autopark`: plan, check, simulate and draw autonomous parking.

mod check;
mod net;
mod paths;
mod plot;
mod regions;
mod report;
mod run;

use anyhow::Result;
use clap::{Parser, Subcommand};

/// Autonomous parking with a Petri-net kernel, a GA planner and a fuzzy controller.
#[derive(Parser)]
#[command(name = "autopark", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a scenario and print the Eq. 7 lot check for each space.
    Check(check::Args),
    /// Classify start positions into the paper's regions 1-4 (Fig. 6) and map the lot (Fig. 7).
    Regions(regions::Args),
    /// Draw the family of Eq. 6 reference paths (Fig. 2).
    Paths(paths::Args),
    /// Build the decision kernel's Petri net (lot net, or --demo-case), export PNML/DOT and routes.
    Net(net::Args),
    /// Simulate a scenario: plan, drive, apply events, re-plan; write run.json, trajectory.csv, report.html.
    Run(run::RunArgs),
    /// Run the paper's movie 3 (a space taken while driving) and write its report to out/demo.
    Demo(run::DemoArgs),
}

fn main() {
    let cli = Cli::parse();
    let result: Result<()> = match cli.command {
        Command::Check(a) => check::run(a),
        Command::Regions(a) => regions::run(a),
        Command::Paths(a) => paths::run(a),
        Command::Net(a) => net::run(a),
        Command::Run(a) => run::run(a),
        Command::Demo(a) => run::demo(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
