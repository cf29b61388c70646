//! What can go wrong while tuning: a genome or an option out of range, or the controller
//! refusing a definition or a run.

use crate::control::ControllerError;
use genetic::GaError;

/// What can go wrong while tuning.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuningError {
    /// The controller refused a definition or a run.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The fuzzy engine refused the tuned terms.
    #[error(transparent)]
    Fuzzy(#[from] fuzzy::FuzzyError),
    /// The GA refused its configuration.
    #[error(transparent)]
    Ga(#[from] GaError),
    /// The controller lacks a variable or term the chromosome codes.
    #[error("controller layout: {0}")]
    Layout(String),
    /// A parameter is out of its domain.
    #[error("invalid {field} = {value}: {rule}")]
    Invalid {
        /// Field name.
        field: &'static str,
        /// The value given.
        value: String,
        /// The rule it broke.
        rule: &'static str,
    },
}
