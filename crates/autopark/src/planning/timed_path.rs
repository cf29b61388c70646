//! From a search path to a timed trajectory: each gear run smoothed inside a corridor of
//! its own clearance ([`super::smoother`]), checked for contact and steering, then the
//! whole timed at the limits ([`super::time_profile`]).
//!
//! The smoothed run is checked on the motion the TPCAP evaluator replays (rows joined by
//! straight lines with the heading interpolated), at `check_step_m`, keeping
//! `check_margin_m`. Where it touches, the corridor is narrowed around the contact and
//! the QP solved again; a run that still fails after `max_solves` keeps the search's
//! geometry. That fallback is counted in [`Geometry`], never hidden: it is slower (the
//! search's steering jumps are driven at the speed the steering rate allows) but within
//! every limit, since the search's own steering stays inside them.

use super::smoother::{headings, smooth_run, Ends, SmoothError, StopRamp, Weights, MIN_ROWS};
use super::time_profile::{time_runs, HEADROOM};
use super::trajectory::steer_between;
use super::trajectory::Trajectory;
use crate::collision::ValidityChecker;
use crate::model::limits::Limits;
use crate::model::path::{Gear, Path, Segment};
use crate::model::vehicle::{Pose, Vehicle};
use crate::model::world::{Margins, World};
use serde::{Deserialize, Serialize};

/// How a path becomes a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimingOptions {
    /// The limits the trajectory keeps.
    pub limits: Limits,
    /// Smooth the runs (false: time the search path as it is).
    pub smooth: bool,
    /// Row spacing of a smoothed run, m.
    pub ds_m: f64,
    /// Widest corridor half-width, m.
    pub corridor_max_m: f64,
    /// Clearance a smoothed footprint keeps, m (the corridor is half the reference's
    /// clearance beyond it).
    pub check_margin_m: f64,
    /// Spacing of the contact check along the replayed motion, m.
    pub check_step_m: f64,
    /// QP solves per run before its search geometry is kept.
    pub max_solves: usize,
    /// Distance of the frame the rows are written in from this one's origin, m (a TPCAP
    /// case's coordinates can be 10^10 m away). Far frames print coarser coordinates, so
    /// steering jumps are spread over longer steps there, or not at all
    /// ([`super::steer_spread::step_m`]).
    pub output_offset_m: f64,
    /// The time-optimal refinement of the timed result ([`super::time_optimal`]); none:
    /// the smoothed path timed as it is.
    pub time_optimal: Option<super::time_optimal::Options>,
}

impl Default for TimingOptions {
    fn default() -> Self {
        TimingOptions {
            limits: Limits::default(),
            smooth: true,
            ds_m: 0.1,
            corridor_max_m: 0.5,
            check_margin_m: 0.01,
            check_step_m: 0.01,
            max_solves: 12,
            output_offset_m: 0.0,
            time_optimal: None,
        }
    }
}

/// How each run's geometry was made.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Runs smoothed.
    pub runs_smoothed: usize,
    /// Runs that kept the search's geometry, with why.
    pub runs_as_searched: Vec<String>,
    /// QP solves over all runs.
    pub qp_solves: usize,
    /// The time-optimal refinement, when it ran and was kept.
    pub refined: Option<super::time_optimal::Stats>,
    /// Why the refinement was not kept, when it ran and was not.
    pub refine_failed: Option<String>,
}

/// Narrowest corridor, m: a box of zero width makes the QP's interior empty, which an
/// interior-point solver reports as infeasible even though the reference lies in it.
/// Where the reference has no clearance to spare, the contact check narrows it further.
pub const CORRIDOR_FLOOR_M: f64 = 1e-3;

/// The steering the search may use so that smoothing has room under the limit.
pub const SEARCH_STEER_FRACTION: f64 = 0.93;

/// The vehicle the search should plan with: its steering limit at
/// [`SEARCH_STEER_FRACTION`] of `limits.phi_rad` when that is tighter.
pub fn search_vehicle(vehicle: &Vehicle, limits: &Limits) -> Vehicle {
    Vehicle {
        phi_max_rad: vehicle
            .phi_max_rad
            .min(limits.phi_rad * SEARCH_STEER_FRACTION),
        ..*vehicle
    }
}

