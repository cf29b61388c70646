//! A set of rules sharing the same operators.

use crate::error::Result;
use crate::norm::{SNorm, TNorm};
use crate::rule::Rule;
use crate::variable::{InputVariable, OutputVariable};
use serde::{Deserialize, Serialize};

/// Rules evaluated with one conjunction, disjunction and implication.
///
/// `conjunction`/`disjunction` may be `None` (fuzzylite `none`) when no rule uses
/// AND/OR; [`crate::Engine::new`] refuses a rule that needs a missing operator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleBlock {
    /// Block name.
    pub name: String,
    /// Free text, kept for round trips.
    pub description: String,
    /// Disabled blocks are kept but never fire.
    pub enabled: bool,
    /// AND operator.
    pub conjunction: Option<TNorm>,
    /// OR operator.
    pub disjunction: Option<SNorm>,
    /// Mamdani implication: how the firing degree shapes the consequent term.
    pub implication: TNorm,
    /// The rules, in order.
    pub rules: Vec<Rule>,
}

impl RuleBlock {
    /// A Mamdani block with AND = min, OR = max, implication = min.
    pub fn mamdani(name: impl Into<String>, rules: Vec<Rule>) -> Self {
        RuleBlock {
            name: name.into(),
            description: String::new(),
            enabled: true,
            conjunction: Some(TNorm::Minimum),
            disjunction: Some(SNorm::Maximum),
            implication: TNorm::Minimum,
            rules,
        }
    }

    /// Parses each rule text (see [`Rule::parse`]) into a Mamdani min/max/min block.
    pub fn parse_mamdani(
        name: impl Into<String>,
        rules: &[&str],
        inputs: &[InputVariable],
        outputs: &[OutputVariable],
    ) -> Result<Self> {
        let rules = rules
            .iter()
            .map(|r| Rule::parse(r, inputs, outputs))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self::mamdani(name, rules))
    }
}
