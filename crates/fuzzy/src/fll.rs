//! The fuzzylite Language (FLL): read and write engines.
//!
//! The subset written and read is what this crate can represent:
//!
//! ```text
//! Engine: name
//!   description: text
//! InputVariable: x
//!   description: text
//!   enabled: true
//!   range: 0 1
//!   lock-range: false
//!   term: lo Triangle 0 0 1          # also Trapezoid a b c d, Gaussian m s, Ramp s e,
//! OutputVariable: y                  #      Discrete x1 y1 x2 y2 ...
//!   enabled: true
//!   range: 0 1
//!   lock-range: false
//!   aggregation: Maximum             # AlgebraicSum, BoundedSum, UnboundedSum
//!   defuzzifier: Centroid 1000       # Bisector, MeanOfMaximum, SmallestOfMaximum,
//!   default: 0.5                     # LargestOfMaximum; the number is the sampling
//!   lock-previous: false             # resolution for curved aggregates
//!   term: ...
//! RuleBlock: r
//!   enabled: true
//!   conjunction: Minimum             # AlgebraicProduct, BoundedDifference, none
//!   disjunction: Maximum             # AlgebraicSum, BoundedSum, UnboundedSum, none
//!   implication: Minimum
//!   activation: General
//!   rule: if x is lo then y is lo
//! ```
//!
//! Not supported (refused with a line-numbered error): term heights (fuzzylite's
//! optional last term parameter), hedges other than `not` (`very`, `somewhat`...),
//! activation methods other than `General`, `lock-previous: true`, other term
//! shapes and norms. `#` starts a comment. Numbers are written with Rust's shortest round-trip
//! formatting, so write -> read gives back bit-identical parameters. `default:
//! nan` (common in fuzzylite files) is refused: this engine never reports NaN.

use crate::defuzzifier::Defuzzifier;
use crate::engine::Engine;
use crate::error::{FuzzyError, Result};
use crate::membership::{Membership, Term};
use crate::norm::{SNorm, TNorm};
use crate::rule::{Dialect, Rule};
use crate::rule_block::RuleBlock;
use crate::variable::{InputVariable, OutputVariable, MAX_RESOLUTION};
use std::fmt::Write;

/// Writes an engine as FLL text.
pub fn to_fll(e: &Engine) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Engine: {}", e.name());
    if !e.description().is_empty() {
        let _ = writeln!(s, "  description: {}", e.description());
    }
    for v in e.inputs() {
        let _ = writeln!(s, "InputVariable: {}", v.name);
        if !v.description.is_empty() {
            let _ = writeln!(s, "  description: {}", v.description);
        }
        let _ = writeln!(s, "  enabled: {}", v.enabled);
        let _ = writeln!(s, "  range: {} {}", v.min, v.max);
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        write_terms(&mut s, &v.terms);
    }
    for v in e.outputs() {
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        if !v.description.is_empty() {
            let _ = writeln!(s, "  description: {}", v.description);
        }
        let _ = writeln!(s, "  enabled: {}", v.enabled);
        let _ = writeln!(s, "  range: {} {}", v.min, v.max);
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        let _ = writeln!(s, "  aggregation: {}", v.aggregation.fll_name());
        let _ = writeln!(
            s,
            "  defuzzifier: {} {}",
            v.defuzzifier.fll_name(),
            v.resolution
        );
        let _ = writeln!(s, "  default: {}", v.default);
        let _ = writeln!(s, "  lock-previous: false");
        write_terms(&mut s, &v.terms);
    }
    for b in e.rule_blocks() {
        let _ = writeln!(s, "RuleBlock: {}", b.name);
        if !b.description.is_empty() {
            let _ = writeln!(s, "  description: {}", b.description);
        }
        let _ = writeln!(s, "  enabled: {}", b.enabled);
        let _ = writeln!(
            s,
            "  conjunction: {}",
            b.conjunction.map_or("none", TNorm::fll_name)
        );
        let _ = writeln!(
            s,
            "  disjunction: {}",
            b.disjunction.map_or("none", SNorm::fll_name)
        );
        let _ = writeln!(s, "  implication: {}", b.implication.fll_name());
        let _ = writeln!(s, "  activation: General");
        for r in &b.rules {
            let _ = writeln!(
                s,
                "  rule: {}",
                r.to_text(e.inputs(), e.outputs(), Dialect::Fll)
            );
        }
    }
    s
}

