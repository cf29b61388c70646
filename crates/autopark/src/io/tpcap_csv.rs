//! TPCAP case files (the Trajectory Planning Competition for Automated Parking, IEEE
//! ITSC 2022, Bai Li et al.).
//!
//! A case file is one flat list of comma-separated numbers, on one line or several
//! (LF or CRLF): start `x, y, theta`; goal `x, y, theta` (rear-axle centre, metres,
//! radians, not wrapped); the obstacle count `m`; `m` vertex counts; then the vertices
//! as `x, y` pairs, polygon by polygon, each ring closing implicitly. [`parse`] reads the
//! text; errors name the file, the token and the line.

use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Most obstacles a case may declare: far above any published case, low enough that a
/// corrupt count cannot make the reader allocate much.
pub const MAX_OBSTACLES: usize = 10_000;

/// Most vertices one obstacle may declare.
pub const MAX_VERTICES_PER_OBSTACLE: usize = 100_000;

/// A case as read from its file, in the file's coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TpcapCase {
    /// Where it came from (file name), for reports.
    pub name: String,
    /// Start pose (heading as given, not wrapped).
    pub start: Pose,
    /// Goal pose (heading as given, not wrapped).
    pub goal: Pose,
    /// Obstacle outlines as given: vertex lists, either winding, ring closing implicitly.
    pub obstacles: Vec<Vec<[f64; 2]>>,
}

/// Where in a file an error is: 1-based index of the number (token) and 1-based line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Position {
    /// 1-based index of the token among the file's numbers.
    pub token: usize,
    /// 1-based line.
    pub line: usize,
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "token {} (line {})", self.token, self.line)
    }
}

/// What is wrong with a case file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TpcapErrorKind {
    /// A field is not a number.
    #[error("{at}: {text:?} is not a number")]
    NotANumber {
        /// Where.
        at: Position,
        /// The field as written.
        text: String,
    },
    /// A field is empty (two commas in a row).
    #[error("{at}: empty field between two commas")]
    EmptyField {
        /// Where.
        at: Position,
    },
    /// A number is NaN or infinite.
    #[error("{at}: {text:?} is not finite; every number must be finite")]
    NonFinite {
        /// Where.
        at: Position,
        /// The field as written.
        text: String,
    },
    /// The file ends before the numbers its counts announce.
    #[error("{at}: the file ends after {got} numbers, but {needed} are needed ({what})")]
    TooFewNumbers {
        /// Just past the last number.
        at: Position,
        /// Numbers present.
        got: usize,
        /// Numbers needed.
        needed: usize,
        /// What was being read.
        what: String,
    },
    /// A count is not a whole number in its range.
    #[error("{at}: {what} = {value} is invalid: {rule}")]
    BadCount {
        /// Where.
        at: Position,
        /// Which count.
        what: String,
        /// Value given.
        value: f64,
        /// The rule it breaks.
        rule: String,
    },
    /// Numbers left after the last vertex.
    #[error("{at}: {extra} numbers after the last vertex (trailing junk)")]
    TrailingJunk {
        /// The first extra number.
        at: Position,
        /// How many extra numbers.
        extra: usize,
    },
}

/// A case file error: the file and what is wrong where.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}: {kind}")]
pub struct TpcapError {
    /// The file (or name) read.
    pub file: String,
    /// What is wrong.
    pub kind: TpcapErrorKind,
}

struct Token {
    value: f64,
    at: Position,
}

fn tokenize(text: &str) -> Result<(Vec<Token>, Position), TpcapErrorKind> {
    let mut out = Vec::new();
    let mut line_no = 0;
    for (i, line) in text.lines().enumerate() {
        line_no = i + 1;
        let fields: Vec<&str> = line.split(',').collect();
        let n = fields.len();
        for (j, raw) in fields.into_iter().enumerate() {
            let t = raw.trim();
            let at = Position {
                token: out.len() + 1,
                line: line_no,
            };
            if t.is_empty() {
                // A trailing comma, or a blank line, is tolerated; a hole is not.
                if j + 1 == n || (j == 0 && n == 1) {
                    continue;
                }
                return Err(TpcapErrorKind::EmptyField { at });
            }
            let value: f64 = t.parse().map_err(|_| TpcapErrorKind::NotANumber {
                at,
                text: t.chars().take(40).collect(),
            })?;
            if !value.is_finite() {
                return Err(TpcapErrorKind::NonFinite {
                    at,
                    text: t.to_string(),
                });
            }
            out.push(Token { value, at });
        }
    }
    let end = Position {
        token: out.len() + 1,
        line: line_no.max(1),
    };
    Ok((out, end))
}

fn count(tok: &Token, what: String, max: usize, min: usize) -> Result<usize, TpcapErrorKind> {
    let v = tok.value;
    let bad = |rule: String| TpcapErrorKind::BadCount {
        at: tok.at,
        what: what.clone(),
        value: v,
        rule,
    };
    if v.fract() != 0.0 {
        return Err(bad("must be a whole number".into()));
    }
    if v < min as f64 {
        return Err(bad(format!("must be at least {min}")));
    }
    if v > max as f64 {
        return Err(bad(format!("must be at most {max}")));
    }
    Ok(v as usize)
}

