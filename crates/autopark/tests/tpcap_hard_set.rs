//! The 200-case hard set (`sim::tpcap_gen`, seed 1): tight parallel, perpendicular and
//! angled spaces with random starts. At least 95 % reach the goal within 1 cm / 1 deg
//! with no collision frame at 1 ms and no limit exceeded; every failure is listed with
//! its reason. Release only (about 25 s on two cores); `.ci/run` runs it.
#![cfg(not(debug_assertions))]

use autopark::control::TwoStageController;
use autopark::io::tpcap_solution::Sample;
use autopark::model::limits::Limits;
use autopark::sim::tpcap::{solve, tpcap_vehicle, SolveOptions};
use autopark::sim::tpcap_gen::hard_case;
use autopark::sim::tpcap_score::score;
use rayon::prelude::*;

/// A case's name and its outcome: (clean, collision frames, execution s), or why not.
type CaseResult = (String, Result<(bool, usize, f64), String>);

#[test]
fn at_least_95_percent_of_the_hard_set_parks_cleanly() {
    let car = tpcap_vehicle();
    let results: Vec<CaseResult> = (0..200u64)
        .into_par_iter()
        .map(|i| {
            let h = hard_case(&car, 1, i);
            let mut ctrl = TwoStageController::paper_unoptimised();
            let r = solve(&h.case, &car, &mut ctrl, &SolveOptions::default())
                .map_err(|e| {
                    format!(
                        "{e}: {:?}",
                        std::error::Error::source(&e).map(|s| s.to_string())
                    )
                })
                .map(|s| {
                    let rows: Vec<Sample> = s
                        .solution_rows()
                        .iter()
                        .map(|&[t, x, y, theta]| Sample { t, x, y, theta })
                        .collect();
                    let sc = score(&h.case, &car, &rows, &Limits::default());
                    let clean = sc.reached && sc.collision_frames == 0 && sc.exceeded.is_empty();
                    (clean, sc.collision_frames, sc.execution_s)
                });
            (
                format!("{} ({:?}, slack {:.2} m)", h.case.name, h.kind, h.slack_m),
                r,
            )
        })
        .collect();
    let mut clean = 0;
    for (name, r) in &results {
        match r {
            Ok((true, _, _)) => clean += 1,
            Ok((false, frames, t)) => {
                println!("failed: {name}: not clean ({frames} collision frames, {t:.1} s)")
            }
            Err(why) => println!("failed: {name}: {why}"),
        }
        if let Ok((_, frames, _)) = r {
            assert_eq!(*frames, 0, "{name}: a solved case collides");
        }
    }
    println!("hard set: {clean} of {} clean", results.len());
    assert!(clean >= 190, "{clean} of 200 clean");
}
