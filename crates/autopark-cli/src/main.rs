//! `autopark`: plan, check, simulate and draw autonomous parking.

mod batch;
mod check;
mod common;
mod drive;
mod files;
mod fleet;
mod fleet_batch;
mod fleet_report;
mod fuzzy_cmd;
mod live_feed;
mod live_http;
mod live_link;
mod live_topics;
mod live_view;
mod lot_gen;
mod net;
mod paper;
mod paper_real_car;
mod paths;
mod plan;
mod plot;
mod regions;
mod report;
mod run;
mod sensor_sim;
mod serve;
mod tpcap;
mod tpcap_all;
mod tpcap_gen;
mod tpcap_score;
mod track_bench;
mod tune;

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
    /// Run every experiment of the paper and write its figures with an index page.
    Paper(paper::Args),
    /// Evaluate or export a fuzzy engine file (FLL or FCL).
    Fuzzy(fuzzy_cmd::Args),
    /// Drive one goal-seeking run of the fuzzy controller (Figs. 19, 21).
    Drive(drive::Args),
    /// Tune the controller's membership functions by GA (Eqs. 16-18; Figs. 19-21).
    Tune(tune::Args),
    /// Plan a path by GA from the scenario's start (Eq. 11; Fig. 26).
    Plan(plan::Args),
    /// Run many randomised variations of a scenario in parallel; write batch.csv, summary.json, distributions.png.
    Batch(batch::Args),
    /// Solve a TPCAP case (or --all DIR): hybrid A*, smoothing, timing; write solution.csv, trajectory.csv, score.json, run.json.
    Tpcap(tpcap::Args),
    /// Score a TPCAP solution as the competition does; write score.json.
    TpcapScore(tpcap_score::Args),
    /// Write seeded random hard cases (tight parallel, perpendicular and angled spaces) as TPCAP files.
    TpcapGen(tpcap_gen::Args),
    /// Write a seeded garage (rows of parallel, perpendicular or angled spaces) as a scenario file.
    LotGen(lot_gen::Args),
    /// Compare steering laws on the same plans and cars; write track_bench.csv, summary.json, tracking.png.
    TrackBench(track_bench::Args),
    /// Run a scenario live: occupancy from the lot's sensors over MQTT, re-planning as it changes; pose, plans and status out.
    Serve(serve::Args),
    /// Publish a lot's sensors on the broker: the occupancy at the start, then seeded random arrivals and departures.
    SensorSim(sensor_sim::Args),
    /// Run seeded random multi-car lots (many cars, the reservation net); write fleet_batch.csv, summary.json.
    FleetBatch(fleet_batch::Args),
}

fn main() {
    // Output piped into a reader that stops early (`autopark net ... | head`) should end
    // the program quietly, as it does any Unix tool, not panic in `println!`: restore the
    // default SIGPIPE action that the Rust runtime replaces with "ignore".
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result: Result<()> = match cli.command {
        Command::Check(a) => check::run(a),
        Command::Regions(a) => regions::run(a),
        Command::Paths(a) => paths::run(a),
        Command::Net(a) => net::run(a),
        Command::Run(a) => run::run(a),
        Command::Demo(a) => run::demo(a),
        Command::Paper(a) => paper::run(a),
        Command::Fuzzy(a) => fuzzy_cmd::run(a),
        Command::Drive(a) => drive::run(a),
        Command::Tune(a) => tune::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Tpcap(a) => tpcap::run(a),
        Command::Batch(a) => batch::run(a),
        Command::TrackBench(a) => track_bench::run(a),
        Command::TpcapScore(a) => tpcap_score::run(a),
        Command::TpcapGen(a) => tpcap_gen::run(a),
        Command::LotGen(a) => lot_gen::run(a),
        Command::FleetBatch(a) => fleet_batch::run(a),
        Command::Serve(a) => serve::run(a),
        Command::SensorSim(a) => sensor_sim::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
