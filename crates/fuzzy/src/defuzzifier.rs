//! The ways an aggregated fuzzy set becomes one crisp number.

use serde::{Deserialize, Serialize};

/// Defuzzification method of an output variable.
///
/// Maxima are located on the aggregate itself (exactly for piecewise-linear
/// aggregates), with a relative tolerance of 1e-9 of the maximum, so that a
/// plateau produced by clipping is recognised as one plateau.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Defuzzifier {
    /// Centre of gravity `∫x mu / ∫mu` (fuzzylite `Centroid`, FCL `COG`).
    Centroid,
    /// The abscissa that splits the area in two halves (fuzzylite `Bisector`, FCL `COA`).
    Bisector,
    /// Midpoint of the smallest and largest maximiser, as fuzzylite defines it
    /// (fuzzylite `MeanOfMaximum`, FCL `MM`).
    MeanOfMaximum,
    /// Smallest maximiser (fuzzylite `SmallestOfMaximum`, FCL `LM`).
    SmallestOfMaximum,
    /// Largest maximiser (fuzzylite `LargestOfMaximum`, FCL `RM`).
    LargestOfMaximum,
}

impl Defuzzifier {
    const ALL: [Defuzzifier; 5] = [
        Defuzzifier::Centroid,
        Defuzzifier::Bisector,
        Defuzzifier::MeanOfMaximum,
        Defuzzifier::SmallestOfMaximum,
        Defuzzifier::LargestOfMaximum,
    ];

    /// fuzzylite class name.
    pub fn fll_name(self) -> &'static str {
        match self {
            Defuzzifier::Centroid => "Centroid",
            Defuzzifier::Bisector => "Bisector",
            Defuzzifier::MeanOfMaximum => "MeanOfMaximum",
            Defuzzifier::SmallestOfMaximum => "SmallestOfMaximum",
            Defuzzifier::LargestOfMaximum => "LargestOfMaximum",
        }
    }

    /// Parses a fuzzylite class name.
    pub fn from_fll_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|d| d.fll_name() == s)
    }

    /// IEC 61131-7 METHOD keyword.
    pub fn fcl_name(self) -> &'static str {
        match self {
            Defuzzifier::Centroid => "COG",
            Defuzzifier::Bisector => "COA",
            Defuzzifier::MeanOfMaximum => "MM",
            Defuzzifier::SmallestOfMaximum => "LM",
            Defuzzifier::LargestOfMaximum => "RM",
        }
    }

    /// Parses an IEC 61131-7 METHOD keyword (case-insensitive).
    pub fn from_fcl_name(s: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|d| d.fcl_name().eq_ignore_ascii_case(s))
    }
}
