//! The time-optimal speed along a fixed path under speed, acceleration and steering-rate
//! limits: the forward-backward pass of TOPP (time-optimal path parametrisation) on a
//! polyline, with the speed zero at both ends and at every cusp.
//!
//! Steering is what the geometry asks for between two rows, `atan(l dtheta / ds)`, so a
//! change of steering from one interval to the next takes time at the steering-rate
//! limit, and the intervals on either side must each last at least that long: the speed
//! there is capped at `ds omega_max / dphi`. That cap is what makes a path with steering
//! jumps slow and a smoothed one fast. Written here rather than taken from a crate: the
//! crates that parametrise time (e.g. for robot arms) work on joint-space splines, not
//! on a bicycle's polyline whose steering is implied by its heading.

use super::steer_spread::spread;
use super::trajectory::steer_between;
use super::trajectory::TrajectoryPoint;
use crate::model::angle::wrap_pi;
use crate::model::limits::Limits;
use crate::model::path::Gear;
use crate::model::vehicle::Pose;

/// How far under each limit the profile aims, so that rounding in the rows written
/// (and the evaluator's differences) stay inside it.
pub const HEADROOM: f64 = 0.995;

/// Rows closer than this are one row, m.
const SAME_M: f64 = 1e-9;

/// One interval between two rows.
struct Interval {
    ds: f64,
    phi: f64,
    gear: Gear,
}

/// Steering jumps larger than these are tried spread ([`super::steer_spread`]), rad:
/// at a cusp any jump pays, inside a run only a large one.
const SPREAD_THRESHOLDS_RAD: [f64; 3] = [0.6, 0.3, 0.1];

/// Times the gear runs `runs` (each a list of rear-axle poses in driving order; a run
/// starts where the previous one ended) for a car of wheelbase `wheelbase_m` under
/// `limits`, steering jumps tried spread over steps of `spread_step_m`
/// ([`super::steer_spread`]). Returns the rows; a run with fewer than two distinct poses
/// is skipped.
pub fn time_runs(
    runs: &[(Gear, Vec<Pose>)],
    wheelbase_m: f64,
    limits: &Limits,
    spread_step_m: f64,
) -> Vec<TrajectoryPoint> {
    let (poses, iv) = intervals(runs, wheelbase_m);
    if iv.is_empty() {
        return poses
            .first()
            .map(|p| vec![still(*p, Gear::Forward)])
            .unwrap_or_default();
    }
    let duration = |r: &[TrajectoryPoint]| r.last().map_or(0.0, |p| p.t_s);
    let mut best = profile(&poses, &iv, limits);
    for threshold in SPREAD_THRESHOLDS_RAD {
        let (p, gears) = spread(
            &poses,
            &iv.iter().map(|i| (i.gear, i.phi)).collect::<Vec<_>>(),
            threshold,
            wheelbase_m,
            spread_step_m,
            limits.phi_rad * HEADROOM,
        );
        let i: Vec<Interval> = p
            .windows(2)
            .zip(gears)
            .map(|(w, gear)| Interval {
                ds: (w[1].position() - w[0].position()).length(),
                phi: steer_between(w[0], w[1], gear, wheelbase_m),
                gear,
            })
            .collect();
        if p.len() == poses.len() {
            continue;
        }
        let rows = profile(&p, &i, limits);
        if duration(&rows) < duration(&best) {
            best = rows;
        }
    }
    best
}

