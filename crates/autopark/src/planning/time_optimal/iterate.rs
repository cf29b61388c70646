//! The state the SCP iterates on.

use crate::model::path::Gear;
use crate::model::vehicle::Pose;

/// The reference the QP is linearised about.
#[derive(Debug, Clone)]
pub(super) struct Iterate {
    /// Rows, heading continuous.
    pub(super) poses: Vec<Pose>,
    /// Per interval: signed chord, m.
    pub(super) d: Vec<f64>,
    /// Per interval: curvature, 1/m.
    pub(super) kappa: Vec<f64>,
    /// Per interval: time step, s.
    pub(super) h: Vec<f64>,
    /// Per row: signed speed, m/s. The speed is linear in time between rows, so that
    /// the rows are the samples of a motion a car can drive (see the QP's speed).
    pub(super) u: Vec<f64>,
}

/// Row speeds for intervals `d`, `h` of runs `runs`: each interior row of a run the
/// mean of its two intervals' speeds, the rows at rest (both ends, each cusp) zero.
pub(super) fn row_speeds(d: &[f64], h: &[f64], runs: &Runs) -> Vec<f64> {
    let n = d.len();
    (0..=n)
        .map(|j| {
            if runs.at_rest(j) {
                0.0
            } else {
                0.5 * (d[j - 1] / h[j - 1] + d[j] / h[j])
            }
        })
        .collect()
}

/// The run structure: per run its gear; per interval its run.
#[derive(Debug, Clone)]
pub(super) struct Runs {
    /// Per run.
    pub(super) gear: Vec<Gear>,
    /// Per interval: its run.
    pub(super) of: Vec<usize>,
}

impl Runs {
    /// Whether row `j` is at rest: the first, the last, or a cusp.
    pub(super) fn at_rest(&self, j: usize) -> bool {
        j == 0 || j == self.of.len() || self.of[j - 1] != self.of[j]
    }
}
