//! Typed errors of the engine.
//!
//! Every rule the engine enforces on user input has its own variant, so a caller
//! can match on the kind of mistake and a message can name the field, the value
//! and the broken rule.

use thiserror::Error;

/// Everything that can go wrong when configuring or running a GA.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GaError {
    /// A field of [`crate::GaConfig`] (or of an operator's parameters) broke a rule.
    #[error("parameter `{field}` = {value}: {rule}")]
    InvalidParameter {
        /// Name of the offending field.
        field: &'static str,
        /// The rejected value, formatted.
        value: String,
        /// The rule it broke.
        rule: &'static str,
    },
    /// One field of a binary layout or one gene of a real-coded space is malformed.
    #[error("gene {index}: `{field}` = {value}: {rule}")]
    InvalidGene {
        /// Position of the field or gene.
        index: usize,
        /// Name of the offending property (`bits`, `lo`, `hi`, `sigma`, ...).
        field: &'static str,
        /// The rejected value, formatted.
        value: String,
        /// The rule it broke.
        rule: &'static str,
    },
    /// Two sequences that must have the same length do not.
    #[error("{what}: expected length {expected}, got {got}")]
    LengthMismatch {
        /// What was being compared.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length supplied.
        got: usize,
    },
    /// A crossover cut point lies outside the chromosome.
    #[error("cut point {cut} outside 0..={len}")]
    CutOutOfRange {
        /// The cut supplied.
        cut: usize,
        /// The chromosome length.
        len: usize,
    },
    /// A selection was asked to choose from nothing.
    #[error("cannot select from an empty population")]
    EmptyPopulation,
    /// A fitness value was negative, NaN or infinite.
    #[error("fitness of individual {index} in generation {generation} is {value}: it must be finite and >= 0")]
    InvalidFitness {
        /// Generation in which it was produced (0 for stand-alone selection).
        generation: usize,
        /// Index of the individual in the population.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// The population-level scoring closure returned the wrong number of values.
    #[error("score function returned {got} fitness values for a population of {expected}")]
    ScoreLength {
        /// Population size.
        expected: usize,
        /// Number of values returned.
        got: usize,
    },
}
