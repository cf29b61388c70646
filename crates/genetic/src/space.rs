//! Search spaces: what a genome is and how the operators act on it.
//!
//! The engine is written once against [`SearchSpace`]; [`BinarySpace`] (bit
//! vectors, the paper's path GA) and [`RealSpace`] (bounded `Vec<f64>`, the
//! controller tuning) are the two provided. A user can implement the trait for a
//! custom encoding (permutations, trees) and reuse the engine unchanged.

use rand::rngs::ChaCha8Rng;
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::binary::{BinaryLayout, Value};
use crate::crossover::{blx_alpha, one_point, two_point, uniform, BinaryCrossover};
use crate::error::GaError;
use crate::mutation::{bit_flip, gaussian};
use crate::real::Bounds;

/// A genome representation and its variation operators.
///
/// All randomness comes from the engine's single generator, passed in; an
/// implementation must draw from it in an order that depends only on its inputs,
/// so runs are reproducible from the seed.
pub trait SearchSpace: Sync {
    /// The genome type.
    type Genome: Clone + Send + Sync;

    /// A uniformly random genome, for the initial population.
    fn random_genome(&self, rng: &mut ChaCha8Rng) -> Self::Genome;

    /// Two children of two parents.
    fn crossover(
        &self,
        a: &Self::Genome,
        b: &Self::Genome,
        rng: &mut ChaCha8Rng,
    ) -> Result<(Self::Genome, Self::Genome), GaError>;

    /// Mutates in place; `rate` is the per-position probability from
    /// [`crate::GaConfig::mutation_rate`].
    fn mutate(
        &self,
        genome: &mut Self::Genome,
        rate: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<(), GaError>;

    /// Whether a user-supplied genome (an initial seed) belongs to the space.
    fn check(&self, genome: &Self::Genome) -> Result<(), GaError>;
}

/// Bit-vector genomes laid out by a [`BinaryLayout`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BinarySpace {
    layout: BinaryLayout,
    crossover: BinaryCrossover,
}

impl BinarySpace {
    /// A space over `layout` using `crossover`.
    #[must_use]
    pub fn new(layout: BinaryLayout, crossover: BinaryCrossover) -> Self {
        Self { layout, crossover }
    }

    /// The layout.
    #[must_use]
    pub fn layout(&self) -> &BinaryLayout {
        &self.layout
    }

    /// The crossover operator.
    #[must_use]
    pub fn crossover_kind(&self) -> BinaryCrossover {
        self.crossover
    }

    /// Decodes a genome field by field (see [`BinaryLayout::decode`]).
    pub fn decode(&self, genome: &[bool]) -> Result<Vec<Value>, GaError> {
        self.layout.decode(genome)
    }
}

impl SearchSpace for BinarySpace {
    type Genome = Vec<bool>;

    fn random_genome(&self, rng: &mut ChaCha8Rng) -> Vec<bool> {
        (0..self.layout.len_bits())
            .map(|_| rng.random_bool(0.5))
            .collect()
    }

    fn crossover(
        &self,
        a: &Vec<bool>,
        b: &Vec<bool>,
        rng: &mut ChaCha8Rng,
    ) -> Result<(Vec<bool>, Vec<bool>), GaError> {
        match self.crossover {
            BinaryCrossover::OnePoint => one_point(a, b, rng),
            BinaryCrossover::TwoPoint => two_point(a, b, rng),
            BinaryCrossover::Uniform => uniform(a, b, rng),
        }
    }

    fn mutate(
        &self,
        genome: &mut Vec<bool>,
        rate: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<(), GaError> {
        bit_flip(genome, rate, rng).map(|_| ())
    }

    fn check(&self, genome: &Vec<bool>) -> Result<(), GaError> {
        if genome.len() == self.layout.len_bits() {
            Ok(())
        } else {
            Err(GaError::LengthMismatch {
                what: "binary genome",
                expected: self.layout.len_bits(),
                got: genome.len(),
            })
        }
    }
}

/// Real-coded genomes: one `f64` per gene, each inside its [`Bounds`]; BLX-alpha
/// crossover and Gaussian mutation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RealSpace {
    bounds: Vec<Bounds>,
    sigma: Vec<f64>,
    alpha: f64,
}