fn write_terms(s: &mut String, terms: &[Term]) {
    for t in terms {
        let _ = match &t.membership {
            Membership::Triangle { a, b, c } => {
                writeln!(s, "  term: {} Triangle {a} {b} {c}", t.name)
            }
            Membership::Trapezoid { a, b, c, d } => {
                writeln!(s, "  term: {} Trapezoid {a} {b} {c} {d}", t.name)
            }
            Membership::Gaussian { mean, sigma } => {
                writeln!(s, "  term: {} Gaussian {mean} {sigma}", t.name)
            }
            Membership::Ramp { start, end } => writeln!(s, "  term: {} Ramp {start} {end}", t.name),
            Membership::PiecewiseLinear(pts) => {
                let _ = write!(s, "  term: {} Discrete", t.name);
                for (x, y) in pts {
                    let _ = write!(s, " {x} {y}");
                }
                writeln!(s)
            }
        };
    }
}

enum Section {
    None,
    Engine,
    Input(usize),
    Output(usize),
    Block(usize),
}

fn perr(line: usize, message: String) -> FuzzyError {
    FuzzyError::Parse { line, message }
}

fn num(line: usize, tok: &str, what: &str) -> Result<f64> {
    tok.parse::<f64>()
        .map_err(|_| perr(line, format!("`{tok}` is not a number ({what})")))
}

fn boolean(line: usize, tok: &str, key: &str) -> Result<bool> {
    match tok {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(perr(
            line,
            format!("`{key}` must be true or false, found `{tok}`"),
        )),
    }
}

/// Parses a term line's value: `name Type params...`.
pub(crate) fn parse_term(line: usize, value: &str) -> Result<Term> {
    let mut it = value.split_whitespace();
    let name = it
        .next()
        .ok_or_else(|| perr(line, "term needs a name and a type".into()))?;
    let kind = it
        .next()
        .ok_or_else(|| perr(line, format!("term `{name}` has no type")))?;
    let params = it
        .map(|t| num(line, t, &format!("parameter of term `{name}`")))
        .collect::<Result<Vec<f64>>>()?;
    let want = |n: usize| -> Result<()> {
        if params.len() == n {
            Ok(())
        } else {
            Err(perr(
                line,
                format!(
                    "{kind} term `{name}` needs {n} parameters, found {}",
                    params.len()
                ),
            ))
        }
    };
    let p = |i: usize| params.get(i).copied().unwrap_or(f64::NAN);
    let membership = match kind {
        "Triangle" => {
            want(3)?;
            Membership::Triangle {
                a: p(0),
                b: p(1),
                c: p(2),
            }
        }
        "Trapezoid" => {
            want(4)?;
            Membership::Trapezoid {
                a: p(0),
                b: p(1),
                c: p(2),
                d: p(3),
            }
        }
        "Gaussian" => {
            want(2)?;
            Membership::Gaussian {
                mean: p(0),
                sigma: p(1),
            }
        }
        "Ramp" => {
            want(2)?;
            Membership::Ramp {
                start: p(0),
                end: p(1),
            }
        }
        "Discrete" => {
            if params.len() < 2 || params.len() % 2 != 0 {
                return Err(perr(
                    line,
                    format!(
                        "Discrete term `{name}` needs x y pairs, found {} numbers",
                        params.len()
                    ),
                ));
            }
            Membership::PiecewiseLinear(params.chunks(2).map(|c| (c[0], c[1])).collect())
        }
        other => {
            return Err(perr(
                line,
                format!(
                "unsupported term type `{other}` (Triangle, Trapezoid, Gaussian, Ramp, Discrete)"
            ),
            ))
        }
    };
    membership
        .validate()
        .map_err(|reason| perr(line, format!("term `{name}`: {reason}")))?;
    Ok(Term::new(name, membership))
}

/// What the lines of a file declare, gathered in one pass. Rules are parsed only
/// at the end, against finished variables.
#[derive(Default)]
struct Declared {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    blocks: Vec<RuleBlock>,
    /// (line, block index, rule text)
    rules: Vec<(usize, usize, String)>,
    /// Each variable's header line, where variable-level errors are reported.
    var_lines: Vec<(String, usize)>,
}

