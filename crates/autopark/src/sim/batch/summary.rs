//! A batch's statistics: success rate with its Wilson interval, percentiles, failure
//! reasons by class.

use crate::io::batch_row::BatchRow;
use crate::io::run_record::Outcome;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Linear-interpolation percentile (Hyndman-Fan type 7, numpy's default) of finite values.
///
/// ```
/// use autopark::sim::batch::percentile;
/// // Ranks 0..4 of [1, 2, 3, 4, 5]: the 25th percentile sits at rank 1, the 10th at 0.4.
/// assert_eq!(percentile(&[5.0, 1.0, 3.0, 2.0, 4.0], 25.0), Some(2.0));
/// assert!((percentile(&[1.0, 2.0, 3.0, 4.0, 5.0], 10.0).unwrap() - 1.4).abs() < 1e-12);
/// assert_eq!(percentile(&[], 50.0), None);
/// ```
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * p / 100.0;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    let (a, b) = (*v.get(lo)?, *v.get(hi)?);
    Some(a + (h - lo as f64) * (b - a))
}

/// The 95% Wilson score interval of `k` successes in `n` trials.
///
/// ```
/// use autopark::sim::batch::wilson_95;
/// // 50 of 100: centre 0.5, half width z sqrt(0.25/100 + z^2/40000)/(1 + z^2/100).
/// let (lo, hi) = wilson_95(50, 100);
/// assert!((lo - 0.4038).abs() < 1e-4 && (hi - 0.5962).abs() < 1e-4);
/// // All successes: the upper end is 1, the lower n/(n + z^2).
/// let (lo, hi) = wilson_95(10, 10);
/// assert!((lo - 10.0 / (10.0 + 1.96f64.powi(2))).abs() < 1e-12 && (hi - 1.0).abs() < 1e-12);
/// ```
pub fn wilson_95(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.96_f64;
    let n_f = n as f64;
    let p = k as f64 / n_f;
    let denom = 1.0 + z * z / n_f;
    let centre = (p + z * z / (2.0 * n_f)) / denom;
    let half = z / denom * (p * (1.0 - p) / n_f + z * z / (4.0 * n_f * n_f)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// p5, p50 and p95 of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl Percentiles {
    /// Of finite values (NaN everywhere when there are none).
    pub fn of(values: &[f64]) -> Percentiles {
        let q = |p| percentile(values, p).unwrap_or(f64::NAN);
        Percentiles {
            p5: q(5.0),
            p50: q(50.0),
            p95: q(95.0),
        }
    }
}

/// What `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchSummary {
    /// Runs done.
    pub runs: usize,
    /// Runs asked for (more than `runs` when a time limit stopped the batch; the
    /// summarising code sets it to `runs`, the caller to what was asked).
    pub runs_requested: usize,
    /// Runs that parked.
    pub parked: usize,
    /// parked / runs.
    pub success_rate: f64,
    /// 95% Wilson interval of the success rate.
    pub success_rate_95: [f64; 2],
    /// Steps in contact, summed over every run.
    pub collisions: usize,
    /// Runs with at least one step in contact.
    pub runs_with_collisions: usize,
    /// Safety-guard stops, summed over every run.
    pub guard_stops: usize,
    /// Runs with at least one guard stop.
    pub runs_with_guard_stops: usize,
    /// Steps whose motion touched, summed over every run.
    pub touching_motions: usize,
    /// Rests at standstill cut by the tracker's 20 s cap, summed over every run.
    #[serde(default)]
    pub rest_caps: usize,
    /// Outcomes that are not `parked`, by reason class ([`reason_class`]).
    pub failure_reasons: BTreeMap<String, usize>,
    /// Distance driven by the parked runs, m.
    pub length_m: Percentiles,
    /// Gear changes of the parked runs.
    pub gear_changes: Percentiles,
    /// Planning time of every run, ms.
    pub plan_ms: Percentiles,
    /// Final position error of the parked runs, m.
    pub final_error_m: Percentiles,
    /// Wall time of the batch, s.
    pub wall_s: f64,
    /// runs / wall_s.
    pub runs_per_s: f64,
    /// Cache sets built.
    pub cache_builds: usize,
}

/// A failure reason with its numbers replaced by `#`, so reasons that differ only in a
/// distance or a coordinate count together.
///
/// ```
/// use autopark::sim::batch::reason_class;
/// assert_eq!(
///     reason_class("tracking stopped 0.412 m and 3.10 deg from the goal"),
///     "tracking stopped # m and # deg from the goal"
/// );
/// assert_eq!(reason_class("target S4 taken"), "target S# taken");
/// ```
pub fn reason_class(reason: &str) -> String {
    let mut out = String::with_capacity(reason.len());
    let mut in_num = false;
    for c in reason.chars() {
        let numeric = c.is_ascii_digit() || (in_num && (c == '.' || c == 'e'));
        if numeric || (c == '-' && !in_num && out.ends_with([' ', '['])) {
            if !in_num {
                out.push('#');
                in_num = true;
            }
        } else {
            in_num = false;
            out.push(c);
        }
    }
    out
}

/// The statistics of a batch.
pub fn summarise(rows: &[BatchRow], wall_s: f64, cache_builds: usize) -> BatchSummary {
    let parked: Vec<&BatchRow> = rows
        .iter()
        .filter(|r| r.outcome == Outcome::Parked)
        .collect();
    let mut failure_reasons = BTreeMap::new();
    for r in rows.iter().filter(|r| r.outcome != Outcome::Parked) {
        let key = match r.outcome {
            Outcome::Timeout => format!("timeout: {}", reason_class(&r.reason)),
            _ => reason_class(&r.reason),
        };
        *failure_reasons.entry(key).or_insert(0) += 1;
    }
    let (lo, hi) = wilson_95(parked.len(), rows.len());
    let f = |g: &dyn Fn(&BatchRow) -> f64, only_parked: bool| -> Vec<f64> {
        if only_parked {
            parked.iter().map(|r| g(r)).collect()
        } else {
            rows.iter().map(g).collect()
        }
    };
    BatchSummary {
        runs: rows.len(),
        runs_requested: rows.len(),
        parked: parked.len(),
        success_rate: if rows.is_empty() {
            0.0
        } else {
            parked.len() as f64 / rows.len() as f64
        },
        success_rate_95: [lo, hi],
        collisions: rows.iter().map(|r| r.collisions).sum(),
        runs_with_collisions: rows.iter().filter(|r| r.collisions > 0).count(),
        guard_stops: rows.iter().map(|r| r.guard_stops).sum(),
        runs_with_guard_stops: rows.iter().filter(|r| r.guard_stops > 0).count(),
        touching_motions: rows.iter().map(|r| r.touching_motions).sum(),
        rest_caps: rows.iter().map(|r| r.rest_caps).sum(),
        failure_reasons,
        length_m: Percentiles::of(&f(&|r| r.length_m, true)),
        gear_changes: Percentiles::of(&f(&|r| r.gear_changes as f64, true)),
        plan_ms: Percentiles::of(&f(&|r| r.plan_ms, false)),
        final_error_m: Percentiles::of(&f(&|r| r.final_error_m, true)),
        wall_s,
        runs_per_s: if wall_s > 0.0 {
            rows.len() as f64 / wall_s
        } else {
            0.0
        },
        cache_builds,
    }
}
