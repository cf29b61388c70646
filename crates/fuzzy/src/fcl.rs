//! IEC 61131-7 Fuzzy Control Language (FCL): read and write engines.
//!
//! ```text
//! FUNCTION_BLOCK name
//! VAR_INPUT  x : REAL; END_VAR
//! VAR_OUTPUT y : REAL; END_VAR
//! FUZZIFY x
//!     RANGE := (0 .. 1);               (* optional for inputs; inferred from the points *)
//!     TERM lo := (0, 1) (1, 0);        (* points; also TRIAN a b c, TRAPE a b c d, GAUSS m s *)
//! END_FUZZIFY
//! DEFUZZIFY y
//!     TERM hi := (0, 0) (1, 1) (1, 0);
//!     METHOD : COG;                    (* COA, LM, RM, MM; COGS needs singletons: refused *)
//!     DEFAULT := 0;
//!     RANGE := (0 .. 1);
//! END_DEFUZZIFY
//! RULEBLOCK r
//!     AND : MIN;  OR : MAX;  ACT : MIN;  ACCU : MAX;
//!     RULE 1 : IF x IS lo THEN y IS hi;
//! END_RULEBLOCK
//! END_FUNCTION_BLOCK
//! ```
//!
//! Keywords are case-insensitive; comments are `(* ... *)` and `// ...`.
//!
//! Mapping choices (FCL and this engine differ):
//! - shapes are written as points, the standard form; on reading, points that
//!   spell a triangle `(a,0)(b,1)(c,0)`, a trapezoid `(a,0)(b,1)(c,1)(d,0)` or a
//!   shoulder `(a,0)(b,1)` / `(a,1)(b,0)` become that shape, so write -> read gives
//!   an equal engine; Gaussians are written `GAUSS mean sigma` (jFuzzyLogic style);
//! - FCL puts ACCU on the rule block, this engine on the output variable: reading
//!   gives every output a block concludes that block's ACCU (a conflict is an
//!   error); writing gives a block the aggregation of its first rule's first output;
//! - descriptions, enabled flags, lock-range and the sampling resolution have no
//!   FCL form: they are not written and read back as defaults.

use crate::defuzzifier::Defuzzifier;
use crate::engine::Engine;
use crate::error::{FuzzyError, Result};
use crate::membership::{Membership, Term};
use crate::norm::{SNorm, TNorm};
use crate::rule::{Dialect, Rule};
use crate::rule_block::RuleBlock;
use crate::variable::{InputVariable, OutputVariable};
use std::fmt::Write;

mod lexer;

use lexer::{lex, Tok, P};

/// Writes an engine as FCL text.
pub fn to_fcl(e: &Engine) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "FUNCTION_BLOCK {}\n", e.name());
    let _ = writeln!(s, "VAR_INPUT");
    for v in e.inputs() {
        let _ = writeln!(s, "    {} : REAL;", v.name);
    }
    let _ = writeln!(s, "END_VAR\n\nVAR_OUTPUT");
    for v in e.outputs() {
        let _ = writeln!(s, "    {} : REAL;", v.name);
    }
    let _ = writeln!(s, "END_VAR\n");
    for v in e.inputs() {
        let _ = writeln!(s, "FUZZIFY {}", v.name);
        let _ = writeln!(s, "    RANGE := ({} .. {});", v.min, v.max);
        write_terms(&mut s, &v.terms);
        let _ = writeln!(s, "END_FUZZIFY\n");
    }
    for v in e.outputs() {
        let _ = writeln!(s, "DEFUZZIFY {}", v.name);
        write_terms(&mut s, &v.terms);
        let _ = writeln!(s, "    METHOD : {};", v.defuzzifier.fcl_name());
        let _ = writeln!(s, "    DEFAULT := {};", v.default);
        let _ = writeln!(s, "    RANGE := ({} .. {});", v.min, v.max);
        let _ = writeln!(s, "END_DEFUZZIFY\n");
    }
    for b in e.rule_blocks() {
        let _ = writeln!(s, "RULEBLOCK {}", b.name);
        if let Some(c) = b.conjunction {
            let _ = writeln!(s, "    AND : {};", c.fcl_name());
        }
        if let Some(d) = b.disjunction {
            let _ = writeln!(s, "    OR : {};", d.fcl_name());
        }
        let _ = writeln!(s, "    ACT : {};", b.implication.fcl_name());
        let accu = b
            .rules
            .first()
            .and_then(|r| r.consequents.first())
            .and_then(|c| e.outputs().get(c.output))
            .map_or(SNorm::Maximum, |v| v.aggregation);
        let _ = writeln!(s, "    ACCU : {};", accu.fcl_name());
        for (i, r) in b.rules.iter().enumerate() {
            let _ = writeln!(
                s,
                "    RULE {} : {};",
                i + 1,
                r.to_text(e.inputs(), e.outputs(), Dialect::Fcl)
            );
        }
        let _ = writeln!(s, "END_RULEBLOCK\n");
    }
    let _ = writeln!(s, "END_FUNCTION_BLOCK");
    s
}

