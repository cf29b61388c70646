//! What a run returns: the best individual, why it stopped, and the history.

use serde::{Deserialize, Serialize};

/// Why a run ended. When several conditions hold in the same generation the
/// first in this order is reported: target, stagnation, generation limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// [`crate::GaConfig::target_fitness`] was reached.
    TargetReached,
    /// The best fitness did not improve for [`crate::GaConfig::stagnation`] generations.
    Stagnation,
    /// [`crate::GaConfig::generations`] generations ran.
    GenerationLimit,
    /// [`crate::GaConfig::time_limit_s`] passed.
    TimeLimit,
}

/// One evaluated member of a population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual<G, R> {
    /// The genome.
    pub genome: G,
    /// What the per-individual evaluation returned (for the plain API, the fitness).
    pub raw: R,
    /// Fitness as scored within its own generation.
    pub fitness: f64,
}

/// Statistics of one generation, for convergence plots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats<G, R> {
    /// 0 for the initial population.
    pub generation: usize,
    /// Highest fitness.
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Lowest fitness.
    pub worst: f64,
    /// Genome of the fittest individual (the lowest index on ties).
    pub best_genome: G,
    /// Raw evaluation of that individual (e.g. its D, N_g, sum |phi|).
    pub best_raw: R,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaOutcome<G, R> {
    /// The fittest individual of the final population.
    ///
    /// Not the best ever seen: with population-normalised scores (Eq. 11) fitness
    /// values of different generations are not comparable, while within the final
    /// population they are. With elitism >= 1 and a plain fitness the two agree.
    pub best: Individual<G, R>,
    /// Why the run stopped.
    pub stop: StopReason,
    /// Number of per-individual evaluations performed.
    pub evaluations: usize,
    /// One entry per generation, initial population first.
    pub history: Vec<GenerationStats<G, R>>,
    /// The final population, in population order.
    pub population: Vec<Individual<G, R>>,
}
