//! A TPCAP trajectory scored as the competition scores it (the organiser's evaluator as
//! documented by CommonParking's `evaluation/README.md`):
//! `cost = 100 t_f + 10 ∫(a² + (v ω)²) dt + 10 ∫φ² dt + 5 N_gear_changes`,
//! the terminal pose reached within 1 cm and 1 deg, and collision tested on the full
//! rectangle at every 1 ms with linear interpolation in time (heading unwrapped first).
//!
//! The solution gives only `t, x, y, theta` of the rear axle, so speed, steering,
//! acceleration and steering rate are recovered through the kinematic bicycle:
//! - between rows `i` and `i + 1`, `v` is the distance over the time, signed by whether
//!   the motion points along the heading;
//! - `phi = atan(l dtheta / ds)`, with `ds` the distance driven;
//! - `a` and `omega` are the changes of `v` and `phi` between neighbouring intervals over
//!   the time between their midpoints.
//!
//! Integrals are sums of these piecewise-constant values times their intervals.

use crate::geometry::hull::{convex_hull, thicken};
use crate::geometry::intersect::rect_intersects_polygon;
use crate::geometry::Polygon;
use crate::io::tpcap_csv::TpcapCase;
use crate::io::tpcap_solution::Sample;
use crate::model::angle::{heading_error, wrap_pi};
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use serde::{Deserialize, Serialize};

pub use crate::model::limits::Limits;

/// A limit exceeded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Exceeded {
    /// Which quantity (`v`, `a`, `phi`, `omega`).
    pub quantity: String,
    /// The limit.
    pub limit: f64,
    /// The largest |value| found.
    pub worst: f64,
    /// By how much, percent of the limit.
    pub over_pct: f64,
}

/// What `score.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// Terminal pose within 1 cm and 1 deg of the goal.
    pub reached: bool,
    /// Distance of the last row from the goal, m.
    pub terminal_error_m: f64,
    /// Heading error of the last row, degrees.
    pub terminal_error_deg: f64,
    /// 1 ms frames tested.
    pub frames: usize,
    /// Frames whose footprint overlaps an obstacle.
    pub collision_frames: usize,
    /// collision_frames / frames, percent.
    pub collision_pct: f64,
    /// Execution time t_f, s.
    pub execution_s: f64,
    /// ∫(a² + (v ω)²) dt.
    pub effort: f64,
    /// ∫φ² dt.
    pub steering: f64,
    /// Changes of the direction of travel.
    pub gear_changes: usize,
    /// `100 t_f + 10 effort + 10 steering + 5 gear_changes`.
    pub cost: f64,
    /// Every limit exceeded, with by how much.
    pub exceeded: Vec<Exceeded>,
}

/// Speeds below this count as standing still for the direction of travel, m/s.
const STILL_MPS: f64 = 1e-6;

/// The case's obstacles as polygons in its own frame (a degenerate outline by its hull,
/// as the solver reads it).
fn obstacles(case: &TpcapCase) -> Vec<Polygon> {
    case.obstacles
        .iter()
        .filter_map(|ring| {
            let pts: Vec<DVec2> = ring.iter().map(|[x, y]| DVec2::new(*x, *y)).collect();
            Polygon::new(pts.clone())
                .ok()
                .or_else(|| convex_hull(&pts).or_else(|| thicken(&pts)))
        })
        .collect()
}