/// Times `path` for `vehicle` in `world` under `opts`: smoothed twice, with and without
/// the curvature ramps at the stops ([`StopRamp`]), and the faster kept (a ramp lets
/// the steering turn while the car brakes, but it also bends the run, and which wins
/// depends on the room there is). With the time-optimal refinement on, smoothed once,
/// without ramps, and refined: the refinement decides how the steering turns at the
/// stops, and the second smoothing made no difference to what it returns (19 TPCAP
/// cases 270.2 s with it, 270.3 s without) at twice the cost.
pub fn timed(
    path: &Path,
    world: &World,
    vehicle: &Vehicle,
    opts: &TimingOptions,
) -> (Trajectory, Geometry) {
    let (t, g) = if opts.smooth && opts.time_optimal.is_some() {
        timed_with(path, world, vehicle, opts, false)
    } else if opts.smooth {
        let (a, ga) = timed_with(path, world, vehicle, opts, true);
        let (b, gb) = timed_with(path, world, vehicle, opts, false);
        let solves = ga.qp_solves + gb.qp_solves;
        let (t, mut g) = if b.duration_s() < a.duration_s() {
            (b, gb)
        } else {
            (a, ga)
        };
        g.qp_solves = solves;
        (t, g)
    } else {
        timed_with(path, world, vehicle, opts, true)
    };
    match &opts.time_optimal {
        Some(o) => refined(t, g, world, vehicle, opts, o),
        None => (t, g),
    }
}

/// `t` refined ([`super::time_optimal::refine`]) when that succeeds and is faster; the
/// outcome either way in the geometry.
fn refined(
    t: Trajectory,
    mut g: Geometry,
    world: &World,
    vehicle: &Vehicle,
    opts: &TimingOptions,
    o: &super::time_optimal::Options,
) -> (Trajectory, Geometry) {
    let checker = ValidityChecker::new(vehicle, world, Margins::uniform(opts.check_margin_m));
    let offset_floor = 1e3 * opts.output_offset_m * f64::EPSILON;
    // A far frame prints coordinates with errors of up to `offset_floor` m: chords and
    // steps stay long enough that the evaluator's differences of them do not magnify
    // those past the limits' margin (steps of 0.05 s keep its second differences of
    // 1e-6 m under 1e-3 m/s^2).
    let far = offset_floor > o.min_chord_m;
    let o = super::time_optimal::Options {
        min_chord_m: o.min_chord_m.max(offset_floor),
        min_step_s: if far {
            o.min_step_s.max(0.05)
        } else {
            o.min_step_s
        },
        ..o.clone()
    };
    match super::time_optimal::refine(&t, &checker, vehicle, &opts.limits, &o) {
        Ok((r, stats)) if r.duration_s() < t.duration_s() => {
            g.refined = Some(stats);
            (r, g)
        }
        Ok((r, _)) => {
            g.refine_failed = Some(format!(
                "no faster: {:.3} s against {:.3} s",
                r.duration_s(),
                t.duration_s()
            ));
            (t, g)
        }
        Err(e) => {
            g.refine_failed = Some(e.to_string());
            (t, g)
        }
    }
}

fn timed_with(
    path: &Path,
    world: &World,
    vehicle: &Vehicle,
    opts: &TimingOptions,
    ramps: bool,
) -> (Trajectory, Geometry) {
    let mut geometry = Geometry::default();
    let checker = ValidityChecker::new(vehicle, world, Margins::uniform(opts.check_margin_m));
    let contact = ValidityChecker::contact(vehicle, world);
    let mut runs = Vec::new();
    // The curvature the car stands with: straight at the start.
    let mut kappa_now = 0.0;
    for (k, seg) in path.segments.iter().enumerate() {
        let searched: Vec<Pose> = seg.points.iter().map(|p| p.pose).collect();
        if !opts.smooth {
            geometry
                .runs_as_searched
                .push(format!("run {}: smoothing off", k + 1));
            runs.push((seg.gear, searched));
            continue;
        }
        match smooth_segment(
            seg,
            vehicle,
            &checker,
            &contact,
            opts,
            (kappa_now, ramps),
            &mut geometry.qp_solves,
        ) {
            Ok((rows, end_kappa)) => {
                geometry.runs_smoothed += 1;
                runs.push((seg.gear, rows));
                kappa_now = end_kappa;
            }
            Err(why) => {
                geometry
                    .runs_as_searched
                    .push(format!("run {}: {why}", k + 1));
                runs.push((seg.gear, searched));
                kappa_now = seg.points.last().map_or(0.0, |p| p.kappa);
            }
        }
    }
    let step = super::steer_spread::step_m(opts.output_offset_m);
    let points = time_runs(&runs, vehicle.wheelbase, &opts.limits, step);
    (Trajectory { points }, geometry)
}

