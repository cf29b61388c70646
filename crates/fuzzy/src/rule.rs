//! Mamdani rules: `if <antecedent> then <output> is <term> [and ...] [with w]`.
//!
//! One grammar serves FLL and FCL (keywords are case-insensitive, names are not):
//!
//! ```text
//! rule       := IF or_expr THEN consequent ((AND | ",") consequent)* [WITH number]
//! or_expr    := and_expr (OR and_expr)*
//! and_expr   := unary (AND unary)*
//! unary      := NOT unary | "(" or_expr ")" | input IS [NOT] term
//! consequent := output IS term
//! ```
//!
//! AND binds tighter than OR, both associate to the left.

use crate::error::{FuzzyError, Result};
use crate::variable::{InputVariable, OutputVariable};
use serde::{Deserialize, Serialize};

/// The condition of a rule, over input variables and terms by index.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Antecedent {
    /// `input is term`.
    Is {
        /// Index into the engine's inputs.
        input: usize,
        /// Index into that input's terms.
        term: usize,
    },
    /// `1 - x`.
    Not(Box<Antecedent>),
    /// Conjunction with the rule block's t-norm.
    And(Box<Antecedent>, Box<Antecedent>),
    /// Disjunction with the rule block's s-norm.
    Or(Box<Antecedent>, Box<Antecedent>),
}

impl Antecedent {
    /// True when the expression uses AND anywhere.
    pub fn uses_and(&self) -> bool {
        match self {
            Antecedent::Is { .. } => false,
            Antecedent::Not(e) => e.uses_and(),
            Antecedent::And(..) => true,
            Antecedent::Or(l, r) => l.uses_and() || r.uses_and(),
        }
    }

    /// True when the expression uses OR anywhere.
    pub fn uses_or(&self) -> bool {
        match self {
            Antecedent::Is { .. } => false,
            Antecedent::Not(e) => e.uses_or(),
            Antecedent::Or(..) => true,
            Antecedent::And(l, r) => l.uses_or() || r.uses_or(),
        }
    }

    pub(crate) fn for_each_leaf(&self, f: &mut impl FnMut(usize, usize)) {
        match self {
            Antecedent::Is { input, term } => f(*input, *term),
            Antecedent::Not(e) => e.for_each_leaf(f),
            Antecedent::And(l, r) | Antecedent::Or(l, r) => {
                l.for_each_leaf(f);
                r.for_each_leaf(f);
            }
        }
    }
}

/// `output is term`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Consequent {
    /// Index into the engine's outputs.
    pub output: usize,
    /// Index into that output's terms.
    pub term: usize,
}

/// One rule of a rule block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// The condition.
    pub antecedent: Antecedent,
    /// What it concludes, one or more outputs.
    pub consequents: Vec<Consequent>,
    /// Multiplies the firing degree (in `[0, 1]`, default 1).
    pub weight: f64,
}

/// Which file dialect a rule is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dialect {
    /// fuzzylite: lower-case keywords, consequents joined by `and`.
    Fll,
    /// IEC 61131-7: upper-case keywords, consequents joined by `,`.
    Fcl,
}

impl Rule {
    /// Parses rule text against the engine's variables; errors name the token.
    ///
    /// ```
    /// use fuzzy::{InputVariable, OutputVariable, Rule, Term, Membership};
    /// let tri = |a, b, c| Membership::Triangle { a, b, c };
    /// let x = InputVariable::new("x", 0.0, 1.0, vec![Term::new("lo", tri(0.0, 0.0, 1.0))]);
    /// let y = OutputVariable::new("y", 0.0, 1.0, vec![Term::new("hi", tri(0.0, 1.0, 1.0))]);
    /// let r = Rule::parse("if x is not lo then y is hi", &[x], &[y]).unwrap();
    /// assert_eq!(r.consequents.len(), 1);
    /// ```
    pub fn parse(text: &str, inputs: &[InputVariable], outputs: &[OutputVariable]) -> Result<Rule> {
        let toks = tokenize(text);
        let mut p = Parser {
            toks: &toks,
            pos: 0,
            inputs,
            outputs,
            depth: 0,
        };
        p.rule().map_err(|reason| FuzzyError::InvalidRule {
            rule: text.trim().to_string(),
            reason,
        })
    }

