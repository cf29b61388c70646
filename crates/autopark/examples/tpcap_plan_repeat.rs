//! Plans TPCAP cases as `autopark tpcap` does (search, smoothing, timing, refinement),
//! without writing anything, so that a profiler sees planning alone: the instruction
//! counts in the README's Performance section are
//! `valgrind --tool=callgrind target/release/examples/tpcap_plan_repeat DIR 1 1,4,12,13,16`,
//! which count what this host's drifting clock cannot (the search has no wall-clock
//! budget here, so that the count is of the plan `autopark tpcap` makes). The criterion bench
//! (`benches/tpcap_plan.rs`) is what times planning.
//!
//! `cargo run --release -p autopark --example tpcap_plan_repeat -- DIR [REPS] [CASES]`
//! with DIR the folder of `CaseN.csv`, REPS plans per case (default 1, at most 1000),
//! CASES a comma-separated list of case numbers (default 1-20). Prints, per case, the
//! median wall time, its search and timing parts, and the trajectory's duration.

use autopark::io::tpcap_csv::parse;
use autopark::sim::tpcap::{plan_case, tpcap_vehicle, SolveOptions};
use std::process::ExitCode;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: tpcap_plan_repeat DIR [REPS (1-1000)] [CASES, e.g. 1,4,12]";
    let dir = args.first().ok_or(usage)?;
    let reps: usize = match args.get(1) {
        None => 1,
        Some(s) => s
            .parse()
            .ok()
            .filter(|r| (1..=1000).contains(r))
            .ok_or(format!("REPS: '{s}' is not a whole number from 1 to 1000"))?,
    };
    let cases: Vec<usize> = match args.get(2) {
        None => (1..=20).collect(),
        Some(s) => s
            .split(',')
            .map(|c| {
                c.trim()
                    .parse()
                    .map_err(|_| format!("CASES: '{c}' is not a case number"))
            })
            .collect::<Result<_, _>>()?,
    };
    let car = tpcap_vehicle();
    // No wall-clock budget for the search: under valgrind, some 50 times slower, case
    // 19's first search passed the default 20 s and the count measured another plan.
    let mut opts = SolveOptions::default();
    opts.search.max_time_s = 1e6;
    for i in cases {
        let path = format!("{dir}/Case{i}.csv");
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
        let case = parse(&path, &text).map_err(|e| e.to_string())?;
        let (mut wall, mut search, mut timing) = (vec![], vec![], vec![]);
        let mut duration = 0.0;
        for _ in 0..reps {
            let t0 = std::time::Instant::now();
            let p = plan_case(&case, &car, &opts).map_err(|e| format!("{path}: {e}"))?;
            wall.push(t0.elapsed().as_secs_f64() * 1e3);
            search.push(p.search_ms);
            timing.push(p.timing_ms);
            duration = p.trajectory.duration_s();
        }
        println!(
            "Case{i}: {:.1} ms (search {:.1}, timing {:.1}), execution {duration:.3} s",
            median(&mut wall),
            median(&mut search),
            median(&mut timing)
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tpcap_plan_repeat: {e}");
            ExitCode::from(2)
        }
    }
}
