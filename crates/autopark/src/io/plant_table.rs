//! The scenario file's `[plant]` table: a preset by name, then any field over it, in the
//! file's units (degrees where the file writes angles).

use crate::model::plant::{PlantParams, PRESETS};
use serde::{Deserialize, Serialize};

/// `[plant]` as written. Every field but `preset` replaces the preset's value.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantFile {
    /// `ideal`, `realistic` (the default) or `harsh`.
    pub preset: Option<String>,
    /// Steering rate limit at the wheels, deg/s; 0 for none.
    pub steer_rate_deg_s: Option<f64>,
    /// Steering lag time constant, s.
    pub steer_lag_s: Option<f64>,
    /// Steering dead time, s.
    pub steer_dead_time_s: Option<f64>,
    /// Steering command noise, deg.
    pub steer_noise_deg: Option<f64>,
    /// Speed lag time constant, s.
    pub speed_lag_s: Option<f64>,
    /// Acceleration limit, m/s^2; 0 for none.
    pub accel_mps2: Option<f64>,
    /// True wheelbase over the planner's.
    pub wheelbase_factor: Option<f64>,
    /// True wheel angle over the actuator's.
    pub steer_gain: Option<f64>,
    /// Position noise, m.
    pub pose_noise_m: Option<f64>,
    /// Heading noise, deg.
    pub heading_noise_deg: Option<f64>,
    /// Position bias (stationary standard deviation), m.
    pub bias_m: Option<f64>,
    /// Heading bias (stationary standard deviation), deg.
    pub bias_heading_deg: Option<f64>,
    /// Bias correlation time, s.
    pub bias_time_s: Option<f64>,
    /// Range of the car's own sensing of a space's pose relative to it, m; 0: none.
    pub slot_range_m: Option<f64>,
    /// Position noise of that sensing, m.
    pub slot_noise_m: Option<f64>,
    /// Heading noise of that sensing, deg.
    pub slot_noise_heading_deg: Option<f64>,
}

impl PlantFile {
    /// The plant this table describes, or `(field, value, rule)` for the first bad field
    /// (field names without the `plant.` prefix).
    pub fn resolve(&self) -> Result<PlantParams, (String, String, String)> {
        let name = self.preset.as_deref().unwrap_or("realistic");
        let mut p = PlantParams::preset(name).ok_or_else(|| {
            (
                "preset".to_string(),
                format!("\"{name}\""),
                format!("must be one of {}", PRESETS.join(", ")),
            )
        })?;
        let rad = f64::to_radians;
        let limit = |v: f64| if v == 0.0 { None } else { Some(v) };
        if let Some(v) = self.steer_rate_deg_s {
            p.steer_rate_rad_s = limit(v).map(rad);
            if v < 0.0 {
                p.steer_rate_rad_s = Some(rad(v));
            }
        }
        if let Some(v) = self.accel_mps2 {
            p.accel_mps2 = if v < 0.0 { Some(v) } else { limit(v) };
        }
        let set = |dst: &mut f64, v: Option<f64>, f: fn(f64) -> f64| {
            if let Some(v) = v {
                *dst = f(v);
            }
        };
        let id = |v: f64| v;
        set(&mut p.steer_lag_s, self.steer_lag_s, id);
        set(&mut p.steer_dead_time_s, self.steer_dead_time_s, id);
        set(&mut p.steer_noise_rad, self.steer_noise_deg, rad);
        set(&mut p.speed_lag_s, self.speed_lag_s, id);
        set(&mut p.wheelbase_factor, self.wheelbase_factor, id);
        set(&mut p.steer_gain, self.steer_gain, id);
        set(&mut p.pose_noise_m, self.pose_noise_m, id);
        set(&mut p.heading_noise_rad, self.heading_noise_deg, rad);
        set(&mut p.bias_m, self.bias_m, id);
        set(&mut p.bias_heading_rad, self.bias_heading_deg, rad);
        set(&mut p.bias_time_s, self.bias_time_s, id);
        set(&mut p.slot_range_m, self.slot_range_m, id);
        set(&mut p.slot_noise_m, self.slot_noise_m, id);
        set(
            &mut p.slot_noise_heading_rad,
            self.slot_noise_heading_deg,
            rad,
        );
        p.check()
            .map_err(|(field, v, rule)| (field.to_string(), format!("{v}"), rule.to_string()))?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_preset_with_one_field_changed() {
        let f: PlantFile = toml::from_str("preset = \"ideal\"\nsteer_rate_deg_s = 30.0").unwrap();
        let p = f.resolve().unwrap();
        assert!((p.steer_rate_rad_s.unwrap() - 30f64.to_radians()).abs() < 1e-12);
        assert_eq!(p.steer_lag_s, 0.0);
        assert_eq!(
            PlantFile::default().resolve().unwrap(),
            PlantParams::realistic()
        );
    }

    #[test]
    fn bad_values_name_the_field() {
        let f: PlantFile = toml::from_str("preset = \"sporty\"").unwrap();
        assert_eq!(f.resolve().unwrap_err().0, "preset");
        let f: PlantFile = toml::from_str("steer_dead_time_s = 9.0").unwrap();
        let (field, value, rule) = f.resolve().unwrap_err();
        assert_eq!((field.as_str(), value.as_str()), ("steer_dead_time_s", "9"));
        assert!(rule.contains("[0, 2]"), "{rule}");
        let f: PlantFile = toml::from_str("steer_rate_deg_s = -3.0").unwrap();
        assert_eq!(f.resolve().unwrap_err().0, "steer_rate_deg_s");
        assert!(toml::from_str::<PlantFile>("colour = 1").is_err());
        let f: PlantFile = toml::from_str("slot_range_m = -1.0").unwrap();
        let (field, value, rule) = f.resolve().unwrap_err();
        assert_eq!((field.as_str(), value.as_str()), ("slot_range_m", "-1"));
        assert!(rule.contains("[0, 50]"), "{rule}");
        let f: PlantFile = toml::from_str("slot_noise_heading_deg = 45.0").unwrap();
        assert_eq!(f.resolve().unwrap_err().0, "slot_noise_heading_deg");
        let f: PlantFile = toml::from_str("slot_range_m = 5.0").unwrap();
        assert_eq!(f.resolve().unwrap().slot_range_m, 5.0);
    }
}
