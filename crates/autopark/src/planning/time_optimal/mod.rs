//! Time-optimal refinement of a timed trajectory by sequential convex programming (SCP):
//! the duration itself is minimised, with the path, the speed and the steering free
//! together, where [`super::smoother`] and [`super::time_profile`] fix the path first
//! and then time it. A fixed path wastes time wherever its curvature changes faster
//! than the steering rate allows at speed, and at every cusp, where the wheels turn
//! standing; here the path bends so that the steering turns while the car drives.
//!
//! The unknowns are those the TPCAP evaluator reads, so that its figures are the
//! optimiser's own and not an approximation of them:
//! - per row `j`, the rear-axle pose `(x_j, y_j, theta_j)`;
//! - per interval `k`, the signed chord `d_k` (distance between the rows, negative in
//!   reverse), the curvature `kappa_k = dtheta / d` and the time step `h_k`: the
//!   evaluator's speed is `d_k / h_k` and its steering `atan(l kappa_k)`; the duration,
//!   which the QP minimises, is `sum h_k`.
//!
//! A time step per interval, not per run, is what lets the QP make progress: with one
//! step per run, every row slides along the path when the run gets faster, and the rows
//! in a tight spot, whose boxes are small, hold the whole run back (19 cases: 295.8 s
//! after 30 iterations with one step per run, 261.6 s with one per interval).
//!
//! Constraints (the limits at [`Options::limit_fraction`] of their values):
//! - the chord kinematics `theta_{k+1} = theta_k + kappa_k d_k`,
//!   `p_{k+1} = p_k + d_k (cos m_k, sin m_k)` with `m_k` the mean heading, linearised
//!   about the last iterate, with slacks (penalised) so that every QP is feasible;
//! - `|d_k| <= v h_k`, `|kappa_k| <= tan(phi) / l`, the sign of `d_k` the run's gear;
//! - the speed linear in time between rows: per row a signed speed `u_j`, zero at
//!   both ends and at each cusp, of the run's sign and at most `v`; per interval
//!   `d_k = (u_k + u_{k+1}) h_k / 2` (linearised, with slack) and
//!   `|u_{k+1} - u_k| <= a h_k`. The evaluator's speed `d / h` is then a step's mean
//!   speed and its acceleration, the change of two means over the time between the
//!   steps' middles, is within `a` too; and the rows are samples of a motion a car can
//!   drive. Bounding the evaluator's acceleration alone is not enough: long steps let
//!   the rows hide a stop (a 5 s last step of 12.5 m at 2.5 m/s into rest reads as
//!   within the limits, and took a 31 m run 1.1 s under any motion from rest to rest);
//! - `|phi_k - phi_{k-1}| <= omega (h_{k-1} + h_k) / 2`, `phi = atan(l kappa)`
//!   linearised, across cusps too; the wheels start straight;
//! - each row inside a box around its last value sized from the clearance of the last
//!   iterate's motion (below), intersected with a trust region that shrinks each
//!   iteration;
//! - what linearisation leaves over a limit at the end is removed by slowing the whole
//!   trajectory uniformly ([`Stats::time_scale`]), which keeps its geometry.
//!
//! Why the boxes keep the car clear: between rows the evaluator interpolates the pose
//! linearly, so a body point at distance `q` from the rear axle moves, between two such
//! interpolated motions, by at most `|dp| + q |dtheta|` where `dp, dtheta` bound the two
//! rows' deviations. With every row within `r` (per axis) and `delta` of the last
//! iterate and `sqrt(2) r + rho delta <= c`, `rho` the farthest footprint corner from the
//! rear axle and `c` the last iterate's swept clearance over the margin at both of the
//! row's intervals, no point comes closer than the margin. The result is checked
//! anyway, on the replayed motion, before it is returned.
//!
//! Why hand-built over a general NLP solver (IPOPT): each step is a sparse QP for
//! Clarabel, the solver the smoother already uses; the problem's only nonlinearities are
//! a product, a cosine and an arctangent, whose linearisations are written below; and
//! no C library or build-time download is needed.

use super::trajectory::{Trajectory, TrajectoryPoint};
use crate::collision::ValidityChecker;
use crate::model::limits::Limits;
use crate::model::vehicle::{Pose, Vehicle};
use serde::{Deserialize, Serialize};
use thiserror::Error;

mod clearance;
mod iterate;
mod merge;
mod options;
mod qp;
mod resample;

