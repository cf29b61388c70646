//! Mutation operators.

use rand::{Rng, RngExt};

use crate::error::GaError;
use crate::real::Bounds;

fn check_rate(rate: f64) -> Result<(), GaError> {
    if (0.0..=1.0).contains(&rate) {
        Ok(())
    } else {
        Err(GaError::InvalidParameter {
            field: "mutation rate",
            value: rate.to_string(),
            rule: "a rate must lie in [0, 1]",
        })
    }
}

/// Flips each bit independently with probability `rate` (one draw per bit, in
/// order) and returns how many flipped.
///
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(0);
/// let mut bits = vec![false; 8];
/// assert_eq!(genetic::bit_flip(&mut bits, 1.0, &mut rng)?, 8);
/// assert_eq!(bits, vec![true; 8]);
/// # Ok::<(), genetic::GaError>(())
/// ```
pub fn bit_flip<R: Rng + ?Sized>(
    bits: &mut [bool],
    rate: f64,
    rng: &mut R,
) -> Result<usize, GaError> {
    check_rate(rate)?;
    let mut flipped = 0;
    for b in bits.iter_mut() {
        if rng.random::<f64>() < rate {
            *b = !*b;
            flipped += 1;
        }
    }
    Ok(flipped)
}

/// A standard normal deviate by the Box–Muller transform (two uniform draws).
///
/// `rand_distr` is not a dependency of the workspace, and Box–Muller is exact,
/// so it is written out here.
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    // 1 - U is in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The deterministic core of [`gaussian`]: `x + sigma z` clamped to `bounds`.
///
/// ```
/// use genetic::{gaussian_step, Bounds};
/// let b = Bounds::new(0.0, 1.0)?;
/// assert_eq!(gaussian_step(0.5, 0.1, 2.0, b), 0.7);
/// assert_eq!(gaussian_step(0.5, 0.1, -9.0, b), 0.0);
/// # Ok::<(), genetic::GaError>(())
/// ```
#[must_use]
pub fn gaussian_step(x: f64, sigma: f64, z: f64, bounds: Bounds) -> f64 {
    bounds.clamp(x + sigma * z)
}

/// Gaussian mutation: each gene, with probability `rate`, moves by
/// `sigma[i] * N(0, 1)` and is clamped to `bounds[i]`. Returns how many genes
/// moved. Draw order per gene: the rate draw, then (if mutated) two for the
/// normal deviate.
pub fn gaussian<R: Rng + ?Sized>(
    genes: &mut [f64],
    sigma: &[f64],
    bounds: &[Bounds],
    rate: f64,
    rng: &mut R,
) -> Result<usize, GaError> {
    check_rate(rate)?;
    for (what, len) in [
        ("sigma (one per gene)", sigma.len()),
        ("bounds (one per gene)", bounds.len()),
    ] {
        if len != genes.len() {
            return Err(GaError::LengthMismatch {
                what,
                expected: genes.len(),
                got: len,
            });
        }
    }
    if let Some((index, s)) = sigma
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.is_finite() && **s >= 0.0))
    {
        return Err(GaError::InvalidGene {
            index,
            field: "sigma",
            value: s.to_string(),
            rule: "sigma must be finite and >= 0",
        });
    }
    let mut moved = 0;
    for ((x, &s), &b) in genes.iter_mut().zip(sigma).zip(bounds) {
        if rng.random::<f64>() < rate {
            *x = gaussian_step(*x, s, standard_normal(rng), b);
            moved += 1;
        }
    }
    Ok(moved)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    #[test]
    fn bit_flip_rate_zero_and_frequency() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut bits = vec![true; 64];
        assert_eq!(bit_flip(&mut bits, 0.0, &mut rng).unwrap(), 0);
        assert!(bits.iter().all(|&b| b));
        // 100 000 bits at rate 0.05: mean 5000, sd sqrt(n p (1-p)) = 68.9; allow 5 sd.
        let mut bits = vec![false; 100_000];
        let n = bit_flip(&mut bits, 0.05, &mut rng).unwrap();
        assert_eq!(n, bits.iter().filter(|&&b| b).count());
        assert!((n as f64 - 5000.0).abs() < 5.0 * 68.9, "flipped {n}");
        assert!(bit_flip(&mut bits, 1.5, &mut rng).is_err());
        assert!(bit_flip(&mut bits, f64::NAN, &mut rng).is_err());
    }

    /// Mean 0 and variance 1 to within 5 standard errors over 200 000 deviates
    /// (se of the mean 1/sqrt(n) = 0.0022, of the variance sqrt(2/n) = 0.0032).
    #[test]
    fn box_muller_moments() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 5.0 * 0.0022, "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * 0.0032, "var {var}");
        // P(|z| < 1) = 0.6827; se = sqrt(p(1-p)/n) = 0.00104.
        let inside = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
        assert!((inside - 0.6827).abs() < 5.0 * 0.00104, "inside {inside}");
    }

    #[test]
    fn gaussian_respects_bounds_and_sigma_zero() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let bounds = vec![Bounds::new(-1.0, 1.0).unwrap(); 3];
        let mut g = vec![0.9, 0.0, -0.9];
        for _ in 0..500 {
            gaussian(&mut g, &[0.5, 0.0, 2.0], &bounds, 1.0, &mut rng).unwrap();
            assert!(g.iter().all(|x| (-1.0..=1.0).contains(x)));
            assert_eq!(g[1], 0.0, "sigma 0 never moves a gene");
        }
        assert!(gaussian(&mut g, &[0.1], &bounds, 0.5, &mut rng).is_err());
        assert!(gaussian(&mut g, &[0.1, -1.0, 0.1], &bounds, 0.5, &mut rng).is_err());
        assert!(gaussian(&mut g, &[0.1; 3], &bounds, -0.5, &mut rng).is_err());
    }
}