    /// Writes the rule back as text in the given dialect (without the FCL
    /// `RULE n :` prefix and `;`).
    pub fn to_text(
        &self,
        inputs: &[InputVariable],
        outputs: &[OutputVariable],
        d: Dialect,
    ) -> String {
        let kw = |s: &'static str| -> String {
            match d {
                Dialect::Fll => s.to_ascii_lowercase(),
                Dialect::Fcl => s.to_string(),
            }
        };
        let mut s = format!("{} ", kw("IF"));
        write_expr(&self.antecedent, inputs, d, &mut s);
        s.push(' ');
        s.push_str(&kw("THEN"));
        for (i, c) in self.consequents.iter().enumerate() {
            if i > 0 {
                s.push_str(match d {
                    Dialect::Fll => " and",
                    Dialect::Fcl => ",",
                });
            }
            let (vn, tn) = outputs
                .get(c.output)
                .and_then(|v| {
                    v.terms
                        .get(c.term)
                        .map(|t| (v.name.as_str(), t.name.as_str()))
                })
                .unwrap_or(("?", "?"));
            s.push_str(&format!(" {vn} {} {tn}", kw("IS")));
        }
        if self.weight != 1.0 {
            s.push_str(&format!(" {} {}", kw("WITH"), self.weight));
        }
        s
    }
}

fn write_expr(e: &Antecedent, inputs: &[InputVariable], d: Dialect, s: &mut String) {
    let kw = |w: &'static str| -> String {
        match d {
            Dialect::Fll => w.to_ascii_lowercase(),
            Dialect::Fcl => w.to_string(),
        }
    };
    let compound = |e: &Antecedent| matches!(e, Antecedent::And(..) | Antecedent::Or(..));
    match e {
        Antecedent::Is { input, term } => {
            let (vn, tn) = name_of(inputs, *input, *term);
            s.push_str(&format!("{vn} {} {tn}", kw("IS")));
        }
        Antecedent::Not(inner) => {
            if let Antecedent::Is { input, term } = **inner {
                let (vn, tn) = name_of(inputs, input, term);
                s.push_str(&format!("{vn} {} {} {tn}", kw("IS"), kw("NOT")));
            } else {
                s.push_str(&kw("NOT"));
                s.push_str(" (");
                write_expr(inner, inputs, d, s);
                s.push(')');
            }
        }
        Antecedent::And(l, r) | Antecedent::Or(l, r) => {
            let is_and = matches!(e, Antecedent::And(..));
            let paren_l = is_and && matches!(**l, Antecedent::Or(..));
            let paren_r = compound(r);
            wrap(l, paren_l, inputs, d, s);
            s.push(' ');
            s.push_str(&kw(if is_and { "AND" } else { "OR" }));
            s.push(' ');
            wrap(r, paren_r, inputs, d, s);
        }
    }
}

fn wrap(e: &Antecedent, paren: bool, inputs: &[InputVariable], d: Dialect, s: &mut String) {
    if paren {
        s.push('(');
        write_expr(e, inputs, d, s);
        s.push(')');
    } else {
        write_expr(e, inputs, d, s);
    }
}

fn name_of(inputs: &[InputVariable], input: usize, term: usize) -> (&str, &str) {
    inputs
        .get(input)
        .and_then(|v| {
            v.terms
                .get(term)
                .map(|t| (v.name.as_str(), t.name.as_str()))
        })
        .unwrap_or(("?", "?"))
}