use iterate::{Iterate, Runs};
pub use options::{Options, MAX_ROWS, MIN_STEPS};
#[cfg(test)]
mod tests;

/// A gain below this share of the duration counts as a stall.
const STALL: f64 = 1e-3;

/// Spacing of the replayed-motion check of the result, m. What keeps the margin is the
/// boxes' argument (above); this checks it. The evaluator samples every 1 ms (2.5 mm at
/// full speed) for contact, this every 1 cm for the planning margins. Over one 1 cm
/// sample a body point moves by at most about 2.2 cm (1 cm, plus the farthest corner,
/// 3.9 m from the rear axle, times the heading change at full lock, 3 mrad), so a pose
/// between two samples has each body point within about 1.1 cm of where it is at the
/// nearer one. That is less than the margins TPCAP planning keeps (0.1 m, at least 2 cm
/// on the fallback ladder), so a contact cannot pass between samples there (a margin
/// capped below 1.1 cm at a tight start or goal is not covered).
const REPLAY_STEP_M: f64 = 0.01;

/// What the refinement did.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// SCP iterations run: the first refinement's and every attempt's to leave a short
    /// run out, kept or not, since each costs planning time.
    pub iterations: usize,
    /// Duration of the trajectory given, s.
    pub from_s: f64,
    /// Duration of the refined one, s.
    pub to_s: f64,
    /// Largest kinematic defect left before the rows were integrated, m or rad.
    pub defect: f64,
    /// The uniform slow-down that brought every limit back within its bound (1: none
    /// needed).
    pub time_scale: f64,
    /// Short runs left out, their neighbours joined (see [`refine`]).
    #[serde(default)]
    pub merged_runs: usize,
    /// Attempts to leave a short run out, kept or not: one more than `merged_runs`
    /// when the last attempt failed or was no faster, and its trajectory dropped.
    #[serde(default)]
    pub merge_attempts: usize,
    /// Iterations [`Options::max_row_iterations`] took from [`Options::max_iterations`]
    /// for a trajectory of many rows (0: none).
    #[serde(default)]
    pub iterations_cut: usize,
}

/// Why a trajectory could not be refined.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RefineError {
    /// Too few rows, or more than [`MAX_ROWS`] after resampling.
    #[error("{0} rows to refine: at least 2 and at most {MAX_ROWS}")]
    Rows(usize),
    /// The QP solver failed.
    #[error("QP not solved at iteration {iteration}: {status}")]
    Solver {
        /// SCP iteration.
        iteration: usize,
        /// The solver's status.
        status: String,
    },
    /// The iterations ended with slack left: no trajectory within the limits found.
    #[error("not converged after {iterations} iterations: slack {slack:.2e}")]
    NotConverged {
        /// Iterations run.
        iterations: usize,
        /// Total slack left.
        slack: f64,
    },
    /// The integrated rows miss the goal.
    #[error("the integrated rows end {error_m:.2e} m from the goal")]
    Missed {
        /// Distance from the goal, m.
        error_m: f64,
    },
    /// The result touches (within the margins) on its replayed motion.
    #[error("the result breaks the margin at row {0}")]
    Contact(usize),
    /// The result exceeds a limit.
    #[error("the result exceeds {0}")]
    Limit(String),
}

/// Refines `init` (rows in time order, starting and ending at rest) for `vehicle` among
/// `checker`'s obstacles under `limits`. Returns a trajectory no longer than `init`
/// that keeps the checker's margins on its replayed motion and every limit, or why not.
///
/// Then, up to [`Options::merge_attempts`] times, the result's shortest run under
/// [`Options::merge_below_m`] is left out and the rest refined again (see `merge.rs`);
/// the first attempt that fails or is no faster ends this, and a trajectory of more than
/// [`Options::merge_max_runs`] runs is not tried.
pub fn refine(
    init: &Trajectory,
    checker: &ValidityChecker,
    vehicle: &Vehicle,
    limits: &Limits,
    opts: &Options,
) -> Result<(Trajectory, Stats), RefineError> {
    let mut ran = 0;
    let (mut best, mut stats) = refine_once(init, checker, vehicle, limits, opts, false, &mut ran)?;
    for _ in 0..opts.merge_attempts {
        let runs = merge::runs(&best);
        if runs.len() > opts.merge_max_runs {
            break;
        }
        let shortest = runs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.2 < opts.merge_below_m)
            .min_by(|a, b| a.1 .2.total_cmp(&b.1 .2));
        let Some((r, _)) = shortest else { break };
        let Some(cand) = merge::without_run(&best, &runs, r) else {
            break;
        };
        stats.merge_attempts += 1;
        // The candidate's rows are the refined ones, which agree with their chords:
        // resampled, they would not (see `resample`).
        match refine_once(&cand, checker, vehicle, limits, opts, true, &mut ran) {
            Ok((t, s)) if t.duration_s() < best.duration_s() => {
                best = t;
                stats = Stats {
                    from_s: stats.from_s,
                    merged_runs: stats.merged_runs + 1,
                    merge_attempts: stats.merge_attempts,
                    ..s
                };
            }
            _ => break,
        }
    }
    stats.iterations = ran;
    Ok((best, stats))
}

