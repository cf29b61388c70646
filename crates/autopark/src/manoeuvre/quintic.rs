//! The paper's reference path, Eq. 6: `y(x) = y_e (6 s^5 - 15 s^4 + 10 s^3)`, `s = x / x_e`.
//!
//! It joins `(x_e, y_e)` to the origin with zero slope and zero curvature at both ends, so
//! the car starts and ends with straight wheels and heading 0 in the local frame. The
//! local frame is the goal's: the car faces +x throughout; it reverses when `x_e > 0`
//! (parallel parking) and drives forward when `x_e < 0` (a lateral shift ahead).

use crate::model::path::{Gear, Segment};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// The largest |s (2s - 1)(s - 1)| on [0, 1], at `s = (3 - sqrt 3) / 6`; times `60 y_e /
/// x_e^2` it is the largest |y''|, so for small slopes max |kappa| ≈ 5.7735 y_e / x_e^2.
pub const PEAK_Y2_FACTOR: f64 = 5.773_502_691_896_258;

/// An Eq. 6 quintic in its goal's frame.
///
/// ```
/// use autopark::manoeuvre::quintic::Quintic;
/// let q = Quintic { x_e: 8.0, y_e: 1.0 };
/// assert!((q.y(8.0) - 1.0).abs() < 1e-12 && q.y(0.0).abs() < 1e-12);
/// assert!(q.dy(0.0).abs() < 1e-12 && q.dy(8.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quintic {
    /// Start x in the goal frame (non-zero).
    pub x_e: f64,
    /// Start y in the goal frame.
    pub y_e: f64,
}

