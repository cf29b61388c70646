//! The refinement against closed forms (the trapezoid and triangle of a run from rest
//! to rest), a cusp's steering reversal, and a post it must not cut through.

use super::*;
use crate::model::path::Gear;
use crate::model::path::Segment;
use crate::model::world::{Margins, Obstacle, ObstacleId, ObstacleKind, World};
use crate::planning::time_profile::time_runs;
use glam::DVec2;

fn car() -> Vehicle {
    crate::sim::tpcap::tpcap_vehicle()
}

fn timed(runs: &[(Gear, Vec<Pose>)]) -> Trajectory {
    Trajectory {
        points: time_runs(runs, car().wheelbase, &Limits::default(), 1.0),
    }
}

fn poses(seg: &Segment) -> Vec<Pose> {
    seg.points.iter().map(|p| p.pose).collect()
}

/// `init` refined with the default options, among `checker`'s obstacles.
fn refine_in(init: &Trajectory, checker: &ValidityChecker) -> (Trajectory, Stats) {
    refine(
        init,
        checker,
        &car(),
        &Limits::default(),
        &Options::default(),
    )
    .unwrap()
}

/// Leaving short runs out, as the defaults do (see `Options::merge_attempts`).
fn merging() -> Options {
    Options {
        merge_attempts: 2,
        ..Options::default()
    }
}

/// `init` refined with `opts` where there is nothing to touch, or why not.
fn try_refine_free(init: &Trajectory, opts: &Options) -> Result<(Trajectory, Stats), RefineError> {
    let world = World::default();
    let checker = ValidityChecker::contact(&car(), &world);
    refine(init, &checker, &car(), &Limits::default(), opts)
}

/// `init` refined with `opts` where there is nothing to touch.
fn refine_free_with(init: &Trajectory, opts: &Options) -> (Trajectory, Stats) {
    try_refine_free(init, opts).unwrap()
}

/// `init` refined where there is nothing to touch.
fn refine_free(init: &Trajectory) -> (Trajectory, Stats) {
    refine_free_with(init, &Options::default())
}

/// A straight line of `length_m` from rest to rest, timed at the limits and then
/// slowed (every step doubled), for the refinement to find its time again.
fn slowed_line(length_m: f64) -> Trajectory {
    let line = Segment::line(Pose::new(0.0, 0.0, 0.0), length_m, Gear::Forward, 0.1);
    let mut slow = timed(&[(Gear::Forward, poses(&line))]);
    for p in &mut slow.points {
        p.t_s *= 2.0;
    }
    slow
}

/// Every limit kept, on the rows as the evaluator reads them.
fn assert_within_limits(t: &Trajectory) {
    let (v, a, phi, om) = t.peaks();
    let l = Limits::default();
    assert!(v <= l.v_mps && a <= l.a_mps2, "v {v} a {a}");
    assert!(
        phi <= l.phi_rad && om <= l.omega_rad_s,
        "phi {phi} omega {om}"
    );
}

/// The `v` column is the speed of a motion that drives the rows: linear in time between
/// them, it changes by at most `a h` over a step of `h` s and covers each step's
/// distance, `(v_j + v_{j+1}) h / 2` (within the linearisation's tolerance).
fn assert_speeds_drive_the_rows(t: &Trajectory) {
    for (j, w) in t.points.windows(2).enumerate() {
        let h = w[1].t_s - w[0].t_s;
        let dv = (w[1].v_mps - w[0].v_mps).abs();
        assert!(dv <= 1.0 * h + 1e-6, "row {j}: dv {dv} over {h} s");
        let chord = (w[1].pose().position() - w[0].pose().position()).length();
        let covered = 0.5 * (w[0].v_mps + w[1].v_mps).abs() * h;
        assert!(
            (chord - covered).abs() <= 1e-3,
            "row {j}: {chord} m, {covered} m"
        );
    }
}

#[test]
fn a_long_line_refines_to_the_trapezoid_time() {
    // 20 m from rest to rest at 0.99 of 2.5 m/s and 1 m/s^2: 20 / 2.475 + 2.475 /
    // 0.99 = 10.581 s, and never under the 10.5 s of the full limits. The timed
    // path takes the same already; what matters is that the refinement, which
    // starts from a slowed copy (every step doubled), finds it again.
    let slow = slowed_line(20.0);
    let (t, stats) = refine_free(&slow);
    let d = t.duration_s();
    assert!((10.5..=10.581 * 1.01).contains(&d), "{d} s, {stats:?}");
    assert_within_limits(&t);
    assert_speeds_drive_the_rows(&t);
    let end = t.points.last().unwrap().pose();
    assert!(end.position().distance(DVec2::new(20.0, 0.0)) < 1e-6);
}

