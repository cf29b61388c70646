//! The given trajectory as the first iterate: each gear run resampled at equal
//! distances.

use super::iterate::{Iterate, Runs};
use super::options::{Options, MAX_ROWS, MIN_STEPS};
use crate::model::limits::Limits;
use crate::model::vehicle::{Pose, Vehicle};
use crate::planning::trajectory::{Trajectory, TrajectoryPoint};

/// The rows where the gear runs begin and end: the first row, every row whose gear
/// (that of the interval it begins) differs from the one before, and the last row. A
/// run spans two consecutive bounds, sharing its end row with the next run.
pub(super) fn run_bounds(pts: &[TrajectoryPoint]) -> Vec<usize> {
    let mut bounds = vec![0usize];
    if pts.len() < 2 {
        return bounds;
    }
    bounds.extend((1..pts.len() - 1).filter(|&i| pts[i].gear != pts[i - 1].gear));
    bounds.push(pts.len() - 1);
    bounds
}

/// `init` resampled: each run at equal distances, about `opts.step_s` apart in time;
/// with `keep_rows`, its rows as they are. A refined trajectory's rows are about 1 m
/// apart and agree with their chords and curvatures; rows interpolated between them
/// would not (a chord no longer along the mean heading), and where the car has no
/// clearance the QP cannot move them back (TPCAP case 10: 2 cm of slack left).
pub(super) fn resample(
    init: &Trajectory,
    vehicle: &Vehicle,
    limits: &Limits,
    opts: &Options,
    keep_rows: bool,
) -> Result<(Runs, Iterate), usize> {
    let pts = &init.points;
    if pts.len() < 2 {
        return Err(pts.len());
    }
    let bounds = run_bounds(pts);
    let kappa_lim = (limits.phi_rad * opts.limit_fraction).tan() / vehicle.wheelbase;
    let mut runs = Runs {
        gear: Vec::new(),
        of: Vec::new(),
    };
    let mut it = Iterate {
        poses: vec![pts[0].pose()],
        d: Vec::new(),
        kappa: Vec::new(),
        h: Vec::new(),
        u: Vec::new(),
    };
    // Rows a step of about `step` apart, coarser where that would pass `max_rows`.
    let total = pts[pts.len() - 1].t_s - pts[0].t_s;
    let step = opts.step_s.max(total / opts.max_rows as f64);
    for (r, w) in bounds.windows(2).enumerate() {
        let run = &pts[w[0]..=w[1]];
        let (t0, t1) = (run[0].t_s, run[run.len() - 1].t_s);
        let gear = run[0].gear;
        let n = if keep_rows {
            run.len() - 1
        } else {
            (((t1 - t0) / step).ceil() as usize).max(MIN_STEPS)
        };
        if it.poses.len() + n > MAX_ROWS {
            return Err(it.poses.len() + n);
        }
        // Equal distances along the run, each at the time the given trajectory gets
        // there: the wheels it turns standing then turn over a moving interval, which
        // the QP times; equal times would leave intervals with no motion. Kept rows
        // need no distances.
        let mut cum = vec![0.0];
        if !keep_rows {
            for q in run.windows(2) {
                let ds = (q[1].pose().position() - q[0].pose().position()).length();
                cum.push(cum[cum.len() - 1] + ds);
            }
        }
        let len = cum[cum.len() - 1];
        runs.gear.push(gear);
        let mut t_prev = t0;
        let mut i = 0;
        for j in 1..=n {
            let (p, t) = if j == n {
                (run[run.len() - 1].pose(), t1)
            } else if keep_rows {
                (run[j].pose(), run[j].t_s)
            } else {
                let s = len * j as f64 / n as f64;
                while i + 2 < cum.len() && cum[i + 1] < s {
                    i += 1;
                }
                let seg = (cum[i + 1] - cum[i]).max(1e-12);
                let u = ((s - cum[i]) / seg).clamp(0.0, 1.0);
                let (a, b) = (run[i], run[i + 1]);
                (
                    Pose::new(
                        a.x_m + u * (b.x_m - a.x_m),
                        a.y_m + u * (b.y_m - a.y_m),
                        a.theta_rad + u * (b.theta_rad - a.theta_rad),
                    ),
                    a.t_s + u * (b.t_s - a.t_s),
                )
            };
            it.h.push((t - t_prev).max(opts.min_step_s));
            t_prev = t;
            let q = it.poses[it.poses.len() - 1];
            let chord = (p.position() - q.position()).length().max(opts.min_chord_m);
            let d = gear.sign() * chord;
            it.d.push(d);
            it.kappa
                .push(((p.theta - q.theta) / d).clamp(-kappa_lim, kappa_lim));
            it.poses.push(p);
            runs.of.push(r);
        }
    }
    it.u = super::iterate::row_speeds(&it.d, &it.h, &runs);
    Ok((runs, it))
}
