//! P-invariants and T-invariants (semiflows) by the Farkas algorithm.
//!
//! A P-invariant `y >= 0` with `y^T W = 0` is a weighted token count that no firing
//! changes, so it bounds every place in its support for *every* initial marking
//! and lets a marking be rejected as unreachable without searching the state
//! space (`y . M != y . M0`). A T-invariant `x >= 0` with `W x = 0` is a firing
//! count that returns to the marking it starts from: the only way a bounded net
//! can run forever. Both are read off the structure alone, which is why they
//! scale where the reachability graph does not.
//!
//! The algorithm is Farkas' elimination with the minimal-support pruning of
//! Martinez & Silva (1982): start from `[W | I]`, cancel one column of `W` at a
//! time by positive combinations of pairs of rows of opposite sign, and drop every
//! row whose support (in the `I` part) strictly contains another row's. What is
//! left are the *minimal-support* semiflows; each is the unique smallest integer
//! vector on its support (gcd 1), and every semiflow is a non-negative rational
//! combination of them. The number of intermediate rows can grow exponentially,
//! so it is bounded ([`DEFAULT_MAX_ROWS`], or the `_bounded` variants) and the
//! bound reported when hit ([`AnalysisError::TooManyRows`]).
//!
//! Arc weights count; place capacities do not (a capacity restricts which
//! firings happen, and every firing still changes `y . M` by `y^T W` = 0).

use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::marking::Marking;
use crate::matrix::Matrix;
use crate::net::Net;

/// The bound on rows of the Farkas table used by [`Net::p_invariants`] and
/// [`Net::t_invariants`].
///
/// The table never holds more rows than this while a column is eliminated, so
/// memory stays at `bound x (places + transitions)` integers; each new row is
/// compared with the rows kept, so time grows with the square of the bound.
/// Measured (release, the shared 2-core machine): the T-invariants of a complete
/// state machine on 7 places (42 transitions, 2365 minimal cycles) take 83 ms;
/// on 8 places (16 064 cycles) the default bound stops the search after 76 ms with
/// [`AnalysisError::TooManyRows`], and a bound of 20 000 finds them in 3.9 s.
pub const DEFAULT_MAX_ROWS: usize = 5_000;

/// A semiflow: a non-negative integer weight per place (P-invariant) or per
/// transition (T-invariant), with gcd 1 and a minimal support.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Invariant {
    weights: Vec<u64>,
}

impl Invariant {
    /// A semiflow from its weights; used to check vectors found elsewhere.
    pub fn new(weights: Vec<u64>) -> Self {
        Invariant { weights }
    }

    /// Weights by place (P-invariant) or transition (T-invariant) index.
    pub fn weights(&self) -> &[u64] {
        &self.weights
    }

    /// Indices with a non-zero weight: the places (transitions) it constrains.
    pub fn support(&self) -> Vec<usize> {
        self.weights
            .iter()
            .enumerate()
            .filter(|(_, &w)| w != 0)
            .map(|(i, _)| i)
            .collect()
    }

    /// `y . M`, the weighted token count this P-invariant keeps constant. `u128`
    /// because a `u64` weight times a `u32` count summed over places can exceed
    /// `u64`; `None` if the marking's length differs from the invariant's.
    pub fn weighted_sum(&self, marking: &Marking) -> Option<u128> {
        if marking.len() != self.weights.len() {
            return None;
        }
        Some(
            self.weights
                .iter()
                .zip(marking.as_slice())
                .map(|(&w, &n)| u128::from(w) * u128::from(n))
                .sum(),
        )
    }
}

/// One row of the Farkas table: the not yet eliminated constraint part followed
/// by the combination (identity) part, and the support of the latter as a bitset.
#[derive(Clone, PartialEq, Eq)]
struct Row {
    v: Vec<i64>,
    support: Vec<u64>,
}

