//! The three preliminary TPCAP cases (libai1943/TPCAP_benchmarks, commit aada83d, as
//! shipped in /work/shared/benchmarks/tpcap), planned with hybrid A* and tracked by the
//! two-stage controller. The files' text is embedded so the test runs anywhere; a test
//! checks it against the shared copy when that exists.

use autopark::collision::{Margins, ValidityChecker};
use autopark::control::TwoStageController;
use autopark::io::tpcap_csv::parse;
use autopark::io::tpcap_solution::Sample;
use autopark::model::limits::Limits;
use autopark::sim::tpcap::{solve, tpcap_vehicle, SolveOptions};
use autopark::sim::tpcap_score::score;

// Case1 parallel, Case2 perpendicular (reverse in), Case3 angled (reverse in).
const CASE1: &str = "-16.0199004975124,-13.5074626865672,0.200398553825878,-11.3930348258706,-14.7512437810945,0.379494743668899,3,4,4,4,-27.4772772205217,-20.1206970670547,-13.54449831631,-14.5639289410347,-12.8250820695946,-16.3677593831667,-26.7578609738064,-21.9245275091866,-7.33140777695847,-12.0859808080382,6.60137112725331,-6.52921268201827,7.32078737396869,-8.33304312415022,-6.61199153024308,-13.8898112501702,-26.6684777172482,-22.2659643815702,6.27303390041167,-9.05522345303718,7.63848515917477,-11.2058091855891,-25.9516158063976,-23.6314156403333\r\n";
const CASE2: &str = "-8.85572139303482,0.621890547263682,-0.98971402799757,-5.57213930348259,-12.7114427860696,0.761450646475241,3,4,4,4,5.13995848718782,-25.2957187653668,-5.2096245228832,-14.4381807609364,-1.81555814269828,-11.2029011119882,8.53402486737274,-22.0604391164186,-7.27954112489741,-12.2666731600503,-17.6291241349684,-1.40913515562,-14.2350577547835,1.8261444933282,-3.88547474471248,-9.03139351110214,-17.8563390102952,-1.912209695465,1.6158082962849,-22.1293782902968,-2.95591324525998,-25.2110572553382,-21.4121224314967,-5.50185772067802\r\n";
const CASE3: &str = "-3.88059701492537,-2.2636815920398,-0.912370953011526,-1.89054726368159,-11.8159203980099,0.146591855791659,3,4,4,4,-10.8293368883947,-0.984601061110563,1.21278392036841,-9.92816446878843,-5.40447415429951,-10.9052092851823,-17.4465949630626,-1.96164587750448,4.42401613603857,-12.3131147108359,16.4661369448017,-21.2566781185137,9.84887887013376,-22.2337229349077,-2.19324193862935,-13.2901595272298,-15.6936071539831,-3.61660423903895,-5.28079017512342,-11.4012661337775,-3.3179908085013,-11.101856060903,-2.95204516387684,-13.4306010721495\r\n";

const SHARED: &str = "/work/shared/benchmarks/tpcap";

#[test]
fn embedded_text_matches_the_shared_files() {
    for (n, text) in [(1, CASE1), (2, CASE2), (3, CASE3)] {
        let path = std::path::PathBuf::from(format!("{SHARED}/Case{n}.csv"));
        if let Ok(file) = std::fs::read_to_string(&path) {
            assert_eq!(file, text, "Case{n}");
        } else {
            eprintln!(
                "{} not present; only the embedded copy is tested",
                path.display()
            );
        }
    }
}

#[test]
fn the_files_read_as_documented() {
    let c = parse("Case1.csv", CASE1).expect("Case1 parses");
    assert_eq!(c.start.x, -16.0199004975124);
    assert_eq!(c.goal.theta, 0.379494743668899);
    assert_eq!(c.obstacles.len(), 3);
    assert!(c.obstacles.iter().all(|o| o.len() == 4));
    assert_eq!(c.obstacles[2][3], [-25.9516158063976, -23.6314156403333]);
}

