//! The paper's closed-loop cases with the unoptimised controller (Figs. 19 and 22),
//! plus robustness around them. Run with `--nocapture` to see the measured numbers.

use autopark::control::{
    objective_e, seek_goal, track_path, DriveOptions, Ideal, Tolerance, TrackOptions,
    TwoStageController,
};
use autopark::manoeuvre::quintic::Quintic;
use autopark::model::path::{Gear, Path, Segment};
use autopark::model::vehicle::{Pose, Vehicle};

fn deg(d: f64) -> f64 {
    d.to_radians()
}

fn fig22_path(x_e: f64, y_e: f64) -> Path {
    Path::new(vec![
        Quintic { x_e, y_e }.segment(&Pose::new(0.0, 0.0, 0.0), 0.05)
    ])
}

#[test]
fn paper_goal_seeking_case_reaches_the_goal_forward() {
    let v = Vehicle::camry();
    let mut c = TwoStageController::paper_unoptimised();
    let start = Pose::new(20.0, 30.0, deg(-50.0));
    let goal = Pose::new(50.0, 70.0, deg(60.0));
    let run = seek_goal(
        &mut c,
        &v,
        start,
        goal,
        Gear::Forward,
        &DriveOptions::default(),
    )
    .unwrap();
    println!(
        "Fig. 19 unoptimised: reached {} after {} steps ({:.2} s), final {:.3} m / {:.2} deg, E = {:.1}",
        run.reached,
        run.steps.len() - 1,
        run.steps.last().map_or(0.0, |s| s.t),
        run.final_distance_m,
        run.final_heading_error_rad.to_degrees(),
        run.objective_e
    );
    assert!(run.reached);
    assert!(run.final_distance_m < 0.5 && run.final_heading_error_rad < deg(5.0));
    assert!(run.steps.len() < 2000, "{} steps", run.steps.len());
    // every control step drives forward at most at 5 km/h, within the steering limit
    assert!(run
        .steps
        .iter()
        .all(|s| s.v_mps >= 0.0 && s.v_mps <= 5.0 / 3.6 + 1e-12));
    assert!(run
        .steps
        .iter()
        .all(|s| s.phi_rad.abs() <= v.phi_max_rad + 1e-12));
    // the first record is Eqs. 12-15 at the start: theta_G = atan2(40, 30)
    let first = run.steps[0];
    assert!((first.d_e_m - 50.0).abs() < 1e-12);
    assert!((first.u1_rad - ((40f64).atan2(30.0) + deg(50.0))).abs() < 1e-12);
    assert!((first.u2_rad - (deg(60.0) - (40f64).atan2(30.0))).abs() < 1e-12);
    // E is Eq. 17 over the records, and each term is bounded: d_e <= 50 m (never
    // farther than at the start by more than a turning circle) so E stays below
    // the number of steps times (1 + (pi / u1_0)^2)
    assert_eq!(run.objective_e, objective_e(&run.steps));
    let bound =
        run.steps.len() as f64 * (1.2f64.powi(2) + (std::f64::consts::PI / first.u1_rad).powi(2));
    assert!(run.objective_e > 0.0 && run.objective_e < bound);
}

#[test]
fn paper_goal_seeking_also_works_in_reverse() {
    // Mirror of the forward case: start facing away from the goal and reverse to it.
    let v = Vehicle::camry();
    let mut c = TwoStageController::paper_unoptimised();
    let start = Pose::new(20.0, 30.0, deg(-50.0 + 180.0));
    let goal = Pose::new(50.0, 70.0, deg(60.0 + 180.0));
    let run = seek_goal(
        &mut c,
        &v,
        start,
        goal,
        Gear::Reverse,
        &DriveOptions::default(),
    )
    .unwrap();
    assert!(
        run.reached,
        "{:.3} m {:.2} deg",
        run.final_distance_m,
        run.final_heading_error_rad.to_degrees()
    );
    assert!(run.steps.iter().all(|s| s.v_mps <= 0.0));
}

fn check_fig22(x_e: f64, y_e: f64, theta_deg: f64) {
    let v = Vehicle::camry();
    let mut c = TwoStageController::paper_unoptimised();
    let path = fig22_path(x_e, y_e);
    let r = track_path(
        &mut c,
        &v,
        Pose::new(x_e, y_e, deg(theta_deg)),
        &path,
        &TrackOptions::default(),
        &mut Ideal::default(),
    )
    .unwrap();
    let steps = r.steps().count();
    let pure = &r.segments[0];
    println!(
        "Fig. 22 from ({x_e}, {y_e}, {theta_deg} deg): end of the reference {:.3} m / {:.2} deg; after corrections: reached {}, final {:.4} m / {:.3} deg, max deviation {:.3} m, {} correction(s), {} steps",
        pure.final_distance_m,
        pure.final_heading_error_rad.to_degrees(),
        r.reached,
        r.final_distance_m,
        r.final_heading_error_rad.to_degrees(),
        r.max_deviation_m,
        r.corrections,
        steps
    );
    assert!(r.reached);
    assert!(r.final_distance_m <= 0.1 && r.final_heading_error_rad <= deg(2.0));
    assert!(steps < 3000, "{steps} steps");
    // the reference itself is reversed: every step of the path's own segment reverses
    let first = &r.segments[0];
    assert!(!first.correction && first.gear == Gear::Reverse);
    assert!(first.steps.iter().all(|s| s.v_mps <= 0.0));
    // at each gear change the car stops: every segment ends with a v = 0 record
    assert!(r
        .segments
        .iter()
        .all(|s| s.steps.last().is_some_and(|l| l.v_mps == 0.0)));
    // the deviation is measured and bounded by the lateral size of the manoeuvre
    assert!(r.max_deviation_m > 0.0 && r.max_deviation_m < y_e);
}

