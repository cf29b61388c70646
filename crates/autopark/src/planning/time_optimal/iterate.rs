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
}

/// The run structure: per run its gear; per interval its run.
#[derive(Debug, Clone)]
pub(super) struct Runs {
    /// Per run.
    pub(super) gear: Vec<Gear>,
    /// Per interval: its run.
    pub(super) of: Vec<usize>,
}