fn support_of(v: &[i64], offset: usize) -> Vec<u64> {
    let n = v.len().saturating_sub(offset);
    let mut bits = vec![0u64; n.div_ceil(64)];
    for (i, &x) in v.iter().skip(offset).enumerate() {
        if x != 0 {
            if let Some(word) = bits.get_mut(i / 64) {
                *word |= 1 << (i % 64);
            }
        }
    }
    bits
}

/// `a ⊆ b` for bitsets of equal length.
fn subset(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x & !y == 0)
}

fn gcd(a: i64, b: i64) -> i64 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    i64::try_from(a).unwrap_or(1)
}

fn normalise(v: &mut [i64]) {
    let g = v.iter().fold(0, |g, &x| gcd(g, x));
    if g > 1 {
        for x in v.iter_mut() {
            *x /= g;
        }
    }
}

/// `ca * a + cb * b`, entry-wise, or `None` on overflow.
fn combine(ca: i64, a: &[i64], cb: i64, b: &[i64]) -> Option<Vec<i64>> {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| ca.checked_mul(x)?.checked_add(cb.checked_mul(y)?))
        .collect()
}

/// Add `row` to `kept` unless a kept row's support is strictly inside its own or
/// an identical row is kept; drop the kept rows whose support strictly contains
/// the new one's. Rows of equal support that differ are both kept: at the end
/// they are proportional and deduplicated, and keeping both is always safe.
fn insert_minimal(kept: &mut Vec<Row>, row: Row) {
    for k in kept.iter() {
        if subset(&k.support, &row.support) && (k.support != row.support || k.v == row.v) {
            return;
        }
    }
    kept.retain(|k| !(subset(&row.support, &k.support) && k.support != row.support));
    kept.push(row);
}

/// The column still to eliminate whose elimination creates the fewest rows
/// (Martinez-Silva's heuristic): `pos * neg - pos - neg`, first on ties.
fn next_column(rows: &[Row], remaining: &[usize]) -> Option<usize> {
    remaining.iter().copied().min_by_key(|&c| {
        let pos = rows.iter().filter(|r| r.v.get(c).is_some_and(|&x| x > 0));
        let neg = rows.iter().filter(|r| r.v.get(c).is_some_and(|&x| x < 0));
        let (p, n) = (pos.count() as i128, neg.count() as i128);
        p * n - p - n
    })
}

/// Minimal-support semiflows `y >= 0` with `y^T a = 0` for a matrix `a` given as
/// rows (one per object: place or transition) of constraint coefficients.
///
/// `labels` name the constraint columns in errors; `what` names the analysis.
fn farkas(
    a: &[Vec<i64>],
    labels: &[String],
    what: &'static str,
    max_rows: usize,
) -> Result<Vec<Invariant>, AnalysisError> {
    let n = a.len();
    let m = labels.len();
    let mut rows: Vec<Row> = Vec::with_capacity(n);
    for (i, coeffs) in a.iter().enumerate() {
        let mut v = vec![0i64; m + n];
        for (slot, &c) in v.iter_mut().zip(coeffs) {
            *slot = c;
        }
        if let Some(slot) = v.get_mut(m + i) {
            *slot = 1;
        }
        let support = support_of(&v, m);
        rows.push(Row { v, support });
    }
    let mut remaining: Vec<usize> = (0..m).collect();
    while let Some(col) = next_column(&rows, &remaining) {
        remaining.retain(|&c| c != col);
        let label = || labels.get(col).cloned().unwrap_or_default();
        let entry = |r: &Row| r.v.get(col).copied().unwrap_or(0);
        let (pos, rest): (Vec<Row>, Vec<Row>) = rows.into_iter().partition(|r| entry(r) > 0);
        let (neg, zero): (Vec<Row>, Vec<Row>) = rest.into_iter().partition(|r| entry(r) < 0);
        let mut kept: Vec<Row> = Vec::new();
        for r in zero {
            insert_minimal(&mut kept, r);
        }
        for p in &pos {
            for q in &neg {
                let (cp, cq) = (entry(p), entry(q));
                let mut v =
                    combine(-cq, &p.v, cp, &q.v).ok_or_else(|| AnalysisError::Overflow {
                        what,
                        column: label(),
                    })?;
                normalise(&mut v);
                let support = support_of(&v, m);
                insert_minimal(&mut kept, Row { v, support });
                if kept.len() > max_rows {
                    return Err(AnalysisError::TooManyRows {
                        what,
                        bound: max_rows,
                        column: label(),
                    });
                }
            }
        }
        if kept.len() > max_rows {
            return Err(AnalysisError::TooManyRows {
                what,
                bound: max_rows,
                column: label(),
            });
        }
        rows = kept;
    }
    // Every column was eliminated, so the constraint part of each row is zero.
    debug_assert!(rows
        .iter()
        .all(|r| r.v.get(..m).is_some_and(|c| c.iter().all(|&x| x == 0))));
    let mut out: Vec<Invariant> = rows
        .into_iter()
        .map(|r| {
            let mut y: Vec<i64> = r.v.get(m..).unwrap_or(&[]).to_vec();
            normalise(&mut y);
            Invariant::new(y.into_iter().map(|x| x.unsigned_abs()).collect())
        })
        .collect();
    // Stable order: by support (as an index list), then by weights.
    out.sort_by(|a, b| {
        a.support()
            .cmp(&b.support())
            .then_with(|| a.weights.cmp(&b.weights))
    });
    out.dedup();
    Ok(out)
}