/// `seg` resampled at the nearest spacing to `ds_m` that divides it.
fn resample(seg: &Segment, ds_m: f64) -> (Vec<Pose>, f64) {
    let len = seg.length_m();
    let n = ((len / ds_m).round() as usize).max(1);
    let rows = (0..=n)
        .filter_map(|i| seg.pose_at(len * i as f64 / n as f64))
        .collect();
    (rows, len / n as f64)
}

/// The largest steering the rows ask for between two of them, and where.
fn worst_steer(rows: &[Pose], gear: Gear, wheelbase: f64) -> (f64, usize) {
    let mut worst = (0.0, 0);
    for (i, w) in rows.windows(2).enumerate() {
        let phi = steer_between(w[0], w[1], gear, wheelbase).abs();
        if phi > worst.0 {
            worst = (phi, i);
        }
    }
    worst
}

fn smooth_segment(
    seg: &Segment,
    vehicle: &Vehicle,
    checker: &ValidityChecker,
    contact: &ValidityChecker,
    opts: &TimingOptions,
    (start_kappa, ramps): (f64, bool),
    solves: &mut usize,
) -> Result<(Vec<Pose>, f64), String> {
    let (reference, ds) = resample(seg, opts.ds_m);
    if reference.len() < MIN_ROWS {
        return Err(format!("{} rows, too short to smooth", reference.len()));
    }
    let mut corridor: Vec<f64> = reference
        .iter()
        .map(|p| {
            let free = contact.slack(*p).distance_m - opts.check_margin_m;
            (0.5 * free).clamp(CORRIDOR_FLOOR_M, opts.corridor_max_m)
        })
        .collect();
    let phi_cap = opts.limits.phi_rad * HEADROOM;
    let mut kappa_max = phi_cap.tan() / vehicle.wheelbase;
    let weights = Weights::default();
    let mut last = String::new();
    // Start with the steering the car stands with, end straight; where there is no room
    // for that, end as searched; then start as searched; then both ends as searched.
    let ramp = ramps.then_some(StopRamp {
        accel_mps2: opts.limits.a_mps2 * HEADROOM,
        v_max_mps: opts.limits.v_mps * HEADROOM,
        steer_rate_rad_s: opts.limits.omega_rad_s * HEADROOM,
        wheelbase_m: vehicle.wheelbase,
    });
    let mut tries = vec![
        Ends {
            start_kappa: Some(start_kappa),
            end_kappa: Some(0.0),
            ramp,
        },
        Ends {
            start_kappa: Some(start_kappa),
            end_kappa: None,
            ramp,
        },
        Ends {
            start_kappa: Some(start_kappa),
            end_kappa: Some(0.0),
            ramp: None,
        },
        Ends {
            start_kappa: Some(start_kappa),
            end_kappa: None,
            ramp: None,
        },
        // The search's start (the steering then turns at the stop before it) with a
        // straight end still beats keeping the whole run as searched.
        Ends {
            start_kappa: None,
            end_kappa: Some(0.0),
            ramp,
        },
        Ends::AS_SEARCHED,
    ]
    .into_iter()
    .peekable();
    let mut ends = tries.next().unwrap_or(Ends::AS_SEARCHED);
    for _ in 0..opts.max_solves {
        *solves += 1;
        let pts = match smooth_run(
            &reference, seg.gear, ds, &corridor, kappa_max, ends, &weights,
        ) {
            Ok(p) => p,
            Err(SmoothError::Solver(why)) if tries.peek().is_some() => {
                ends = tries.next().unwrap_or(Ends::AS_SEARCHED);
                last = format!("ends {ends:?}: {why}");
                continue;
            }
            Err(e) => return Err(e.to_string()),
        };
        let first = reference[0];
        let end = reference[reference.len() - 1];
        let rows = headings(&pts, seg.gear, first, end);
        let (phi, at) = worst_steer(&rows, seg.gear, vehicle.wheelbase);
        if phi > phi_cap {
            kappa_max *= 0.98 * phi_cap.tan() / phi.tan();
            last = format!("steering {phi:.4} rad at row {at}");
            continue;
        }
        match checker.first_replayed_contact(&rows, opts.check_step_m) {
            None => {
                let end_kappa = ends
                    .end_kappa
                    .unwrap_or(seg.points.last().map_or(0.0, |p| p.kappa));
                return Ok((rows, end_kappa));
            }
            Some(i) => {
                last = format!("contact at row {i}");
                let lo = i.saturating_sub(15);
                let hi = (i + 16).min(corridor.len());
                corridor[lo..hi]
                    .iter_mut()
                    .for_each(|w| *w = (*w * 0.25).max(0.1 * CORRIDOR_FLOOR_M));
            }
        }
    }
    Err(format!(
        "not clear after {} solves ({last})",
        opts.max_solves
    ))
}
