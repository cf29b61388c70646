//! Parent selection: fitness-proportional (roulette) and tournament.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::error::GaError;

/// Which parent-selection scheme the engine uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Selection {
    /// Fitness-proportional, as in the paper (§3.3.2 step 6). Weak pressure once
    /// the population's fitnesses are close to each other.
    Roulette,
    /// The best of `size` individuals drawn uniformly with replacement; pressure
    /// grows with `size` and does not depend on the fitness scale.
    Tournament {
        /// Number of contestants, at least 1 (1 is uniform random selection).
        size: usize,
    },
}

fn check_fitness(fitness: &[f64]) -> Result<(), GaError> {
    if fitness.is_empty() {
        return Err(GaError::EmptyPopulation);
    }
    match fitness.iter().position(|f| !f.is_finite() || *f < 0.0) {
        Some(index) => Err(GaError::InvalidFitness {
            generation: 0,
            index,
            value: fitness.get(index).copied().unwrap_or(f64::NAN),
        }),
        None => Ok(()),
    }
}

/// A roulette wheel over a fitness vector, built once per generation so each
/// spin costs a binary search.
///
/// Individual `i` is picked with probability `f_i / sum f`. When every fitness is
/// zero (e.g. every decoded path infeasible) there is no proportion to follow, so
/// the wheel picks uniformly: the population keeps drifting instead of stopping.
#[derive(Debug, Clone, PartialEq)]
pub struct RouletteWheel {
    cumulative: Vec<f64>,
    last_positive: Option<usize>,
}

impl RouletteWheel {
    /// Builds the wheel; fails on an empty vector or a negative / non-finite value.
    ///
    /// ```
    /// use genetic::RouletteWheel;
    /// let wheel = RouletteWheel::new(&[1.0, 0.0, 3.0])?;
    /// // Slices of the wheel: [0, 0.25) -> 0, [0.25, 1) -> 2; index 1 has none.
    /// assert_eq!(wheel.pick_at(0.2), 0);
    /// assert_eq!(wheel.pick_at(0.25), 2);
    /// assert_eq!(wheel.pick_at(0.99), 2);
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn new(fitness: &[f64]) -> Result<Self, GaError> {
        check_fitness(fitness)?;
        let mut acc = 0.0;
        let cumulative = fitness
            .iter()
            .map(|f| {
                acc += f;
                acc
            })
            .collect();
        let last_positive = fitness.iter().rposition(|f| *f > 0.0);
        Ok(Self {
            cumulative,
            last_positive,
        })
    }

    /// Number of individuals on the wheel.
    #[must_use]
    pub fn len(&self) -> usize {
        self.cumulative.len()
    }

    /// Always false: an empty wheel cannot be built.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.cumulative.is_empty()
    }

    /// The individual under the pointer at `u` in `[0, 1)` of the way round: the
    /// deterministic core of [`RouletteWheel::spin`].
    #[must_use]
    pub fn pick_at(&self, u: f64) -> usize {
        let n = self.cumulative.len();
        let Some(last) = self.last_positive else {
            // All zero: uniform.
            return ((u * n as f64) as usize).min(n.saturating_sub(1));
        };
        let total = self.cumulative.get(last).copied().unwrap_or(0.0);
        let target = u * total;
        let idx = self.cumulative.partition_point(|c| *c <= target);
        // Rounding can push `target` to the total; the last positive slice owns it.
        idx.min(last)
    }

    /// Picks one individual with one draw from `rng`.
    pub fn spin<R: Rng + ?Sized>(&self, rng: &mut R) -> usize {
        self.pick_at(rng.random::<f64>())
    }
}

/// The winner among `contestants` (indices into `fitness`): the highest fitness,
/// the earliest contestant on ties. `None` if there are none or one is out of range.
///
/// ```
/// assert_eq!(genetic::tournament_among(&[0.5, 2.0, 1.0], &[0, 2, 2]), Some(2));
/// ```
#[must_use]
pub fn tournament_among(fitness: &[f64], contestants: &[usize]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for &c in contestants {
        let f = *fitness.get(c)?;
        if best.is_none_or(|(_, bf)| f > bf) {
            best = Some((c, f));
        }
    }
    best.map(|(c, _)| c)
}