fn rows_of(w: &Matrix) -> Vec<Vec<i64>> {
    (0..w.rows())
        .map(|r| w.row(r).map(<[i64]>::to_vec).unwrap_or_default())
        .collect()
}

fn transpose(rows: &[Vec<i64>], cols: usize) -> Vec<Vec<i64>> {
    (0..cols)
        .map(|c| {
            rows.iter()
                .map(|r| r.get(c).copied().unwrap_or(0))
                .collect()
        })
        .collect()
}

impl Net {
    /// The minimal-support P-invariants (`y >= 0`, `y^T W = 0`), gcd 1, sorted by
    /// support then weights; at most [`DEFAULT_MAX_ROWS`] intermediate rows.
    ///
    /// ```
    /// use petri::Net;
    /// // A token going round a two-place cycle: p + q is conserved.
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 1)?;
    /// let q = net.add_place("q", 0)?;
    /// let go = net.add_transition("go")?;
    /// let back = net.add_transition("back")?;
    /// net.add_arc_in(p, go, 1)?;
    /// net.add_arc_out(go, q, 1)?;
    /// net.add_arc_in(q, back, 1)?;
    /// net.add_arc_out(back, p, 1)?;
    /// let y = net.p_invariants()?;
    /// assert_eq!(y.len(), 1);
    /// assert_eq!(y[0].weights(), &[1, 1]);
    /// assert_eq!(net.t_invariants()?[0].weights(), &[1, 1]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn p_invariants(&self) -> Result<Vec<Invariant>, AnalysisError> {
        self.p_invariants_bounded(DEFAULT_MAX_ROWS)
    }

    /// [`p_invariants`](Self::p_invariants) with an explicit bound on rows.
    pub fn p_invariants_bounded(&self, max_rows: usize) -> Result<Vec<Invariant>, AnalysisError> {
        let w = self.incidence_matrix();
        farkas(&rows_of(&w), w.col_labels(), "P-invariants", max_rows)
    }

    /// The minimal-support T-invariants (`x >= 0`, `W x = 0`), gcd 1, sorted by
    /// support then weights; at most [`DEFAULT_MAX_ROWS`] intermediate rows.
    pub fn t_invariants(&self) -> Result<Vec<Invariant>, AnalysisError> {
        self.t_invariants_bounded(DEFAULT_MAX_ROWS)
    }

    /// [`t_invariants`](Self::t_invariants) with an explicit bound on rows.
    pub fn t_invariants_bounded(&self, max_rows: usize) -> Result<Vec<Invariant>, AnalysisError> {
        let w = self.incidence_matrix();
        let wt = transpose(&rows_of(&w), w.cols());
        farkas(&wt, w.row_labels(), "T-invariants", max_rows)
    }

    /// Whether every place lies in the support of some P-invariant.
    ///
    /// Then the sum of all minimal ones is a P-invariant `y > 0`, so
    /// `M(p) <= y . M0 / y(p)` for every reachable `M`: the net is *structurally
    /// bounded* (bounded whatever the initial marking), which the reachability
    /// graph can never show on its own.
    pub fn is_covered_by_p_invariants(&self) -> Result<bool, AnalysisError> {
        Ok(covers(&self.p_invariants()?, self.place_count()))
    }

    /// Whether every transition lies in the support of some T-invariant (the net
    /// is *consistent*): a necessary condition for a bounded net to be live,
    /// since a bounded run that fires everything forever repeats a marking.
    pub fn is_covered_by_t_invariants(&self) -> Result<bool, AnalysisError> {
        Ok(covers(&self.t_invariants()?, self.transition_count()))
    }

    /// Indices (into `invariants`) of the P-invariants that `marking` breaks,
    /// `y . M != y . M0`; empty when it satisfies them all.
    ///
    /// A marking that breaks one is unreachable from M0: a proof that needs no
    /// search. The converse does not hold (satisfying all of them is necessary,
    /// not sufficient, for reachability).
    pub fn violated_p_invariants(
        &self,
        invariants: &[Invariant],
        marking: &Marking,
    ) -> Result<Vec<usize>, AnalysisError> {
        let m0 = self.initial_marking();
        if marking.len() != m0.len() {
            return Err(AnalysisError::Size {
                what: "marking",
                expected: m0.len(),
                found: marking.len(),
            });
        }
        let mut out = Vec::new();
        for (i, y) in invariants.iter().enumerate() {
            match (y.weighted_sum(&m0), y.weighted_sum(marking)) {
                (Some(a), Some(b)) => {
                    if a != b {
                        out.push(i);
                    }
                }
                _ => {
                    return Err(AnalysisError::Size {
                        what: "invariant",
                        expected: m0.len(),
                        found: y.weights().len(),
                    })
                }
            }
        }
        Ok(out)
    }

    /// Whether `marking` satisfies `y . M = y . M0` for every minimal-support
    /// P-invariant of the net (computed here).
    pub fn satisfies_p_invariants(&self, marking: &Marking) -> Result<bool, AnalysisError> {
        let y = self.p_invariants()?;
        Ok(self.violated_p_invariants(&y, marking)?.is_empty())
    }
}