fn write_terms(s: &mut String, terms: &[Term]) {
    for t in terms {
        let _ = write!(s, "    TERM {} :=", t.name);
        let pts: Vec<(f64, f64)> = match &t.membership {
            Membership::Triangle { a, b, c } => vec![(*a, 0.0), (*b, 1.0), (*c, 0.0)],
            Membership::Trapezoid { a, b, c, d } => {
                vec![(*a, 0.0), (*b, 1.0), (*c, 1.0), (*d, 0.0)]
            }
            Membership::Ramp { start, end } => {
                if start < end {
                    vec![(*start, 0.0), (*end, 1.0)]
                } else {
                    vec![(*end, 1.0), (*start, 0.0)]
                }
            }
            Membership::PiecewiseLinear(p) => p.clone(),
            Membership::Gaussian { mean, sigma } => {
                let _ = writeln!(s, " GAUSS {mean} {sigma};");
                continue;
            }
        };
        for (x, y) in pts {
            let _ = write!(s, " ({x}, {y})");
        }
        let _ = writeln!(s, ";");
    }
}

fn perr(line: usize, message: String) -> FuzzyError {
    FuzzyError::Parse { line, message }
}

/// The grammar pieces that several sections share, on top of the token cursor.
impl P {
    /// `( lo .. hi ) ;` after `RANGE :=`.
    fn range(&mut self) -> Result<(f64, f64)> {
        let line = self.line();
        self.sym("(")?;
        let lo = self.number("the range minimum")?;
        self.sym("..")?;
        let hi = self.number("the range maximum")?;
        self.sym(")")?;
        self.sym(";")?;
        if lo >= hi || lo.is_nan() || hi.is_nan() {
            return Err(perr(
                line,
                format!("RANGE needs min < max, got {lo} .. {hi}"),
            ));
        }
        Ok((lo, hi))
    }

