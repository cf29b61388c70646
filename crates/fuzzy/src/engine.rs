//! The inference engine: fuzzify, fire rules, aggregate, defuzzify.

use crate::aggregate::{self, Activation, DefuzzScratch};
use crate::error::{FuzzyError, Result};
use crate::norm::{SNorm, TNorm};
use crate::rule::{Antecedent, Dialect};
use crate::rule_block::RuleBlock;
use crate::variable::{InputVariable, OutputVariable};
use serde::{Deserialize, Serialize};

/// The crisp result for one output variable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Defuzzified value, or the variable's default when nothing fired.
    pub value: f64,
    /// False when no rule concluded anything about this output (value = default).
    pub fired: bool,
}

/// A Mamdani fuzzy inference engine with preallocated scratch space.
///
/// [`Engine::evaluate`] takes `&mut self` because it writes into buffers sized
/// at construction; it performs no heap allocation.
///
/// ```
/// use fuzzy::{Engine, InputVariable, OutputVariable, RuleBlock, Term, Membership};
/// let tri = |a, b, c| Membership::Triangle { a, b, c };
/// let x = InputVariable::new("x", 0.0, 1.0, vec![
///     Term::new("lo", tri(0.0, 0.0, 1.0)), Term::new("hi", tri(0.0, 1.0, 1.0))]);
/// let y = OutputVariable::new("y", 0.0, 1.0, vec![
///     Term::new("lo", tri(0.0, 0.0, 1.0)), Term::new("hi", tri(0.0, 1.0, 1.0))]);
/// let block = RuleBlock::parse_mamdani("r", &["if x is lo then y is lo",
///     "if x is hi then y is hi"], &[x.clone()], &[y.clone()]).unwrap();
/// let mut e = Engine::new("demo", vec![x], vec![y], vec![block]).unwrap();
/// // x = 1: only `hi` fires fully, the centroid of the right triangle is 2/3.
/// let out = e.evaluate(&[1.0]).unwrap()[0];
/// assert!(out.fired && (out.value - 2.0 / 3.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Engine {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    blocks: Vec<RuleBlock>,
    offsets: Vec<usize>,
    /// Conjunction-only rules, listed under the mu index of their first leaf, so
    /// that only rules whose first leaf is non-zero are looked at.
    by_first_leaf: Vec<Vec<FlatRule>>,
    /// Rules with OR/NOT, evaluated on their tree (block, rule).
    tree_rules: Vec<(usize, usize)>,
    /// Consequents (output, term) of the flat rules.
    flat_cons: Vec<(usize, usize)>,
    /// Per output: whether its aggregation is Maximum (activations merge by term).
    merge: Vec<bool>,
    scratch: Scratch,
}

/// A conjunction-only rule of an enabled block with at most `MAX_FLAT` leaves,
/// copied into one compact record (operators, weight, leaf indices, and its
/// consequents as a range of `flat_cons`). Flattening and the first-leaf index
/// matter for speed: walking every rule's tree was most of the evaluation time
/// of a 7x7 rule base.
#[derive(Debug, Clone, Copy)]
struct FlatRule {
    leaves: [usize; MAX_FLAT],
    n: usize,
    conj: TNorm,
    implication: TNorm,
    weight: f64,
    cons_start: usize,
    cons_len: usize,
}

const MAX_FLAT: usize = 4;

#[derive(Debug, Clone, Default)]
struct Scratch {
    mu: Vec<f64>,
    acts: Vec<Vec<Activation>>,
    defuzz: DefuzzScratch,
    outcomes: Vec<Outcome>,
}

impl PartialEq for Engine {
    /// Engines are equal when their definitions are (scratch space is ignored).
    fn eq(&self, o: &Self) -> bool {
        self.name == o.name
            && self.description == o.description
            && self.inputs == o.inputs
            && self.outputs == o.outputs
            && self.blocks == o.blocks
    }
}