/// Reads an engine from FLL text. Errors name the 1-based line and the token.
///
/// ```
/// let text = "Engine: e\nInputVariable: x\n  range: 0 1\n  term: lo Ramp 1 0\n\
///   OutputVariable: y\n  range: 0 1\n  default: 0\n  term: hi Triangle 0 1 1\n\
///   RuleBlock: r\n  implication: Minimum\n  rule: if x is lo then y is hi\n";
/// let mut e = fuzzy::fll::from_fll(text).unwrap();
/// assert!((e.evaluate(&[0.0]).unwrap()[0].value - 2.0 / 3.0).abs() < 1e-12);
/// let err = fuzzy::fll::from_fll("Engine: e\nInputVariable: x\n  range: 0 one\n").unwrap_err();
/// assert_eq!(err.to_string(), "line 3: `one` is not a number (range max)");
/// ```
pub fn from_fll(text: &str) -> Result<Engine> {
    let Declared {
        name,
        description,
        inputs,
        outputs,
        mut blocks,
        rules,
        var_lines,
    } = read_lines(text)?;
    // Variable-level checks, reported at the variable's header line.
    for v in &inputs {
        if let Err(e) = v.validate() {
            return Err(at_var(&var_lines, &v.name, e));
        }
    }
    for v in &outputs {
        if let Err(e) = v.validate() {
            return Err(at_var(&var_lines, &v.name, e));
        }
    }
    attach_rules(rules, &inputs, &outputs, &mut blocks)?;
    let last = text.lines().count();
    if outputs.is_empty() {
        // An empty or comment-only file is not an engine anyone meant to load.
        return Err(perr(
            last.max(1),
            "no OutputVariable: the file defines no engine output".to_string(),
        ));
    }
    let e = Engine::new(name, inputs, outputs, blocks).map_err(|e| perr(last, e.to_string()))?;
    Ok(e.with_description(description))
}

/// Every `key: value` line, each applied to the section the last header opened.
fn read_lines(text: &str) -> Result<Declared> {
    let mut d = Declared::default();
    let mut sec = Section::None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let (key, value) = match content.split_once(':') {
            Some((k, v)) => (k.trim(), v.trim()),
            None => {
                return Err(perr(
                    line,
                    format!("expected `key: value`, found `{content}`"),
                ))
            }
        };
        if let Some(opened) = open_section(&mut d, line, key, value) {
            sec = opened;
            continue;
        }
        match sec {
            Section::None => return Err(perr(line, format!("`{key}` before any section"))),
            Section::Engine => match key {
                "description" => d.description = value.to_string(),
                _ => return Err(unknown(line, key)),
            },
            Section::Input(k) => {
                let v = d.inputs.get_mut(k).ok_or_else(|| unknown(line, key))?;
                input_key(v, line, key, value)?;
            }
            Section::Output(k) => {
                let v = d.outputs.get_mut(k).ok_or_else(|| unknown(line, key))?;
                output_key(v, line, key, value)?;
            }
            Section::Block(k) => {
                let b = d.blocks.get_mut(k).ok_or_else(|| unknown(line, key))?;
                block_key(b, k, &mut d.rules, line, key, value)?;
            }
        }
    }
    Ok(d)
}

/// A section header (`Engine:`, `InputVariable:`, `OutputVariable:`,
/// `RuleBlock:`) starts its object and gives the section the next lines fill;
/// any other key gives `None`.
fn open_section(d: &mut Declared, line: usize, key: &str, value: &str) -> Option<Section> {
    match key {
        "Engine" => {
            d.name = value.to_string();
            Some(Section::Engine)
        }
        "InputVariable" => {
            d.inputs
                .push(InputVariable::new(value, 0.0, 1.0, Vec::new()));
            d.var_lines.push((value.to_string(), line));
            Some(Section::Input(d.inputs.len() - 1))
        }
        "OutputVariable" => {
            d.outputs
                .push(OutputVariable::new(value, 0.0, 1.0, Vec::new()));
            d.var_lines.push((value.to_string(), line));
            Some(Section::Output(d.outputs.len() - 1))
        }
        "RuleBlock" => {
            let mut b = RuleBlock::mamdani(value, Vec::new());
            b.conjunction = None;
            b.disjunction = None;
            d.blocks.push(b);
            Some(Section::Block(d.blocks.len() - 1))
        }
        _ => None,
    }
}

fn unknown(line: usize, key: &str) -> FuzzyError {
    perr(line, format!("unexpected key `{key}` here"))
}

fn input_key(v: &mut InputVariable, line: usize, key: &str, value: &str) -> Result<()> {
    match key {
        "description" => v.description = value.to_string(),
        "enabled" => v.enabled = boolean(line, value, key)?,
        "lock-range" => v.lock_range = boolean(line, value, key)?,
        "range" => (v.min, v.max) = range(line, value)?,
        "term" => v.terms.push(parse_term(line, value)?),
        _ => return Err(unknown(line, key)),
    }
    Ok(())
}

