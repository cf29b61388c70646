//! Smoothing one gear run of a search path: a QP over the positions of its rows (the
//! "discrete points" smoother of Apollo's open-space planner, with a curvature bound and
//! a curvature-rate objective added), solved by Clarabel.
//!
//! Variables are the rows' positions `P_i`, equally spaced `ds` along the reference at
//! the start. The objective penalises third differences (the change of curvature, which
//! the steering-rate limit turns into low speed), second differences (curvature) and,
//! lightly, distance from the reference. Constraints:
//! - both end poses are kept exactly, and the curvature is zero at both ends (three rows
//!   on a line), so that the steering is straight at every stop and never has to turn
//!   while the car stands;
//! - each row stays in a box of half-width `corridor_m[i]` around its reference row: the
//!   corridor, free of obstacles because the reference is, whose width the caller takes
//!   from the reference's clearance and narrows where a check finds contact;
//! - |curvature| <= `kappa_max`, linearised along the reference's normal, with the rows
//!   kept at least [`SPACING_FLOOR`] `ds` apart so that the linear bound is a true one.
//!
//! Why Clarabel: a pure-Rust interior-point solver (no C toolchain or system library, so
//! CI builds it from crates.io alone), maintained by Oxford's control group, which solves
//! these QPs of a few hundred variables in about a millisecond to 1e-8 accuracy. OSQP, the
//! other candidate, is C behind a `-sys` crate built with CMake, and its first-order
//! method needs polishing to reach the accuracy the exact end poses ask for.

use crate::model::path::Gear;
use crate::model::vehicle::Pose;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use glam::DVec2;
use thiserror::Error;

/// Fewest rows a run needs to be smoothed (three fixed at each end, one free).
pub const MIN_ROWS: usize = 7;

/// Rows stay at least this fraction of `ds` apart along the reference.
pub const SPACING_FLOOR: f64 = 0.97;

/// Weights of the objective, per row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// On (curvature change x ds^3)^2: the term that buys speed.
    pub curvature_rate: f64,
    /// On (curvature x ds^2)^2.
    pub curvature: f64,
    /// On the squared distance from the reference row, 1/m^2.
    pub reference: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            curvature_rate: 1.0,
            curvature: 0.05,
            reference: 1e-6,
        }
    }
}

/// Why a run could not be smoothed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SmoothError {
    /// Fewer rows than [`MIN_ROWS`].
    #[error("{0} rows, at least {MIN_ROWS} needed")]
    TooShort(usize),
    /// The corridor has a different length from the reference, or a negative width.
    #[error("corridor of {got} widths for {rows} rows, or a width < 0")]
    BadCorridor {
        /// Widths given.
        got: usize,
        /// Rows.
        rows: usize,
    },
    /// The solver did not reach a solution.
    #[error("QP not solved: {0}")]
    Solver(String),
}

/// Accumulates `w (sum c_j z_j)^2` into the upper triangle of `P` (as `1/2 z' P z`).
fn add_square(p: &mut Vec<(usize, usize, f64)>, terms: &[(usize, f64)], w: f64) {
    for &(i, ci) in terms {
        for &(j, cj) in terms {
            if i <= j {
                p.push((i, j, 2.0 * w * ci * cj));
            }
        }
    }
}

/// How a smoothed run starts and ends: at a given curvature (the first or last two
/// rows on the end pose's line, the third set off it by `kappa ds^2`), or as searched
/// (the first or last three rows kept).
///
/// Zero curvature at a stop means the wheels are straight there; the curvature the
/// previous run ended with means the steering need not change while the car stands at
/// the cusp. The search's own ends are always feasible, since the reference itself is
/// a solution; the steering then changes at the stop, which the timing pays for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ends {
    /// Curvature at the first row, or `None` for the search's.
    pub start_kappa: Option<f64>,
    /// Curvature at the last row, or `None` for the search's.
    pub end_kappa: Option<f64>,
    /// Near an end with a given curvature, bound the change of curvature so that the
    /// steering can follow it while the car brakes to (or pulls away from) the stop.
    pub ramp: Option<StopRamp>,
}