impl Quintic {
    /// y(x).
    pub fn y(&self, x: f64) -> f64 {
        let s = x / self.x_e;
        self.y_e * s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
    }
    /// dy/dx.
    pub fn dy(&self, x: f64) -> f64 {
        let s = x / self.x_e;
        30.0 * self.y_e * s * s * (s - 1.0) * (s - 1.0) / self.x_e
    }
    /// d2y/dx2.
    pub fn d2y(&self, x: f64) -> f64 {
        let s = x / self.x_e;
        60.0 * self.y_e * s * (2.0 * s - 1.0) * (s - 1.0) / (self.x_e * self.x_e)
    }
    /// Curvature, Eq. 8: `y'' / (1 + y'^2)^(3/2)`, as d theta / d s along +x.
    pub fn kappa(&self, x: f64) -> f64 {
        let d = self.dy(x);
        self.d2y(x) / (1.0 + d * d).powf(1.5)
    }
    /// Largest |kappa| along the path: a dense scan refined by golden-section search
    /// around the best sample (the curve has at most two interior extrema of |kappa|).
    pub fn max_abs_kappa(&self) -> f64 {
        let n = 64;
        let f = |s: f64| self.kappa(s * self.x_e).abs();
        let (mut best_s, mut best) = (0.0, 0.0);
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let v = f(s);
            if v > best {
                best = v;
                best_s = s;
            }
        }
        let (mut a, mut b) = (
            (best_s - 1.0 / n as f64).max(0.0),
            (best_s + 1.0 / n as f64).min(1.0),
        );
        let g = 0.618_033_988_749_895;
        for _ in 0..40 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if f(c) > f(d) {
                b = d;
            } else {
                a = c;
            }
        }
        best.max(f(0.5 * (a + b)))
    }
    /// Eq. 8's test: curvature within `kappa_max` everywhere.
    ///
    /// Decided from the scaled table of [`ratio_table`] when the answer is clear by more
    /// than 0.1 %, else by the exact maximum (the answer is the exact one either way: the
    /// table's log-log interpolation is far better than 0.1 %).
    pub fn is_feasible(&self, kappa_max: f64) -> bool {
        let y = self.y_e.abs();
        if y < 1e-12 {
            return true;
        }
        if let Some(h) = interpolated_ratio_curvature(self.x_e.abs() / y) {
            let k = h / y;
            if k < kappa_max * (1.0 - 1e-3) {
                return true;
            }
            if k > kappa_max * (1.0 + 1e-3) {
                return false;
            }
        }
        self.max_abs_kappa() <= kappa_max
    }
    /// Gear the car drives this quintic in.
    pub fn gear(&self) -> Gear {
        if self.x_e > 0.0 {
            Gear::Reverse
        } else {
            Gear::Forward
        }
    }
    /// Arc length, by dense chord sum.
    pub fn length_m(&self) -> f64 {
        let n = 200;
        let mut len = 0.0;
        let (mut px, mut py) = (self.x_e, self.y_e);
        for i in 1..=n {
            let x = self.x_e * (1.0 - i as f64 / n as f64);
            let y = self.y(x);
            len += ((x - px).powi(2) + (y - py).powi(2)).sqrt();
            px = x;
            py = y;
        }
        len
    }

    /// Samples the path from `(x_e, y_e)` to the origin, at most `spacing_m` apart, placed in
    /// the world by `goal` (the origin's pose in the world).
    pub fn segment(&self, goal: &Pose, spacing_m: f64) -> Segment {
        // x_e + y_e bounds the arc length (the curve is monotone in both): enough samples
        // without integrating the length first.
        let approx_len = self.x_e.abs() + self.y_e.abs();
        let n = ((approx_len / spacing_m.max(1e-3)).ceil() as usize).max(2);
        let samples = (0..=n).map(|i| {
            let x = self.x_e * (1.0 - i as f64 / n as f64);
            let local = Pose::new(x, self.y(x), self.dy(x).atan());
            (local.to_world(goal), self.kappa(x))
        });
        Segment::from_samples(self.gear(), samples)
    }

    /// Like [`Self::segment`] for a space whose aisle is on its right: the path is
    /// designed in the mirrored frame (y -> -y) and mapped to the world.
    pub fn segment_mirrored(&self, goal: &Pose, spacing_m: f64) -> Segment {
        // x_e + y_e bounds the arc length (the curve is monotone in both): enough samples
        // without integrating the length first.
        let approx_len = self.x_e.abs() + self.y_e.abs();
        let n = ((approx_len / spacing_m.max(1e-3)).ceil() as usize).max(2);
        let samples = (0..=n).map(|i| {
            let x = self.x_e * (1.0 - i as f64 / n as f64);
            let local = Pose::new(x, -self.y(x), -self.dy(x).atan());
            (local.to_world(goal), -self.kappa(x))
        });
        Segment::from_samples(self.gear(), samples)
    }

    /// The quintic that joins `start` to `goal` when both have the same heading (within
    /// `heading_tol_rad`), or `None` when they do not or the start is level with the goal.
    pub fn connecting(start: &Pose, goal: &Pose, heading_tol_rad: f64) -> Option<Quintic> {
        let local = start.to_local(goal);
        if local.theta.abs() > heading_tol_rad || local.x.abs() < 1e-6 {
            return None;
        }
        Some(Quintic {
            x_e: local.x,
            y_e: local.y,
        })
    }

    /// Shortest |x_e| for a lateral offset `y_e` so that the curvature stays within
    /// `kappa_max` (bisection on the exact maximum curvature).
    pub fn min_length_for_offset(y_e: f64, kappa_max: f64) -> f64 {
        if y_e.abs() < 1e-12 || !(kappa_max.is_finite() && kappa_max > 0.0) {
            return 0.0;
        }
        // Scaling x_e and y_e together by s scales the curvature by 1/s, so
        // max|kappa|(x_e, y_e) = H(|x_e| / |y_e|) / |y_e| with H(r) = max|kappa|(r, 1), which
        // falls with r. The shortest length is |y_e| r* with H(r*) = kappa_max |y_e|: a
        // table of H on a log grid brackets r*, regula falsi on the exact curvature
        // finishes it, and the returned length is always feasible.
        let y = y_e.abs();
        let target = kappa_max * y;
        let h = |r: f64| (Quintic { x_e: r, y_e: 1.0 }).max_abs_kappa();
        let table = ratio_table();
        // First grid point whose H is within the target (feasible side).
        let i = table.partition_point(|&(_, hr)| hr > target);
        let (mut lo, mut g_lo, mut hi, mut g_hi) =
            match (i.checked_sub(1).and_then(|j| table.get(j)), table.get(i)) {
                (Some(&(r0, h0)), Some(&(r1, h1))) => {
                    // Log-log inverse interpolation, then a bracket 0.1 % either side of
                    // it when the exact curvature confirms it (almost always).
                    let u = (target.ln() - h0.ln()) / (h1.ln() - h0.ln());
                    let r = (r0.ln() + u * (r1.ln() - r0.ln())).exp();
                    // The interpolation is good to far better than 0.05 %: 0.05 % longer
                    // is feasible in practice, and one exact test confirms it.
                    let quick = r * (1.0 + 5e-4);
                    if h(quick) <= target {
                        return y * quick;
                    }
                    let (a, b) = (r * (1.0 - 1e-3), r * (1.0 + 1e-3));
                    let (ga, gb) = (h(a) - target, h(b) - target);
                    if ga > 0.0 && gb <= 0.0 {
                        (a, ga, b, gb)
                    } else {
                        (r0, h0 - target, r1, h1 - target)
                    }
                }
                // Outside the table: widen a bracket by doubling.
                _ => {
                    let mut hi = table.last().map_or(1.0, |t| t.0).max(1.0);
                    if i == 0 {
                        hi = table.first().map_or(1.0, |t| t.0);
                        let mut lo = hi * 0.5;
                        while h(lo) <= target && lo > 1e-9 {
                            hi = lo;
                            lo *= 0.5;
                        }
                        (lo, h(lo) - target, hi, h(hi) - target)
                    } else {
                        while h(hi) > target {
                            hi *= 2.0;
                        }
                        (hi * 0.5, h(hi * 0.5) - target, hi, h(hi) - target)
                    }
                }
            };
        let mut side = 0i8;
        for _ in 0..60 {
            if hi - lo < 1e-7 * hi {
                break;
            }
            let r = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
            let r = if r > lo && r < hi { r } else { 0.5 * (lo + hi) };
            let g = h(r) - target;
            if g > 0.0 {
                lo = r;
                g_lo = g;
                if side == -1 {
                    g_hi *= 0.5;
                }
                side = -1;
            } else {
                hi = r;
                g_hi = g;
                if side == 1 {
                    g_lo *= 0.5;
                }
                side = 1;
            }
        }
        // A hair longer, so that the unscaled curve passes the exact test as well.
        y * hi * (1.0 + 1e-9)
    }
}

