//! Crossover operators.
//!
//! Each random operator has a deterministic core (`*_at`, `*_with_mask`,
//! [`blend_gene`]) that takes the cut points or draws explicitly, so the exact
//! children can be checked by hand; the random wrapper only draws those inputs.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::error::GaError;
use crate::real::Bounds;

/// Which crossover the binary engine applies to a pair of parents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum BinaryCrossover {
    /// One cut, tails swapped.
    #[default]
    OnePoint,
    /// Two cuts, middle segment swapped: keeps the chromosome ends together.
    TwoPoint,
    /// Each position swapped with probability 1/2: ignores gene adjacency.
    Uniform,
}

fn same_len<T>(a: &[T], b: &[T]) -> Result<(), GaError> {
    if a.len() == b.len() {
        Ok(())
    } else {
        Err(GaError::LengthMismatch {
            what: "second parent",
            expected: a.len(),
            got: b.len(),
        })
    }
}

/// One-point crossover at `cut` (`0..=len`): the first child is `a[..cut]`
/// followed by `b[cut..]`, the second the reverse.
///
/// ```
/// let (c, d) = genetic::one_point_at(&[1, 1, 1, 1], &[0, 0, 0, 0], 1)?;
/// assert_eq!((c, d), (vec![1, 0, 0, 0], vec![0, 1, 1, 1]));
/// # Ok::<(), genetic::GaError>(())
/// ```
pub fn one_point_at<T: Clone>(a: &[T], b: &[T], cut: usize) -> Result<(Vec<T>, Vec<T>), GaError> {
    if cut > a.len() {
        return Err(GaError::CutOutOfRange { cut, len: a.len() });
    }
    two_point_at(a, b, cut, a.len())
}

/// Two-point crossover: positions in `first..second` are exchanged
/// (`first <= second <= len`).
///
/// ```
/// let (c, d) = genetic::two_point_at(&[1, 1, 1, 1, 1], &[0, 0, 0, 0, 0], 1, 3)?;
/// assert_eq!((c, d), (vec![1, 0, 0, 1, 1], vec![0, 1, 1, 0, 0]));
/// # Ok::<(), genetic::GaError>(())
/// ```
pub fn two_point_at<T: Clone>(
    a: &[T],
    b: &[T],
    first: usize,
    second: usize,
) -> Result<(Vec<T>, Vec<T>), GaError> {
    same_len(a, b)?;
    let len = a.len();
    if second > len {
        return Err(GaError::CutOutOfRange { cut: second, len });
    }
    if first > second {
        return Err(GaError::InvalidParameter {
            field: "first cut",
            value: format!("{first} (second cut = {second})"),
            rule: "the first cut must not exceed the second",
        });
    }
    let mut c = a.to_vec();
    let mut d = b.to_vec();
    if let (Some(cs), Some(ds)) = (c.get_mut(first..second), d.get_mut(first..second)) {
        cs.swap_with_slice(ds);
    }
    Ok((c, d))
}

/// Uniform crossover with an explicit mask: where `mask` is true the first child
/// takes from `b` and the second from `a`.
///
/// ```
/// let (c, d) = genetic::uniform_with_mask(&[1, 2, 3], &[7, 8, 9], &[true, false, true])?;
/// assert_eq!((c, d), (vec![7, 2, 9], vec![1, 8, 3]));
/// # Ok::<(), genetic::GaError>(())
/// ```
pub fn uniform_with_mask<T: Clone>(
    a: &[T],
    b: &[T],
    mask: &[bool],
) -> Result<(Vec<T>, Vec<T>), GaError> {
    same_len(a, b)?;
    if mask.len() != a.len() {
        return Err(GaError::LengthMismatch {
            what: "crossover mask",
            expected: a.len(),
            got: mask.len(),
        });
    }
    let (c, d) = a
        .iter()
        .zip(b)
        .zip(mask)
        .map(|((x, y), &m)| {
            if m {
                (y.clone(), x.clone())
            } else {
                (x.clone(), y.clone())
            }
        })
        .unzip();
    Ok((c, d))
}

/// One-point crossover with the cut drawn uniformly from `1..len` (an interior
/// cut, so the children differ from the parents when the parents differ there).
/// Chromosomes shorter than 2 come back unchanged.
pub fn one_point<T: Clone, R: Rng + ?Sized>(
    a: &[T],
    b: &[T],
    rng: &mut R,
) -> Result<(Vec<T>, Vec<T>), GaError> {
    same_len(a, b)?;
    if a.len() < 2 {
        return Ok((a.to_vec(), b.to_vec()));
    }
    let cut = rng.random_range(1..a.len());
    one_point_at(a, b, cut)
}