/// The car's limits near a stop: within `v_max^2 / (2 a)` of it the speed is at most
/// `sqrt(2 a d)`, so the steering, at most `omega` per second, can change by at most
/// `omega / sqrt(2 a d)` per metre, and the curvature by that over the wheelbase
/// (`dkappa / dphi = sec^2 phi / l >= 1 / l`). A run whose curvature changes faster
/// there would make the car stand still to steer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRamp {
    /// Acceleration limit, m/s^2.
    pub accel_mps2: f64,
    /// Speed limit, m/s.
    pub v_max_mps: f64,
    /// Steering-rate limit, rad/s.
    pub steer_rate_rad_s: f64,
    /// Wheelbase, m.
    pub wheelbase_m: f64,
}

impl Ends {
    /// Straight wheels at both stops.
    pub const STRAIGHT: Ends = Ends {
        start_kappa: Some(0.0),
        end_kappa: Some(0.0),
        ramp: None,
    };
    /// The search's ends.
    pub const AS_SEARCHED: Ends = Ends {
        start_kappa: None,
        end_kappa: None,
        ramp: None,
    };
}

/// The objective `1/2 z' P z + q' z` over `z = (x0, y0, x1, y1, ...)`, P's upper
/// triangle as triplets.
fn objective(
    reference: &[Pose],
    ds_m: f64,
    weights: &Weights,
) -> (Vec<(usize, usize, f64)>, Vec<f64>) {
    let n = reference.len();
    let (x, y) = (|i: usize| 2 * i, |i: usize| 2 * i + 1);
    let nv = 2 * n;
    let mut p = Vec::new();
    let mut q = vec![0.0; nv];
    for c in [x, y] {
        for i in 1..n - 1 {
            add_square(
                &mut p,
                &[(c(i - 1), 1.0), (c(i), -2.0), (c(i + 1), 1.0)],
                weights.curvature,
            );
        }
        for i in 1..n - 2 {
            add_square(
                &mut p,
                &[
                    (c(i - 1), -1.0),
                    (c(i), 3.0),
                    (c(i + 1), -3.0),
                    (c(i + 2), 1.0),
                ],
                weights.curvature_rate,
            );
        }
    }
    for (i, r) in reference.iter().enumerate() {
        for (j, v) in [(x(i), r.x), (y(i), r.y)] {
            p.push((j, j, 2.0 * weights.reference));
            q[j] -= 2.0 * weights.reference * v;
        }
    }
    // Scale so that the objective's entries are near one whatever ds is.
    let scale = 1.0 / ds_m.powi(4);
    p.iter_mut().for_each(|e| e.2 *= scale);
    q.iter_mut().for_each(|e| *e *= scale);

    (p, q)
}

