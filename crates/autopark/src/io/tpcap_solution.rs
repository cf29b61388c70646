//! A TPCAP solution file: `t,x,y,theta` rows (rear-axle pose, seconds, metres, radians),
//! an optional header line, time strictly increasing. Every bad row is refused with its
//! line number and the rule it breaks.

use serde::{Deserialize, Serialize};

/// Most rows a solution may have: 10^6 (a 1000 s trajectory at 1 ms).
pub const MAX_ROWS: usize = 1_000_000;
/// Longest trajectory scored, seconds: the 1 ms collision frames stay under 3.6 * 10^6.
pub const MAX_DURATION_S: f64 = 3600.0;

/// One row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Rear-axle x, m.
    pub x: f64,
    /// Rear-axle y, m.
    pub y: f64,
    /// Heading, radians (not necessarily wrapped).
    pub theta: f64,
}

/// A bad solution file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolutionError {
    /// A row that breaks a rule.
    #[error("{file}: line {line}: `{text}`: {rule}")]
    Line {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// The line as written (cut at 80 characters).
        text: String,
        /// The rule.
        rule: String,
    },
    /// The whole file breaks a rule.
    #[error("{file}: {rule}")]
    File {
        /// File name.
        file: String,
        /// The rule.
        rule: String,
    },
}

/// The submission's text: a `t,x,y,theta` header, then one row per sample, each number
/// to 1e-10 (the steps of a spread steering jump, tens of micrometres long, are read
/// from these differences: `planning::steer_spread`). The CLI's `solution.csv` and the
/// Python package's `solution_csv` are both this text.
pub fn to_text(rows: &[[f64; 4]]) -> String {
    let mut out = String::from("t,x,y,theta\n");
    for [t, x, y, th] in rows {
        out.push_str(&format!("{t:.10},{x:.10},{y:.10},{th:.10}\n"));
    }
    out
}

/// Parses solution text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Vec<Sample>, SolutionError> {
    let mut rows: Vec<Sample> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        let bad = |rule: &str| SolutionError::Line {
            file: file.to_string(),
            line,
            text: trimmed.chars().take(80).collect(),
            rule: rule.to_string(),
        };
        if rows.is_empty() && line == 1 && trimmed.replace(' ', "") == "t,x,y,theta" {
            continue;
        }
        let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        if fields.len() != 4 {
            return Err(bad(&format!(
                "expected 4 comma-separated numbers (t,x,y,theta), found {}",
                fields.len()
            )));
        }
        let mut v = [0.0f64; 4];
        for (slot, (name, f)) in v
            .iter_mut()
            .zip(["t", "x", "y", "theta"].iter().zip(&fields))
        {
            *slot = f
                .parse::<f64>()
                .map_err(|_| bad(&format!("{name} = `{f}` is not a number")))?;
            if !slot.is_finite() {
                return Err(bad(&format!("{name} = {f} must be finite")));
            }
        }
        let s = Sample {
            t: v[0],
            x: v[1],
            y: v[2],
            theta: v[3],
        };
        if let Some(prev) = rows.last() {
            if s.t <= prev.t {
                return Err(bad(&format!(
                    "time must increase: {} after {}",
                    s.t, prev.t
                )));
            }
        }
        if rows.len() >= MAX_ROWS {
            return Err(bad(&format!("more than {MAX_ROWS} rows")));
        }
        if let Some(first) = rows.first() {
            if s.t - first.t > MAX_DURATION_S {
                return Err(bad(&format!(
                    "the trajectory lasts more than {MAX_DURATION_S} s"
                )));
            }
        }
        rows.push(s);
    }
    if rows.len() < 2 {
        return Err(SolutionError::File {
            file: file.to_string(),
            rule: format!("needs at least 2 rows, found {}", rows.len()),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_our_own_format() {
        let s = parse("t,x,y,theta\n0.000,1,2,0.1\n0.050,1.1,2,0.1\n", "s.csv").unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[1].x, 1.1);
    }

    #[test]
    fn the_text_written_reads_back_to_1e10() {
        // A micro-step of 5e-5 m at 16 m from the origin: its length reads back to
        // within 2e-10 m, 4e-6 of itself.
        let rows = [
            [0.0, -16.0199004975124, -13.5, 0.2],
            [0.1, -16.0198504975124, -13.5, 0.2],
        ];
        let back = parse(&to_text(&rows), "s.csv").unwrap();
        assert_eq!(back.len(), 2);
        let ds = back[1].x - back[0].x;
        assert!((ds - 5e-5).abs() < 2e-10, "{ds}");
        assert!(to_text(&rows).starts_with("t,x,y,theta\n0.0000000000,-16.0199004975,"));
    }

    #[test]
    fn bad_rows_name_their_line_and_rule() {
        let e = |t: &str| parse(t, "s.csv").unwrap_err().to_string();
        assert!(
            e("0,0,0,0\n0,1,0,0\n").contains("line 2")
                && e("0,0,0,0\n0,1,0,0\n").contains("time must increase")
        );
        assert!(e("0,0,0\n").contains("line 1: `0,0,0`: expected 4"));
        assert!(e("0,0,0,0\n1,NaN,0,0\n").contains("x = NaN must be finite"));
        assert!(e("0,0,0,0\n1,abc,0,0\n").contains("x = `abc` is not a number"));
        assert!(e("0,0,0,0\n4000,0,0,0\n").contains("lasts more than 3600"));
        assert!(e("t,x,y,theta\n0,0,0,0\n").contains("at least 2 rows"));
        let many: String = (0..=MAX_ROWS)
            .map(|i| format!("{},0,0,0\n", i as f64 * 1e-3))
            .collect();
        assert!(e(&many).contains("more than 1000000 rows"));
    }
}
