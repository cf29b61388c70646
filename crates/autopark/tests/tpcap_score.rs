//! The TPCAP scorer on hand-built trajectories whose answers are known in closed form.

use autopark::io::tpcap_csv::TpcapCase;
use autopark::io::tpcap_solution::Sample;
use autopark::model::vehicle::Pose;
use autopark::sim::tpcap::tpcap_vehicle;
use autopark::sim::tpcap_score::{score, Limits};

fn case(goal: Pose, obstacles: Vec<Vec<[f64; 2]>>) -> TpcapCase {
    TpcapCase {
        name: "hand-built".into(),
        start: Pose::new(0.0, 0.0, 0.0),
        goal,
        obstacles,
    }
}

fn samples(n: usize, dt: f64, f: impl Fn(f64) -> (f64, f64, f64)) -> Vec<Sample> {
    (0..=n)
        .map(|i| {
            let t = i as f64 * dt;
            let (x, y, theta) = f(t);
            Sample { t, x, y, theta }
        })
        .collect()
}

/// From rest at a = 0.5 m/s^2 for 2 s: effort = a^2 T = 0.5 (the sum misses half an
/// interval at each end: 0.25 * 1.99), no steering, no gear change, cost 100 * 2 + 10 * 0.5.
#[test]
fn a_straight_line_at_constant_acceleration() {
    let traj = samples(200, 0.01, |t| (0.25 * t * t, 0.0, 0.0));
    let last = traj[traj.len() - 1];
    let s = score(
        &case(Pose::new(last.x, 0.0, 0.0), vec![]),
        &tpcap_vehicle(),
        &traj,
        &Limits::default(),
    );
    assert!(s.reached);
    assert!((s.execution_s - 2.0).abs() < 1e-12);
    assert!((s.effort - 0.25 * 1.99).abs() < 1e-9, "{}", s.effort);
    assert!(s.steering.abs() < 1e-12);
    assert_eq!((s.gear_changes, s.collision_frames, s.frames), (0, 0, 2001));
    assert!(
        (s.cost - (200.0 + 10.0 * 0.25 * 1.99)).abs() < 1e-6,
        "{}",
        s.cost
    );
    assert!(s.exceeded.is_empty(), "{:?}", s.exceeded);
}

/// A circle of radius 10 m at 1 m/s for 10 s: phi = atan(l / R) throughout, so
/// steering = phi^2 T and the effort is zero; 0.28 rad is within the limits.
#[test]
fn a_circle() {
    let r = 10.0;
    let traj = samples(1000, 0.01, |t| {
        let a = t / r;
        (r * a.sin(), r * (1.0 - a.cos()), a)
    });
    let last = traj[traj.len() - 1];
    let car = tpcap_vehicle();
    let s = score(
        &case(Pose::new(last.x, last.y, last.theta), vec![]),
        &car,
        &traj,
        &Limits::default(),
    );
    let phi = (car.wheelbase / r).atan();
    assert!(
        (s.steering - phi * phi * 10.0).abs() < 1e-4,
        "{} vs {}",
        s.steering,
        phi * phi * 10.0
    );
    assert!(s.effort < 1e-6, "{}", s.effort);
    assert!((s.cost - (1000.0 + 10.0 * phi * phi * 10.0)).abs() < 1e-3);
    assert!(s.reached && s.exceeded.is_empty());
}

/// Straight at 1 m/s for 1 s; the front bumper (3.76 m ahead of the rear axle) reaches the
/// corner of a box at x = 4.7575 m at t = 0.9975 s, so the frames at 0.998, 0.999 and
/// 1.000 s overlap: exactly 3 of 1001.
#[test]
fn a_trajectory_that_clips_a_corner_for_exactly_3_ms() {
    let car = tpcap_vehicle();
    assert!((car.wheelbase + car.front_overhang - 3.76).abs() < 1e-12);
    let traj = samples(100, 0.01, |t| (t, 0.0, 0.0));
    let x0 = 3.76 + 0.9975;
    let boxed = vec![[x0, 0.9], [6.0, 0.9], [6.0, 2.0], [x0, 2.0]];
    let s = score(
        &case(Pose::new(1.0, 0.0, 0.0), vec![boxed]),
        &car,
        &traj,
        &Limits::default(),
    );
    assert_eq!((s.collision_frames, s.frames), (3, 1001));
    assert!((s.collision_pct - 300.0 / 1001.0).abs() < 1e-9);
}

/// Limits are reported with by how much: 3 m/s against 2.5 is 20 % over; a reverse leg
/// is one gear change.
#[test]
fn exceeded_limits_and_gear_changes_are_counted() {
    let traj = samples(200, 0.01, |t| {
        let x = if t <= 1.0 {
            3.0 * t
        } else {
            3.0 - 3.0 * (t - 1.0)
        };
        (x, 0.0, 0.0)
    });
    let s = score(
        &case(Pose::new(0.0, 0.0, 0.0), vec![]),
        &tpcap_vehicle(),
        &traj,
        &Limits::default(),
    );
    assert_eq!(s.gear_changes, 1);
    let v = s
        .exceeded
        .iter()
        .find(|e| e.quantity == "v")
        .expect("v over");
    assert!((v.over_pct - 20.0).abs() < 1e-6, "{v:?}");
    assert!(s.exceeded.iter().any(|e| e.quantity == "a"));
}