fn covers(invariants: &[Invariant], n: usize) -> bool {
    let mut covered = vec![false; n];
    for y in invariants {
        for i in y.support() {
            if let Some(c) = covered.get_mut(i) {
                *c = true;
            }
        }
    }
    covered.into_iter().all(|c| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn farkas_on_a_hand_matrix() {
        // One constraint column (-2, 1, 1): -2 y0 + y1 + y2 = 0. The cone y >= 0
        // has two rays, (1, 2, 0) and (1, 0, 2), sorted by support {0,1} < {0,2}.
        let a = vec![vec![-2], vec![1], vec![1]];
        let y = farkas(&a, &["t".to_string()], "P-invariants", 100).unwrap();
        let w: Vec<&[u64]> = y.iter().map(Invariant::weights).collect();
        assert_eq!(w, vec![&[1, 2, 0][..], &[1, 0, 2][..]]);
    }

    #[test]
    fn bound_is_reported() {
        // Four positive and four negative rows: 16 combinations > 10.
        let a: Vec<Vec<i64>> = (0..8).map(|i| vec![if i < 4 { 1 } else { -1 }]).collect();
        let err = farkas(&a, &["t".to_string()], "P-invariants", 10).unwrap_err();
        assert_eq!(
            err.to_string(),
            "Farkas algorithm for P-invariants: more than 10 rows after eliminating 't' (raise the bound to go on)"
        );
        assert_eq!(
            farkas(&a, &["t".to_string()], "P-invariants", 16)
                .unwrap()
                .len(),
            16
        );
    }
}