    /// `TERM name := shape ;` after `TERM`.
    fn term(&mut self) -> Result<Term> {
        let line = self.line();
        let name = self.word("a term name")?;
        self.sym(":=")?;
        let mf = if matches!(self.peek(), Some(Tok::Word(_))) {
            let kind = self.word("a shape")?;
            let mut params = Vec::new();
            while let Some(Tok::Num(v, _)) = self.peek() {
                params.push(*v);
                self.pos += 1;
            }
            let k = kind.to_ascii_uppercase();
            let p = |i: usize| params.get(i).copied().unwrap_or(f64::NAN);
            let need = match k.as_str() {
                "TRIAN" | "TRIANGLE" => 3,
                "TRAPE" | "TRAPEZOID" => 4,
                "GAUSS" | "GAUSSIAN" => 2,
                _ => {
                    return Err(perr(
                        line,
                        format!(
                        "unsupported shape `{kind}` of term `{name}` (points, TRIAN, TRAPE, GAUSS)"
                    ),
                    ))
                }
            };
            if params.len() != need {
                return Err(perr(
                    line,
                    format!(
                        "{kind} term `{name}` needs {need} numbers, found {}",
                        params.len()
                    ),
                ));
            }
            match need {
                3 => Membership::Triangle {
                    a: p(0),
                    b: p(1),
                    c: p(2),
                },
                4 => Membership::Trapezoid {
                    a: p(0),
                    b: p(1),
                    c: p(2),
                    d: p(3),
                },
                _ => Membership::Gaussian {
                    mean: p(0),
                    sigma: p(1),
                },
            }
        } else if matches!(self.peek(), Some(Tok::Num(..))) {
            return Err(perr(
                line,
                format!("singleton term `{name}` is not supported (use points)"),
            ));
        } else {
            let mut pts = Vec::new();
            while self.peek() == Some(&Tok::Sym("(")) {
                self.pos += 1;
                let x = self.number("a point's x")?;
                self.sym(",")?;
                let y = self.number("a point's membership")?;
                self.sym(")")?;
                pts.push((x, y));
            }
            if pts.is_empty() {
                let l = self.line();
                let t = self.peek().map_or("end of file".to_string(), Tok::show);
                return Err(perr(
                    l,
                    format!("expected points `(x, mu)` for term `{name}`, found `{t}`"),
                ));
            }
            recognise(pts)
        };
        self.sym(";")?;
        mf.validate()
            .map_err(|r| perr(line, format!("term `{name}`: {r}")))?;
        Ok(Term::new(name, mf))
    }
}

/// Points that spell a standard shape become that shape (see the module docs).
fn recognise(pts: Vec<(f64, f64)>) -> Membership {
    let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let cand = match (ys.as_slice(), xs.as_slice()) {
        ([0.0, 1.0, 0.0], &[a, b, c]) => Some(Membership::Triangle { a, b, c }),
        ([0.0, 1.0, 1.0, 0.0], &[a, b, c, d]) => Some(Membership::Trapezoid { a, b, c, d }),
        ([0.0, 1.0], &[a, b]) => Some(Membership::Ramp { start: a, end: b }),
        ([1.0, 0.0], &[a, b]) => Some(Membership::Ramp { start: b, end: a }),
        _ => None,
    };
    match cand {
        Some(m) if m.validate().is_ok() => m,
        _ => Membership::PiecewiseLinear(pts),
    }
}

struct Var {
    name: String,
    line: usize,
    range: Option<(f64, f64)>,
    terms: Vec<Term>,
    method: Defuzzifier,
    default: f64,
    accu: Option<SNorm>,
}

impl Var {
    fn new(name: String, line: usize) -> Self {
        Var {
            name,
            line,
            range: None,
            terms: Vec::new(),
            method: Defuzzifier::Centroid,
            default: 0.0,
            accu: None,
        }
    }
}

/// What the sections of a function block declare, gathered in one pass. Rules
/// are parsed only once every section has been read: they need finished
/// variables, and a FUZZIFY or DEFUZZIFY may follow the RULEBLOCK that uses it.
#[derive(Default)]
struct Declared {
    ins: Vec<Var>,
    outs: Vec<Var>,
    /// (line, block index, tokens of the rule)
    rules: Vec<(usize, usize, String)>,
    blocks: Vec<RuleBlock>,
    block_accu: Vec<SNorm>,
}