/// Two-point crossover with two distinct interior cuts drawn uniformly; falls
/// back to [`one_point`] below length 3, where two distinct interior cuts do not
/// exist.
pub fn two_point<T: Clone, R: Rng + ?Sized>(
    a: &[T],
    b: &[T],
    rng: &mut R,
) -> Result<(Vec<T>, Vec<T>), GaError> {
    same_len(a, b)?;
    let len = a.len();
    if len < 3 {
        return one_point(a, b, rng);
    }
    let p = rng.random_range(1..len);
    let mut q = rng.random_range(1..len - 1);
    if q >= p {
        q += 1;
    }
    two_point_at(a, b, p.min(q), p.max(q))
}

/// Uniform crossover: one fair coin per position.
pub fn uniform<T: Clone, R: Rng + ?Sized>(
    a: &[T],
    b: &[T],
    rng: &mut R,
) -> Result<(Vec<T>, Vec<T>), GaError> {
    let mask: Vec<bool> = (0..a.len()).map(|_| rng.random_bool(0.5)).collect();
    uniform_with_mask(a, b, &mask)
}

/// One gene of BLX-alpha: the point at fraction `u` of the interval
/// `[min - alpha d, max + alpha d]` (`d = |x - y|`), clamped to `bounds`.
///
/// Extending the parents' interval by `alpha d` on both sides lets the search
/// leave the hull of the population; alpha = 0.5 keeps the spread statistically
/// constant under selection-free iteration (Eshelman & Schaffer 1993).
///
/// ```
/// use genetic::{blend_gene, Bounds};
/// let b = Bounds::new(-10.0, 10.0)?;
/// // Parents 1 and 3, alpha 0.5: interval [0, 4]; u = 0.25 -> 1.
/// assert_eq!(blend_gene(1.0, 3.0, 0.5, 0.25, b), 1.0);
/// assert_eq!(blend_gene(1.0, 3.0, 0.5, 1.0, Bounds::new(0.0, 3.5)?), 3.5);
/// # Ok::<(), genetic::GaError>(())
/// ```
#[must_use]
pub fn blend_gene(x: f64, y: f64, alpha: f64, u: f64, bounds: Bounds) -> f64 {
    let (lo, hi) = (x.min(y), x.max(y));
    let d = hi - lo;
    let from = lo - alpha * d;
    let to = hi + alpha * d;
    (from + u * (to - from)).clamp(bounds.lo(), bounds.hi())
}

