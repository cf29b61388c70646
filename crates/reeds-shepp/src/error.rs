//! Typed errors for queries and sampling.

use thiserror::Error;

/// Why a query or a sampling request was refused.
///
/// Every variant names the offending field and value, so a caller can report the
/// problem without re-deriving it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RsError {
    /// A coordinate, heading, radius or step is NaN or infinite.
    #[error("{field} = {value} is not finite")]
    NonFinite {
        /// Name of the offending input, e.g. `"goal.x"`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The turning radius must be strictly positive.
    #[error("turning_radius = {0} must be > 0")]
    NonPositiveRadius(f64),
    /// The sampling step must be strictly positive.
    #[error("step = {0} must be > 0")]
    NonPositiveStep(f64),
    /// Sampling at this step would allocate more samples than [`crate::MAX_SAMPLES`].
    #[error("sampling would need {needed} samples, more than the limit of {limit}")]
    TooManySamples {
        /// Samples the request would need.
        needed: f64,
        /// The limit.
        limit: usize,
    },
    /// No word of the family produced a path. For finite inputs this happens only when
    /// the goal is more than 1e150 turning radii from the start (e.g. 1e300 m with
    /// r = 1 m), beyond what the formulas evaluate without overflow.
    #[error("no Reeds-Shepp word solves this query (goal more than 1e150 turning radii away?)")]
    NoPath,
}

/// Checks that `value` is finite, naming it as `field` otherwise.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, RsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RsError::NonFinite { field, value })
    }
}

/// Checks a turning radius: finite and strictly positive.
pub(crate) fn radius(value: f64) -> Result<f64, RsError> {
    let r = finite("turning_radius", value)?;
    if r > 0.0 {
        Ok(r)
    } else {
        Err(RsError::NonPositiveRadius(r))
    }
}

/// Checks a pose given as `(x, y, theta)`, naming the pose as `which`.
pub(crate) fn pose(
    which: [&'static str; 3],
    p: (f64, f64, f64),
) -> Result<(f64, f64, f64), RsError> {
    Ok((
        finite(which[0], p.0)?,
        finite(which[1], p.1)?,
        finite(which[2], p.2)?,
    ))
}