/// Reads an engine from FCL text. Errors name the 1-based line and the token.
///
/// ```
/// let text = "FUNCTION_BLOCK f VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR\n\
///   FUZZIFY x TERM lo := (0, 1) (1, 0); END_FUZZIFY\n\
///   DEFUZZIFY y TERM hi := (0,0) (1,1) (1,0); METHOD : COG; DEFAULT := 0; RANGE := (0 .. 1); END_DEFUZZIFY\n\
///   RULEBLOCK r ACT : MIN; ACCU : MAX; RULE 1 : IF x IS lo THEN y IS hi; END_RULEBLOCK END_FUNCTION_BLOCK";
/// let mut e = fuzzy::fcl::from_fcl(text).unwrap();
/// assert!((e.evaluate(&[0.0]).unwrap()[0].value - 2.0 / 3.0).abs() < 1e-12);
/// let err = fuzzy::fcl::from_fcl("FUNCTION_BLOCK f\nVAR_INPUT x : REAL END_VAR").unwrap_err();
/// assert_eq!(err.to_string(), "line 2: expected `;`, found `END_VAR`");
/// ```
pub fn from_fcl(text: &str) -> Result<Engine> {
    let mut p = P {
        toks: lex(text)?,
        pos: 0,
    };
    p.kw("FUNCTION_BLOCK")?;
    let name = if matches!(p.peek(), Some(Tok::Word(w)) if !w.eq_ignore_ascii_case("VAR_INPUT") && !w.eq_ignore_ascii_case("VAR_OUTPUT"))
    {
        p.word("a name")?
    } else {
        String::new()
    };
    let Declared {
        ins,
        outs,
        rules,
        mut blocks,
        block_accu,
    } = read_sections(&mut p)?;
    if let Some(t) = p.peek() {
        return Err(perr(
            p.line(),
            format!("unexpected `{}` after END_FUNCTION_BLOCK", t.show()),
        ));
    }
    let inputs = input_variables(&ins)?;
    let mut outputs = output_variables(&outs)?;
    attach_rules(
        rules,
        &mut blocks,
        &block_accu,
        &outs,
        &inputs,
        &mut outputs,
    )?;
    let last = p.toks.last().map_or(1, |t| t.1);
    Engine::new(name, inputs, outputs, blocks).map_err(|e| perr(last, e.to_string()))
}

/// The sections up to and including `END_FUNCTION_BLOCK`, in any order.
fn read_sections(p: &mut P) -> Result<Declared> {
    let mut d = Declared::default();
    loop {
        let line = p.line();
        let head = p.word("a section keyword")?.to_ascii_uppercase();
        match head.as_str() {
            "END_FUNCTION_BLOCK" => break,
            "VAR_INPUT" => read_var_decls(p, &mut d.ins)?,
            "VAR_OUTPUT" => read_var_decls(p, &mut d.outs)?,
            "FUZZIFY" => read_fuzzify(p, &head, line, &mut d.ins)?,
            "DEFUZZIFY" => read_fuzzify(p, &head, line, &mut d.outs)?,
            "RULEBLOCK" => read_rule_block(p, &mut d)?,
            _ => return Err(perr(line, format!("unexpected `{head}` (expected VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK)"))),
        }
    }
    Ok(d)
}

/// `name : REAL ;` lines up to `END_VAR`, after `VAR_INPUT` or `VAR_OUTPUT`.
fn read_var_decls(p: &mut P, list: &mut Vec<Var>) -> Result<()> {
    while !p.peek_kw("END_VAR") {
        let l = p.line();
        let n = p.word("a variable name")?;
        p.sym(":")?;
        let ty = p.word("a type")?;
        if !ty.eq_ignore_ascii_case("REAL") {
            return Err(perr(
                l,
                format!("variable `{n}` has type `{ty}`, expected REAL"),
            ));
        }
        p.sym(";")?;
        list.push(Var::new(n, l));
    }
    p.kw("END_VAR")
}

