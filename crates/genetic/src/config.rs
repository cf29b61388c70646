//! Engine configuration with the paper's defaults.

use serde::{Deserialize, Serialize};

use crate::error::GaError;
use crate::selection::Selection;

/// How the engine breeds and when it stops.
///
/// `generations` counts populations including the initial random one, so
/// `population = 20, generations = 50` evaluates the 20 initial individuals plus
/// 49 offspring generations of `20 - elitism` each (elites are not re-evaluated).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GaConfig {
    /// Individuals per generation (paper: 20).
    pub population: usize,
    /// Generation limit, initial population included (paper: 50).
    pub generations: usize,
    /// Best individuals copied unchanged into the next generation (paper: 1).
    pub elitism: usize,
    /// Probability that a selected pair is crossed (else copied). The paper gives
    /// none; 0.8 is the common textbook value.
    pub crossover_rate: f64,
    /// Per-position mutation probability: per bit for binary genomes, per gene for
    /// real ones. The paper gives none; 0.02 is about one flip per 50 bits.
    pub mutation_rate: f64,
    /// Parent selection (paper: roulette).
    pub selection: Selection,
    /// Stop as soon as a generation's best fitness reaches this value.
    pub target_fitness: Option<f64>,
    /// Stop when the generation's best fitness has not strictly exceeded the
    /// best seen so far for this many generations. With population-normalised
    /// scores the best fitness can fall as the population converges, so this
    /// then measures relative, not absolute, progress.
    pub stagnation: Option<usize>,
    /// Seed of the run: the same seed gives the same run, bit for bit.
    pub seed: u64,
    /// Stop after the first generation that ends past this much wall time, seconds. Off
    /// by default: a run it stops is reproducible only up to the generation it reached,
    /// which depends on the machine (the outcome says so by its stop reason).
    #[serde(default)]
    pub time_limit_s: Option<f64>,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 20,
            generations: 50,
            elitism: 1,
            crossover_rate: 0.8,
            mutation_rate: 0.02,
            selection: Selection::Roulette,
            target_fitness: None,
            stagnation: None,
            seed: 0,
            time_limit_s: None,
        }
    }
}

fn bad(field: &'static str, value: impl ToString, rule: &'static str) -> GaError {
    GaError::InvalidParameter {
        field,
        value: value.to_string(),
        rule,
    }
}

impl GaConfig {
    /// Checks every field.
    ///
    /// ```
    /// use genetic::{GaConfig, GaError};
    /// assert!(GaConfig::default().validate().is_ok());
    /// let bad = GaConfig { mutation_rate: 1.5, ..GaConfig::default() };
    /// assert!(matches!(bad.validate(), Err(GaError::InvalidParameter { field: "mutation_rate", .. })));
    /// ```
    pub fn validate(&self) -> Result<(), GaError> {
        if self.population == 0 {
            return Err(bad(
                "population",
                0,
                "the population needs at least one individual",
            ));
        }
        if self.generations == 0 {
            return Err(bad(
                "generations",
                0,
                "at least the initial generation must run",
            ));
        }
        if self.elitism > self.population {
            return Err(bad(
                "elitism",
                format!("{} (population = {})", self.elitism, self.population),
                "cannot keep more elites than the population holds",
            ));
        }
        if !(0.0..=1.0).contains(&self.crossover_rate) {
            return Err(bad(
                "crossover_rate",
                self.crossover_rate,
                "a rate must lie in [0, 1]",
            ));
        }
        if !(0.0..=1.0).contains(&self.mutation_rate) {
            return Err(bad(
                "mutation_rate",
                self.mutation_rate,
                "a rate must lie in [0, 1]",
            ));
        }
        if let Selection::Tournament { size: 0 } = self.selection {
            return Err(bad(
                "selection.size",
                0,
                "a tournament needs at least one contestant",
            ));
        }
        if let Some(t) = self.time_limit_s {
            if !(t.is_finite() && t > 0.0) {
                return Err(bad("time_limit_s", t, "must be finite and > 0"));
            }
        }
        if let Some(t) = self.target_fitness {
            if t.is_nan() {
                return Err(bad("target_fitness", t, "the target must not be NaN"));
            }
        }
        if self.stagnation == Some(0) {
            return Err(bad(
                "stagnation",
                0,
                "the stagnation window must be at least one generation",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_defaults() {
        let c = GaConfig::default();
        assert_eq!((c.population, c.generations, c.elitism), (20, 50, 1));
        assert_eq!(c.selection, Selection::Roulette);
    }

    #[test]
    fn every_rule_has_its_error() {
        let d = GaConfig::default();
        let cases: Vec<(GaConfig, &str)> = vec![
            (
                GaConfig {
                    population: 0,
                    ..d.clone()
                },
                "population",
            ),
            (
                GaConfig {
                    generations: 0,
                    ..d.clone()
                },
                "generations",
            ),
            (
                GaConfig {
                    elitism: 21,
                    ..d.clone()
                },
                "elitism",
            ),
            (
                GaConfig {
                    crossover_rate: -0.1,
                    ..d.clone()
                },
                "crossover_rate",
            ),
            (
                GaConfig {
                    crossover_rate: f64::NAN,
                    ..d.clone()
                },
                "crossover_rate",
            ),
            (
                GaConfig {
                    mutation_rate: 1.01,
                    ..d.clone()
                },
                "mutation_rate",
            ),
            (
                GaConfig {
                    selection: Selection::Tournament { size: 0 },
                    ..d.clone()
                },
                "selection.size",
            ),
            (
                GaConfig {
                    target_fitness: Some(f64::NAN),
                    ..d.clone()
                },
                "target_fitness",
            ),
            (
                GaConfig {
                    stagnation: Some(0),
                    ..d.clone()
                },
                "stagnation",
            ),
        ];
        for (cfg, name) in cases {
            match cfg.validate() {
                Err(GaError::InvalidParameter { field, .. }) => assert_eq!(field, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(GaConfig { elitism: 20, ..d }.validate().is_ok());
    }

    #[test]
    fn serde_fills_defaults() {
        let c: GaConfig = serde_json::from_str(r#"{"population": 30, "seed": 5}"#).unwrap();
        assert_eq!(
            c,
            GaConfig {
                population: 30,
                seed: 5,
                ..GaConfig::default()
            }
        );
    }
}