#[test]
fn fig22_reverse_tracking_from_10_4_minus10() {
    check_fig22(10.0, 4.0, -10.0);
}

#[test]
fn fig22_reverse_tracking_from_8_6p5_60() {
    check_fig22(8.0, 6.5, 60.0);
}

#[test]
fn tracking_is_robust_around_the_paper_cases() {
    let v = Vehicle::camry();
    let mut c = TwoStageController::paper_unoptimised();
    let mut worst: (f64, f64) = (0.0, 0.0);
    for (x_e, y_e) in [(9.0, 3.0), (10.0, 4.0), (12.0, 5.0), (8.0, 2.5)] {
        for dth in [-15.0, 0.0, 15.0] {
            let path = fig22_path(x_e, y_e);
            let r = track_path(
                &mut c,
                &v,
                Pose::new(x_e, y_e, deg(dth)),
                &path,
                &TrackOptions::default(),
                &mut Ideal::default(),
            )
            .unwrap();
            assert!(
                r.reached,
                "({x_e}, {y_e}, {dth}): {:.3} m {:.2} deg",
                r.final_distance_m,
                r.final_heading_error_rad.to_degrees()
            );
            worst = (
                worst.0.max(r.final_distance_m),
                worst.1.max(r.final_heading_error_rad.to_degrees()),
            );
        }
    }
    println!(
        "12 perturbed quintic cases: worst final {:.4} m / {:.3} deg",
        worst.0, worst.1
    );
}

#[test]
fn multi_segment_path_stops_at_the_gear_change() {
    // forward 6 m along +x from (4, 4) to (10, 4), stop, then the Fig. 22 reverse quintic.
    let v = Vehicle::camry();
    let mut c = TwoStageController::paper_unoptimised();
    let fwd = Segment::line(Pose::new(4.0, 4.0, 0.0), 6.0, Gear::Forward, 0.05);
    let rev = Quintic {
        x_e: 10.0,
        y_e: 4.0,
    }
    .segment(&Pose::new(0.0, 0.0, 0.0), 0.05);
    let path = Path::new(vec![fwd, rev]);
    assert_eq!(path.gear_runs(), 2);
    let r = track_path(
        &mut c,
        &v,
        Pose::new(4.0, 4.0, 0.0),
        &path,
        &TrackOptions::default(),
        &mut Ideal::default(),
    )
    .unwrap();
    assert!(
        r.reached,
        "{:.3} m {:.2} deg",
        r.final_distance_m,
        r.final_heading_error_rad.to_degrees()
    );
    let s0 = &r.segments[0];
    assert_eq!(s0.gear, Gear::Forward);
    // the forward segment ended (stopped) near (10, 4) within the elsewhere tolerance
    assert!(s0.reached && s0.final_distance_m <= Tolerance::elsewhere().distance_m);
    assert_eq!(s0.steps.last().map(|s| s.v_mps), Some(0.0));
    // time runs on across the gear change
    let t_end0 = s0.steps.last().map_or(0.0, |s| s.t);
    assert_eq!(r.segments[1].steps.first().map(|s| s.t), Some(t_end0));
}

#[test]
fn bad_options_are_errors_not_panics() {
    let v = Vehicle::camry();
    let mut c = TwoStageController::paper_unoptimised();
    let p = Pose::new(0.0, 0.0, 0.0);
    let g = Pose::new(10.0, 0.0, 0.0);
    for opts in [
        DriveOptions {
            dt_secs: 0.0,
            ..DriveOptions::default()
        },
        DriveOptions {
            speed_mps: Some(-1.0),
            ..DriveOptions::default()
        },
        DriveOptions {
            min_speed_fraction: 0.0,
            ..DriveOptions::default()
        },
        DriveOptions {
            tolerance: Tolerance {
                distance_m: f64::NAN,
                heading_rad: 0.1,
            },
            ..DriveOptions::default()
        },
    ] {
        assert!(seek_goal(&mut c, &v, p, g, Gear::Forward, &opts).is_err());
    }
    assert!(seek_goal(
        &mut c,
        &v,
        Pose::new(f64::NAN, 0.0, 0.0),
        g,
        Gear::Forward,
        &DriveOptions::default()
    )
    .is_err());
    let path = fig22_path(10.0, 4.0);
    let bad = TrackOptions {
        look_ahead_m: -1.0,
        ..TrackOptions::default()
    };
    assert!(track_path(&mut c, &v, p, &path, &bad, &mut Ideal::default()).is_err());
}
