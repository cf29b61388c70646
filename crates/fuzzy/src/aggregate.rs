//! The aggregated output fuzzy set, cut into straight pieces, and defuzzified.
//!
//! # Exact integration
//!
//! When every activated term is piecewise linear (Triangle, Trapezoid, Ramp,
//! PiecewiseLinear), the implication is Minimum, AlgebraicProduct or
//! BoundedDifference, and the aggregation is Maximum, BoundedSum or
//! UnboundedSum, the aggregate is itself piecewise linear. Its pieces are found
//! exactly:
//!
//! 1. the kinks of every activated term (plus the range ends) cut the range into
//!    base intervals on which every term is one straight line `l_i`;
//! 2. on a base interval the implied term is built from up to two lines
//!    (`min(l, h)`: `l` and the constant `h`; `h l`: one line;
//!    `max(0, l + h - 1)`: `l + h - 1` and `0`), so its own kink is where those
//!    two cross, and the Maximum of implied terms can only bend where a line of
//!    one term crosses a line of another: all those crossings cut the base
//!    interval into pieces on which the aggregate is one line;
//! 3. a BoundedSum piece is further cut where the sum crosses 1.
//!
//! A term's line on a base interval is read from its shape at the interval's
//! midpoint (no sampling), and on each final piece the aggregate's line is the
//! branch that is active at the piece's midpoint, so a vertical edge at a piece
//! end cannot leak into the piece. On a piece `[x0, x1]` with end values `m0`, `m1`, the area is
//! `(m0 + m1)(x1 - x0)/2` and the first moment `(x1 - x0)(x0(2 m0 + m1) + x1(m0 + 2 m1))/6`,
//! so the centroid is exact up to rounding; the bisector solves the quadratic
//! of the cumulative area on its piece; maxima are piece ends.
//!
//! # Sampling fallback
//!
//! With a Gaussian term or AlgebraicSum aggregation the aggregate is curved; it is
//! then sampled at `resolution + 1` evenly spaced points of the output range and
//! treated as the piecewise-linear interpolant of the samples (trapezoidal rule,
//! error O(1/resolution^2) for the centroid).

use crate::defuzzifier::Defuzzifier;
use crate::norm::{SNorm, TNorm};
use crate::variable::OutputVariable;

/// One rule conclusion: term `term` of an output, fired to `degree`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Activation {
    pub term: usize,
    pub degree: f64,
    pub implication: TNorm,
}

/// A term's straight line on the current base interval, with its activation.
#[derive(Debug, Clone, Copy)]
struct Line {
    slope: f64,
    icpt: f64,
    h: f64,
    imp: TNorm,
}

impl Line {
    /// The straight branch of the implied term active at `x`, as (slope, intercept).
    #[inline]
    fn branch_at(&self, x: f64) -> (f64, f64) {
        let l = self.slope * x + self.icpt;
        match self.imp {
            TNorm::Minimum => {
                if l < self.h {
                    (self.slope, self.icpt)
                } else {
                    (0.0, self.h)
                }
            }
            TNorm::AlgebraicProduct => (self.h * self.slope, self.h * self.icpt),
            TNorm::BoundedDifference => {
                if l + self.h - 1.0 > 0.0 {
                    (self.slope, self.icpt + self.h - 1.0)
                } else {
                    (0.0, 0.0)
                }
            }
        }
    }

    /// The (up to two) lines the implied term is made of, as (slope, intercept).
    #[inline]
    fn aux(&self) -> ([(f64, f64); 2], usize) {
        match self.imp {
            TNorm::Minimum => ([(self.slope, self.icpt), (0.0, self.h)], 2),
            TNorm::AlgebraicProduct => ([(self.h * self.slope, self.h * self.icpt), (0.0, 0.0)], 1),
            TNorm::BoundedDifference => ([(self.slope, self.icpt + self.h - 1.0), (0.0, 0.0)], 2),
        }
    }
}

/// Reusable buffers so that defuzzification allocates nothing.
#[derive(Debug, Clone, Default)]
pub(crate) struct DefuzzScratch {
    breaks: Vec<f64>,
    cands: Vec<f64>,
    lines: Vec<Line>,
}

impl DefuzzScratch {
    pub(crate) fn with_capacity(acts: usize, kinks: usize) -> Self {
        DefuzzScratch {
            breaks: Vec::with_capacity(kinks + 2),
            cands: Vec::with_capacity(2 + acts + 2 * acts * acts),
            lines: Vec::with_capacity(acts),
        }
    }
}