#[test]
fn long_steps_hide_no_braking_from_the_rest_to_rest_bound() {
    // 31 m from rest to rest cannot take less than 31 / 2.5 + 2.5 = 14.9 s at the full
    // limits. Refined hard (long steps that may grow, many iterations, a wide trust
    // region), the rows once ended in a 5 s step of 12.5 m at 2.5 m/s into rest, which
    // the evaluator reads as within the limits, and took 13.8 s (TPCAP case 11). The
    // speed linear in time between rows rules that out; the refinement still finds
    // the trapezoid (within 2 % of it at the 0.99 of the limits it keeps).
    let slow = slowed_line(31.0);
    let hard = Options {
        step_s: 1.0,
        gain_iterations: 32,
        max_iterations: 47,
        trust_m: 2.0,
        trust_shrink: 0.95,
        ..Options::default()
    };
    let (t, stats) = refine_free_with(&slow, &hard);
    let d = t.duration_s();
    let bound = rest_to_rest(31.0, 2.5, 1.0);
    let kept = rest_to_rest(31.0, 2.475, 0.99);
    assert!(
        (bound..=kept * 1.02).contains(&d),
        "{d} s against {bound} s, {stats:?}"
    );
    assert_within_limits(&t);
}

#[test]
fn the_row_iteration_budget_bounds_the_iterations_of_a_long_trajectory() {
    // 20 m timed at half speed, 0.5 s steps: 44 rows, which the refinement takes 5
    // iterations over; a budget of twice the rows in row-iterations leaves 2.
    let slow = slowed_line(20.0);
    let (t, s) = refine_free(&slow);
    let rows = t.points.len();
    assert!(
        s.iterations > 2 && s.iterations_cut == 0,
        "{rows} rows, {s:?}"
    );
    let budget = Options {
        max_row_iterations: 2 * rows,
        ..Options::default()
    };
    let iterations = match try_refine_free(&slow, &budget) {
        Ok((_, s)) => {
            assert_eq!(s.iterations_cut, budget.max_iterations - 2, "{s:?}");
            s.iterations
        }
        Err(RefineError::NotConverged { iterations, .. }) => iterations,
        Err(e) => panic!("{e}"),
    };
    assert!(iterations <= 2, "{iterations} iterations of {rows} rows");
}

/// Each gear run's length, from the rows (a row's gear is its interval's).
fn run_lengths(t: &Trajectory) -> Vec<f64> {
    let mut out = vec![0.0];
    for w in t.points.windows(2) {
        if w[0].gear != t.points[0].gear && out.len() == 1 {
            out.push(0.0);
        }
        let n = out.len();
        out[n - 1] += w[1].pose().position().distance(w[0].pose().position());
    }
    out
}

/// Rest to rest over `l` m at `a` m/s^2 and `v` m/s.
fn rest_to_rest(l: f64, v: f64, a: f64) -> f64 {
    if l <= v * v / a {
        2.0 * (l / a).sqrt()
    } else {
        l / v + v / a
    }
}

#[test]
fn a_cusp_stops_the_car_and_each_run_is_driven_in_its_rest_to_rest_time() {
    // 6 m forward, 3 m back to (3, 0). With no run left out the gear runs stay (one
    // cusp); the refinement may shorten them (the goal only needs 3 m forward), but
    // each is then driven in no less than its rest-to-rest time at the full limits
    // and within 2 % of it at the 0.99 the optimiser keeps: time-optimal on the
    // geometry it chose.
    let a = Segment::line(Pose::new(0.0, 0.0, 0.0), 6.0, Gear::Forward, 0.1);
    let b = Segment::line(a.end().unwrap(), 3.0, Gear::Reverse, 0.1);
    let init = timed(&[(Gear::Forward, poses(&a)), (Gear::Reverse, poses(&b))]);
    let keep_runs = Options {
        merge_attempts: 0,
        ..Options::default()
    };
    let (t, _) = refine_free_with(&init, &keep_runs);
    assert_eq!(t.gear_changes(), 1);
    let lengths = run_lengths(&t);
    assert_eq!(lengths.len(), 2);
    // The evaluator's differences allow a run of an odd number K of steps h a h^2 / 4
    // more than the continuous triangle (sum of v_k h over a peak held for one
    // step: a h^2 (K^2 + 1) / 4 against a (K h)^2 / 4), so the lower bound is taken
    // on the length less that.
    let h_max = t
        .points
        .windows(2)
        .fold(0.0f64, |m, w| m.max(w[1].t_s - w[0].t_s));
    let low: f64 = lengths
        .iter()
        .map(|&l| rest_to_rest((l - h_max * h_max / 4.0).max(0.0), 2.5, 1.0))
        .sum();
    let kept: f64 = lengths.iter().map(|&l| rest_to_rest(l, 2.475, 0.99)).sum();
    let d = t.duration_s();
    assert!(d >= low && d <= 1.02 * kept, "{d} s for runs {lengths:?}");
    assert!(d < init.duration_s());
    let cusp = t.points.iter().find(|p| p.gear == Gear::Reverse).unwrap();
    assert_eq!(cusp.v_mps, 0.0);
    assert_within_limits(&t);
    assert_speeds_drive_the_rows(&t);
    // The reverse run it shortened is then left out: 3 m forward, 2 sqrt(3 / 0.99) s.
    let (m, stats) = refine_free_with(&init, &merging());
    assert_eq!((m.gear_changes(), stats.merged_runs), (0, 1), "{stats:?}");
    let d = m.duration_s();
    assert!(
        (rest_to_rest(3.0, 2.5, 1.0)..=1.01 * rest_to_rest(3.0, 2.475, 0.99)).contains(&d),
        "{d} s"
    );
}

