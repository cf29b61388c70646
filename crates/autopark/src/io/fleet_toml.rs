//! The `[[cars]]` tables of a scenario file: many cars in one lot. Either an arriving car
//! (`id`, `arrive_s`, `start = {x, y, theta_deg}`) or a parked one that leaves (`id`,
//! `leave = "S3"`, `depart_s`, `exit = {x, y, theta_deg}`). Checked once, with errors
//! naming the file, the field (`cars[2].arrive_s`), the value and the rule.

use crate::collision::Margins;
pub use crate::io::pose_file::PoseFile;
use crate::model::fleet::{CarKind, CarTask, MAX_CARS};
use crate::model::scenario::{Scenario, ScenarioError};
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// One `[[cars]]` table as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarFile {
    /// Unique id.
    pub id: String,
    /// Arrival time at the gate, s (arriving cars).
    #[serde(default)]
    pub arrive_s: Option<f64>,
    /// Where the arriving car enters the lot.
    #[serde(default)]
    pub start: Option<PoseFile>,
    /// The occupied space a leaving car stands in.
    #[serde(default)]
    pub leave: Option<String>,
    /// When the leaving car sets off, s.
    #[serde(default)]
    pub depart_s: Option<f64>,
    /// Where the leaving car leaves the lot.
    #[serde(default)]
    pub exit: Option<PoseFile>,
}

fn bad(file: &str, field: String, value: String, rule: &str) -> ScenarioError {
    ScenarioError::invalid(file, field, value, rule)
}

fn time(file: &str, field: String, v: Option<f64>) -> Result<f64, ScenarioError> {
    match v {
        Some(t) if t.is_finite() && t >= 0.0 => Ok(t),
        Some(t) => Err(bad(
            file,
            field,
            t.to_string(),
            "must be a finite time >= 0 s",
        )),
        None => Err(bad(file, field, "(missing)".into(), "is required")),
    }
}

/// A pose inside the drivable area whose footprint touches nothing of the static world
/// (the occupied spaces included): where a car can stand.
fn pose(
    file: &str,
    field: String,
    sc: &Scenario,
    p: Option<PoseFile>,
) -> Result<Pose, ScenarioError> {
    let Some(p) = p else {
        return Err(bad(file, field, "(missing)".into(), "is required"));
    };
    let pose = Pose::new(p.x, p.y, p.theta_deg.to_radians());
    if !pose.is_finite() {
        return Err(bad(file, field, format!("{p:?}"), "must be finite"));
    }
    let world = sc.world();
    let slack = sc.checker(&world).with_margins(Margins::ZERO).slack(pose);
    if slack.distance_m <= 0.0 {
        return Err(bad(
            file,
            field,
            format!("{p:?}"),
            "the car's footprint there must lie inside the drivable area and touch nothing",
        ));
    }
    Ok(pose)
}

/// Checks the cars against the checked rest of the scenario: unique non-empty ids, at
/// most [`MAX_CARS`], finite times >= 0, exactly one of the two kinds, a leaving car's
/// space exists and is occupied and no two cars leave one space, poses where a car can
/// stand.
pub fn check_cars(
    raw: &[CarFile],
    sc: &Scenario,
    file: &str,
) -> Result<Vec<CarTask>, ScenarioError> {
    if raw.len() > MAX_CARS {
        return Err(bad(
            file,
            "cars".into(),
            raw.len().to_string(),
            &format!("at most {MAX_CARS} cars"),
        ));
    }
    let mut ids = BTreeSet::new();
    let mut leaving = BTreeSet::new();
    let mut cars = Vec::with_capacity(raw.len());
    for (i, c) in raw.iter().enumerate() {
        let f = |x: &str| format!("cars[{i}].{x}");
        if c.id.trim().is_empty() {
            return Err(bad(
                file,
                f("id"),
                format!("{:?}", c.id),
                "must not be empty",
            ));
        }
        if !ids.insert(c.id.clone()) {
            return Err(bad(
                file,
                f("id"),
                format!("{:?}", c.id),
                "must be unique among the cars",
            ));
        }
        let arriving = c.arrive_s.is_some() || c.start.is_some();
        let departing = c.leave.is_some() || c.depart_s.is_some() || c.exit.is_some();
        let task = match (arriving, departing) {
            (true, false) => CarTask {
                id: c.id.clone(),
                arrive_s: time(file, f("arrive_s"), c.arrive_s)?,
                kind: CarKind::Park {
                    start: pose(file, f("start"), sc, c.start)?,
                },
            },
            (false, true) => {
                let depart_s = time(file, f("depart_s"), c.depart_s)?;
                let Some(space) = c.leave.clone() else {
                    return Err(bad(file, f("leave"), "(missing)".into(), "is required"));
                };
                match sc.space(&space) {
                    None => {
                        return Err(bad(
                            file,
                            f("leave"),
                            format!("{space:?}"),
                            "must name a space of this scenario",
                        ))
                    }
                    Some(s) if !s.occupied => {
                        return Err(bad(
                            file,
                            f("leave"),
                            format!("{space:?}"),
                            "must name an occupied space (the leaving car stands in it)",
                        ))
                    }
                    Some(_) => {}
                }
                if !leaving.insert(space.clone()) {
                    return Err(bad(
                        file,
                        f("leave"),
                        format!("{space:?}"),
                        "another car already leaves this space",
                    ));
                }
                let exit = pose(file, f("exit"), sc, c.exit)?;
                CarTask {
                    id: c.id.clone(),
                    arrive_s: depart_s,
                    kind: CarKind::Leave { space, exit },
                }
            }
            _ => {
                return Err(bad(
                    file,
                    format!("cars[{i}]"),
                    "{..}".into(),
                    "needs either `arrive_s` and `start` (a car that parks) or `leave`, `depart_s` and `exit` (a parked car that leaves), not both",
                ))
            }
        };
        cars.push(task);
    }
    Ok(cars)
}