impl Engine {
    /// Validates the definition and sizes the scratch space.
    pub fn new(
        name: impl Into<String>,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        rule_blocks: Vec<RuleBlock>,
    ) -> Result<Self> {
        let mut e = Engine {
            name: name.into(),
            description: String::new(),
            inputs,
            outputs,
            blocks: rule_blocks,
            offsets: Vec::new(),
            by_first_leaf: Vec::new(),
            tree_rules: Vec::new(),
            flat_cons: Vec::new(),
            merge: Vec::new(),
            scratch: Scratch::default(),
        };
        e.validate()?;
        e.resize();
        Ok(e)
    }

    /// Sets the free-text description (kept in FLL files).
    pub fn with_description(mut self, d: impl Into<String>) -> Self {
        self.description = d.into();
        self
    }

    fn validate(&self) -> Result<()> {
        for v in &self.inputs {
            v.validate()?;
        }
        for v in &self.outputs {
            v.validate()?;
        }
        let names: Vec<&str> = self
            .inputs
            .iter()
            .map(|v| v.name.as_str())
            .chain(self.outputs.iter().map(|v| v.name.as_str()))
            .collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(FuzzyError::InvalidVariable {
                    variable: n.to_string(),
                    reason: "name used twice".into(),
                });
            }
        }
        for b in &self.blocks {
            for r in &b.rules {
                let text = || r.to_text(&self.inputs, &self.outputs, Dialect::Fll);
                let bad = |reason: String| FuzzyError::InvalidRule {
                    rule: text(),
                    reason,
                };
                let mut ok = true;
                r.antecedent.for_each_leaf(&mut |i, t| {
                    ok &= self.inputs.get(i).is_some_and(|v| t < v.terms.len());
                });
                if !ok {
                    return Err(bad("refers to a missing input variable or term".into()));
                }
                if r.consequents.is_empty()
                    || !r.consequents.iter().all(|c| {
                        self.outputs
                            .get(c.output)
                            .is_some_and(|v| c.term < v.terms.len())
                    })
                {
                    return Err(bad("refers to a missing output variable or term".into()));
                }
                if !(0.0..=1.0).contains(&r.weight) {
                    return Err(bad(format!("weight {} is not in [0, 1]", r.weight)));
                }
                if r.antecedent.uses_and() && b.conjunction.is_none() {
                    return Err(bad(format!(
                        "uses AND but block `{}` has no conjunction",
                        b.name
                    )));
                }
                if r.antecedent.uses_or() && b.disjunction.is_none() {
                    return Err(bad(format!(
                        "uses OR but block `{}` has no disjunction",
                        b.name
                    )));
                }
            }
        }
        Ok(())
    }

    fn resize(&mut self) {
        self.offsets.clear();
        let mut n = 0;
        for v in &self.inputs {
            self.offsets.push(n);
            n += v.terms.len();
        }
        self.tree_rules.clear();
        self.flat_cons.clear();
        self.merge = self
            .outputs
            .iter()
            .map(|v| v.aggregation == SNorm::Maximum)
            .collect();
        self.by_first_leaf = vec![Vec::new(); n];
        let mut leaves = Vec::new();
        for (bi, b) in self.blocks.iter().enumerate() {
            if !b.enabled {
                continue;
            }
            for (ri, r) in b.rules.iter().enumerate() {
                leaves.clear();
                let flat = flatten(&r.antecedent, &self.offsets, &mut leaves)
                    && (1..=MAX_FLAT).contains(&leaves.len());
                match leaves.first() {
                    Some(&first) if flat && first < n => {
                        let mut fr = FlatRule {
                            leaves: [0; MAX_FLAT],
                            n: leaves.len(),
                            conj: b.conjunction.unwrap_or(TNorm::Minimum),
                            implication: b.implication,
                            weight: r.weight,
                            cons_start: self.flat_cons.len(),
                            cons_len: r.consequents.len(),
                        };
                        for (slot, &l) in fr.leaves.iter_mut().zip(&leaves) {
                            *slot = l;
                        }
                        self.flat_cons
                            .extend(r.consequents.iter().map(|c| (c.output, c.term)));
                        if let Some(list) = self.by_first_leaf.get_mut(first) {
                            list.push(fr);
                        }
                    }
                    _ => self.tree_rules.push((bi, ri)),
                }
            }
        }
        let mut acts = Vec::with_capacity(self.outputs.len());
        let (mut max_acts, mut max_kinks) = (0, 0);
        for (o, v) in self.outputs.iter().enumerate() {
            let refs: usize = self
                .blocks
                .iter()
                .flat_map(|b| &b.rules)
                .flat_map(|r| &r.consequents)
                .filter(|c| c.output == o)
                .count();
            let cap = if v.aggregation == SNorm::Maximum {
                refs.min(v.terms.len() * 3)
            } else {
                refs
            };
            let kinks = v
                .terms
                .iter()
                .map(|t| t.membership.kink_count())
                .max()
                .unwrap_or(0);
            max_acts = max_acts.max(cap);
            max_kinks = max_kinks.max(kinks * cap);
            acts.push(Vec::with_capacity(cap));
        }
        self.scratch = Scratch {
            mu: vec![0.0; n],
            acts,
            defuzz: DefuzzScratch::with_capacity(max_acts, max_kinks),
            outcomes: self
                .outputs
                .iter()
                .map(|v| Outcome {
                    value: v.default,
                    fired: false,
                })
                .collect(),
        };
    }

    /// Engine name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Free-text description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Input variables in order (the order of `evaluate`'s argument).
    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }

    /// Output variables in order (the order of `evaluate`'s result).
    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }

    /// Rule blocks in order.
    pub fn rule_blocks(&self) -> &[RuleBlock] {
        &self.blocks
    }

    /// Index of the input variable called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }

    /// Index of the output variable called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }

    /// Replaces the definition parts through a closure, then re-validates and
    /// re-sizes scratch; on error the engine is left unchanged.
    ///
    /// This is how a tuner (e.g. a GA moving membership parameters) edits terms.
    pub fn modify(
        &mut self,
        f: impl FnOnce(&mut Vec<InputVariable>, &mut Vec<OutputVariable>, &mut Vec<RuleBlock>),
    ) -> Result<()> {
        let mut copy = self.clone();
        f(&mut copy.inputs, &mut copy.outputs, &mut copy.blocks);
        copy.validate()?;
        copy.resize();
        *self = copy;
        Ok(())
    }

    /// Runs one inference. `inputs` follows [`Engine::inputs`]; the result follows
    /// [`Engine::outputs`]. No heap allocation happens here.
    pub fn evaluate(&mut self, inputs: &[f64]) -> Result<&[Outcome]> {
        if inputs.len() != self.inputs.len() {
            return Err(FuzzyError::InputCount {
                expected: self.inputs.len(),
                got: inputs.len(),
            });
        }
        let s = &mut self.scratch;
        for ((v, &x), &off) in self.inputs.iter().zip(inputs).zip(&self.offsets) {
            if !x.is_finite() {
                return Err(FuzzyError::NonFiniteInput {
                    variable: v.name.clone(),
                    value: x,
                });
            }
            let x = if v.lock_range {
                x.clamp(v.min, v.max)
            } else {
                x
            };
            for (j, t) in v.terms.iter().enumerate() {
                if let Some(m) = s.mu.get_mut(off + j) {
                    *m = if v.enabled { t.membership.eval(x) } else { 0.0 };
                }
            }
        }
        for a in &mut s.acts {
            a.clear();
        }
        for (list, &m0) in self.by_first_leaf.iter().zip(&s.mu) {
            if m0 <= 0.0 {
                continue;
            }
            for fr in list {
                let mut deg = 1.0;
                for &li in fr.leaves.iter().take(fr.n) {
                    // Every t-norm has T(0, x) = 0: stop at the first zero.
                    let m = s.mu.get(li).copied().unwrap_or(0.0);
                    if m <= 0.0 {
                        deg = 0.0;
                        break;
                    }
                    deg = fr.conj.apply(deg, m);
                }
                let deg = deg * fr.weight;
                if deg <= 0.0 {
                    continue;
                }
                let cons = self
                    .flat_cons
                    .get(fr.cons_start..fr.cons_start + fr.cons_len)
                    .unwrap_or(&[]);
                for &(o, t) in cons {
                    let merge = self.merge.get(o).copied().unwrap_or(false);
                    if let Some(list) = s.acts.get_mut(o) {
                        push_activation(list, merge, t, deg, fr.implication);
                    }
                }
            }
        }
        for &(bi, ri) in &self.tree_rules {
            let Some(b) = self.blocks.get(bi).filter(|b| b.enabled) else {
                continue;
            };
            let conj = b.conjunction.unwrap_or(TNorm::Minimum);
            let disj = b.disjunction.unwrap_or(SNorm::Maximum);
            if let Some(r) = b.rules.get(ri) {
                let deg = fire(&r.antecedent, &s.mu, &self.offsets, conj, disj);
                activate(&mut s.acts, &self.merge, b, r, deg);
            }
        }
        for ((v, acts), out) in self.outputs.iter().zip(&s.acts).zip(&mut s.outcomes) {
            *out = if !v.enabled || acts.is_empty() {
                Outcome {
                    value: v.default,
                    fired: false,
                }
            } else {
                let value = aggregate::defuzzify(v, acts, &mut s.defuzz).unwrap_or(v.default);
                Outcome {
                    value: if v.lock_range {
                        value.clamp(v.min, v.max)
                    } else {
                        value
                    },
                    fired: true,
                }
            };
        }
        Ok(&s.outcomes)
    }

    /// Degree of the aggregated output set of output `output` at `x`, for the
    /// activations of the last [`Engine::evaluate`] call (for plots and checks).
    pub fn aggregate_at(&self, output: usize, x: f64) -> f64 {
        match (self.outputs.get(output), self.scratch.acts.get(output)) {
            (Some(v), Some(a)) => aggregate::aggregate_at(v, a, x),
            _ => 0.0,
        }
    }
}