/// Every shipped case: no driven step touches an obstacle (exact footprint, no
/// margin), the plan keeps the 0.1 m margins, its curvature stays within
/// tan(0.93 x 0.7) / 2.8 (room under TPCAP's 0.7 rad for smoothing), the plan ends on the goal and the driven end is within 0.1 m and 2
/// degrees of it.
#[test]
fn shipped_cases_park_without_contact() {
    let car = tpcap_vehicle();
    let kappa_max = (0.93f64 * 0.7).tan() / 2.8;
    for (n, text) in [(1, CASE1), (2, CASE2), (3, CASE3)] {
        let case = parse(&format!("Case{n}.csv"), text).expect("parses");
        let opts = SolveOptions::default();
        let mut ctrl = TwoStageController::paper_unoptimised();
        let s = match solve(&case, &car, &mut ctrl, &opts) {
            Ok(s) => s,
            Err(e) => panic!("Case{n}: {e}: {:?}", std::error::Error::source(&e)),
        };
        let path = &s.planned.plan.path;
        assert!(
            ValidityChecker::new(&car, &s.planned.local.world, opts.margins)
                .check_path(path)
                .is_ok()
        );
        assert!(path.max_abs_kappa() <= kappa_max + 1e-12, "Case{n}");
        let end = path.end().expect("plan");
        assert!((end.position() - s.planned.local.goal.position()).length() < 1e-6);
        let contacts = s
            .track
            .steps()
            .filter(|st| {
                ValidityChecker::new(&car, &s.planned.local.world, Margins::ZERO)
                    .check_pose(st.pose)
                    .is_err()
            })
            .count();
        assert_eq!(contacts, 0, "Case{n}");
        assert_eq!(s.contacts, 0);
        let fin = s.track.final_pose;
        let goal = s.planned.local.to_case(s.planned.local.goal);
        let fin_case = s.planned.local.to_case(fin);
        let d = (fin_case.position() - glam::DVec2::new(case.goal.x, case.goal.y)).length();
        let h = autopark::model::angle::heading_error(fin.theta, goal.theta).to_degrees();
        assert!(d < 0.1 && h < 2.0, "Case{n}: {d:.4} m {h:.3} deg");
        assert_eq!(s.record.outcome, autopark::io::run_record::Outcome::Parked);
        // The driven steering never exceeds the TPCAP limit of 0.75 rad.
        assert!(s.track.steps().all(|st| st.phi_rad.abs() <= 0.75 + 1e-12));
        // The submission is the planned trajectory, scored as TPCAP scores it: the goal
        // within 1 cm / 1 deg, no collision frame at 1 ms, every limit kept (the
        // competition allows 1 %; the profile aims 0.5 % under), every run smoothed.
        let rows = s.solution_rows();
        assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
        let samples: Vec<Sample> = rows
            .iter()
            .map(|&[t, x, y, theta]| Sample { t, x, y, theta })
            .collect();
        let score = score(&case, &car, &samples, &Limits::default());
        assert!(score.reached, "Case{n}: {score:?}");
        assert!(score.terminal_error_m < 1e-6, "Case{n}");
        assert_eq!(score.collision_frames, 0, "Case{n}");
        assert!(score.exceeded.is_empty(), "Case{n}: {:?}", score.exceeded);
        assert!(
            s.planned.geometry.runs_as_searched.is_empty(),
            "Case{n}: {:?}",
            s.planned.geometry
        );
        // No faster than the limits allow: each run at least the time of its length
        // at 1 m/s^2 from rest to rest (2 sqrt(L / a)).
        let bound: f64 = s
            .planned
            .trajectory
            .to_path(car.wheelbase)
            .segments
            .iter()
            .map(|seg| 2.0 * seg.length_m().sqrt())
            .sum();
        assert!(
            score.execution_s >= bound,
            "Case{n}: {} < {bound}",
            score.execution_s
        );
        println!(
            "Case{n}: trajectory {:.2} s (bound {bound:.2} s), cost {:.1}, {} gear changes",
            score.execution_s, score.cost, score.gear_changes
        );
        println!(
            "Case{n}: plan {:.2} m, {} gear runs, {} expansions, {:.1} ms; final {:.4} m {:.3} deg",
            path.length_m(),
            path.gear_runs(),
            s.planned.plan.stats.expansions,
            s.planned.plan.stats.elapsed_ms,
            d,
            h
        );
    }
}

/// Start variants of the shipped cases (the goal and obstacles unchanged). Both were
/// found by a robustness sweep (`docs/dev-tpcap.md`): their plans hold a gear run that
/// turns by more than half a circle, which starts beyond its own end line; the tracker
/// ended it at once and then chased the next run (445 m driven, 6346 steps in contact
/// for the first). Both now park without contact.
#[test]
fn runs_turning_more_than_half_a_circle_are_driven() {
    let car = tpcap_vehicle();
    for (name, text, start) in [
        (
            "Case1 variant",
            CASE1,
            "-18.062275223364168,-11.724580737979974,-2.0692926953646844",
        ),
        (
            "Case3 variant",
            CASE3,
            "-4.161667533925513,0.732118096377008,1.300897853162806",
        ),
    ] {
        let rest: Vec<&str> = text.trim().split(',').skip(3).collect();
        let varied = format!("{start},{}", rest.join(","));
        let case = parse(name, &varied).expect("parses");
        let mut ctrl = TwoStageController::paper_unoptimised();
        let s = solve(&case, &car, &mut ctrl, &SolveOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.contacts, 0, "{name}");
        assert_eq!(
            s.record.outcome,
            autopark::io::run_record::Outcome::Parked,
            "{name}"
        );
        let driven: f64 = s
            .track
            .steps()
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| (w[1].pose.position() - w[0].pose.position()).length())
            .sum();
        assert!(
            driven < 1.5 * s.planned.plan.path.length_m() + 2.0,
            "{name}: drove {driven:.1} m for a {:.1} m plan",
            s.planned.plan.path.length_m()
        );
    }
}
