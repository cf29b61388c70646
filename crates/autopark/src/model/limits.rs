//! The motion limits a timed trajectory keeps: speed, acceleration, steering angle and
//! steering rate. TPCAP scores against them, and a real car's actuators impose them; a
//! path alone says nothing about either, which is why trajectories carry time.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Bounds on |v|, |a|, |phi| and |omega| (omega the steering rate).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// |v|, m/s.
    pub v_mps: f64,
    /// |a|, m/s^2.
    pub a_mps2: f64,
    /// |phi|, rad.
    pub phi_rad: f64,
    /// |omega|, rad/s.
    pub omega_rad_s: f64,
}

impl Default for Limits {
    /// CommonParking's TPCAP vehicle: 2.5 m/s, 1 m/s^2, 0.7 rad, 0.5 rad/s.
    fn default() -> Self {
        Limits {
            v_mps: 2.5,
            a_mps2: 1.0,
            phi_rad: 0.7,
            omega_rad_s: 0.5,
        }
    }
}

/// A limit that cannot be kept: not finite, not positive, or a steering angle of a
/// quarter turn or more (no bicycle turns at pi/2).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("limits.{field} = {value}: {rule}")]
pub struct LimitsError {
    /// `v_mps`, `a_mps2`, `phi_rad` or `omega_rad_s`.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// The rule it breaks.
    pub rule: &'static str,
}

impl Limits {
    /// Checks every bound.
    ///
    /// ```
    /// use autopark::model::limits::Limits;
    /// assert!(Limits::default().check().is_ok());
    /// let bad = Limits { phi_rad: 2.0, ..Limits::default() };
    /// assert_eq!(bad.check().unwrap_err().to_string(),
    ///     "limits.phi_rad = 2: must be below pi/2");
    /// ```
    pub fn check(&self) -> Result<(), LimitsError> {
        for (field, value) in [
            ("v_mps", self.v_mps),
            ("a_mps2", self.a_mps2),
            ("phi_rad", self.phi_rad),
            ("omega_rad_s", self.omega_rad_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LimitsError {
                    field,
                    value,
                    rule: "must be finite and > 0",
                });
            }
        }
        if self.phi_rad >= std::f64::consts::FRAC_PI_2 {
            return Err(LimitsError {
                field: "phi_rad",
                value: self.phi_rad,
                rule: "must be below pi/2",
            });
        }
        Ok(())
    }
}