/// Records the conclusions of tree rule `r` of block `b` fired to `fired` (before weight).
fn activate(
    acts: &mut [Vec<Activation>],
    merge: &[bool],
    b: &RuleBlock,
    r: &crate::rule::Rule,
    fired: f64,
) {
    let deg = r.weight * fired;
    if deg <= 0.0 {
        return;
    }
    for c in &r.consequents {
        let m = merge.get(c.output).copied().unwrap_or(false);
        if let Some(list) = acts.get_mut(c.output) {
            push_activation(list, m, c.term, deg, b.implication);
        }
    }
}

/// Adds one activation; with Maximum aggregation the same term (and implication)
/// keeps only its largest degree, which gives the same aggregate.
#[inline]
fn push_activation(
    list: &mut Vec<Activation>,
    merge: bool,
    term: usize,
    degree: f64,
    implication: TNorm,
) {
    if merge {
        if let Some(a) = list
            .iter_mut()
            .find(|a| a.term == term && a.implication == implication)
        {
            a.degree = a.degree.max(degree);
            return;
        }
    }
    list.push(Activation {
        term,
        degree,
        implication,
    });
}

/// Appends the mu indices of an AND-chain of leaves; false if the tree has OR/NOT.
fn flatten(e: &Antecedent, offsets: &[usize], out: &mut Vec<usize>) -> bool {
    match e {
        Antecedent::Is { input, term } => match offsets.get(*input) {
            Some(o) => {
                out.push(o + term);
                true
            }
            None => false,
        },
        Antecedent::And(l, r) => flatten(l, offsets, out) && flatten(r, offsets, out),
        Antecedent::Not(_) | Antecedent::Or(..) => false,
    }
}

fn fire(e: &Antecedent, mu: &[f64], offsets: &[usize], conj: TNorm, disj: SNorm) -> f64 {
    match e {
        Antecedent::Is { input, term } => offsets
            .get(*input)
            .and_then(|o| mu.get(o + term))
            .copied()
            .unwrap_or(0.0),
        Antecedent::Not(x) => 1.0 - fire(x, mu, offsets, conj, disj),
        Antecedent::And(l, r) => conj.apply(
            fire(l, mu, offsets, conj, disj),
            fire(r, mu, offsets, conj, disj),
        ),
        Antecedent::Or(l, r) => disj.apply(
            fire(l, mu, offsets, conj, disj),
            fire(r, mu, offsets, conj, disj),
        ),
    }
}