/// Parses a case from its text; `name` is used in errors and reports.
///
/// ```
/// use autopark::io::tpcap_csv::{parse, TpcapErrorKind};
/// let text = "0,0,0, 5,1,0.1, 1, 4, 10,10, 11,10, 11,11, 10,11\r\n";
/// let case = parse("tiny.csv", text).unwrap();
/// assert_eq!(case.obstacles.len(), 1);
/// assert_eq!(case.obstacles[0][2], [11.0, 11.0]);
/// // The vertex count promises 4 vertices, the file holds 3.
/// let err = parse("short.csv", "0,0,0,5,1,0.1,1,4,10,10,11,10,11,11").unwrap_err();
/// assert!(err.to_string().starts_with("short.csv: token 15 (line 1)"));
/// assert!(matches!(err.kind, TpcapErrorKind::TooFewNumbers { got: 14, needed: 16, .. }));
/// ```
pub fn parse(name: &str, text: &str) -> Result<TpcapCase, TpcapError> {
    parse_kind(name, text).map_err(|kind| TpcapError {
        file: name.to_string(),
        kind,
    })
}

fn parse_kind(name: &str, text: &str) -> Result<TpcapCase, TpcapErrorKind> {
    let (tokens, end) = tokenize(text)?;
    let need = |needed: usize, what: &str| -> Result<(), TpcapErrorKind> {
        if tokens.len() < needed {
            Err(TpcapErrorKind::TooFewNumbers {
                at: end,
                got: tokens.len(),
                needed,
                what: what.to_string(),
            })
        } else {
            Ok(())
        }
    };
    need(7, "start x, y, theta; goal x, y, theta; obstacle count")?;
    let v = |i: usize| tokens.get(i).map_or(0.0, |t| t.value);
    let start = Pose::new(v(0), v(1), v(2));
    let goal = Pose::new(v(3), v(4), v(5));
    let m = match tokens.get(6) {
        Some(t) => count(t, "obstacle count".into(), MAX_OBSTACLES, 0)?,
        None => 0,
    };
    need(7 + m, &format!("{m} vertex counts"))?;
    let mut sizes = Vec::with_capacity(m);
    for k in 0..m {
        if let Some(t) = tokens.get(7 + k) {
            sizes.push(count(
                t,
                format!("vertex count of obstacle {}", k + 1),
                MAX_VERTICES_PER_OBSTACLE,
                3,
            )?);
        }
    }
    let total: usize = sizes.iter().sum();
    need(
        7 + m + 2 * total,
        &format!("{total} vertices of {m} obstacles as x, y pairs"),
    )?;
    let mut obstacles = Vec::with_capacity(m);
    let mut i = 7 + m;
    for n in sizes {
        let mut ring = Vec::with_capacity(n);
        for _ in 0..n {
            ring.push([v(i), v(i + 1)]);
            i += 2;
        }
        obstacles.push(ring);
    }
    if let Some(t) = tokens.get(i) {
        return Err(TpcapErrorKind::TrailingJunk {
            at: t.at,
            extra: tokens.len() - i,
        });
    }
    Ok(TpcapCase {
        name: name.to_string(),
        start,
        goal,
        obstacles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> TpcapErrorKind {
        match parse("t.csv", text) {
            Err(e) => e.kind,
            Ok(c) => panic!("parsed {c:?}"),
        }
    }

    #[test]
    fn multi_line_crlf_and_trailing_commas_are_accepted() {
        let c = parse("t.csv", "1,2,3,\r\n4,5,6\r\n0\r\n").expect("valid");
        assert_eq!(c.start, Pose::new(1.0, 2.0, 3.0));
        assert_eq!(c.goal, Pose::new(4.0, 5.0, 6.0));
        assert!(c.obstacles.is_empty());
    }

    #[test]
    fn errors_name_token_and_line() {
        assert_eq!(
            err("1,2,3\n4,x,6,0"),
            TpcapErrorKind::NotANumber {
                at: Position { token: 5, line: 2 },
                text: "x".into()
            }
        );
        assert!(matches!(
            err("1,2,3,4,5,NaN,0"),
            TpcapErrorKind::NonFinite {
                at: Position { token: 6, line: 1 },
                ..
            }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,-1"),
            TpcapErrorKind::BadCount {
                at: Position { token: 7, .. },
                ..
            }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,1e12"),
            TpcapErrorKind::BadCount { .. }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,1,2.5"),
            TpcapErrorKind::BadCount {
                at: Position { token: 8, .. },
                ..
            }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,1,3,0,0,1,0,0,1,9\n"),
            TpcapErrorKind::TrailingJunk {
                at: Position { token: 15, line: 1 },
                extra: 1
            }
        ));
        assert!(matches!(
            err("1,2,3,,5,6,0"),
            TpcapErrorKind::EmptyField {
                at: Position { token: 4, line: 1 }
            }
        ));
        assert!(matches!(
            err("1,2,3"),
            TpcapErrorKind::TooFewNumbers {
                got: 3,
                needed: 7,
                ..
            }
        ));
    }
}
