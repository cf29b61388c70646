//! A pose as scenario files write it: metres and a heading in degrees. One type for the
//! scenario's `start` and the `[[cars]]` tables' `start` and `exit`, in a file of its
//! own so that both readers use it without depending on each other.

use serde::{Deserialize, Serialize};

/// A pose as written in a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseFile {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, degrees.
    pub theta_deg: f64,
}
