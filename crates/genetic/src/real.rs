//! Bounds of a real-coded gene.

use serde::{Deserialize, Serialize};

use crate::error::GaError;

/// The closed interval `[lo, hi]` a real gene lives in; `lo < hi`, both finite.
///
/// Kept as a validated type so operators can clamp without re-checking.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BoundsRepr", into = "BoundsRepr")]
pub struct Bounds {
    lo: f64,
    hi: f64,
}

#[derive(Serialize, Deserialize)]
struct BoundsRepr {
    lo: f64,
    hi: f64,
}

impl TryFrom<BoundsRepr> for Bounds {
    type Error = GaError;
    fn try_from(r: BoundsRepr) -> Result<Self, GaError> {
        Bounds::new(r.lo, r.hi)
    }
}

impl From<Bounds> for BoundsRepr {
    fn from(b: Bounds) -> Self {
        Self { lo: b.lo, hi: b.hi }
    }
}

impl Bounds {
    /// Validates and builds the interval.
    ///
    /// ```
    /// use genetic::Bounds;
    /// assert_eq!(Bounds::new(-1.0, 2.0)?.width(), 3.0);
    /// assert!(Bounds::new(1.0, 1.0).is_err());
    /// assert!(Bounds::new(f64::NAN, 1.0).is_err());
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn new(lo: f64, hi: f64) -> Result<Self, GaError> {
        Self::checked(0, lo, hi)
    }

    /// As [`Bounds::new`], with the gene index put into the error.
    pub fn checked(index: usize, lo: f64, hi: f64) -> Result<Self, GaError> {
        let err = |field, value: f64, rule| GaError::InvalidGene {
            index,
            field,
            value: value.to_string(),
            rule,
        };
        if !lo.is_finite() {
            return Err(err("lo", lo, "bounds must be finite"));
        }
        if !hi.is_finite() {
            return Err(err("hi", hi, "bounds must be finite"));
        }
        if lo >= hi {
            return Err(err("lo", lo, "lo must be less than hi"));
        }
        if !(hi - lo).is_finite() {
            return Err(err("hi", hi, "hi - lo must be finite"));
        }
        Ok(Self { lo, hi })
    }

    /// Lower end.
    #[must_use]
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper end.
    #[must_use]
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// `hi - lo`.
    #[must_use]
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// The point at fraction `t` of the way from `lo` to `hi`, clamped inside.
    #[must_use]
    pub fn lerp(&self, t: f64) -> f64 {
        (self.lo * (1.0 - t) + self.hi * t).clamp(self.lo, self.hi)
    }

    /// `x` clamped into the interval (NaN goes to `lo`, so a bad value cannot
    /// leak out of an operator).
    #[must_use]
    pub fn clamp(&self, x: f64) -> f64 {
        if x.is_nan() {
            self.lo
        } else {
            x.clamp(self.lo, self.hi)
        }
    }

    /// Whether `x` lies in `[lo, hi]`.
    #[must_use]
    pub fn contains(&self, x: f64) -> bool {
        (self.lo..=self.hi).contains(&x)
    }
}
