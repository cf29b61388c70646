//! The FCL tokenizer: words, numbers (kept with their spelling, so errors quote
//! the text as written) and symbols, each with its 1-based line. Comments are dropped
//! here, so the parser never sees them.

use super::perr;
use crate::error::Result;

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    Word(String),
    Num(f64, String),
    Sym(&'static str),
}

impl Tok {
    pub(super) fn show(&self) -> String {
        match self {
            Tok::Word(w) => w.clone(),
            Tok::Num(_, raw) => raw.clone(),
            Tok::Sym(s) => s.to_string(),
        }
    }
}

pub(super) fn lex(text: &str) -> Result<Vec<(Tok, usize)>> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0usize, 1usize);
    let at = |k: usize| chars.get(k).copied().unwrap_or('\0');
    while i < chars.len() {
        let c = at(i);
        if c == '\n' {
            line += 1;
            i += 1;
        } else if c.is_whitespace() {
            i += 1;
        } else if c == '(' && at(i + 1) == '*' {
            let start = line;
            i += 2;
            loop {
                if i >= chars.len() {
                    return Err(perr(start, "comment `(*` is never closed".into()));
                }
                if at(i) == '*' && at(i + 1) == ')' {
                    i += 2;
                    break;
                }
                if at(i) == '\n' {
                    line += 1;
                }
                i += 1;
            }
        } else if c == '/' && at(i + 1) == '/' {
            while i < chars.len() && at(i) != '\n' {
                i += 1;
            }
        } else if c.is_ascii_digit()
            || ((c == '-' || c == '+' || c == '.')
                && (at(i + 1).is_ascii_digit() || at(i + 1) == '.')
                && !(c == '.' && at(i + 1) == '.'))
        {
            let start = i;
            i += 1;
            while i < chars.len() {
                let d = at(i);
                let exp_sign = (d == '-' || d == '+') && matches!(at(i - 1), 'e' | 'E');
                if d.is_ascii_digit()
                    || d == 'e'
                    || d == 'E'
                    || exp_sign
                    || (d == '.' && at(i + 1) != '.')
                {
                    i += 1;
                } else {
                    break;
                }
            }
            let raw: String = chars[start..i].iter().collect();
            let v = raw
                .parse::<f64>()
                .map_err(|_| perr(line, format!("`{raw}` is not a number")))?;
            out.push((Tok::Num(v, raw), line));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (at(i).is_ascii_alphanumeric() || at(i) == '_') {
                i += 1;
            }
            out.push((Tok::Word(chars[start..i].iter().collect()), line));
        } else {
            let sym = match (c, at(i + 1)) {
                (':', '=') => ":=",
                ('.', '.') => "..",
                (':', _) => ":",
                (';', _) => ";",
                ('(', _) => "(",
                (')', _) => ")",
                (',', _) => ",",
                _ => return Err(perr(line, format!("unexpected character `{c}`"))),
            };
            i += sym.len();
            out.push((Tok::Sym(sym), line));
        }
    }
    Ok(out)
}

/// A cursor over the tokens; the grammar's pieces build on its expect-or-fail steps.
pub(super) struct P {
    pub(super) toks: Vec<(Tok, usize)>,
    pub(super) pos: usize,
}

impl P {
    pub(super) fn line(&self) -> usize {
        self.toks
            .get(self.pos)
            .or_else(|| self.toks.last())
            .map_or(1, |t| t.1)
    }

    pub(super) fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }

    pub(super) fn peek_kw(&self, kw: &str) -> bool {
        matches!(self.peek(), Some(Tok::Word(w)) if w.eq_ignore_ascii_case(kw))
    }

    pub(super) fn next(&mut self, what: &str) -> Result<Tok> {
        let line = self.line();
        let t = self
            .toks
            .get(self.pos)
            .map(|t| t.0.clone())
            .ok_or_else(|| perr(line, format!("expected {what}, found end of file")))?;
        self.pos += 1;
        Ok(t)
    }

    pub(super) fn word(&mut self, what: &str) -> Result<String> {
        let line = self.line();
        match self.next(what)? {
            Tok::Word(w) => Ok(w),
            t => Err(perr(line, format!("expected {what}, found `{}`", t.show()))),
        }
    }

    pub(super) fn number(&mut self, what: &str) -> Result<f64> {
        let line = self.line();
        match self.next(what)? {
            Tok::Num(v, _) => Ok(v),
            t => Err(perr(line, format!("expected {what}, found `{}`", t.show()))),
        }
    }

    pub(super) fn kw(&mut self, kw: &str) -> Result<()> {
        let line = self.line();
        let t = self.next(&format!("`{kw}`"))?;
        match &t {
            Tok::Word(w) if w.eq_ignore_ascii_case(kw) => Ok(()),
            _ => Err(perr(line, format!("expected `{kw}`, found `{}`", t.show()))),
        }
    }

    pub(super) fn sym(&mut self, s: &'static str) -> Result<()> {
        let line = self.line();
        let t = self.next(&format!("`{s}`"))?;
        if t == Tok::Sym(s) {
            Ok(())
        } else {
            Err(perr(line, format!("expected `{s}`, found `{}`", t.show())))
        }
    }
}
