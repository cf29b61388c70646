//! Linguistic variables: a named range with named terms.

use crate::defuzzifier::Defuzzifier;
use crate::error::{FuzzyError, Result};
use crate::membership::Term;
use crate::norm::SNorm;
use serde::{Deserialize, Serialize};

/// An input of the engine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text, kept for round trips.
    pub description: String,
    /// Disabled inputs are kept but their terms never fire.
    pub enabled: bool,
    /// Lower end of the range.
    pub min: f64,
    /// Upper end of the range.
    pub max: f64,
    /// Clamp values to `[min, max]` before fuzzification (fuzzylite `lock-range`).
    pub lock_range: bool,
    /// Terms in file order.
    pub terms: Vec<Term>,
}

impl InputVariable {
    /// An enabled input with no range lock.
    pub fn new(name: impl Into<String>, min: f64, max: f64, terms: Vec<Term>) -> Self {
        InputVariable {
            name: name.into(),
            description: String::new(),
            enabled: true,
            min,
            max,
            lock_range: false,
            terms,
        }
    }

    /// Index of the term called `name`.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    pub(crate) fn validate(&self) -> Result<()> {
        validate_common(&self.name, self.min, self.max, &self.terms)
    }
}

/// Largest sampling resolution of an output: an evaluation samples the aggregate at
/// `resolution + 1` points, so 10^6 already costs milliseconds per evaluation (the centroid's
/// error falls as 1/resolution^2; the default 1000 is far below any visible error).
pub const MAX_RESOLUTION: usize = 1_000_000;

/// An output of the engine, with how its fuzzy set is aggregated and defuzzified.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text, kept for round trips.
    pub description: String,
    /// Disabled outputs always report their default and `fired == false`.
    pub enabled: bool,
    /// Lower end of the range (the universe of defuzzification).
    pub min: f64,
    /// Upper end of the range.
    pub max: f64,
    /// Clamp the crisp value to `[min, max]` (fuzzylite `lock-range`).
    pub lock_range: bool,
    /// How implied terms are combined.
    pub aggregation: SNorm,
    /// How the aggregate becomes a number.
    pub defuzzifier: Defuzzifier,
    /// Number of intervals used when the aggregate is not piecewise linear
    /// (Gaussian terms, `AlgebraicSum` aggregation); ignored otherwise.
    pub resolution: usize,
    /// Value reported when no rule fires (finite).
    pub default: f64,
    /// Terms in file order.
    pub terms: Vec<Term>,
}

impl OutputVariable {
    /// An enabled output with Maximum aggregation, Centroid, default `(min+max)/2`
    /// and a sampling resolution of 1000 for non-linear aggregates.
    pub fn new(name: impl Into<String>, min: f64, max: f64, terms: Vec<Term>) -> Self {
        OutputVariable {
            name: name.into(),
            description: String::new(),
            enabled: true,
            min,
            max,
            lock_range: false,
            aggregation: SNorm::Maximum,
            defuzzifier: Defuzzifier::Centroid,
            resolution: 1000,
            default: 0.5 * (min + max),
            terms,
        }
    }

    /// Index of the term called `name`.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    pub(crate) fn validate(&self) -> Result<()> {
        validate_common(&self.name, self.min, self.max, &self.terms)?;
        if !self.default.is_finite() {
            return Err(FuzzyError::InvalidVariable {
                variable: self.name.clone(),
                reason: format!("default must be finite, got {}", self.default),
            });
        }
        if !(2..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(FuzzyError::InvalidVariable {
                variable: self.name.clone(),
                reason: format!(
                    "resolution must be in [2, {MAX_RESOLUTION}], got {}",
                    self.resolution
                ),
            });
        }
        Ok(())
    }
}

fn validate_common(name: &str, min: f64, max: f64, terms: &[Term]) -> Result<()> {
    let bad = |reason: String| FuzzyError::InvalidVariable {
        variable: name.to_string(),
        reason,
    };
    if !is_identifier(name) {
        return Err(bad(
            "name must be letters, digits or '_' and start with a letter or '_'".into(),
        ));
    }
    if !(min.is_finite() && max.is_finite() && min < max) {
        return Err(bad(format!(
            "range needs finite min < max, got {min} {max}"
        )));
    }
    for (i, t) in terms.iter().enumerate() {
        if !is_identifier(&t.name) {
            return Err(bad(format!("term name `{}` is not an identifier", t.name)));
        }
        if terms[..i].iter().any(|o| o.name == t.name) {
            return Err(bad(format!("duplicate term `{}`", t.name)));
        }
        t.membership
            .validate()
            .map_err(|reason| FuzzyError::InvalidMembership {
                term: t.name.clone(),
                reason,
            })?;
    }
    Ok(())
}

/// Names must survive both FLL and FCL, so they are plain identifiers.
pub(crate) fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return false,
    }
    chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
