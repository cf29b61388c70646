//! Membership functions: the shapes a linguistic term can take.
//!
//! All shapes but the Gaussian are piecewise linear, which is what lets the
//! centroid be integrated exactly (see [`crate::aggregate`]).

use serde::{Deserialize, Serialize};

/// A membership function `mu: R -> [0, 1]`.
///
/// Parameter order follows fuzzylite (left to right along the axis), so an FLL
/// line `term: A Triangle 1 2 3` is `Triangle { a: 1, b: 2, c: 3 }`. The paper's
/// Eq. 16 names the peak `a` and the feet `b`, `c`; use
/// [`Membership::triangle_eq16`] to write it in the paper's order.
///
/// ```
/// use fuzzy::Membership;
/// let t = Membership::Triangle { a: 0.0, b: 1.0, c: 3.0 };
/// assert_eq!(t.eval(0.5), 0.5);
/// assert_eq!(t.eval(2.0), 0.5);
/// assert_eq!(Membership::triangle_eq16(1.0, 0.0, 3.0), t);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Membership {
    /// Zero outside `[a, c]`, one at `b`, linear in between.
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Zero outside `[a, d]`, one on `[b, c]`, linear in between.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// `exp(-(x - mean)^2 / (2 sigma^2))`.
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation (> 0).
        sigma: f64,
    },
    /// fuzzylite's Ramp: zero at `start`, one at `end`, saturated beyond.
    /// `start < end` is a right shoulder, `start > end` a left shoulder.
    Ramp {
        /// Where the membership is zero.
        start: f64,
        /// Where the membership reaches one.
        end: f64,
    },
    /// Linear interpolation between `(x, mu)` points sorted by `x`, constant
    /// beyond the first and last point (IEC 61131-7 FCL points, fuzzylite Discrete).
    PiecewiseLinear(Vec<(f64, f64)>),
}

impl Membership {
    /// Triangle in the paper's Eq. 16 order: peak `a`, left foot `b`, right foot `c`.
    pub fn triangle_eq16(a: f64, b: f64, c: f64) -> Self {
        Membership::Triangle { a: b, b: a, c }
    }

    /// Left shoulder: one up to `full`, falling to zero at `zero` (`full < zero`).
    pub fn left_shoulder(full: f64, zero: f64) -> Self {
        Membership::Ramp {
            start: zero,
            end: full,
        }
    }

    /// Right shoulder: zero up to `zero`, rising to one at `full` (`zero < full`).
    pub fn right_shoulder(zero: f64, full: f64) -> Self {
        Membership::Ramp {
            start: zero,
            end: full,
        }
    }