/// BLX-alpha crossover of two real-coded parents; each gene of each child takes
/// its own uniform draw (first child's genes, then the second's).
pub fn blx_alpha<R: Rng + ?Sized>(
    a: &[f64],
    b: &[f64],
    alpha: f64,
    bounds: &[Bounds],
    rng: &mut R,
) -> Result<(Vec<f64>, Vec<f64>), GaError> {
    same_len(a, b)?;
    if bounds.len() != a.len() {
        return Err(GaError::LengthMismatch {
            what: "bounds (one per gene)",
            expected: a.len(),
            got: bounds.len(),
        });
    }
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(GaError::InvalidParameter {
            field: "alpha",
            value: alpha.to_string(),
            rule: "BLX alpha must be finite and >= 0",
        });
    }
    let mut child = || -> Vec<f64> {
        a.iter()
            .zip(b)
            .zip(bounds)
            .map(|((&x, &y), &bd)| blend_gene(x, y, alpha, rng.random::<f64>(), bd))
            .collect()
    };
    let c = child();
    let d = child();
    Ok((c, d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    fn bits(s: &str) -> Vec<bool> {
        s.chars().map(|c| c == '1').collect()
    }

    #[test]
    fn one_point_hand_cases() {
        let a = bits("110011");
        let b = bits("001100");
        let (c, d) = one_point_at(&a, &b, 2).unwrap();
        assert_eq!(c, bits("111100"));
        assert_eq!(d, bits("000011"));
        // Cuts at the ends copy the parents.
        assert_eq!(one_point_at(&a, &b, 0).unwrap(), (b.clone(), a.clone()));
        assert_eq!(one_point_at(&a, &b, 6).unwrap(), (a.clone(), b.clone()));
        assert!(matches!(
            one_point_at(&a, &b, 7),
            Err(GaError::CutOutOfRange { cut: 7, len: 6 })
        ));
        assert!(one_point_at(&a, &b[..3], 1).is_err());
    }

    #[test]
    fn two_point_hand_cases() {
        let a = bits("000000");
        let b = bits("111111");
        let (c, d) = two_point_at(&a, &b, 2, 5).unwrap();
        assert_eq!(c, bits("001110"));
        assert_eq!(d, bits("110001"));
        assert_eq!(two_point_at(&a, &b, 3, 3).unwrap(), (a.clone(), b.clone()));
        assert!(two_point_at(&a, &b, 4, 2).is_err());
    }

    #[test]
    fn uniform_hand_case_and_gene_conservation() {
        let a = bits("1010");
        let b = bits("0110");
        let (c, d) = uniform_with_mask(&a, &b, &bits("1100")).unwrap();
        assert_eq!(c, bits("0110"));
        assert_eq!(d, bits("1010"));
        assert!(uniform_with_mask(&a, &b, &bits("1")).is_err());
        // Random uniform: at every position the pair of children holds the pair of parents.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let a: Vec<u32> = (0..50).collect();
        let b: Vec<u32> = (100..150).collect();
        let (c, d) = uniform(&a, &b, &mut rng).unwrap();
        let swapped = (0..50).filter(|&i| c[i] == b[i]).count();
        for i in 0..50 {
            assert!((c[i] == a[i] && d[i] == b[i]) || (c[i] == b[i] && d[i] == a[i]));
        }
        assert!(swapped > 10 && swapped < 40, "swapped {swapped} of 50");
    }

    /// The random wrappers only ever produce children some explicit cut produces.
    #[test]
    fn random_cuts_are_interior() {
        let a = vec![0_u8; 8];
        let b = vec![1_u8; 8];
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut seen_cuts = std::collections::BTreeSet::new();
        for _ in 0..500 {
            let (c, _) = one_point(&a, &b, &mut rng).unwrap();
            let cut = c.iter().position(|&x| x == 1).unwrap();
            assert!(c[cut..].iter().all(|&x| x == 1));
            seen_cuts.insert(cut);
            let (c2, d2) = two_point(&a, &b, &mut rng).unwrap();
            let ones: Vec<usize> = (0..8).filter(|&i| c2[i] == 1).collect();
            let (p, q) = (ones[0], ones[ones.len() - 1] + 1);
            assert!(p >= 1 && q <= 7 && p < q, "segment {p}..{q}");
            assert_eq!(ones.len(), q - p, "contiguous");
            assert_eq!(d2.iter().filter(|&&x| x == 0).count(), q - p);
        }
        assert_eq!(seen_cuts, (1..8).collect());
        let (c, d) = one_point(&[1], &[2], &mut rng).unwrap();
        assert_eq!((c, d), (vec![1], vec![2]));
    }

    #[test]
    fn blx_hand_values_and_bounds() {
        let wide = Bounds::new(-100.0, 100.0).unwrap();
        // Parents 2 and 6, alpha 0.25: interval [1, 7].
        assert_eq!(blend_gene(6.0, 2.0, 0.25, 0.0, wide), 1.0);
        assert_eq!(blend_gene(6.0, 2.0, 0.25, 0.5, wide), 4.0);
        assert_eq!(blend_gene(6.0, 2.0, 0.25, 1.0, wide), 7.0);
        // Equal parents: d = 0, the child is the parent.
        assert_eq!(blend_gene(3.0, 3.0, 0.5, 0.9, wide), 3.0);
        let bounds = vec![Bounds::new(0.0, 1.0).unwrap(); 3];
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let (c, d) =
                blx_alpha(&[0.0, 0.5, 1.0], &[1.0, 0.5, 0.0], 0.5, &bounds, &mut rng).unwrap();
            assert!(c.iter().chain(&d).all(|x| (0.0..=1.0).contains(x)));
            assert_eq!(c[1], 0.5);
        }
        assert!(blx_alpha(&[0.0], &[1.0], -0.1, &bounds[..1], &mut rng).is_err());
        assert!(blx_alpha(&[0.0], &[1.0], 0.5, &bounds, &mut rng).is_err());
    }
}