/// Solves `min 1/2 z' P z + q' z` with the first `equalities` rows of `A z <= b` held
/// as equalities, in the offsets `d = z - origin` from a point near the answer (the
/// reference): boxes a tenth of a millimetre wide around coordinates of tens of metres
/// are then numbers near one to the solver, not differences of large ones, which it
/// would call infeasible.
fn solve_qp(
    nv: usize,
    p: Vec<(usize, usize, f64)>,
    q: &[f64],
    a: Vec<(usize, usize, f64)>,
    mut b: Vec<f64>,
    equalities: usize,
    origin: &[f64],
) -> Result<Vec<f64>, SmoothError> {
    // q + P origin (P symmetric, given by its upper triangle), b - A origin.
    let mut q: Vec<f64> = q.to_vec();
    for &(i, j, v) in &p {
        q[i] += v * origin[j];
        if i != j {
            q[j] += v * origin[i];
        }
    }
    for &(r, j, v) in &a {
        b[r] -= v * origin[j];
    }
    let m = b.len();
    let unzip = |t: Vec<(usize, usize, f64)>| {
        let mut ii = Vec::with_capacity(t.len());
        let mut jj = Vec::with_capacity(t.len());
        let mut vv = Vec::with_capacity(t.len());
        for (i, j, v) in t {
            ii.push(i);
            jj.push(j);
            vv.push(v);
        }
        (ii, jj, vv)
    };
    let (pi, pj, pv) = unzip(p);
    let pm = CscMatrix::new_from_triplets(nv, nv, pi, pj, pv);
    let (ai, aj, av) = unzip(a);
    let am = CscMatrix::new_from_triplets(m, nv, ai, aj, av);
    let cones = [ZeroConeT(equalities), NonnegativeConeT(m - equalities)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| SmoothError::Solver(e.to_string()))?;
    let mut solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
        .map_err(|e| SmoothError::Solver(e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        s => return Err(SmoothError::Solver(format!("{s:?}"))),
    }
    Ok(solver
        .solution
        .x
        .iter()
        .zip(origin)
        .map(|(d, o)| d + o)
        .collect())
}

/// Smooths the run `reference` (rows equally spaced `ds_m` apart, in driving order, in
/// gear `gear`) inside `corridor_m`, with |curvature| <= `kappa_max`, ending as `ends`
/// says. Returns the new rows' positions.
pub fn smooth_run(
    reference: &[Pose],
    gear: Gear,
    ds_m: f64,
    corridor_m: &[f64],
    kappa_max: f64,
    ends: Ends,
    weights: &Weights,
) -> Result<Vec<DVec2>, SmoothError> {
    let n = reference.len();
    if n < MIN_ROWS {
        return Err(SmoothError::TooShort(n));
    }
    if corridor_m.len() != n || corridor_m.iter().any(|w| w.is_nan() || *w < 0.0) {
        return Err(SmoothError::BadCorridor {
            got: corridor_m.len(),
            rows: n,
        });
    }
    let (x, y) = (|i: usize| 2 * i, |i: usize| 2 * i + 1);
    let nv = 2 * n;
    let (p, q) = objective(reference, ds_m, weights);
    // Constraints: equalities first (zero cone), then A z <= b.
    let a: Vec<(usize, usize, f64)> = Vec::new();
    let b: Vec<f64> = Vec::new();
    let row = |terms: &[(usize, f64)], rhs: f64, ab: &mut (Vec<(usize, usize, f64)>, Vec<f64>)| {
        let r = ab.1.len();
        ab.0.extend(terms.iter().map(|&(j, c)| (r, j, c)));
        ab.1.push(rhs);
    };
    let mut ab = (a, b);
    let dir = |pose: &Pose| pose.heading() * gear.sign();
    let (r0, rn) = (reference[0], reference[n - 1]);
    let (d0, dn) = (dir(&r0), dir(&rn));
    // Each end: (row 0 or n-1, the next row inwards, the third, the direction inwards
    // along the motion, the curvature asked for).
    let sides = [
        (0, 1, 2, d0, r0, ends.start_kappa),
        (n - 1, n - 2, n - 3, -dn, rn, ends.end_kappa),
    ];
    for (i0, i1, i2, inward, r, kappa) in sides {
        let fixed: Vec<(usize, DVec2)> = match kappa {
            Some(_) => vec![(i0, r.position()), (i1, r.position() + inward * ds_m)],
            None => [i0, i1, i2]
                .into_iter()
                .map(|i| (i, reference[i].position()))
                .collect(),
        };
        for (i, at) in fixed {
            row(&[(x(i), 1.0)], at.x, &mut ab);
            row(&[(y(i), 1.0)], at.y, &mut ab);
        }
        if let Some(k) = kappa {
            // n . (P0 - 2 P1 + P2) = kappa ds^2 with n the heading's normal (the same
            // sign in either gear), P0 and P1 fixed as above.
            let nrm = DVec2::new(-r.theta.sin(), r.theta.cos());
            let base = r.position() + inward * (2.0 * ds_m);
            row(
                &[(x(i2), nrm.x), (y(i2), nrm.y)],
                nrm.dot(base) + k * ds_m * ds_m,
                &mut ab,
            );
        }
    }
    let equalities = ab.1.len();
    if let Some(r) = ends.ramp {
        let len = ds_m * (n - 1) as f64;
        for (i, rf) in reference.iter().enumerate().take(n - 2).skip(1) {
            // Third difference between rows i-1 .. i+2: the change of curvature times ds^3.
            let s_mid = ds_m * (i as f64 + 0.5);
            let (d_start, d_end) = (s_mid, len - s_mid);
            let near_start = ends.start_kappa.is_some() && d_start <= d_end;
            let near_end = ends.end_kappa.is_some() && d_end < d_start;
            if !(near_start || near_end) {
                continue;
            }
            let v = (2.0 * r.accel_mps2 * d_start.min(d_end)).sqrt();
            if v >= r.v_max_mps {
                continue;
            }
            let sigma = r.steer_rate_rad_s / (v.max(1e-3) * r.wheelbase_m);
            let bound = sigma * ds_m.powi(3);
            let nrm = DVec2::new(-rf.theta.sin(), rf.theta.cos());
            let t: Vec<(usize, f64)> = [(i - 1, -1.0), (i, 3.0), (i + 1, -3.0), (i + 2, 1.0)]
                .iter()
                .flat_map(|&(j, c)| [(x(j), c * nrm.x), (y(j), c * nrm.y)])
                .collect();
            row(&t, bound, &mut ab);
            let neg: Vec<(usize, f64)> = t.iter().map(|&(j, c)| (j, -c)).collect();
            row(&neg, bound, &mut ab);
        }
    }
    for i in 2..n - 2 {
        let (r, w) = (reference[i], corridor_m[i]);
        row(&[(x(i), 1.0)], r.x + w, &mut ab);
        row(&[(x(i), -1.0)], -(r.x - w), &mut ab);
        row(&[(y(i), 1.0)], r.y + w, &mut ab);
        row(&[(y(i), -1.0)], -(r.y - w), &mut ab);
    }
    // Rows may not bunch up: a second difference of a given size means more curvature
    // on closer rows, so the bound holds only with a floor on the spacing (its
    // projection on the reference's direction of travel, linear in the rows).
    for (i, r) in reference.iter().enumerate().take(n - 1) {
        let t = dir(r);
        row(
            &[(x(i), t.x), (y(i), t.y), (x(i + 1), -t.x), (y(i + 1), -t.y)],
            -SPACING_FLOOR * ds_m,
            &mut ab,
        );
    }
    let h = SPACING_FLOOR * ds_m;
    for (i, r) in reference.iter().enumerate().take(n - 1).skip(1) {
        let nrm = DVec2::new(-r.theta.sin(), r.theta.cos());
        // Never tighter than the reference's own second difference, so that the
        // reference stays a solution when the caller lowers `kappa_max` after a
        // steering check (the search's curvature is within the limit by construction).
        let own = nrm
            .dot(reference[i - 1].position() - 2.0 * r.position() + reference[i + 1].position())
            .abs();
        let bound = (kappa_max * h * h).max(own * (1.0 + 1e-9));
        let t = [
            (x(i - 1), nrm.x),
            (y(i - 1), nrm.y),
            (x(i), -2.0 * nrm.x),
            (y(i), -2.0 * nrm.y),
            (x(i + 1), nrm.x),
            (y(i + 1), nrm.y),
        ];
        row(&t, bound, &mut ab);
        let neg: Vec<(usize, f64)> = t.iter().map(|&(j, c)| (j, -c)).collect();
        row(&neg, bound, &mut ab);
    }
    let (a, b) = ab;
    let origin: Vec<f64> = reference.iter().flat_map(|r| [r.x, r.y]).collect();
    let z = solve_qp(nv, p, &q, a, b, equalities, &origin)?;
    Ok((0..n).map(|i| DVec2::new(z[x(i)], z[y(i)])).collect())
}

/// Headings of smoothed rows: along the chord through the two neighbours (turned round
/// in reverse), the reference's at both ends.
pub fn headings(points: &[DVec2], gear: Gear, start: Pose, end: Pose) -> Vec<Pose> {
    let n = points.len();
    (0..n)
        .map(|i| {
            let theta = if i == 0 {
                start.theta
            } else if i + 1 == n {
                end.theta
            } else {
                let d = (points[i + 1] - points[i - 1]) * gear.sign();
                d.y.atan2(d.x)
            };
            Pose::new(points[i].x, points[i].y, theta)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::path::Segment;

    fn resampled(seg: &Segment, ds: f64) -> Vec<Pose> {
        let n = (seg.length_m() / ds).round() as usize;
        (0..=n)
            .map(|i| seg.pose_at(seg.length_m() * i as f64 / n as f64).unwrap())
            .collect()
    }

    #[test]
    fn a_straight_run_stays_straight() {
        let seg = Segment::line(Pose::new(1.0, 2.0, 0.3), 5.0, Gear::Forward, 0.1);
        let r = resampled(&seg, 0.1);
        let w = vec![0.3; r.len()];
        let out = smooth_run(
            &r,
            Gear::Forward,
            0.1,
            &w,
            0.25,
            Ends::STRAIGHT,
            &Weights::default(),
        )
        .unwrap();
        for (p, q) in out.iter().zip(&r) {
            assert!((*p - q.position()).length() < 1e-6, "{p} vs {q:?}");
        }
    }

    #[test]
    fn a_reference_over_the_curvature_bound_stays_a_solution() {
        // An arc at 0.25 /m with the bound lowered to 0.2 (as the steering check lowers
        // it after a try): the rows where the reference is tighter keep its own bound,
        // so the QP still solves (it was PrimalInfeasible on TPCAP case 1 run 2).
        let seg = Segment::arc(Pose::new(3.0, -2.0, 0.4), 0.25, 4.0, Gear::Reverse, 0.05);
        let r = resampled(&seg, 0.1);
        let w = vec![0.05; r.len()];
        let out = smooth_run(
            &r,
            Gear::Reverse,
            0.1,
            &w,
            0.2,
            Ends::AS_SEARCHED,
            &Weights::default(),
        );
        let out = out.expect("the reference itself is feasible");
        assert_eq!(out.len(), r.len());
    }

    #[test]
    fn a_kink_in_curvature_is_spread_within_the_corridor_and_the_ends_are_kept() {
        // Line then quarter arc at kappa 0.25: the steering jump at the join is spread,
        // the rows stay inside the 0.2 m boxes, both end poses hold, curvature <= 0.27.
        let a = Segment::line(Pose::new(0.0, 0.0, 0.0), 4.0, Gear::Reverse, 0.05);
        let b = Segment::arc(a.end().unwrap(), 0.25, 6.0, Gear::Reverse, 0.05);
        let mut r = resampled(&a, 0.1);
        r.extend(resampled(&b, 0.1).into_iter().skip(1));
        let w = vec![0.2; r.len()];
        let out = smooth_run(
            &r,
            Gear::Reverse,
            0.1,
            &w,
            0.27,
            Ends::STRAIGHT,
            &Weights::default(),
        )
        .unwrap();
        let n = r.len();
        assert!((out[0] - r[0].position()).length() < 1e-7);
        assert!((out[n - 1] - r[n - 1].position()).length() < 1e-7);
        for (p, q) in out.iter().zip(&r) {
            let d = *p - q.position();
            assert!(d.x.abs() <= 0.2 + 1e-6 && d.y.abs() <= 0.2 + 1e-6);
        }
        let poses = headings(&out, Gear::Reverse, r[0], r[n - 1]);
        let mut worst_jump = 0.0f64;
        let mut prev_k: Option<f64> = None;
        for i in 1..n - 1 {
            let ds = (out[i + 1] - out[i - 1]).length();
            let dth = crate::model::angle::wrap_pi(poses[i + 1].theta - poses[i - 1].theta);
            let k = -dth / ds;
            // Linearised along the reference normal: within 0.5 %.
            assert!(k.abs() <= 0.27 * 1.005, "row {i}: curvature {k}");
            // Away from the end, where the curvature must come down to zero.
            if let (Some(pk), true) = (prev_k, i < n - 20) {
                worst_jump = worst_jump.max((k - pk).abs());
            }
            prev_k = Some(k);
        }
        // The reference jumps by 0.25 in one row at the join; smoothed, no row before the
        // last 2 m changes by 6 % of that (0.0093 measured; 0.022 without the
        // curvature-rate term).
        assert!(
            worst_jump < 0.015,
            "curvature changes by {worst_jump} between rows"
        );
    }
}