/// True when the aggregate of this output is piecewise linear for these activations.
pub(crate) fn is_exact(out: &OutputVariable, acts: &[Activation]) -> bool {
    out.aggregation != SNorm::AlgebraicSum
        && acts.iter().all(|a| {
            out.terms
                .get(a.term)
                .is_some_and(|t| t.membership.is_piecewise_linear())
        })
}

/// Value of the aggregate at `x` (direct evaluation; used by tests and sampling).
pub(crate) fn aggregate_at(out: &OutputVariable, acts: &[Activation], x: f64) -> f64 {
    acts.iter().fold(0.0, |acc, a| {
        let mu = out.terms.get(a.term).map_or(0.0, |t| t.membership.eval(x));
        out.aggregation
            .apply(acc, a.implication.apply(a.degree, mu))
    })
}

/// Calls `f(x0, x1, m0, m1)` for consecutive straight pieces covering the range
/// where the aggregate may be non-zero.
fn for_each_piece(
    out: &OutputVariable,
    acts: &[Activation],
    s: &mut DefuzzScratch,
    mut f: impl FnMut(f64, f64, f64, f64),
) {
    let (lo, hi) = (out.min, out.max);
    if !is_exact(out, acts) {
        let n = out.resolution.max(2);
        let dx = (hi - lo) / n as f64;
        let mut x0 = lo;
        let mut m0 = aggregate_at(out, acts, lo);
        for i in 1..=n {
            let x1 = if i == n { hi } else { lo + dx * i as f64 };
            let m1 = aggregate_at(out, acts, x1);
            f(x0, x1, m0, m1);
            x0 = x1;
            m0 = m1;
        }
        return;
    }
    s.breaks.clear();
    s.breaks.push(lo);
    s.breaks.push(hi);
    for a in acts {
        if let Some(t) = out.terms.get(a.term) {
            t.membership.for_each_kink(|k| {
                if k > lo && k < hi {
                    s.breaks.push(k);
                }
            });
        }
    }
    insertion_sort(&mut s.breaks);
    s.breaks.dedup();
    let agg = out.aggregation;
    for bi in 1..s.breaks.len() {
        let (p, q) = (s.breaks[bi - 1], s.breaks[bi]);
        let w = q - p;
        if w <= 0.0 {
            continue;
        }
        let (xa, xb) = (p + w / 3.0, p + 2.0 * w / 3.0);
        s.lines.clear();
        for a in acts {
            let Some(t) = out.terms.get(a.term) else {
                continue;
            };
            let (slo, shi) = t.membership.support();
            if shi <= p || slo >= q {
                continue;
            }
            let (slope, icpt) = match t.membership.line_at(0.5 * (p + q)) {
                Some(Some(line)) => line,
                Some(None) => continue,
                None => {
                    let (va, vb) = (t.membership.eval(xa), t.membership.eval(xb));
                    if va == 0.0 && vb == 0.0 {
                        continue;
                    }
                    let slope = (vb - va) / (xb - xa);
                    (slope, va - slope * xa)
                }
            };
            s.lines.push(Line {
                slope,
                icpt,
                h: a.degree,
                imp: a.implication,
            });
        }
        if s.lines.is_empty() {
            continue;
        }
        // Candidate kinks of the aggregate inside (p, q).
        s.cands.clear();
        s.cands.push(p);
        s.cands.push(q);
        let push = |c: &mut Vec<f64>, (s1, i1): (f64, f64), (s2, i2): (f64, f64)| {
            let ds = s1 - s2;
            if ds != 0.0 {
                let x = (i2 - i1) / ds;
                if x > p && x < q {
                    c.push(x);
                }
            }
        };
        for (i, li) in s.lines.iter().enumerate() {
            let (ai, ni) = li.aux();
            if ni == 2 {
                push(&mut s.cands, ai[0], ai[1]);
            }
            if agg == SNorm::Maximum {
                for lj in &s.lines[i + 1..] {
                    let (aj, nj) = lj.aux();
                    for u in &ai[..ni] {
                        for v in &aj[..nj] {
                            push(&mut s.cands, *u, *v);
                        }
                    }
                }
            }
        }
        if s.cands.len() > 2 {
            insertion_sort(&mut s.cands);
            s.cands.dedup();
        }
        for ci in 1..s.cands.len() {
            let (x0, x1) = (s.cands[ci - 1], s.cands[ci]);
            let d = x1 - x0;
            if d <= 0.0 {
                continue;
            }
            // On this piece every implied term is one straight branch and the
            // aggregate is the max (or sum) of those: read them at the midpoint.
            let mid = x0 + 0.5 * d;
            let (mut slope, mut icpt) = (0.0, 0.0);
            let mut best = f64::NEG_INFINITY;
            for l in &s.lines {
                let (a, b) = l.branch_at(mid);
                if agg == SNorm::Maximum {
                    let v = a * mid + b;
                    if v > best {
                        best = v;
                        (slope, icpt) = (a, b);
                    }
                } else {
                    slope += a;
                    icpt += b;
                }
            }
            let m0 = slope * x0 + icpt;
            let m1 = slope * x1 + icpt;
            if agg == SNorm::BoundedSum && (m0 > 1.0 || m1 > 1.0) {
                if (m0 - 1.0) * (m1 - 1.0) < 0.0 {
                    let xc = x0 + (1.0 - m0) / slope;
                    f(x0, xc, m0.min(1.0), 1.0);
                    f(xc, x1, 1.0, m1.min(1.0));
                } else {
                    f(x0, x1, m0.min(1.0), m1.min(1.0));
                }
            } else {
                f(x0, x1, m0.max(0.0), m1.max(0.0));
            }
        }
    }
}