    /// Degree of membership of `x`.
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Membership::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
            Membership::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x <= c {
                    1.0
                } else {
                    (d - x) / (d - c)
                }
            }
            Membership::Gaussian { mean, sigma } => {
                let z = (x - mean) / sigma;
                (-0.5 * z * z).exp()
            }
            Membership::Ramp { start, end } => {
                if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
            Membership::PiecewiseLinear(ref pts) => piecewise(pts, x),
        }
    }

    /// The straight piece `mu = slope x + intercept` through `x`, for `x` strictly
    /// between two kinks: `Some(None)` where the membership is zero there,
    /// `None` for the Gaussian (not piecewise linear).
    pub fn line_at(&self, x: f64) -> Option<Option<(f64, f64)>> {
        let rise = |a: f64, b: f64| Some((1.0 / (b - a), -a / (b - a)));
        let fall = |c: f64, d: f64| Some((-1.0 / (d - c), d / (d - c)));
        Some(match *self {
            Membership::Triangle { a, b, c } => {
                if x <= a || x >= c {
                    None
                } else if x < b {
                    rise(a, b)
                } else {
                    fall(b, c)
                }
            }
            Membership::Trapezoid { a, b, c, d } => {
                if x <= a || x >= d {
                    None
                } else if x < b {
                    rise(a, b)
                } else if x <= c {
                    Some((0.0, 1.0))
                } else {
                    fall(c, d)
                }
            }
            Membership::Ramp { start, end } => {
                if start < end {
                    if x <= start {
                        None
                    } else if x >= end {
                        Some((0.0, 1.0))
                    } else {
                        rise(start, end)
                    }
                } else if x >= start {
                    None
                } else if x <= end {
                    Some((0.0, 1.0))
                } else {
                    fall(end, start)
                }
            }
            Membership::PiecewiseLinear(ref pts) => {
                let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
                    return Some(None);
                };
                let (slope, icpt) = if x <= first.0 {
                    (0.0, first.1)
                } else if x >= last.0 {
                    (0.0, last.1)
                } else {
                    pts.windows(2)
                        .find(|w| x >= w[0].0 && x < w[1].0)
                        .map_or((0.0, last.1), |w| {
                            let sl = (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
                            (sl, w[0].1 - sl * w[0].0)
                        })
                };
                if slope == 0.0 && icpt <= 0.0 {
                    None
                } else {
                    Some((slope, icpt))
                }
            }
            Membership::Gaussian { .. } => return None,
        })
    }

    /// True when the shape is a finite union of straight pieces (all but Gaussian).
    pub fn is_piecewise_linear(&self) -> bool {
        !matches!(self, Membership::Gaussian { .. })
    }

    /// Calls `f` with every abscissa where the slope may change.
    pub fn for_each_kink(&self, mut f: impl FnMut(f64)) {
        match *self {
            Membership::Triangle { a, b, c } => {
                f(a);
                f(b);
                f(c);
            }
            Membership::Trapezoid { a, b, c, d } => {
                f(a);
                f(b);
                f(c);
                f(d);
            }
            Membership::Gaussian { mean, .. } => f(mean),
            Membership::Ramp { start, end } => {
                f(start);
                f(end);
            }
            Membership::PiecewiseLinear(ref pts) => pts.iter().for_each(|p| f(p.0)),
        }
    }

    /// Number of kinks [`Self::for_each_kink`] reports (for sizing scratch space).
    pub fn kink_count(&self) -> usize {
        match self {
            Membership::Triangle { .. } => 3,
            Membership::Trapezoid { .. } => 4,
            Membership::Gaussian { .. } => 1,
            Membership::Ramp { .. } => 2,
            Membership::PiecewiseLinear(pts) => pts.len(),
        }
    }

    /// The open interval outside of which the membership is zero (may be infinite).
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Membership::Triangle { a, c, .. } => (a, c),
            Membership::Trapezoid { a, d, .. } => (a, d),
            Membership::Gaussian { .. } => (f64::NEG_INFINITY, f64::INFINITY),
            Membership::Ramp { start, end } => {
                if start < end {
                    (start, f64::INFINITY)
                } else {
                    (f64::NEG_INFINITY, start)
                }
            }
            Membership::PiecewiseLinear(ref pts) => {
                let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
                    return (0.0, 0.0);
                };
                let lo = if first.1 > 0.0 {
                    f64::NEG_INFINITY
                } else {
                    pts.iter()
                        .take_while(|p| p.1 <= 0.0)
                        .last()
                        .map_or(first.0, |p| p.0)
                };
                let hi = if last.1 > 0.0 {
                    f64::INFINITY
                } else {
                    pts.iter()
                        .rev()
                        .take_while(|p| p.1 <= 0.0)
                        .last()
                        .map_or(last.0, |p| p.0)
                };
                (lo, hi)
            }
        }
    }

    /// Checks the shape rules; the message names the broken rule and the values.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        match *self {
            Membership::Triangle { a, b, c } => {
                if !finite(&[a, b, c]) {
                    return Err(format!("Triangle parameters must be finite: {a} {b} {c}"));
                }
                if !(a <= b && b <= c) || a == c {
                    return Err(format!(
                        "Triangle needs a <= b <= c and a < c, got {a} {b} {c}"
                    ));
                }
            }
            Membership::Trapezoid { a, b, c, d } => {
                if !finite(&[a, b, c, d]) {
                    return Err(format!(
                        "Trapezoid parameters must be finite: {a} {b} {c} {d}"
                    ));
                }
                if !(a <= b && b <= c && c <= d) || a == d {
                    return Err(format!(
                        "Trapezoid needs a <= b <= c <= d and a < d, got {a} {b} {c} {d}"
                    ));
                }
            }
            Membership::Gaussian { mean, sigma } => {
                if !finite(&[mean, sigma]) || sigma <= 0.0 {
                    return Err(format!(
                        "Gaussian needs a finite mean and sigma > 0, got {mean} {sigma}"
                    ));
                }
            }
            Membership::Ramp { start, end } => {
                if !finite(&[start, end]) || start == end {
                    return Err(format!("Ramp needs finite start != end, got {start} {end}"));
                }
            }
            Membership::PiecewiseLinear(ref pts) => {
                if pts.is_empty() {
                    return Err("points list is empty".to_string());
                }
                for (i, &(x, mu)) in pts.iter().enumerate() {
                    if !x.is_finite() || !(0.0..=1.0).contains(&mu) {
                        return Err(format!(
                            "point {} ({x}, {mu}) needs a finite x and mu in [0, 1]",
                            i + 1
                        ));
                    }
                }
                if pts.windows(2).any(|w| w[1].0 < w[0].0) {
                    return Err("points must be sorted by x".to_string());
                }
            }
        }
        Ok(())
    }
}

/// Linear interpolation through sorted points, constant outside.
fn piecewise(pts: &[(f64, f64)], x: f64) -> f64 {
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return 0.0;
    };
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    for w in pts.windows(2) {
        let (p, q) = (w[0], w[1]);
        if x <= q.0 {
            if q.0 == p.0 {
                return q.1;
            }
            return p.1 + (q.1 - p.1) * (x - p.0) / (q.0 - p.0);
        }
    }
    last.1
}

/// A named membership function of a linguistic variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Term {
    /// Name used in rules (case-sensitive).
    pub name: String,
    /// Its shape.
    pub membership: Membership,
}

impl Term {
    /// A term from a name and a shape.
    pub fn new(name: impl Into<String>, membership: Membership) -> Self {
        Term {
            name: name.into(),
            membership,
        }
    }
}