#[test]
fn a_steering_reversal_at_a_cusp_turns_while_the_car_moves() {
    // Left lock forward, right lock in reverse (3 m each): timed on the fixed path
    // the wheels turn 1.222 rad standing at the cusp (2.456 s). The refinement
    // bends the ends of both runs so that they turn while the car brakes and
    // starts: it is faster by more than half of that standing time.
    let a = Segment::arc(Pose::new(0.0, 0.0, 0.0), 0.25, 3.0, Gear::Forward, 0.1);
    let b = Segment::arc(a.end().unwrap(), -0.25, 3.0, Gear::Reverse, 0.1);
    let runs = [(Gear::Forward, poses(&a)), (Gear::Reverse, poses(&b))];
    let init = Trajectory {
        points: time_runs(
            &runs,
            car().wheelbase,
            &Limits::default(),
            crate::planning::steer_spread::STEP_M,
        ),
    };
    let (t, _) = refine_free(&init);
    let saved = init.duration_s() - t.duration_s();
    assert!(
        saved > 0.5 * 2.456,
        "saved {saved} s of {}",
        init.duration_s()
    );
    assert_within_limits(&t);
    let goal = init.points.last().unwrap().pose();
    let end = t.points.last().unwrap().pose();
    assert!(end.position().distance(goal.position()) < 1e-3);
    assert!((end.theta - goal.theta).abs() < 1e-3);
}

#[test]
fn a_post_inside_a_detour_is_kept_at_the_margin() {
    // The path swerves left round a post and back (four 3 m arcs of curvature
    // 0.2): the post stands under the apex, 0.15 m from the car's right side. A
    // faster trajectory straightens the swerve, and through the post were it not
    // for the boxes; with them it keeps the checker's margin on the replayed motion
    // (refine checks that itself and fails otherwise).
    let s0 = Pose::new(0.0, 0.0, 0.0);
    let k = 0.2;
    let arcs = [k, -k, -k, k];
    let mut rows = vec![s0];
    let mut at = s0;
    for kappa in arcs {
        let seg = Segment::arc(at, kappa, 3.0, Gear::Forward, 0.1);
        rows.extend(poses(&seg).into_iter().skip(1));
        at = seg.end().unwrap();
    }
    let apex = rows
        .iter()
        .copied()
        .fold(s0, |m, p| if p.y > m.y { p } else { m });
    let half = 0.5 * car().width;
    let post = Obstacle {
        id: ObstacleId::Named("post".into()),
        kind: ObstacleKind::Other,
        polygon: crate::geometry::Polygon::rect(
            DVec2::new(apex.x + 0.5, -3.0),
            DVec2::new(apex.x + 0.7, apex.y - half - 0.15),
        )
        .unwrap(),
    };
    let world = World {
        boundary: None,
        obstacles: vec![post],
    };
    let checker = ValidityChecker::new(&car(), &world, Margins::uniform(0.05));
    let init = timed(&[(Gear::Forward, rows.clone())]);
    assert_eq!(checker.first_replayed_contact(&rows, 0.005), None);
    let (t, _) = refine_in(&init, &checker);
    assert!(t.duration_s() < init.duration_s());
    let out: Vec<Pose> = t.points.iter().map(|p| p.pose()).collect();
    assert_eq!(checker.first_replayed_contact(&out, 0.005), None);
    assert_within_limits(&t);
}

