//! Typed errors: every failure names what was wrong and, for files, the line.

use thiserror::Error;

/// Everything that can go wrong while building, parsing or evaluating an engine.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FuzzyError {
    /// A file (FLL or FCL) could not be read; `line` is 1-based.
    #[error("line {line}: {message}")]
    Parse {
        /// 1-based line of the offending token.
        line: usize,
        /// What was expected and what was found, naming the token or value.
        message: String,
    },
    /// A membership function's parameters break its shape rules.
    #[error("term `{term}`: {reason}")]
    InvalidMembership {
        /// Name of the term (or the shape if it has no name yet).
        term: String,
        /// The broken rule, with the value.
        reason: String,
    },
    /// A variable is inconsistent (range, duplicate names, no terms...).
    #[error("variable `{variable}`: {reason}")]
    InvalidVariable {
        /// Name of the variable.
        variable: String,
        /// The broken rule, with the value.
        reason: String,
    },
    /// A rule refers to something that does not exist or uses a missing operator.
    #[error("rule `{rule}`: {reason}")]
    InvalidRule {
        /// The rule text (or a description of it).
        rule: String,
        /// The broken rule, with the token.
        reason: String,
    },
    /// `evaluate` was called with the wrong number of inputs.
    #[error("expected {expected} input values, got {got}")]
    InputCount {
        /// Number of input variables of the engine.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// An input value is NaN or infinite.
    #[error("input `{variable}` is not finite: {value}")]
    NonFiniteInput {
        /// Name of the input variable.
        variable: String,
        /// The value given.
        value: f64,
    },
    /// A lookup by index or name found nothing.
    #[error("no {what} `{name}`")]
    NotFound {
        /// Kind of thing looked up ("input variable", "term", ...).
        what: &'static str,
        /// The name or index looked up.
        name: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, FuzzyError>;