/// One SCP from `init`, its run structure kept: from its rows as they are with
/// `keep_rows`, else from each run resampled (see `resample`). Adds the SCP iterations
/// it runs to `iterations_run`, failed or not.
fn refine_once(
    init: &Trajectory,
    checker: &ValidityChecker,
    vehicle: &Vehicle,
    limits: &Limits,
    opts: &Options,
    keep_rows: bool,
    iterations_run: &mut usize,
) -> Result<(Trajectory, Stats), RefineError> {
    let (runs, mut it) =
        resample::resample(init, vehicle, limits, opts, keep_rows).map_err(RefineError::Rows)?;
    let lim = Limits {
        v_mps: limits.v_mps * opts.limit_fraction,
        a_mps2: limits.a_mps2 * opts.limit_fraction,
        phi_rad: limits.phi_rad * opts.limit_fraction,
        omega_rad_s: limits.omega_rad_s * opts.limit_fraction,
    };
    let rho = vehicle.max_reach_from_rear_axle();
    let (start, goal) = (it.poses[0], it.poses[it.poses.len() - 1]);
    let mut trust = (opts.trust_m, opts.trust_rad, opts.trust_kappa);
    let mut stats = Stats {
        from_s: init.duration_s(),
        time_scale: 1.0,
        ..Stats::default()
    };
    let mut slack = f64::INFINITY;
    let mut last_t = f64::INFINITY;
    let mut last_slack = f64::INFINITY;
    // A cut in iterations comes out of the gaining ones: the settling ones are what
    // brings the kinematics within their tolerance.
    let iterations = opts
        .max_iterations
        .min(opts.max_row_iterations / it.poses.len().max(1))
        .max(1);
    let cut = opts.max_iterations - iterations;
    stats.iterations_cut = cut;
    let gain_iterations = opts.gain_iterations.saturating_sub(cut);
    let mut solver = qp::QpSolver::default();
    for iteration in 0..iterations {
        let clear = clearance::row_clearance(&it.poses, checker, rho, opts.clearance_m);
        let solved = qp::step(
            &it,
            &runs,
            &clear,
            rho,
            vehicle,
            &lim,
            trust,
            opts,
            &mut solver,
        );
        let (next, s) = solved.map_err(|status| RefineError::Solver { iteration, status })?;
        it = next;
        slack = s;
        stats.iterations = iteration + 1;
        *iterations_run += 1;
        let t = it.h.iter().sum::<f64>();
        let defect = defect(&it);
        stats.defect = defect;
        // The defect is what integrating the rows from the chords (below) moves them
        // by, so it decides how far the last row lands from the goal: 1e-6 saved one QP
        // in most cases (3.5 % of planning instructions on cases 1, 4, 12, 13, 16) but
        // left TPCAP case 3 more than 1e-6 m from it.
        if slack < 1e-8 && defect < 1e-8 && (last_t - t).abs() < 1e-4 * t.max(1.0) {
            break;
        }
        // Slack that no longer falls once the trust region is settling will not go:
        // the rows cannot reach a trajectory within the limits from here.
        if iteration >= gain_iterations && slack > 1e-6 && slack > 0.99 * last_slack {
            break;
        }
        last_slack = slack;
        // Shrink the trust region slowly while time is won; once it stalls (or after
        // `gain_iterations`), fast, so that the kinematics settle.
        let f = if last_t - t < STALL * t || iteration + 1 >= gain_iterations {
            opts.settle_shrink
        } else {
            opts.trust_shrink
        };
        last_t = t;
        trust = (trust.0 * f, trust.1 * f, trust.2 * f);
    }
    if slack > 1e-6 {
        return Err(RefineError::NotConverged {
            iterations: stats.iterations,
            slack,
        });
    }
    // The rows the evaluator reads, integrated from the start so that they agree with
    // the chords and curvatures exactly.
    let poses = integrate(start, &it);
    let end = poses[poses.len() - 1];
    let error_m = (end.position() - goal.position())
        .length()
        .max((end.theta - goal.theta).abs());
    if error_m > 1e-3 {
        return Err(RefineError::Missed { error_m });
    }
    let mut traj = rows(&poses, &it, &runs, vehicle.wheelbase);
    if let Some(k) = checker.first_replayed_contact(&poses, REPLAY_STEP_M) {
        return Err(RefineError::Contact(k));
    }
    // What linearisation leaves over a limit is taken out by slowing the whole
    // trajectory uniformly: over a time scale s, speed and steering rate fall by s and
    // acceleration by s^2, and the geometry (so the clearance) stays.
    let (v, a, phi, om) = traj.peaks();
    if phi > limits.phi_rad {
        return Err(RefineError::Limit(format!(
            "phi: {phi} > {}",
            limits.phi_rad
        )));
    }
    // Aim a hair under each bound, for the digits the rows are printed with.
    let under = 1.0 - 1e-6;
    let scale = (v / (under * limits.v_mps))
        .max((a / (under * limits.a_mps2)).sqrt())
        .max(om / (under * limits.omega_rad_s));
    if scale > 1.0 {
        for h in &mut it.h {
            *h *= scale;
        }
        for u in &mut it.u {
            *u /= scale;
        }
        traj = rows(&poses, &it, &runs, vehicle.wheelbase);
        stats.time_scale = scale;
    }
    stats.to_s = traj.duration_s();
    Ok((traj, stats))
}