/// Sorts the short, finite lists used here (a few to a few dozen entries),
/// where insertion sort beats the general sort.
fn insertion_sort(v: &mut [f64]) {
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}

/// Defuzzifies; `None` when the aggregate has no area (or no maximum above zero).
pub(crate) fn defuzzify(
    out: &OutputVariable,
    acts: &[Activation],
    s: &mut DefuzzScratch,
) -> Option<f64> {
    match out.defuzzifier {
        Defuzzifier::Centroid => {
            // Twice the area and six times the moment: one division at the end.
            let (mut area2, mut moment6) = (0.0, 0.0);
            for_each_piece(out, acts, s, |x0, x1, m0, m1| {
                let w = x1 - x0;
                area2 += (m0 + m1) * w;
                moment6 += w * (x0 * (2.0 * m0 + m1) + x1 * (m0 + 2.0 * m1));
            });
            (area2 > 0.0).then(|| (moment6 / (3.0 * area2)).clamp(out.min, out.max))
        }
        Defuzzifier::Bisector => {
            let mut area = 0.0;
            for_each_piece(out, acts, s, |x0, x1, m0, m1| {
                area += 0.5 * (m0 + m1) * (x1 - x0)
            });
            if area <= 0.0 {
                return None;
            }
            let half = 0.5 * area;
            let mut acc = 0.0;
            let mut found: Option<f64> = None;
            for_each_piece(out, acts, s, |x0, x1, m0, m1| {
                if found.is_some() {
                    return;
                }
                let w = x1 - x0;
                let a = 0.5 * (m0 + m1) * w;
                if acc + a >= half && a > 0.0 {
                    let r = half - acc;
                    let slope = (m1 - m0) / w;
                    // Solve m0 d + slope d^2 / 2 = r (stable form).
                    let disc = (m0 * m0 + 2.0 * slope * r).max(0.0);
                    let d = 2.0 * r / (m0 + disc.sqrt());
                    found = Some((x0 + d).clamp(x0, x1));
                }
                acc += a;
            });
            found.or(Some(out.max))
        }
        Defuzzifier::MeanOfMaximum
        | Defuzzifier::SmallestOfMaximum
        | Defuzzifier::LargestOfMaximum => {
            let mut top: f64 = 0.0;
            for_each_piece(out, acts, s, |_, _, m0, m1| top = top.max(m0).max(m1));
            if top <= 0.0 {
                return None;
            }
            let thr = top * (1.0 - 1e-9);
            let (mut first, mut last): (Option<f64>, Option<f64>) = (None, None);
            for_each_piece(out, acts, s, |x0, x1, m0, m1| {
                if first.is_none() {
                    if m0 >= thr {
                        first = Some(x0);
                    } else if m1 >= thr {
                        first = Some(x1);
                    }
                }
                if m1 >= thr {
                    last = Some(x1);
                } else if m0 >= thr {
                    last = Some(x0);
                }
            });
            let (first, last) = (first?, last?);
            Some(match out.defuzzifier {
                Defuzzifier::SmallestOfMaximum => first,
                Defuzzifier::LargestOfMaximum => last,
                _ => 0.5 * (first + last),
            })
        }
    }
}
