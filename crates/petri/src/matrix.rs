//! Dense labelled integer matrices: the incidence matrices W-, W+ and W.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::net::Net;

/// A dense `rows x cols` integer matrix with row and column labels, stored row-major.
///
/// Labels are kept so that `Display` prints the matrix the way the paper writes
/// W+ and W-: a header row `*  T1 T2 ...` and one row per place, `P1  0 1 ...`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<i64>,
    row_labels: Vec<String>,
    col_labels: Vec<String>,
}

impl Matrix {
    /// A zero matrix; labels default to the row / column number when too few are given.
    pub fn zeros(
        rows: usize,
        cols: usize,
        row_labels: Vec<String>,
        col_labels: Vec<String>,
    ) -> Self {
        let mut row_labels = row_labels;
        row_labels.truncate(rows);
        while row_labels.len() < rows {
            row_labels.push(row_labels.len().to_string());
        }
        let mut col_labels = col_labels;
        col_labels.truncate(cols);
        while col_labels.len() < cols {
            col_labels.push(col_labels.len().to_string());
        }
        Matrix {
            rows,
            cols,
            data: vec![0; rows * cols],
            row_labels,
            col_labels,
        }
    }

    /// Number of rows (places).
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// Number of columns (transitions).
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// Row labels (place ids).
    pub fn row_labels(&self) -> &[String] {
        &self.row_labels
    }
    /// Column labels (transition ids).
    pub fn col_labels(&self) -> &[String] {
        &self.col_labels
    }

    /// Entry (row, col), `None` outside the matrix.
    pub fn get(&self, row: usize, col: usize) -> Option<i64> {
        if row < self.rows && col < self.cols {
            self.data.get(row * self.cols + col).copied()
        } else {
            None
        }
    }

    /// Entry addressed by labels (place id, transition id).
    pub fn get_by_label(&self, row: &str, col: &str) -> Option<i64> {
        let r = self.row_labels.iter().position(|l| l == row)?;
        let c = self.col_labels.iter().position(|l| l == col)?;
        self.get(r, c)
    }

    /// Set entry (row, col); returns false outside the matrix.
    #[must_use = "false means the entry was outside the matrix"]
    pub fn set(&mut self, row: usize, col: usize, value: i64) -> bool {
        if row < self.rows && col < self.cols {
            if let Some(slot) = self.data.get_mut(row * self.cols + col) {
                *slot = value;
                return true;
            }
        }
        false
    }

    /// One row as a slice.
    pub fn row(&self, row: usize) -> Option<&[i64]> {
        if row < self.rows {
            self.data.get(row * self.cols..(row + 1) * self.cols)
        } else {
            None
        }
    }

    /// Matrix-vector product `self * v` (e.g. W sigma); `None` if `v.len() != cols`.
    pub fn mul_vec(&self, v: &[i64]) -> Option<Vec<i64>> {
        if v.len() != self.cols {
            return None;
        }
        Some(
            (0..self.rows)
                .map(|r| {
                    self.row(r)
                        .unwrap_or(&[])
                        .iter()
                        .zip(v)
                        .map(|(a, b)| a * b)
                        .sum()
                })
                .collect(),
        )
    }

    /// Entry-wise `self - other`; `None` if the shapes differ. Labels are kept from `self`.
    pub fn sub(&self, other: &Matrix) -> Option<Matrix> {
        if self.rows != other.rows || self.cols != other.cols {
            return None;
        }
        let mut out = self.clone();
        for (a, b) in out.data.iter_mut().zip(&other.data) {
            *a -= b;
        }
        Some(out)
    }
}

impl fmt::Display for Matrix {
    /// The paper's layout: a `*` corner, transition labels across, one row per
    /// place, columns right-aligned to the widest entry.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lw = self
            .row_labels
            .iter()
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(0)
            .max(1);
        let widths: Vec<usize> = (0..self.cols)
            .map(|c| {
                let label = self
                    .col_labels
                    .get(c)
                    .map(|l| l.chars().count())
                    .unwrap_or(0);
                let entries = (0..self.rows)
                    .filter_map(|r| self.get(r, c))
                    .map(|v| v.to_string().len())
                    .max()
                    .unwrap_or(1);
                label.max(entries)
            })
            .collect();
        write!(f, "{:<lw$}", "*")?;
        for (c, w) in widths.iter().enumerate() {
            write!(
                f,
                " {:>w$}",
                self.col_labels.get(c).map(String::as_str).unwrap_or("")
            )?;
        }
        writeln!(f)?;
        for r in 0..self.rows {
            write!(
                f,
                "{:<lw$}",
                self.row_labels.get(r).map(String::as_str).unwrap_or("")
            )?;
            for (c, w) in widths.iter().enumerate() {
                write!(f, " {:>w$}", self.get(r, c).unwrap_or(0))?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

impl Net {
    fn blank_matrix(&self) -> Matrix {
        Matrix::zeros(
            self.place_count(),
            self.transition_count(),
            self.places().map(|(_, p)| p.id().to_string()).collect(),
            self.transitions()
                .map(|(_, t)| t.id().to_string())
                .collect(),
        )
    }

    /// W-: the input (pre) incidence matrix, places x transitions, entry = weight
    /// of the arc place -> transition.
    pub fn pre_matrix(&self) -> Matrix {
        let mut m = self.blank_matrix();
        for (t, tr) in self.transitions() {
            for &(p, w) in tr.inputs() {
                let _ = m.set(p.index(), t.index(), i64::from(w));
            }
        }
        m
    }

    /// W+: the output (post) incidence matrix, places x transitions.
    pub fn post_matrix(&self) -> Matrix {
        let mut m = self.blank_matrix();
        for (t, tr) in self.transitions() {
            for &(p, w) in tr.outputs() {
                let _ = m.set(p.index(), t.index(), i64::from(w));
            }
        }
        m
    }

    /// W = W+ - W-: the incidence matrix of the state equation M' = M + W sigma.
    pub fn incidence_matrix(&self) -> Matrix {
        let post = self.post_matrix();
        post.sub(&self.pre_matrix()).unwrap_or(post)
    }
}
