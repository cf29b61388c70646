//! The `[[aisles]]` tables of a scenario file: the aisles of a garage
//! (`id`, `from = [x, y]`, `to = [x, y]`, `width_m`, `one_way`). Optional: a lot without
//! them has the one aisle between its rows of spaces. Checked once, with errors naming
//! the file, the field (`aisles[1].width_m`), the value and the rule.

use crate::model::aisle::{Aisle, MAX_AISLES};
use crate::model::scenario::ScenarioError;
use crate::model::vehicle::Vehicle;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// Widest aisle accepted, metres: wider bands are open areas, not aisles.
pub const MAX_AISLE_WIDTH_M: f64 = 50.0;

/// One `[[aisles]]` table as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AisleFile {
    /// Unique id.
    pub id: String,
    /// Start of the centreline `[x, y]`, metres.
    pub from: [f64; 2],
    /// End of the centreline `[x, y]`, metres: the aisle runs from `from` to `to`.
    pub to: [f64; 2],
    /// Width, metres.
    pub width_m: f64,
    /// Cars drive only from `from` to `to` (default: two-way).
    #[serde(default)]
    pub one_way: bool,
}

fn bad(file: &str, field: String, value: String, rule: &str) -> ScenarioError {
    ScenarioError::invalid(file, field, value, rule)
}

/// Checks the tables: at most [`MAX_AISLES`], unique non-empty ids, finite ends at
/// least a car length apart, a width between the car's and [`MAX_AISLE_WIDTH_M`].
pub fn check_aisles(
    raw: &[AisleFile],
    vehicle: &Vehicle,
    file: &str,
) -> Result<Vec<Aisle>, ScenarioError> {
    if raw.len() > MAX_AISLES {
        return Err(bad(
            file,
            "aisles".into(),
            raw.len().to_string(),
            &format!("at most {MAX_AISLES} aisles"),
        ));
    }
    let mut ids = BTreeSet::new();
    let mut out = Vec::with_capacity(raw.len());
    for (i, a) in raw.iter().enumerate() {
        let f = |x: &str| format!("aisles[{i}].{x}");
        if a.id.trim().is_empty() {
            return Err(bad(
                file,
                f("id"),
                format!("{:?}", a.id),
                "must not be empty",
            ));
        }
        if !ids.insert(a.id.clone()) {
            return Err(bad(
                file,
                f("id"),
                format!("{:?}", a.id),
                "is already used by another aisle",
            ));
        }
        for (name, p) in [("from", a.from), ("to", a.to)] {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(bad(file, f(name), format!("{p:?}"), "must be finite"));
            }
        }
        let (from, to) = (DVec2::from(a.from), DVec2::from(a.to));
        if (to - from).length() < vehicle.length {
            return Err(bad(
                file,
                f("to"),
                format!("{:?}", a.to),
                &format!(
                    "must lie at least the car's length ({:.2} m) from `from`",
                    vehicle.length
                ),
            ));
        }
        if !(a.width_m.is_finite() && (vehicle.width..=MAX_AISLE_WIDTH_M).contains(&a.width_m)) {
            return Err(bad(
                file,
                f("width_m"),
                a.width_m.to_string(),
                &format!(
                    "must lie between the car's width ({:.2} m) and {MAX_AISLE_WIDTH_M} m",
                    vehicle.width
                ),
            ));
        }
        out.push(Aisle {
            id: a.id.clone(),
            from,
            to,
            width_m: a.width_m,
            one_way: a.one_way,
        });
    }
    Ok(out)
}

/// The tables of checked aisles (what [`check_aisles`] reads back).
pub fn to_files(aisles: &[Aisle]) -> Vec<AisleFile> {
    aisles
        .iter()
        .map(|a| AisleFile {
            id: a.id.clone(),
            from: a.from.to_array(),
            to: a.to.to_array(),
            width_m: a.width_m,
            one_way: a.one_way,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(width_m: f64, to: [f64; 2]) -> AisleFile {
        AisleFile {
            id: "A1".into(),
            from: [0.0, 0.0],
            to,
            width_m,
            one_way: false,
        }
    }

    #[test]
    fn bad_fields_are_named() {
        let v = Vehicle::camry();
        let e = check_aisles(&[one(1.0, [20.0, 0.0])], &v, "g.toml").unwrap_err();
        assert!(e.to_string().contains("aisles[0].width_m` = 1"), "{e}");
        let e = check_aisles(&[one(6.0, [2.0, 0.0])], &v, "g.toml").unwrap_err();
        assert!(e.to_string().contains("aisles[0].to"), "{e}");
        let e = check_aisles(&[one(6.0, [f64::NAN, 0.0])], &v, "g.toml").unwrap_err();
        assert!(e.to_string().contains("must be finite"), "{e}");
        let twice = [one(6.0, [20.0, 0.0]), one(6.0, [0.0, 20.0])];
        let e = check_aisles(&twice, &v, "g.toml").unwrap_err();
        assert!(e.to_string().contains("aisles[1].id"), "{e}");
        let ok = check_aisles(&[one(6.0, [20.0, 0.0])], &v, "g.toml").unwrap();
        assert_eq!(to_files(&ok), vec![one(6.0, [20.0, 0.0])]);
    }
}
