//! The three shipped TPCAP cases, planned with hybrid A* and tracked by the controller.

use autopark::controller::{TrackOptions, TwoStageController};
use autopark::drive::track_path_ff;
use autopark::geometry::{check_path, swept::check_pose, Margins};
use autopark::hybrid_astar::{plan, HybridOptions};
use autopark::tpcap::{read, tpcap_vehicle};

fn case(n: usize) -> std::path::PathBuf {
    std::path::PathBuf::from(format!("/work/shared/benchmarks/tpcap/Case{n}.csv"))
}

#[test]
fn shipped_cases_park() {
    for n in 1..=3 {
        let car = tpcap_vehicle();
        let c = read(&case(n)).expect("reads");
        let l = c.local(&car, 5.0).expect("local");
        let margins = Margins::uniform(0.1);
        let p = plan(
            &l.world,
            &car,
            &margins,
            l.start,
            l.goal,
            &HybridOptions::default(),
        );
        let p = match p {
            Ok(p) => p,
            Err(e) => panic!("case {n}: {e}"),
        };
        println!(
            "case {n}: len {:.2} gears {} stats {:?}",
            p.path.length_m(),
            p.path.gear_changes(),
            p.stats
        );
        assert!(check_path(&car, &l.world, &margins, &p.path).is_ok());
        let mut ctrl = TwoStageController::paper_unoptimised();
        let mut opts = TrackOptions::default();
        opts.drive.dt_secs = 0.05;
        let run = track_path_ff(&mut ctrl, &car, l.start, &p.path, &opts).expect("tracks");
        let contacts = run
            .steps()
            .filter(|s| check_pose(&car, &l.world, &Margins::ZERO, s.pose).is_err())
            .count();
        println!(
            "  final {:.4} m {:.3} deg reached {} dev {:.4} contacts {contacts}",
            run.final_distance_m,
            run.final_heading_error_rad.to_degrees(),
            run.reached,
            run.max_deviation_m
        );
    }
}