/// Scores `traj` (at least 2 rows, time increasing: as [`crate::io::tpcap_solution::parse`]
/// returns it) for `case` driven by `vehicle`.
pub fn score(case: &TpcapCase, vehicle: &Vehicle, traj: &[Sample], limits: &Limits) -> Score {
    // Heading unwrapped first.
    let mut theta: Vec<f64> = Vec::with_capacity(traj.len());
    for s in traj {
        let th = match theta.last() {
            Some(&prev) => prev + wrap_pi(s.theta - prev),
            None => s.theta,
        };
        theta.push(th);
    }
    // Per interval: duration, signed speed, steering.
    let mut dt = Vec::new();
    let mut v = Vec::new();
    let mut phi = Vec::new();
    for i in 0..traj.len().saturating_sub(1) {
        let (a, b) = (traj[i], traj[i + 1]);
        let d = DVec2::new(b.x - a.x, b.y - a.y);
        let h = (b.t - a.t).max(1e-12);
        let along = d.dot(DVec2::new(theta[i].cos(), theta[i].sin()));
        let dist = d.length();
        let sign = if along < 0.0 { -1.0 } else { 1.0 };
        let dth = theta[i + 1] - theta[i];
        let p = if dist > 1e-12 {
            (vehicle.wheelbase * dth / (sign * dist)).atan()
        } else {
            phi.last().copied().unwrap_or(0.0)
        };
        dt.push(h);
        v.push(sign * dist / h);
        phi.push(p);
    }
    let mut effort = 0.0;
    let mut steering = 0.0;
    let (mut a_max, mut om_max) = (0.0f64, 0.0f64);
    for k in 0..v.len() {
        steering += phi[k] * phi[k] * dt[k];
        if k + 1 < v.len() {
            let span = 0.5 * (dt[k] + dt[k + 1]);
            let a = (v[k + 1] - v[k]) / span;
            let om = (phi[k + 1] - phi[k]) / span;
            let vm = 0.5 * (v[k] + v[k + 1]);
            effort += (a * a + (vm * om) * (vm * om)) * span;
            a_max = a_max.max(a.abs());
            om_max = om_max.max(om.abs());
        }
    }
    let mut gear_changes = 0;
    let mut last_sign = 0.0;
    for &s in &v {
        if s.abs() > STILL_MPS {
            let sg = s.signum();
            if last_sign != 0.0 && sg != last_sign {
                gear_changes += 1;
            }
            last_sign = sg;
        }
    }
    let v_max = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let phi_max = phi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let exceeded = [
        ("v", limits.v_mps, v_max),
        ("a", limits.a_mps2, a_max),
        ("phi", limits.phi_rad, phi_max),
        ("omega", limits.omega_rad_s, om_max),
    ]
    .into_iter()
    .filter(|(_, lim, worst)| worst > lim)
    .map(|(q, lim, worst)| Exceeded {
        quantity: q.to_string(),
        limit: lim,
        worst,
        over_pct: 100.0 * (worst - lim) / lim,
    })
    .collect();
    let (frames, collision_frames) = collisions(case, vehicle, traj, &theta);
    let (first, last) = (traj[0], traj[traj.len() - 1]);
    let terminal_error_m = (last.x - case.goal.x).hypot(last.y - case.goal.y);
    let terminal_error_deg = heading_error(last.theta, case.goal.theta).to_degrees();
    let execution_s = last.t - first.t;
    Score {
        reached: terminal_error_m <= 0.01 && terminal_error_deg <= 1.0,
        terminal_error_m,
        terminal_error_deg,
        frames,
        collision_frames,
        collision_pct: 100.0 * collision_frames as f64 / frames.max(1) as f64,
        execution_s,
        effort,
        steering,
        gear_changes,
        cost: 100.0 * execution_s + 10.0 * effort + 10.0 * steering + 5.0 * gear_changes as f64,
        exceeded,
    }
}

/// Frames at every whole millisecond from the first row's time to the last's, and how
/// many of them overlap an obstacle.
fn collisions(
    case: &TpcapCase,
    vehicle: &Vehicle,
    traj: &[Sample],
    theta: &[f64],
) -> (usize, usize) {
    let polys = obstacles(case);
    let (t0, t1) = (traj[0].t, traj[traj.len() - 1].t);
    let n = ((t1 - t0) * 1000.0 + 1e-9).floor() as usize + 1;
    let mut hits = 0;
    let mut i = 0;
    for f in 0..n {
        let t = t0 + f as f64 * 1e-3;
        while i + 2 < traj.len() && traj[i + 1].t < t {
            i += 1;
        }
        let (a, b) = (traj[i], traj[i + 1]);
        let u = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
        let pose = Pose::new(
            a.x + u * (b.x - a.x),
            a.y + u * (b.y - a.y),
            theta[i] + u * (theta[i + 1] - theta[i]),
        );
        let rect = vehicle.footprint(pose);
        if polys.iter().any(|p| rect_intersects_polygon(&rect, p)) {
            hits += 1;
        }
    }
    (n, hits)
}