/// Tournament selection: draws `size` indices uniformly with replacement and
/// returns the fittest.
pub fn tournament<R: Rng + ?Sized>(
    fitness: &[f64],
    size: usize,
    rng: &mut R,
) -> Result<usize, GaError> {
    check_fitness(fitness)?;
    if size == 0 {
        return Err(GaError::InvalidParameter {
            field: "tournament size",
            value: "0".into(),
            rule: "a tournament needs at least one contestant",
        });
    }
    let n = fitness.len();
    let contestants: Vec<usize> = (0..size).map(|_| rng.random_range(0..n)).collect();
    tournament_among(fitness, &contestants).ok_or(GaError::EmptyPopulation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    /// Pearson chi-square of observed counts against expected probabilities.
    fn chi_square(counts: &[usize], probs: &[f64], draws: usize) -> f64 {
        counts
            .iter()
            .zip(probs)
            .filter(|(_, p)| **p > 0.0)
            .map(|(&c, &p)| {
                let e = p * draws as f64;
                (c as f64 - e).powi(2) / e
            })
            .sum()
    }

    #[test]
    fn roulette_frequencies_follow_fitness() {
        let fitness = [1.0, 2.0, 3.0, 4.0, 0.0];
        let probs = [0.1, 0.2, 0.3, 0.4, 0.0];
        let wheel = RouletteWheel::new(&fitness).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        let draws = 100_000;
        let mut counts = [0_usize; 5];
        for _ in 0..draws {
            counts[wheel.spin(&mut rng)] += 1;
        }
        assert_eq!(counts[4], 0, "zero fitness is never picked");
        // 3 degrees of freedom: P(chi2 > 16.27) = 0.001.
        let chi2 = chi_square(&counts, &probs, draws);
        assert!(chi2 < 16.27, "chi2 = {chi2}, counts = {counts:?}");
    }

    #[test]
    fn all_zero_fitness_is_uniform() {
        let wheel = RouletteWheel::new(&[0.0; 4]).unwrap();
        assert_eq!(wheel.pick_at(0.0), 0);
        assert_eq!(wheel.pick_at(0.49), 1);
        assert_eq!(wheel.pick_at(0.999_999), 3);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let draws = 40_000;
        let mut counts = [0_usize; 4];
        for _ in 0..draws {
            counts[wheel.spin(&mut rng)] += 1;
        }
        let chi2 = chi_square(&counts, &[0.25; 4], draws);
        assert!(chi2 < 16.27, "chi2 = {chi2}, counts = {counts:?}");
    }

    #[test]
    fn wheel_edges() {
        let wheel = RouletteWheel::new(&[0.0, 5.0, 0.0]).unwrap();
        for u in [0.0, 0.5, 0.999_999_999] {
            assert_eq!(wheel.pick_at(u), 1);
        }
        assert!(matches!(
            RouletteWheel::new(&[]),
            Err(GaError::EmptyPopulation)
        ));
        assert!(matches!(
            RouletteWheel::new(&[1.0, -1.0]),
            Err(GaError::InvalidFitness { index: 1, .. })
        ));
        assert!(RouletteWheel::new(&[f64::NAN]).is_err());
        assert!(RouletteWheel::new(&[f64::INFINITY]).is_err());
    }

    /// With k contestants drawn with replacement from n ranked individuals, the
    /// worst-ranked wins only if all k are it: probability (1/n)^k; the best wins
    /// with 1 - ((n-1)/n)^k. For n = 4, k = 2: 1/16 and 7/16.
    #[test]
    fn tournament_win_rates_match_closed_form() {
        let fitness = [1.0, 4.0, 2.0, 3.0];
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let draws = 80_000;
        let mut counts = [0_usize; 4];
        for _ in 0..draws {
            counts[tournament(&fitness, 2, &mut rng).unwrap()] += 1;
        }
        // rank r from worst (1) to best (4) wins with (r^2 - (r-1)^2)/16.
        let probs = [1.0 / 16.0, 7.0 / 16.0, 3.0 / 16.0, 5.0 / 16.0];
        let chi2 = chi_square(&counts, &probs, draws);
        assert!(chi2 < 16.27, "chi2 = {chi2}, counts = {counts:?}");
        assert!(tournament(&fitness, 0, &mut rng).is_err());
        assert_eq!(tournament_among(&fitness, &[]), None);
        assert_eq!(tournament_among(&fitness, &[9]), None);
        assert_eq!(tournament_among(&[1.0, 1.0], &[1, 0]), Some(1));
    }
}