/// A `FUZZIFY` or `DEFUZZIFY` section (`head`, on `line`), which fills in a
/// variable already declared in `list`; the two share TERM and RANGE, and only
/// DEFUZZIFY takes METHOD, DEFAULT and ACCU.
fn read_fuzzify(p: &mut P, head: &str, line: usize, list: &mut [Var]) -> Result<()> {
    let n = p.word("a variable name")?;
    let Some(v) = list.iter_mut().find(|v| v.name == n) else {
        return Err(perr(
            line,
            format!(
                "{head} `{n}`: no such {} variable",
                if head == "FUZZIFY" { "input" } else { "output" }
            ),
        ));
    };
    v.line = line;
    let end = if head == "FUZZIFY" {
        "END_FUZZIFY"
    } else {
        "END_DEFUZZIFY"
    };
    loop {
        let l = p.line();
        let item = p
            .word(&format!("TERM, RANGE or {end}"))?
            .to_ascii_uppercase();
        match item.as_str() {
            x if x == end => break,
            "TERM" => v.terms.push(p.term()?),
            "RANGE" => {
                p.sym(":=")?;
                v.range = Some(p.range()?);
            }
            "METHOD" if head == "DEFUZZIFY" => {
                p.sym(":")?;
                let m = p.word("a method")?;
                if m.eq_ignore_ascii_case("COGS") {
                    return Err(perr(
                        l,
                        "METHOD `COGS` needs singleton terms, which are not supported".into(),
                    ));
                }
                v.method = Defuzzifier::from_fcl_name(&m).ok_or_else(|| {
                    perr(
                        l,
                        format!("unsupported METHOD `{m}` (COG, COA, LM, RM, MM)"),
                    )
                })?;
                p.sym(";")?;
            }
            "DEFAULT" if head == "DEFUZZIFY" => {
                p.sym(":=")?;
                if p.peek_kw("NC") {
                    return Err(perr(
                        l,
                        "DEFAULT := NC is not supported (give a number)".into(),
                    ));
                }
                v.default = p.number("a default value")?;
                p.sym(";")?;
            }
            "ACCU" if head == "DEFUZZIFY" => {
                p.sym(":")?;
                let a = p.word("an accumulation method")?;
                v.accu = Some(
                    SNorm::from_fcl_name(&a)
                        .ok_or_else(|| perr(l, format!("unsupported ACCU `{a}`")))?,
                );
                p.sym(";")?;
            }
            _ => return Err(perr(l, format!("unexpected `{item}` in {head} `{n}`"))),
        }
    }
    Ok(())
}

/// A `RULEBLOCK` section after its keyword. The rules' texts are kept for
/// [`attach_rules`]; the block's ACCU goes to `block_accu` at the block's index.
fn read_rule_block(p: &mut P, d: &mut Declared) -> Result<()> {
    let n = p.word("a rule block name")?;
    let mut b = RuleBlock::mamdani(n.clone(), Vec::new());
    b.conjunction = None;
    b.disjunction = None;
    let mut accu = SNorm::Maximum;
    let k = d.blocks.len();
    loop {
        let l = p.line();
        let item = p
            .word("AND, OR, ACT, ACCU, RULE or END_RULEBLOCK")?
            .to_ascii_uppercase();
        match item.as_str() {
            "END_RULEBLOCK" => break,
            "AND" | "OR" | "ACT" | "ACCU" => {
                p.sym(":")?;
                let op = p.word("an operator")?;
                let bad = || perr(l, format!("unsupported {item} operator `{op}`"));
                match item.as_str() {
                    "AND" => b.conjunction = Some(TNorm::from_fcl_name(&op).ok_or_else(bad)?),
                    "OR" => b.disjunction = Some(SNorm::from_fcl_name(&op).ok_or_else(bad)?),
                    "ACT" => b.implication = TNorm::from_fcl_name(&op).ok_or_else(bad)?,
                    _ => accu = SNorm::from_fcl_name(&op).ok_or_else(bad)?,
                }
                p.sym(";")?;
            }
            "RULE" => {
                let _label = p.next("a rule number")?;
                p.sym(":")?;
                let mut words = Vec::new();
                loop {
                    match p.next("`;` ending the rule")? {
                        Tok::Sym(";") => break,
                        t => words.push(t.show()),
                    }
                }
                d.rules.push((l, k, words.join(" ")));
            }
            _ => return Err(perr(l, format!("unexpected `{item}` in RULEBLOCK `{n}`"))),
        }
    }
    d.blocks.push(b);
    d.block_accu.push(accu);
    Ok(())
}

