//! Fitness as the inverse of a weighted cost normalised by population maxima.
//!
//! The paper's Eq. 11 scores a path by
//! `1 / (W1 D/D_max + W2 N_g/N_g,max + W3 S/S_max)`, where each maximum is taken
//! over the current population. Normalising makes the weights comparable
//! whatever the objectives' units; taking the maxima over the population makes
//! the score a population-level function, which is why it plugs into
//! [`crate::Ga::run_scored`] rather than a per-individual fitness.

use serde::{Deserialize, Serialize};

use crate::error::GaError;

/// A population-level scorer: minimised objectives in, fitnesses out.
///
/// Each individual's raw value is `Some(objectives)` (all finite and >= 0) or
/// `None` for an infeasible individual, which gets fitness 0 and does not enter
/// the maxima. An objective whose maximum over the feasible individuals is 0
/// contributes nothing (every feasible individual ties on it).
///
/// The cost is floored at `1e-6 * sum(weights)` before inverting, so an
/// individual that is zero on every objective gets a large but finite fitness.
/// A malformed raw value (wrong length, negative or NaN) scores NaN, which the
/// engine reports as [`GaError::InvalidFitness`] naming the individual.
///
/// ```
/// use genetic::NormalisedCost;
/// let eq11 = NormalisedCost::new(vec![1.0, 1.0])?;
/// let raw = vec![Some(vec![10.0, 2.0]), Some(vec![5.0, 4.0]), None];
/// // Maxima 10 and 4: costs 1 + 0.5 = 1.5 and 0.5 + 1 = 1.5.
/// assert_eq!(eq11.score(&raw), vec![1.0 / 1.5, 1.0 / 1.5, 0.0]);
/// # Ok::<(), genetic::GaError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NormalisedCost {
    weights: Vec<f64>,
}

impl NormalisedCost {
    /// One weight per objective, each finite and >= 0, at least one positive.
    pub fn new(weights: Vec<f64>) -> Result<Self, GaError> {
        if let Some((index, w)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && **w >= 0.0))
        {
            return Err(GaError::InvalidGene {
                index,
                field: "weight",
                value: w.to_string(),
                rule: "weights must be finite and >= 0",
            });
        }
        if !weights.iter().any(|w| *w > 0.0) {
            return Err(GaError::InvalidParameter {
                field: "weights",
                value: format!("{weights:?}"),
                rule: "at least one weight must be positive",
            });
        }
        Ok(Self { weights })
    }

    /// The weights.
    #[must_use]
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The cost `sum_k w_k x_k / max_k` of one objective vector under given
    /// maxima (the denominator of Eq. 11), without the floor.
    #[must_use]
    pub fn cost(&self, objectives: &[f64], maxima: &[f64]) -> f64 {
        self.weights
            .iter()
            .zip(objectives)
            .zip(maxima)
            .map(|((w, x), m)| if *m > 0.0 { w * x / m } else { 0.0 })
            .sum()
    }

    /// Per-objective maxima over the well-formed feasible individuals.
    #[must_use]
    pub fn maxima<O: AsRef<[f64]>>(&self, raws: &[Option<O>]) -> Vec<f64> {
        let mut maxima = vec![0.0_f64; self.weights.len()];
        for o in raws.iter().flatten() {
            let o = o.as_ref();
            if self.well_formed(o) {
                for (m, x) in maxima.iter_mut().zip(o) {
                    *m = m.max(*x);
                }
            }
        }
        maxima
    }

    fn well_formed(&self, o: &[f64]) -> bool {
        o.len() == self.weights.len() && o.iter().all(|x| x.is_finite() && *x >= 0.0)
    }

    /// Fitness of every individual (the scoring closure for [`crate::Ga::run_scored`]).
    #[must_use]
    pub fn score<O: AsRef<[f64]>>(&self, raws: &[Option<O>]) -> Vec<f64> {
        let maxima = self.maxima(raws);
        let floor = 1e-6 * self.weights.iter().sum::<f64>();
        raws.iter()
            .map(|r| match r {
                None => 0.0,
                Some(o) if self.well_formed(o.as_ref()) => {
                    1.0 / self.cost(o.as_ref(), &maxima).max(floor)
                }
                Some(_) => f64::NAN,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three paths with (D, N_g, sum|phi|), weights (1, 2, 1) emphasising gear
    /// changes as in the paper's Fig. 26. Maxima (30, 3, 4):
    /// a = 10/30 + 2*1/3 + 2/4 = 1.5;  b = 30/30 + 0 + 4/4 = 2;  c = 20/30 + 2 + 1/4 = 35/12.
    #[test]
    fn eq11_by_hand() {
        let s = NormalisedCost::new(vec![1.0, 2.0, 1.0]).unwrap();
        let raw = vec![
            Some([10.0, 1.0, 2.0]),
            Some([30.0, 0.0, 4.0]),
            Some([20.0, 3.0, 1.0]),
            None,
        ];
        assert_eq!(s.maxima(&raw), vec![30.0, 3.0, 4.0]);
        let f = s.score(&raw);
        let expected = [1.0 / 1.5, 0.5, 12.0 / 35.0, 0.0];
        for (a, b) in f.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{f:?}");
        }
    }

    #[test]
    fn degenerate_cases() {
        let s = NormalisedCost::new(vec![1.0, 1.0]).unwrap();
        // Second objective zero everywhere: it drops out.
        let f = s.score(&[Some(vec![2.0, 0.0]), Some(vec![4.0, 0.0])]);
        assert_eq!(f, vec![2.0, 1.0]);
        // All-zero objectives: floored cost 2e-6.
        let f = s.score(&[Some(vec![0.0, 0.0])]);
        assert!((f[0] - 5e5).abs() < 1e-6);
        // Malformed raw values score NaN so the engine can name them.
        let f = s.score(&[Some(vec![1.0]), Some(vec![-1.0, 1.0]), Some(vec![1.0, 1.0])]);
        assert!(f[0].is_nan() && f[1].is_nan());
        assert_eq!(
            f[2], 0.5,
            "maxima (1, 1) from the only well-formed row: cost 2"
        );
        let none: Vec<Option<Vec<f64>>> = vec![None, None];
        assert_eq!(s.score(&none), vec![0.0, 0.0]);
        assert!(NormalisedCost::new(vec![0.0, 0.0]).is_err());
        assert!(NormalisedCost::new(vec![1.0, -1.0]).is_err());
        assert!(NormalisedCost::new(vec![f64::NAN]).is_err());
    }
}