/// Largest kinematic defect of an iterate, m or rad.
fn defect(it: &Iterate) -> f64 {
    let mut worst = 0.0f64;
    for k in 0..it.d.len() {
        let (a, b) = (it.poses[k], it.poses[k + 1]);
        let m = 0.5 * (a.theta + b.theta);
        worst = worst
            .max((b.theta - a.theta - it.kappa[k] * it.d[k]).abs())
            .max((b.x - a.x - it.d[k] * m.cos()).abs())
            .max((b.y - a.y - it.d[k] * m.sin()).abs());
    }
    worst
}

/// The rows of `it`'s chords and curvatures from `start`.
fn integrate(start: Pose, it: &Iterate) -> Vec<Pose> {
    let mut out = vec![start];
    for k in 0..it.d.len() {
        let a = out[k];
        let th = a.theta + it.kappa[k] * it.d[k];
        let m = 0.5 * (a.theta + th);
        out.push(Pose::new(
            a.x + it.d[k] * m.cos(),
            a.y + it.d[k] * m.sin(),
            th,
        ));
    }
    out
}

/// The trajectory's rows, with the evaluator's speed, steering and rates.
fn rows(poses: &[Pose], it: &Iterate, runs: &Runs, wheelbase: f64) -> Trajectory {
    let n = it.d.len();
    let h = |k: usize| it.h[k];
    let v = |k: usize| it.d[k] / h(k);
    let phi = |k: usize| (wheelbase * it.kappa[k]).atan();
    let mut points = Vec::with_capacity(n + 1);
    let mut t = 0.0;
    for (j, p) in poses.iter().enumerate() {
        let k = j.min(n - 1);
        // The speed at the row is the QP's: the motion's speed there, linear in time
        // between rows (zero at both ends and at cusps). The mean of the two steps'
        // speeds, written here until session 14, is no speed the car has at the row,
        // and between a long step and a short one its differences read as tens of
        // m/s^2. Acceleration and steering rate are the evaluator's readings.
        let (v_row, a, om) = if j == 0 || j == n {
            (0.0, 0.0, 0.0)
        } else {
            let span = 0.5 * (h(j - 1) + h(j));
            (
                if runs.at_rest(j) { 0.0 } else { it.u[j] },
                (v(j) - v(j - 1)) / span,
                (phi(j) - phi(j - 1)) / span,
            )
        };
        points.push(TrajectoryPoint {
            t_s: t,
            x_m: p.x,
            y_m: p.y,
            theta_rad: p.theta,
            v_mps: v_row,
            steer_rad: phi(k),
            accel_mps2: a,
            steer_rate_rad_s: om,
            gear: runs.gear[runs.of[k]],
        });
        if j < n {
            t += h(j);
        }
    }
    Trajectory { points }
}