#[test]
fn a_short_back_up_between_two_forward_runs_is_left_out() {
    // 4 m forward, 0.3 m back, 4 m forward on a line. The SCP keeps both cusps (at
    // best about 2 x 3.9 s for the forward runs and 0.9 s for the back-up); left out
    // and joined, the 7.7 m are one run from rest to rest: 7.7 / 2.475 + 2.475 / 0.99
    // = 5.611 s at the limits kept, never under 5.58 s at the full ones.
    let a = Segment::line(Pose::new(0.0, 0.0, 0.0), 4.0, Gear::Forward, 0.1);
    let b = Segment::line(a.end().unwrap(), 0.3, Gear::Reverse, 0.1);
    let c = Segment::line(b.end().unwrap(), 4.0, Gear::Forward, 0.1);
    let init = timed(&[
        (Gear::Forward, poses(&a)),
        (Gear::Reverse, poses(&b)),
        (Gear::Forward, poses(&c)),
    ]);
    let (t, stats) = refine_free_with(&init, &merging());
    // One attempt, kept; a second finds no short run in the one run left.
    assert_eq!(
        (stats.merged_runs, stats.merge_attempts),
        (1, 1),
        "{stats:?}"
    );
    assert_eq!(t.gear_changes(), 0);
    // Its iterations are the first SCP's and the attempt's: the work both cost.
    let world = World::default();
    let checker = ValidityChecker::contact(&car(), &world);
    let (lim, opts) = (Limits::default(), merging());
    let mut first = 0;
    let (kept, _) = refine_once(&init, &checker, &car(), &lim, &opts, false, &mut first).unwrap();
    let runs = merge::runs(&kept);
    let short = (0..runs.len())
        .min_by(|&a, &b| runs[a].2.total_cmp(&runs[b].2))
        .unwrap();
    let cand = merge::without_run(&kept, &runs, short).unwrap();
    let mut attempt = 0;
    refine_once(&cand, &checker, &car(), &lim, &opts, true, &mut attempt).unwrap();
    assert!(first > 0 && attempt > 0);
    assert_eq!(stats.iterations, first + attempt, "{stats:?}");
    let d = t.duration_s();
    assert!(
        (rest_to_rest(7.7, 2.5, 1.0)..=1.01 * rest_to_rest(7.7, 2.475, 0.99)).contains(&d),
        "{d} s, {stats:?}"
    );
    assert_within_limits(&t);
    let end = t.points.last().unwrap().pose();
    assert!(end.position().distance(DVec2::new(7.7, 0.0)) < 1e-3);
    // Three runs are more than a cap of two: nothing is left out.
    let capped = Options {
        merge_max_runs: 2,
        ..merging()
    };
    let (t, stats) = refine_free_with(&init, &capped);
    assert_eq!((stats.merged_runs, t.gear_changes()), (0, 2), "{stats:?}");
    assert_eq!(
        (stats.merge_attempts, stats.iterations),
        (0, first),
        "{stats:?}"
    );
}

#[test]
fn refined_rows_taken_as_they_are_agree_with_their_chords() {
    // A 6 m arc of radius 5 m, refined: its rows are integrated from their chords and
    // curvatures, so taken as they are (how a run left out is tried again) they have
    // no kinematic defect. Resampled, the rows fall between the refined ones, about
    // 1 m apart, on chords off the mean heading: about d^2 kappa / 8 off for a chord
    // of d m at curvature kappa (3 cm here), which the QP must then move back,
    // and which it cannot where the car has no clearance.
    let arc = Segment::arc(Pose::new(0.0, 0.0, 0.0), 0.2, 6.0, Gear::Forward, 0.05);
    let init = timed(&[(Gear::Forward, poses(&arc))]);
    let (t, _) = refine_free(&init);
    let (lim, opts) = (Limits::default(), Options::default());
    let (_, kept) = resample::resample(&t, &car(), &lim, &opts, true).unwrap();
    assert_eq!(kept.poses.len(), t.points.len());
    for (p, q) in kept.poses.iter().zip(&t.points) {
        assert_eq!((p.x, p.y, p.theta), (q.x_m, q.y_m, q.theta_rad));
    }
    assert!(defect(&kept) < 1e-9, "{}", defect(&kept));
    let (_, moved) = resample::resample(&t, &car(), &lim, &opts, false).unwrap();
    assert!(defect(&moved) > 1e-3, "{}", defect(&moved));
}