fn output_key(v: &mut OutputVariable, line: usize, key: &str, value: &str) -> Result<()> {
    match key {
        "description" => v.description = value.to_string(),
        "enabled" => v.enabled = boolean(line, value, key)?,
        "lock-range" => v.lock_range = boolean(line, value, key)?,
        "lock-previous" => {
            if boolean(line, value, key)? {
                return Err(perr(line, "`lock-previous: true` is not supported".into()));
            }
        }
        "range" => {
            (v.min, v.max) = range(line, value)?;
        }
        "term" => v.terms.push(parse_term(line, value)?),
        "aggregation" => {
            v.aggregation = SNorm::from_fll_name(value)
                .ok_or_else(|| perr(line, format!("unsupported aggregation `{value}`")))?
        }
        "defuzzifier" => defuzzifier(v, line, value)?,
        "default" => {
            let d = num(line, value, "default")?;
            if !d.is_finite() {
                return Err(perr(
                    line,
                    format!("default `{value}` must be finite (this engine never outputs NaN)"),
                ));
            }
            v.default = d;
        }
        _ => return Err(unknown(line, key)),
    }
    Ok(())
}

/// `defuzzifier: Name [resolution]`.
fn defuzzifier(v: &mut OutputVariable, line: usize, value: &str) -> Result<()> {
    let mut it = value.split_whitespace();
    let d = it.next().unwrap_or("");
    v.defuzzifier = Defuzzifier::from_fll_name(d)
        .ok_or_else(|| perr(line, format!("unsupported defuzzifier `{d}`")))?;
    if let Some(r) = it.next() {
        v.resolution = r
            .parse::<usize>()
            .ok()
            .filter(|n| (2..=MAX_RESOLUTION).contains(n))
            .ok_or_else(|| {
                perr(
                    line,
                    format!("resolution `{r}` is not an integer in [2, {MAX_RESOLUTION}]"),
                )
            })?;
    }
    if let Some(t) = it.next() {
        return Err(perr(line, format!("unexpected `{t}` after the resolution")));
    }
    Ok(())
}

/// A key of rule block `b` (index `k`); rule texts wait in `rules` for
/// [`attach_rules`].
fn block_key(
    b: &mut RuleBlock,
    k: usize,
    rules: &mut Vec<(usize, usize, String)>,
    line: usize,
    key: &str,
    value: &str,
) -> Result<()> {
    match key {
        "description" => b.description = value.to_string(),
        "enabled" => b.enabled = boolean(line, value, key)?,
        "conjunction" => {
            b.conjunction = if value == "none" {
                None
            } else {
                Some(
                    TNorm::from_fll_name(value)
                        .ok_or_else(|| perr(line, format!("unsupported conjunction `{value}`")))?,
                )
            }
        }
        "disjunction" => {
            b.disjunction = if value == "none" {
                None
            } else {
                Some(
                    SNorm::from_fll_name(value)
                        .ok_or_else(|| perr(line, format!("unsupported disjunction `{value}`")))?,
                )
            }
        }
        "implication" => {
            b.implication = TNorm::from_fll_name(value)
                .ok_or_else(|| perr(line, format!("unsupported implication `{value}`")))?
        }
        "activation" => {
            if value != "General" {
                return Err(perr(
                    line,
                    format!("unsupported activation `{value}` (only General)"),
                ));
            }
        }
        "rule" => rules.push((line, k, value.to_string())),
        _ => return Err(unknown(line, key)),
    }
    Ok(())
}

/// Parses the collected rule texts into their blocks, once every variable is
/// known; a block must allow the `and` / `or` its rules use.
fn attach_rules(
    rules: Vec<(usize, usize, String)>,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
    blocks: &mut [RuleBlock],
) -> Result<()> {
    for (line, k, text) in rules {
        let r = Rule::parse(&text, inputs, outputs).map_err(|e| perr(line, e.to_string()))?;
        if let Some(b) = blocks.get_mut(k) {
            if r.antecedent.uses_and() && b.conjunction.is_none() {
                return Err(perr(
                    line,
                    format!(
                        "rule uses `and` but block `{}` has `conjunction: none`",
                        b.name
                    ),
                ));
            }
            if r.antecedent.uses_or() && b.disjunction.is_none() {
                return Err(perr(
                    line,
                    format!(
                        "rule uses `or` but block `{}` has `disjunction: none`",
                        b.name
                    ),
                ));
            }
            b.rules.push(r);
        }
    }
    Ok(())
}

fn at_var(lines: &[(String, usize)], name: &str, e: FuzzyError) -> FuzzyError {
    let line = lines.iter().find(|(n, _)| n == name).map_or(0, |l| l.1);
    perr(line, e.to_string())
}

fn range(line: usize, value: &str) -> Result<(f64, f64)> {
    let mut it = value.split_whitespace();
    let lo = num(line, it.next().unwrap_or(""), "range min")?;
    let hi = num(line, it.next().unwrap_or(""), "range max")?;
    if let Some(t) = it.next() {
        return Err(perr(line, format!("unexpected `{t}` after the range")));
    }
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(perr(
            line,
            format!("range needs finite min < max, got {lo} {hi}"),
        ));
    }
    Ok((lo, hi))
}