impl RealSpace {
    /// A space over `bounds` with alpha = 0.5 and sigma = 10 % of each gene's
    /// width: large enough to escape a basin in a few steps, small enough to
    /// refine near the end.
    ///
    /// ```
    /// use genetic::{Bounds, RealSpace};
    /// let space = RealSpace::new(vec![Bounds::new(0.0, 10.0)?; 2])?;
    /// assert_eq!(space.sigma(), &[1.0, 1.0]);
    /// assert!(RealSpace::new(vec![]).is_err());
    /// # Ok::<(), genetic::GaError>(())
    /// ```
    pub fn new(bounds: Vec<Bounds>) -> Result<Self, GaError> {
        if bounds.is_empty() {
            return Err(GaError::InvalidParameter {
                field: "bounds",
                value: "[]".into(),
                rule: "a real-coded space needs at least one gene",
            });
        }
        let sigma = bounds.iter().map(|b| 0.1 * b.width()).collect();
        Ok(Self {
            bounds,
            sigma,
            alpha: 0.5,
        })
    }

    /// Replaces the per-gene mutation standard deviations.
    pub fn with_sigma(mut self, sigma: Vec<f64>) -> Result<Self, GaError> {
        if sigma.len() != self.bounds.len() {
            return Err(GaError::LengthMismatch {
                what: "sigma (one per gene)",
                expected: self.bounds.len(),
                got: sigma.len(),
            });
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
        self.sigma = sigma;
        Ok(self)
    }

    /// Replaces the BLX alpha (finite, >= 0).
    pub fn with_alpha(mut self, alpha: f64) -> Result<Self, GaError> {
        if !(alpha.is_finite() && alpha >= 0.0) {
            return Err(GaError::InvalidParameter {
                field: "alpha",
                value: alpha.to_string(),
                rule: "BLX alpha must be finite and >= 0",
            });
        }
        self.alpha = alpha;
        Ok(self)
    }

    /// Per-gene bounds.
    #[must_use]
    pub fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    /// Per-gene mutation standard deviations.
    #[must_use]
    pub fn sigma(&self) -> &[f64] {
        &self.sigma
    }

    /// BLX alpha.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
}

impl SearchSpace for RealSpace {
    type Genome = Vec<f64>;

    fn random_genome(&self, rng: &mut ChaCha8Rng) -> Vec<f64> {
        self.bounds
            .iter()
            .map(|b| b.lerp(rng.random::<f64>()))
            .collect()
    }

    fn crossover(
        &self,
        a: &Vec<f64>,
        b: &Vec<f64>,
        rng: &mut ChaCha8Rng,
    ) -> Result<(Vec<f64>, Vec<f64>), GaError> {
        blx_alpha(a, b, self.alpha, &self.bounds, rng)
    }

    fn mutate(
        &self,
        genome: &mut Vec<f64>,
        rate: f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<(), GaError> {
        gaussian(genome, &self.sigma, &self.bounds, rate, rng).map(|_| ())
    }

    fn check(&self, genome: &Vec<f64>) -> Result<(), GaError> {
        if genome.len() != self.bounds.len() {
            return Err(GaError::LengthMismatch {
                what: "real genome",
                expected: self.bounds.len(),
                got: genome.len(),
            });
        }
        match genome
            .iter()
            .zip(&self.bounds)
            .position(|(x, b)| !b.contains(*x))
        {
            Some(index) => Err(GaError::InvalidGene {
                index,
                field: "value",
                value: genome.get(index).map_or_else(String::new, f64::to_string),
                rule: "a gene must lie inside its bounds",
            }),
            None => Ok(()),
        }
    }
}
