//! # fuzzy
//!
//! A general Mamdani fuzzy inference engine: membership functions, rule bases
//! with AND/OR/NOT, several t-norms and s-norms, defuzzifiers with an exact
//! centroid on piecewise-linear aggregates, allocation-free evaluation, and
//! import/export of the fuzzylite FLL and IEC 61131-7 FCL formats, so that a
//! controller built here can be checked in other tools.
#![warn(missing_docs)]

pub mod aggregate;
pub mod defuzzifier;
pub mod engine;
pub mod error;
pub mod fcl;
pub mod fll;
pub mod membership;
pub mod norm;
pub mod rule;
pub mod rule_block;
pub mod variable;

pub use defuzzifier::Defuzzifier;
pub use engine::{Engine, Outcome};
pub use error::{FuzzyError, Result};
pub use membership::{Membership, Term};
pub use norm::{SNorm, TNorm};
pub use rule::{Antecedent, Consequent, Dialect, Rule};
pub use rule_block::RuleBlock;
pub use variable::{InputVariable, OutputVariable, MAX_RESOLUTION};