/// The time-optimal rows over fixed `poses` and their intervals `iv` (at least one).
fn profile(poses: &[Pose], iv: &[Interval], limits: &Limits) -> Vec<TrajectoryPoint> {
    let v_max = limits.v_mps * HEADROOM;
    let a_max = limits.a_mps2 * HEADROOM;
    let om_max = limits.omega_rad_s * HEADROOM;
    let n = poses.len();
    // Speed caps at the rows.
    let mut cap = vec![v_max; n];
    cap[0] = 0.0;
    cap[n - 1] = 0.0;
    for k in 1..iv.len() {
        if iv[k].gear != iv[k - 1].gear {
            cap[k] = 0.0;
        }
    }
    // An interval of length ds with a steering change `jump` at an end must last
    // jump / omega: the mean of its end speeds at most ds omega / jump. Each end gets
    // that bound, or twice it when the other end stands still (a cusp or a stop).
    let stops: Vec<bool> = cap.iter().map(|c| *c == 0.0).collect();
    for k in 0..iv.len() {
        let jump = jump_at(iv, k);
        if jump > 0.0 {
            let c = iv[k].ds * om_max / jump;
            cap[k] = cap[k].min(if stops[k + 1] { 2.0 * c } else { c });
            cap[k + 1] = cap[k + 1].min(if stops[k] { 2.0 * c } else { c });
        }
    }
    // Forward (acceleration) and backward (braking) passes.
    let mut u = cap.clone();
    for k in 0..iv.len() {
        u[k + 1] = u[k + 1].min((u[k] * u[k] + 2.0 * a_max * iv[k].ds).sqrt());
    }
    for k in (0..iv.len()).rev() {
        u[k] = u[k].min((u[k + 1] * u[k + 1] + 2.0 * a_max * iv[k].ds).sqrt());
    }
    // Interval durations: exact for constant acceleration between the rows, which the
    // caps above keep at least `jump / omega` (the `max` only absorbs rounding, 2e-16
    // relative on the TPCAP cases). An interval between two stops (a run of one
    // interval, e.g. a short move of an escape) has no speed at its rows: it accelerates
    // then brakes, and lasts at least as long as its steering change needs.
    let dt: Vec<f64> = iv
        .iter()
        .enumerate()
        .map(|(k, it)| {
            let sum = u[k] + u[k + 1];
            let need = jump_at(iv, k) / om_max;
            if sum > 1e-12 {
                let d = 2.0 * it.ds / sum;
                debug_assert!(d >= need * (1.0 - 1e-9), "interval {k}: {d} < {need}");
                d.max(need)
            } else {
                (2.0 * (it.ds / a_max).sqrt()).max(need)
            }
        })
        .collect();
    rows(poses, iv, &u, &dt)
}

/// The largest steering change at either end of interval `k`. The wheels are straight
/// before the first interval (the car is taken to stand with them straight), so that end
/// counts from zero; after the last the car is parked, and TPCAP, like a driver, leaves
/// them as they are.
fn jump_at(iv: &[Interval], k: usize) -> f64 {
    let before = k
        .checked_sub(1)
        .map_or(iv[k].phi, |j| iv[k].phi - iv[j].phi);
    let after = iv.get(k + 1).map_or(0.0, |n| n.phi - iv[k].phi);
    before.abs().max(after.abs())
}

/// The distinct rows of all runs and the intervals between them, headings unwrapped.
fn intervals(runs: &[(Gear, Vec<Pose>)], wheelbase_m: f64) -> (Vec<Pose>, Vec<Interval>) {
    let mut poses: Vec<Pose> = Vec::new();
    let mut iv: Vec<Interval> = Vec::new();
    for (gear, run) in runs {
        for p in run {
            let Some(last) = poses.last().copied() else {
                poses.push(*p);
                continue;
            };
            let d = p.position() - last.position();
            let ds = d.length();
            if ds <= SAME_M {
                continue;
            }
            let theta = last.theta + wrap_pi(p.theta - last.theta);
            let phi = steer_between(last, *p, *gear, wheelbase_m);
            poses.push(Pose::new(p.x, p.y, theta));
            iv.push(Interval {
                ds,
                phi,
                gear: *gear,
            });
        }
    }
    (poses, iv)
}

fn still(p: Pose, gear: Gear) -> TrajectoryPoint {
    TrajectoryPoint {
        t_s: 0.0,
        x_m: p.x,
        y_m: p.y,
        theta_rad: p.theta,
        v_mps: 0.0,
        steer_rad: 0.0,
        accel_mps2: 0.0,
        steer_rate_rad_s: 0.0,
        gear,
    }
}

