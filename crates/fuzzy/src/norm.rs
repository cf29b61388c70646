//! Triangular norms (AND, implication) and conorms (OR, aggregation).

use serde::{Deserialize, Serialize};

/// A t-norm: fuzzy AND, also used as the Mamdani implication operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TNorm {
    /// `min(a, b)` (fuzzylite `Minimum`, FCL `MIN`).
    Minimum,
    /// `a * b` (fuzzylite `AlgebraicProduct`, FCL `PROD`).
    AlgebraicProduct,
    /// `max(0, a + b - 1)` (fuzzylite `BoundedDifference`, FCL `BDIF`).
    BoundedDifference,
}

impl TNorm {
    /// Applies the norm.
    ///
    /// ```
    /// use fuzzy::TNorm;
    /// assert_eq!(TNorm::Minimum.apply(0.3, 0.6), 0.3);
    /// assert!((TNorm::AlgebraicProduct.apply(0.5, 0.6) - 0.3).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
        }
    }

    /// fuzzylite class name.
    pub fn fll_name(self) -> &'static str {
        match self {
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
            TNorm::BoundedDifference => "BoundedDifference",
        }
    }

    /// Parses a fuzzylite class name.
    pub fn from_fll_name(s: &str) -> Option<Self> {
        [
            TNorm::Minimum,
            TNorm::AlgebraicProduct,
            TNorm::BoundedDifference,
        ]
        .into_iter()
        .find(|t| t.fll_name() == s)
    }

    /// IEC 61131-7 keyword.
    pub fn fcl_name(self) -> &'static str {
        match self {
            TNorm::Minimum => "MIN",
            TNorm::AlgebraicProduct => "PROD",
            TNorm::BoundedDifference => "BDIF",
        }
    }

    /// Parses an IEC 61131-7 keyword (case-insensitive).
    pub fn from_fcl_name(s: &str) -> Option<Self> {
        [
            TNorm::Minimum,
            TNorm::AlgebraicProduct,
            TNorm::BoundedDifference,
        ]
        .into_iter()
        .find(|t| t.fcl_name().eq_ignore_ascii_case(s))
    }
}

/// An s-norm (or sum): fuzzy OR, also the aggregation of implied rule outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SNorm {
    /// `max(a, b)` (fuzzylite `Maximum`, FCL `MAX`).
    Maximum,
    /// Probabilistic sum `a + b - a b` (fuzzylite `AlgebraicSum`, FCL `ASUM`).
    AlgebraicSum,
    /// `min(1, a + b)` (fuzzylite `BoundedSum`, FCL `BSUM`).
    BoundedSum,
    /// `a + b`, not an s-norm but a common aggregation (fuzzylite `UnboundedSum`,
    /// FCL `SUM`); the aggregate may exceed one, which the centroid tolerates.
    UnboundedSum,
}

impl SNorm {
    /// Applies the norm.
    ///
    /// ```
    /// use fuzzy::SNorm;
    /// assert_eq!(SNorm::Maximum.apply(0.3, 0.6), 0.6);
    /// assert!((SNorm::AlgebraicSum.apply(0.5, 0.5) - 0.75).abs() < 1e-15);
    /// assert_eq!(SNorm::BoundedSum.apply(0.7, 0.6), 1.0);
    /// ```
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::UnboundedSum => a + b,
        }
    }

    /// fuzzylite class name.
    pub fn fll_name(self) -> &'static str {
        match self {
            SNorm::Maximum => "Maximum",
            SNorm::AlgebraicSum => "AlgebraicSum",
            SNorm::BoundedSum => "BoundedSum",
            SNorm::UnboundedSum => "UnboundedSum",
        }
    }

    /// Parses a fuzzylite class name.
    pub fn from_fll_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.fll_name() == s)
    }

    /// IEC 61131-7 keyword.
    pub fn fcl_name(self) -> &'static str {
        match self {
            SNorm::Maximum => "MAX",
            SNorm::AlgebraicSum => "ASUM",
            SNorm::BoundedSum => "BSUM",
            SNorm::UnboundedSum => "SUM",
        }
    }

    /// Parses an IEC 61131-7 keyword (case-insensitive).
    pub fn from_fcl_name(s: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|t| t.fcl_name().eq_ignore_ascii_case(s))
    }

    const ALL: [SNorm; 4] = [
        SNorm::Maximum,
        SNorm::AlgebraicSum,
        SNorm::BoundedSum,
        SNorm::UnboundedSum,
    ];
}