/// H(r) by log-log interpolation in [`ratio_table`], or `None` outside it.
fn interpolated_ratio_curvature(r: f64) -> Option<f64> {
    let t = ratio_table();
    let i = t.partition_point(|&(ri, _)| ri < r);
    let (&(r0, h0), &(r1, h1)) = (t.get(i.checked_sub(1)?)?, t.get(i)?);
    let u = (r.ln() - r0.ln()) / (r1.ln() - r0.ln());
    Some((h0.ln() + u * (h1.ln() - h0.ln())).exp())
}

/// H(r) = max|kappa| of the quintic with y_e = 1 and x_e = r, on a log grid of r from 0.05
/// to 2000 (computed once).
fn ratio_table() -> &'static [(f64, f64)] {
    static TABLE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = 600;
        let (a, b) = (0.05f64.ln(), 2000f64.ln());
        (0..=n)
            .map(|i| {
                let r = (a + (b - a) * i as f64 / n as f64).exp();
                (r, (Quintic { x_e: r, y_e: 1.0 }).max_abs_kappa())
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn end_conditions_value_slope_curvature() {
        let q = Quintic { x_e: 7.0, y_e: 2.3 };
        assert_abs_diff_eq!(q.y(7.0), 2.3, epsilon = 1e-12);
        assert_abs_diff_eq!(q.y(0.0), 0.0, epsilon = 1e-12);
        for x in [0.0, 7.0] {
            assert_abs_diff_eq!(q.dy(x), 0.0, epsilon = 1e-12);
            assert_abs_diff_eq!(q.d2y(x), 0.0, epsilon = 1e-12);
            assert_abs_diff_eq!(q.kappa(x), 0.0, epsilon = 1e-12);
        }
        // Symmetry: y(x_e/2) = y_e/2.
        assert_abs_diff_eq!(q.y(3.5), 1.15, epsilon = 1e-12);
    }

    #[test]
    fn max_curvature_small_slope_closed_form() {
        // Small slope: y_e / x_e tiny, so kappa ≈ y''.
        let q = Quintic {
            x_e: 100.0,
            y_e: 0.5,
        };
        let expect = 5.7735 * 0.5 / 100.0f64.powi(2);
        assert!((q.max_abs_kappa() - expect).abs() / expect < 1e-4);
        assert_abs_diff_eq!(PEAK_Y2_FACTOR, 10.0 / 3f64.sqrt(), epsilon = 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let q = Quintic {
            x_e: -6.0,
            y_e: 1.7,
        };
        let h = 1e-5;
        for x in [-5.5, -3.0, -1.2] {
            assert_abs_diff_eq!(
                q.dy(x),
                (q.y(x + h) - q.y(x - h)) / (2.0 * h),
                epsilon = 1e-7
            );
            assert_abs_diff_eq!(
                q.d2y(x),
                (q.dy(x + h) - q.dy(x - h)) / (2.0 * h),
                epsilon = 1e-6
            );
        }
    }

    #[test]
    fn segment_in_world_ends_at_goal() {
        let goal = Pose::new(10.0, 5.0, 0.5);
        let start = Pose::new(8.0, 2.0, 0.0).to_world(&goal);
        let q = Quintic::connecting(&start, &goal, 1e-9).unwrap();
        let seg = q.segment(&goal, 0.05);
        assert_eq!(seg.gear, Gear::Reverse);
        let end = seg.end().unwrap();
        assert_abs_diff_eq!(end.x, 10.0, epsilon = 1e-9);
        assert_abs_diff_eq!(end.y, 5.0, epsilon = 1e-9);
        assert_abs_diff_eq!(end.theta, 0.5, epsilon = 1e-9);
        let s0 = seg.start().unwrap();
        assert_abs_diff_eq!(s0.x, start.x, epsilon = 1e-9);
    }

    #[test]
    fn min_length_is_tight_over_offsets_and_curvatures() {
        for k in [0.05, 1.0 / 2.755, 2.0] {
            for y in [-7.0, -0.3, 0.01, 0.4, 2.5, 12.0, 60.0] {
                let x = Quintic::min_length_for_offset(y, k);
                assert!(
                    (Quintic { x_e: x, y_e: y }).is_feasible(k),
                    "k {k} y {y} x {x}"
                );
                // Tight to 0.1 %.
                assert!(
                    !(Quintic {
                        x_e: x * 0.999,
                        y_e: y
                    })
                    .is_feasible(k),
                    "k {k} y {y} x {x}"
                );
            }
        }
    }

    #[test]
    fn table_decisions_equal_exact_decisions() {
        let k = 1.0 / 2.755;
        for i in 0..400 {
            let x = 0.2 + 0.07 * i as f64;
            for y in [-4.0, -1.0, 0.05, 0.6, 2.0, 3.3] {
                let q = Quintic { x_e: x, y_e: y };
                assert_eq!(q.is_feasible(k), q.max_abs_kappa() <= k, "x {x} y {y}");
            }
        }
    }

    #[test]
    fn min_length_is_tight() {
        let k = 1.0 / 2.755;
        let x = Quintic::min_length_for_offset(2.0, k);
        assert!((Quintic { x_e: x, y_e: 2.0 }).is_feasible(k));
        assert!(!(Quintic {
            x_e: x * 0.999,
            y_e: 2.0
        })
        .is_feasible(k));
    }
}