/// The variable's RANGE, or, for a variable without one (optional for inputs),
/// the span of its terms' kinks, Gaussians counted to three sigma.
fn range_of(v: &Var) -> Result<(f64, f64)> {
    if let Some(r) = v.range {
        return Ok(r);
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for t in &v.terms {
        t.membership.for_each_kink(|k| {
            lo = lo.min(k);
            hi = hi.max(k);
        });
        if let Membership::Gaussian { mean, sigma } = t.membership {
            lo = lo.min(mean - 3.0 * sigma);
            hi = hi.max(mean + 3.0 * sigma);
        }
    }
    if lo < hi {
        Ok((lo, hi))
    } else {
        Err(perr(
            v.line,
            format!(
                "variable `{}` has no RANGE and its terms do not give one",
                v.name
            ),
        ))
    }
}

fn input_variables(ins: &[Var]) -> Result<Vec<InputVariable>> {
    let mut inputs = Vec::new();
    for v in ins {
        let (lo, hi) = range_of(v)?;
        let iv = InputVariable::new(v.name.clone(), lo, hi, v.terms.clone());
        iv.validate().map_err(|e| perr(v.line, e.to_string()))?;
        inputs.push(iv);
    }
    Ok(inputs)
}

/// Outputs start with their own ACCU (Maximum without one); [`attach_rules`]
/// then applies the ACCU of the blocks that conclude them.
fn output_variables(outs: &[Var]) -> Result<Vec<OutputVariable>> {
    let mut outputs = Vec::new();
    for v in outs {
        let (lo, hi) = range_of(v)?;
        let mut ov = OutputVariable::new(v.name.clone(), lo, hi, v.terms.clone());
        ov.defuzzifier = v.method;
        ov.default = v.default;
        ov.aggregation = v.accu.unwrap_or(SNorm::Maximum);
        ov.validate().map_err(|e| perr(v.line, e.to_string()))?;
        outputs.push(ov);
    }
    Ok(outputs)
}

/// Parses the collected rule texts into their blocks, once every variable is
/// known, and gives each output the ACCU of the blocks that conclude it (see
/// the module docs): a block must declare the AND / OR its rules use, and two
/// ACCUs for one output are a conflict.
fn attach_rules(
    rules: Vec<(usize, usize, String)>,
    blocks: &mut [RuleBlock],
    block_accu: &[SNorm],
    outs: &[Var],
    inputs: &[InputVariable],
    outputs: &mut [OutputVariable],
) -> Result<()> {
    let mut accu_set: Vec<Option<SNorm>> = outs.iter().map(|v| v.accu).collect();
    for (line, k, text) in rules {
        let r = Rule::parse(&text, inputs, outputs).map_err(|e| perr(line, e.to_string()))?;
        let (Some(b), Some(&accu)) = (blocks.get_mut(k), block_accu.get(k)) else {
            continue;
        };
        if r.antecedent.uses_and() && b.conjunction.is_none() {
            return Err(perr(
                line,
                format!(
                    "rule uses AND but RULEBLOCK `{}` has no `AND :` line",
                    b.name
                ),
            ));
        }
        if r.antecedent.uses_or() && b.disjunction.is_none() {
            return Err(perr(
                line,
                format!("rule uses OR but RULEBLOCK `{}` has no `OR :` line", b.name),
            ));
        }
        for c in &r.consequents {
            if let (Some(slot), Some(ov)) = (accu_set.get_mut(c.output), outputs.get_mut(c.output))
            {
                match slot {
                    Some(prev) if *prev != accu => {
                        return Err(perr(
                            line,
                            format!(
                                "output `{}` is accumulated with {} elsewhere but RULEBLOCK `{}` says {}",
                                ov.name,
                                prev.fcl_name(),
                                b.name,
                                accu.fcl_name()
                            ),
                        ))
                    }
                    _ => {
                        *slot = Some(accu);
                        ov.aggregation = accu;
                    }
                }
            }
        }
        b.rules.push(r);
    }
    Ok(())
}