/// The rows with their times, and the evaluator's differences between intervals.
fn rows(poses: &[Pose], iv: &[Interval], u: &[f64], dt: &[f64]) -> Vec<TrajectoryPoint> {
    let mean_v = |k: usize| iv[k].gear.sign() * iv[k].ds / dt[k];
    let mut out = Vec::with_capacity(poses.len());
    let mut t = 0.0;
    for (i, p) in poses.iter().enumerate() {
        let k = i.min(iv.len() - 1);
        let (accel, rate) = match (i.checked_sub(1), iv.get(i)) {
            (Some(j), Some(_)) => {
                let span = 0.5 * (dt[j] + dt[i]);
                (
                    (mean_v(i) - mean_v(j)) / span,
                    (iv[i].phi - iv[j].phi) / span,
                )
            }
            _ => (0.0, 0.0),
        };
        out.push(TrajectoryPoint {
            t_s: t,
            x_m: p.x,
            y_m: p.y,
            theta_rad: p.theta,
            v_mps: iv[k].gear.sign() * u[i],
            steer_rad: iv[k].phi,
            accel_mps2: accel,
            steer_rate_rad_s: rate,
            gear: iv[k].gear,
        });
        if let Some(d) = dt.get(i) {
            t += d;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::path::Segment;
    use crate::planning::steer_spread::STEP_M;

    fn poses(seg: &Segment) -> Vec<Pose> {
        seg.points.iter().map(|p| p.pose).collect()
    }

    #[test]
    fn a_long_line_takes_the_trapezoid_time() {
        // 20 m from rest to rest at 2.5 m/s and 1 m/s^2: 2.5 s up, 2.5 s down (6.25 m),
        // 13.75 m at 2.5 m/s: 10.5 s (with the headroom, 10.5 / 0.995 roughly).
        let seg = Segment::line(Pose::new(0.0, 0.0, 0.0), 20.0, Gear::Forward, 0.05);
        let rows = time_runs(
            &[(Gear::Forward, poses(&seg))],
            2.8,
            &Limits::default(),
            STEP_M,
        );
        let (v, a) = (2.5 * HEADROOM, HEADROOM);
        let expect = 20.0 / v + v / a;
        let t = rows.last().unwrap().t_s;
        assert!((t - expect).abs() < 1e-4, "{t} vs {expect}");
        let peak = rows.iter().fold(0.0f64, |m, r| m.max(r.v_mps));
        assert!((peak - v).abs() < 1e-9);
    }

    #[test]
    fn a_short_line_is_a_triangle() {
        // 4 m: accelerate 2 m, brake 2 m, peak sqrt(2 a 2) = 2 m/s, time 2 sqrt(4 / a).
        let seg = Segment::line(Pose::new(0.0, 0.0, 0.0), 4.0, Gear::Reverse, 0.01);
        let rows = time_runs(
            &[(Gear::Reverse, poses(&seg))],
            2.8,
            &Limits::default(),
            STEP_M,
        );
        let t = rows.last().unwrap().t_s;
        let expect = 2.0 * (4.0 / HEADROOM).sqrt();
        assert!((t - expect).abs() < 2e-3, "{t} vs {expect}");
        assert!(rows.iter().all(|r| r.v_mps <= 0.0));
    }

    #[test]
    fn a_steering_jump_is_driven_slowly_enough_for_the_rate_limit() {
        // A line then a full-lock arc: steering 0 -> atan(2.8 * 0.25) = 0.611 rad in one
        // interval junction; at 0.5 rad/s both intervals there must last >= 1.22 s.
        let start = Pose::new(0.0, 0.0, 0.0);
        let a = Segment::line(start, 5.0, Gear::Forward, 0.1);
        let b = Segment::arc(a.end().unwrap(), 0.25, 5.0, Gear::Forward, 0.1);
        let mut p = poses(&a);
        p.extend(poses(&b).into_iter().skip(1));
        let rows = time_runs(&[(Gear::Forward, p)], 2.8, &Limits::default(), STEP_M);
        let worst = rows
            .iter()
            .fold(0.0f64, |m, r| m.max(r.steer_rate_rad_s.abs()));
        assert!(worst <= 0.5, "steering rate {worst}");
        assert!(
            worst > 0.4,
            "the junction is driven at the limit, not far below: {worst}"
        );
        let a_worst = rows.iter().fold(0.0f64, |m, r| m.max(r.accel_mps2.abs()));
        assert!(a_worst <= 1.0 + 1e-9, "accel {a_worst}");
        let phi = rows.iter().fold(0.0f64, |m, r| m.max(r.steer_rad));
        // Spread, the rest of the interval after the steps steers a little more
        // (0.0016 rad here) for the heading the steps did not turn.
        assert!((phi - (2.8f64 * 0.25).atan()).abs() < 2e-3, "{phi}");
    }

    fn cusp_runs() -> Vec<(Gear, Vec<Pose>)> {
        // Left lock forward, right lock in reverse: the steering changes by
        // 2 atan(2.8 * 0.25) = 1.222 rad across the cusp.
        let a = Segment::arc(Pose::new(0.0, 0.0, 0.0), 0.25, 3.0, Gear::Forward, 0.1);
        let b = Segment::arc(a.end().unwrap(), -0.25, 3.0, Gear::Reverse, 0.1);
        vec![(Gear::Forward, poses(&a)), (Gear::Reverse, poses(&b))]
    }

    #[test]
    fn a_steering_reversal_at_a_cusp_unspread_takes_twice_what_the_rate_needs() {
        // In one junction the evaluator takes the change over the time between the two
        // intervals' midpoints, so each must last 1.222 / (0.5 * 0.995) = 2.456 s: at
        // least, and (the cusp standing still) no more. A step too long for the 0.1 m
        // intervals to lend leaves the jump unspread.
        let rows = time_runs(&cusp_runs(), 2.8, &Limits::default(), 1.0);
        let cusp = rows.iter().position(|r| r.gear == Gear::Reverse).unwrap();
        let need = 2.0 * (2.8f64 * 0.25).atan() / (0.5 * HEADROOM);
        let before = rows[cusp].t_s - rows[cusp - 1].t_s;
        let after = rows[cusp + 1].t_s - rows[cusp].t_s;
        for d in [before, after] {
            assert!(d >= need - 1e-9 && d <= need * 1.01, "{d} vs {need}");
        }
        assert!((rows[cusp].steer_rate_rad_s.abs() - 0.5 * HEADROOM).abs() < 0.01);
    }

    #[test]
    fn a_steering_reversal_at_a_cusp_spread_is_turned_standing_in_dphi_over_omega() {
        // Spread over micro-steps the same 1.222 rad take 1.222 / 0.4975 = 2.456 s in
        // all, turned standing: the trajectory is that much shorter (less the 0.1 s each
        // step's neighbours need), no steering rate passes the limit, and the steps
        // move the car by under two millimetres.
        let unspread = time_runs(&cusp_runs(), 2.8, &Limits::default(), 1.0);
        let rows = time_runs(&cusp_runs(), 2.8, &Limits::default(), STEP_M);
        let need = 2.0 * (2.8f64 * 0.25).atan() / (0.5 * HEADROOM);
        // Unspread, the two 0.1 m intervals at the cusp are driven while the wheels turn;
        // spread, each is driven from or to rest after or before it, sqrt(2 ds / a) =
        // 0.448 s: that is what the saving gives back.
        let saved = unspread.last().unwrap().t_s - rows.last().unwrap().t_s;
        let from_rest = (2.0 * 0.1 / HEADROOM).sqrt();
        assert!(
            saved > need - 2.0 * from_rest && saved < need,
            "saved {saved} s of {need}"
        );
        let worst = rows
            .iter()
            .fold(0.0f64, |m, r| m.max(r.steer_rate_rad_s.abs()));
        assert!(
            worst <= 0.5 * HEADROOM * (1.0 + 1e-6),
            "steering rate {worst}"
        );
        let steps: Vec<_> = rows
            .windows(2)
            .filter(|w| (w[1].pose().position() - w[0].pose().position()).length() < 1e-3)
            .collect();
        assert!(steps.len() >= 20, "{} micro-steps", steps.len());
        let moved: f64 = steps
            .iter()
            .map(|w| (w[1].pose().position() - w[0].pose().position()).length())
            .sum();
        // 24 steps at the cusp and 12 at the start (0 to 0.611 rad), 5e-5 m each.
        assert!(moved < 2e-3, "micro-steps move {moved} m");
    }

    #[test]
    fn the_wheels_turn_from_straight_at_the_start_and_may_stay_turned_at_the_end() {
        // A 3 m full-lock arc from rest: the wheels turn 0.611 rad first, which takes
        // 0.611 / 0.4975 = 1.228 s (the first interval lasts that long, the car creeping),
        // then the car drives to rest, in all at least the 2 sqrt(3 / 0.995) = 3.473 s of
        // rest to rest and at most that plus the 1.228 s; straightening the wheels at the
        // stop would take another 1.228 s. It stops with them still turned.
        let seg = Segment::arc(Pose::new(0.0, 0.0, 0.0), 0.25, 3.0, Gear::Forward, 0.1);
        let rows = time_runs(
            &[(Gear::Forward, poses(&seg))],
            2.8,
            &Limits::default(),
            STEP_M,
        );
        let phi = (2.8f64 * 0.25).atan();
        let (turn, drive) = (phi / (0.5 * HEADROOM), 2.0 * (3.0 / HEADROOM).sqrt());
        let t = rows.last().unwrap().t_s;
        assert!(t > drive && t <= turn + drive, "{t}: {drive} + {turn}");
        assert!(rows[1].t_s >= turn - 1e-9, "first interval {}", rows[1].t_s);
        let last_steer = rows[rows.len() - 2].steer_rad;
        assert!((last_steer - phi).abs() < 1e-3, "{last_steer}");
    }

    #[test]
    fn far_frames_get_longer_steps_or_none() {
        // Rows written 4.5e9 m away (TPCAP case 13) round to 1e-6 m: 5e-5 m steps would
        // read 2 % long or short. The step grows past what a 0.1 m interval can lend,
        // and the jump stays unspread.
        use crate::planning::steer_spread::step_m;
        assert_eq!(step_m(0.0), STEP_M);
        assert_eq!(step_m(100.0), STEP_M);
        assert!(step_m(4.5e9) > 0.025);
        let far = time_runs(&cusp_runs(), 2.8, &Limits::default(), step_m(4.5e9));
        let unspread = time_runs(&cusp_runs(), 2.8, &Limits::default(), 1.0);
        assert_eq!(far, unspread);
    }

    #[test]
    fn speed_is_zero_at_a_cusp() {
        let a = Segment::line(Pose::new(0.0, 0.0, 0.0), 3.0, Gear::Forward, 0.1);
        let b = Segment::line(a.end().unwrap(), 3.0, Gear::Reverse, 0.1);
        let rows = time_runs(
            &[(Gear::Forward, poses(&a)), (Gear::Reverse, poses(&b))],
            2.8,
            &Limits::default(),
            STEP_M,
        );
        let cusp = rows.iter().position(|r| r.gear == Gear::Reverse).unwrap();
        assert_eq!(rows[cusp].v_mps, 0.0);
        assert!((rows[cusp].x_m - 3.0).abs() < 1e-9);
        assert!(rows.windows(2).all(|w| w[1].t_s > w[0].t_s));
        // Two triangles of 3 m each.
        let expect = 2.0 * 2.0 * (3.0 / HEADROOM).sqrt();
        assert!((rows.last().unwrap().t_s - expect).abs() < 1e-2);
    }
}