fn tokenize(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for ch in text.chars() {
        if ch.is_whitespace() || matches!(ch, '(' | ')' | ',') {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            if !ch.is_whitespace() {
                out.push(ch.to_string());
            }
        } else {
            cur.push(ch);
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Deepest nesting of `(` and `not` a rule may have. The parser recurses once per level;
/// a limit keeps a hostile file (found by fuzzing: 100000 nested parentheses) from
/// overflowing the stack, and no real rule base comes near it.
pub const MAX_RULE_NESTING: usize = 64;

struct Parser<'a> {
    toks: &'a [String],
    pos: usize,
    inputs: &'a [InputVariable],
    outputs: &'a [OutputVariable],
    depth: usize,
}

type PResult<T> = std::result::Result<T, String>;

impl Parser<'_> {
    fn peek(&self) -> Option<&str> {
        self.toks.get(self.pos).map(String::as_str)
    }

    fn peek_kw(&self, kw: &str) -> bool {
        self.peek().is_some_and(|t| t.eq_ignore_ascii_case(kw))
    }

    fn next(&mut self, what: &str) -> PResult<&str> {
        let t = self
            .toks
            .get(self.pos)
            .ok_or_else(|| format!("expected {what}, found end of rule"))?;
        self.pos += 1;
        Ok(t.as_str())
    }

    fn expect_kw(&mut self, kw: &str) -> PResult<()> {
        let t = self.next(&format!("`{kw}`"))?;
        if t.eq_ignore_ascii_case(kw) {
            Ok(())
        } else {
            Err(format!("expected `{kw}`, found `{t}`"))
        }
    }

    fn rule(&mut self) -> PResult<Rule> {
        self.expect_kw("if")?;
        let antecedent = self.or_expr()?;
        self.expect_kw("then")?;
        let mut consequents = vec![self.consequent()?];
        while self.peek_kw("and") || self.peek() == Some(",") {
            self.pos += 1;
            consequents.push(self.consequent()?);
        }
        let mut weight = 1.0;
        if self.peek_kw("with") {
            self.pos += 1;
            let t = self.next("a weight")?;
            weight = t
                .parse::<f64>()
                .ok()
                .filter(|w| (0.0..=1.0).contains(w))
                .ok_or_else(|| format!("weight `{t}` is not a number in [0, 1]"))?;
        }
        if let Some(t) = self.peek() {
            return Err(format!("unexpected `{t}` after the rule"));
        }
        Ok(Rule {
            antecedent,
            consequents,
            weight,
        })
    }

    fn or_expr(&mut self) -> PResult<Antecedent> {
        let mut e = self.and_expr()?;
        while self.peek_kw("or") {
            self.pos += 1;
            let r = self.and_expr()?;
            e = Antecedent::Or(Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    fn and_expr(&mut self) -> PResult<Antecedent> {
        let mut e = self.unary()?;
        while self.peek_kw("and") {
            self.pos += 1;
            let r = self.unary()?;
            e = Antecedent::And(Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    fn unary(&mut self) -> PResult<Antecedent> {
        let nests = self.peek_kw("not") || self.peek() == Some("(");
        if nests {
            self.depth += 1;
            if self.depth > MAX_RULE_NESTING {
                return Err(format!(
                    "nesting of `(` and `not` deeper than {MAX_RULE_NESTING} levels"
                ));
            }
        }
        let e = self.unary_inner();
        if nests {
            self.depth -= 1;
        }
        e
    }

    fn unary_inner(&mut self) -> PResult<Antecedent> {
        if self.peek_kw("not") {
            self.pos += 1;
            return Ok(Antecedent::Not(Box::new(self.unary()?)));
        }
        if self.peek() == Some("(") {
            self.pos += 1;
            let e = self.or_expr()?;
            let t = self.next("`)`")?;
            if t != ")" {
                return Err(format!("expected `)`, found `{t}`"));
            }
            return Ok(e);
        }
        let var = self.next("an input variable")?.to_string();
        let input = self
            .inputs
            .iter()
            .position(|v| v.name == var)
            .ok_or_else(|| format!("unknown input variable `{var}`"))?;
        self.expect_kw("is")?;
        let negate = if self.peek_kw("not") {
            self.pos += 1;
            true
        } else {
            false
        };
        let tn = self.next("a term")?.to_string();
        let term = self
            .inputs
            .get(input)
            .and_then(|v| v.term_index(&tn))
            .ok_or_else(|| format!("input `{var}` has no term `{tn}`"))?;
        let leaf = Antecedent::Is { input, term };
        Ok(if negate {
            Antecedent::Not(Box::new(leaf))
        } else {
            leaf
        })
    }

    fn consequent(&mut self) -> PResult<Consequent> {
        let var = self.next("an output variable")?.to_string();
        let output = self
            .outputs
            .iter()
            .position(|v| v.name == var)
            .ok_or_else(|| format!("unknown output variable `{var}`"))?;
        self.expect_kw("is")?;
        let tn = self.next("a term")?.to_string();
        let term = self
            .outputs
            .get(output)
            .and_then(|v| v.term_index(&tn))
            .ok_or_else(|| format!("output `{var}` has no term `{tn}`"))?;
        Ok(Consequent { output, term })
    }
}
