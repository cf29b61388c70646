//! Scenario files in TOML: the file's own types (degrees and km/h appear only in fields
//! whose names say so) and their check into a [`Scenario`], once, with errors that name
//! the file, the field, the value and the rule. Text in, scenario out: opening the file is
//! the caller's business (the CLI's).

use crate::collision::{Margins, Obstacle, ObstacleId, ObstacleKind};
use crate::geometry::{OrientedRect, Polygon};
pub use crate::io::pose_file::PoseFile;
use crate::model::scenario::{Event, EventKind, Scenario, ScenarioError, KERB_ROOM_M};
use crate::model::settings::{ControllerSettings, PlannerSettings};
use crate::model::space::{Entry, Side, Space, SpaceKind};
use crate::model::vehicle::{Pose, Vehicle};
use crate::planning::optimiser::MAX_GA_EVALUATIONS;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// The vehicle as written in a file (degrees and km/h in the names that say so).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleFile {
    /// Overall length, m.
    pub length: f64,
    /// Overall width, m.
    pub width: f64,
    /// Wheelbase, m.
    pub wheelbase: f64,
    /// Front overhang, m.
    pub front_overhang: f64,
    /// Rear overhang, m.
    pub rear_overhang: f64,
    /// Steering limit, degrees.
    pub phi_max_deg: f64,
    /// Manoeuvring speed, km/h.
    pub speed_kmh: f64,
}

impl Default for VehicleFile {
    fn default() -> Self {
        let c = Vehicle::camry();
        VehicleFile {
            length: c.length,
            width: c.width,
            wheelbase: c.wheelbase,
            front_overhang: c.front_overhang,
            rear_overhang: c.rear_overhang,
            phi_max_deg: c.phi_max_rad.to_degrees(),
            speed_kmh: c.speed_mps * 3.6,
        }
    }
}

/// An obstacle as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    /// Name for reports.
    #[serde(default)]
    pub name: String,
    /// What it is (wall, kerb, parked_car, other).
    #[serde(default = "default_kind")]
    pub kind: ObstacleKind,
    /// Outline vertices `[x, y]`, either winding.
    pub polygon: Vec<[f64; 2]>,
}

fn default_kind() -> ObstacleKind {
    ObstacleKind::Other
}

/// A space as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceFile {
    /// Unique id.
    pub id: String,
    /// parallel | perpendicular | angled.
    pub kind: SpaceKind,
    /// Centre `[x, y]`.
    pub center: [f64; 2],
    /// Length along the heading, m (paper: 6.5).
    #[serde(default = "default_len")]
    pub length_m: f64,
    /// Width, m (paper: 2.5).
    #[serde(default = "default_width")]
    pub width_m: f64,
    /// Heading a parked car faces, degrees.
    #[serde(default)]
    pub heading_deg: f64,
    /// Side of the space the aisle is on, seen along the heading.
    #[serde(default = "default_side")]
    pub aisle_side: Side,
    /// Whether a car stands in it at the start.
    #[serde(default)]
    pub occupied: bool,
    /// For an angled bay, the angle between its axis and the aisle, degrees (default 60);
    /// a perpendicular bay is 90.
    #[serde(default)]
    pub angle_deg: Option<f64>,
    /// How a bay is entered: `reverse` (default; the heading points out of the bay) or
    /// `forward` (nose first; the heading points into the bay).
    #[serde(default)]
    pub entry: Option<Entry>,
}

fn default_len() -> f64 {
    6.5
}
fn default_width() -> f64 {
    2.5
}
fn default_side() -> Side {
    Side::Left
}

/// A timed event as written in a file: exactly one of `occupy` or `obstacle`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventFile {
    /// Time, s from the start.
    pub at_s: f64,
    /// A space id that becomes occupied.
    #[serde(default)]
    pub occupy: Option<String>,
    /// An obstacle that appears.
    #[serde(default)]
    pub obstacle: Option<ObstacleFile>,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name.
    #[serde(default)]
    pub name: String,
    /// The lot it happens in, as its sensors name it on the broker (`autopark/LOT/...`;
    /// default: `name`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lot: Option<String>,
    /// One line on what it shows.
    #[serde(default)]
    pub description: String,
    /// Seed of every random choice.
    #[serde(default)]
    pub seed: u64,
    /// The car.
    #[serde(default)]
    pub vehicle: VehicleFile,
    /// Start pose.
    pub start: PoseFile,
    /// Drivable area outline `[x, y]`.
    pub drivable: Vec<[f64; 2]>,
    /// Margins by obstacle kind.
    #[serde(default)]
    pub margins: Margins,
    /// Planner settings.
    #[serde(default)]
    pub planner: PlannerSettings,
    /// Controller settings.
    #[serde(default)]
    pub controller: ControllerSettings,
    /// The car driven (default: the realistic preset).
    #[serde(default)]
    pub plant: crate::io::plant_table::PlantFile,
    /// Static obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleFile>,
    /// Spaces.
    #[serde(default)]
    pub spaces: Vec<SpaceFile>,
    /// Timed events.
    #[serde(default)]
    pub events: Vec<EventFile>,
    /// Many cars ([`crate::io::fleet_toml`]); none for a single-car scenario.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cars: Vec<crate::io::fleet_toml::CarFile>,
    /// The aisles of a garage ([`crate::io::aisle_table`]); none for a lot whose one
    /// aisle lies between its rows of spaces.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aisles: Vec<crate::io::aisle_table::AisleFile>,
    /// Motion limits of the plan's timed trajectory ([`LimitsFile`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsFile>,
}

/// The `[limits]` table: each bound optional. `v_mps`, `a_mps2` and `omega_rad_s`
/// default to TPCAP's (2.5 m/s, 1 m/s^2, 0.5 rad/s); `phi_rad` to the scenario car's
/// own lock (after the curvature reserve), which is what its paths are planned with.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsFile {
    /// |v|, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_mps: Option<f64>,
    /// |a|, m/s^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_mps2: Option<f64>,
    /// |phi|, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi_rad: Option<f64>,
    /// |omega|, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_rad_s: Option<f64>,
}

impl LimitsFile {
    /// The limits, missing bounds filled in for a car that steers to `phi_max_rad`.
    pub fn resolve(&self, phi_max_rad: f64) -> crate::model::limits::Limits {
        let d = crate::model::limits::Limits::default();
        crate::model::limits::Limits {
            v_mps: self.v_mps.unwrap_or(d.v_mps),
            a_mps2: self.a_mps2.unwrap_or(d.a_mps2),
            phi_rad: self.phi_rad.unwrap_or(phi_max_rad),
            omega_rad_s: self.omega_rad_s.unwrap_or(d.omega_rad_s),
        }
    }
}

/// Parses and checks scenario text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    check(parse_raw(text, file)?, file)
}

/// Parses scenario text into the file's fields, unchecked (what [`check`] takes; the
/// Python package keeps it for `Scenario.to_dict`).
pub fn parse_raw(text: &str, file: &str) -> Result<ScenarioFile, ScenarioError> {
    toml::from_str(text).map_err(|e| ScenarioError::Parse {
        file: file.to_string(),
        message: e.to_string().trim_end().replace('\n', "\n  "),
    })
}

/// The file as TOML text (what `parse` reads back).
pub fn to_text(file: &ScenarioFile) -> Result<String, toml::ser::Error> {
    toml::to_string(file)
}

/// Checks a parsed file.
pub fn check(raw: ScenarioFile, file: &str) -> Result<Scenario, ScenarioError> {
    let c = Check { file };
    let mut vehicle = c.vehicle(&raw.vehicle)?;
    let r = raw.planner.curvature_reserve;
    if !(r.is_finite() && (0.0..0.5).contains(&r)) {
        return Err(c.bad(
            "planner.curvature_reserve".into(),
            r.to_string(),
            "must lie in [0, 0.5)",
        ));
    }
    // The scenario's car is the planner's: its lock keeps the reserve.
    vehicle.phi_max_rad = ((1.0 - r) * vehicle.phi_max_rad.tan()).atan();
    let drivable = c.polygon("drivable".into(), &raw.drivable)?;
    c.settings(&raw)?;
    let obstacles = c.obstacles(&raw.obstacles)?;
    let spaces = c.spaces(&raw, &vehicle, &drivable)?;
    let start = Pose::new(raw.start.x, raw.start.y, raw.start.theta_deg.to_radians());
    if !start.is_finite() {
        return Err(c.bad("start".into(), format!("{:?}", raw.start), "must be finite"));
    }
    let ids: BTreeSet<String> = spaces.iter().map(|s| s.id.clone()).collect();
    let aisles = crate::io::aisle_table::check_aisles(&raw.aisles, &vehicle, file)?;
    let events = c.events(&raw.events, &ids)?;
    let plant = raw
        .plant
        .resolve()
        .map_err(|(field, value, rule)| c.bad(format!("plant.{field}"), value, &rule))?;
    let limits = raw.limits.unwrap_or_default().resolve(vehicle.phi_max_rad);
    limits
        .check()
        .map_err(|e| c.bad(format!("limits.{}", e.field), e.value.to_string(), e.rule))?;
    let mut scenario = Scenario {
        lot: raw.lot.unwrap_or_else(|| raw.name.clone()),
        name: raw.name,
        description: raw.description,
        seed: raw.seed,
        vehicle,
        start,
        drivable,
        obstacles,
        spaces,
        margins: raw.margins,
        planner: raw.planner,
        controller: raw.controller,
        plant,
        events,
        cars: Vec::new(),
        aisles,
        limits,
    };
    let slack = scenario
        .checker(&scenario.world())
        .with_margins(Margins::ZERO)
        .slack(start);
    if slack.distance_m <= 0.0 {
        let what = match slack.obstacle {
            Some(i) => scenario
                .world()
                .obstacles
                .get(i)
                .map_or("an obstacle".to_string(), |o| o.id.to_string()),
            None => "the drivable area's boundary".to_string(),
        };
        return Err(c.bad(
            "start".into(),
            format!("{:?}", raw.start),
            &format!("the car's footprint there touches {what}"),
        ));
    }
    scenario.cars = crate::io::fleet_toml::check_cars(&raw.cars, &scenario, file)?;
    Ok(scenario)
}

/// The checks of one file, each naming `file` in its error.
struct Check<'f> {
    file: &'f str,
}

impl Check<'_> {
    fn bad(&self, field: String, value: String, rule: &str) -> ScenarioError {
        ScenarioError::invalid(self.file, field, value, rule)
    }

    fn finite_pos(&self, field: &str, v: f64) -> Result<(), ScenarioError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.bad(
                field.into(),
                v.to_string(),
                "must be a positive finite number",
            ))
        }
    }

    fn polygon(&self, field: String, pts: &[[f64; 2]]) -> Result<Polygon, ScenarioError> {
        Polygon::new(pts.iter().map(|p| DVec2::new(p[0], p[1])).collect())
            .map_err(|e| self.bad(field, format!("{pts:?}"), &e.to_string()))
    }

    fn vehicle(&self, vf: &VehicleFile) -> Result<Vehicle, ScenarioError> {
        self.finite_pos("vehicle.length", vf.length)?;
        self.finite_pos("vehicle.width", vf.width)?;
        self.finite_pos("vehicle.wheelbase", vf.wheelbase)?;
        self.finite_pos("vehicle.speed_kmh", vf.speed_kmh)?;
        for (n, v) in [
            ("vehicle.front_overhang", vf.front_overhang),
            ("vehicle.rear_overhang", vf.rear_overhang),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(self.bad(n.into(), v.to_string(), "must be a finite number >= 0"));
            }
        }
        if !(vf.phi_max_deg.is_finite() && vf.phi_max_deg > 0.0 && vf.phi_max_deg < 90.0) {
            return Err(self.bad(
                "vehicle.phi_max_deg".into(),
                vf.phi_max_deg.to_string(),
                "must lie in (0, 90) degrees",
            ));
        }
        let sum = vf.front_overhang + vf.wheelbase + vf.rear_overhang;
        if (sum - vf.length).abs() > 1e-3 {
            return Err(self.bad(
                "vehicle.length".into(),
                vf.length.to_string(),
                &format!("must equal front_overhang + wheelbase + rear_overhang = {sum:.4}"),
            ));
        }
        Ok(Vehicle {
            length: vf.length,
            width: vf.width,
            wheelbase: vf.wheelbase,
            front_overhang: vf.front_overhang,
            rear_overhang: vf.rear_overhang,
            phi_max_rad: vf.phi_max_deg.to_radians(),
            speed_mps: vf.speed_kmh / 3.6,
        })
    }

    /// Margins, planner and controller settings.
    fn settings(&self, raw: &ScenarioFile) -> Result<(), ScenarioError> {
        for (n, v) in [
            ("margins.wall_m", raw.margins.wall_m),
            ("margins.kerb_m", raw.margins.kerb_m),
            ("margins.parked_car_m", raw.margins.parked_car_m),
            ("margins.other_m", raw.margins.other_m),
            ("planner.eps_safe_m", raw.planner.eps_safe_m),
        ] {
            if !(v.is_finite() && (0.0..=5.0).contains(&v)) {
                return Err(self.bad(
                    n.into(),
                    v.to_string(),
                    "must be a finite margin in [0, 5] m",
                ));
            }
        }
        if raw.planner.population > 100_000 {
            return Err(self.bad(
                "planner.population".into(),
                raw.planner.population.to_string(),
                "must be at most 100000",
            ));
        }
        if raw.planner.generations > 1_000_000 {
            return Err(self.bad(
                "planner.generations".into(),
                raw.planner.generations.to_string(),
                "must be at most 1000000",
            ));
        }
        if raw.planner.population < 2 {
            return Err(self.bad(
                "planner.population".into(),
                raw.planner.population.to_string(),
                "must be at least 2",
            ));
        }
        if raw.planner.generations < 1 {
            return Err(self.bad(
                "planner.generations".into(),
                raw.planner.generations.to_string(),
                "must be at least 1",
            ));
        }
        let evaluations = raw
            .planner
            .population
            .saturating_mul(raw.planner.generations);
        if evaluations > MAX_GA_EVALUATIONS {
            return Err(self.bad(
                "planner.generations".into(),
                raw.planner.generations.to_string(),
                &format!(
                    "population x generations = {evaluations} must be at most {MAX_GA_EVALUATIONS}"
                ),
            ));
        }
        for (i, w) in raw.planner.weights.iter().enumerate() {
            if !(w.is_finite() && *w >= 0.0) {
                return Err(self.bad(
                    format!("planner.weights[{i}]"),
                    w.to_string(),
                    "must be a finite number >= 0",
                ));
            }
        }
        if raw.planner.weights.iter().all(|w| *w == 0.0) {
            return Err(self.bad(
                "planner.weights".into(),
                format!("{:?}", raw.planner.weights),
                "at least one weight must be positive",
            ));
        }
        self.finite_pos("controller.dt_s", raw.controller.dt_s)?;
        self.finite_pos("controller.max_time_s", raw.controller.max_time_s)?;
        if raw.controller.dt_s > 1.0 {
            return Err(self.bad(
                "controller.dt_s".into(),
                raw.controller.dt_s.to_string(),
                "must be at most 1 s",
            ));
        }
        Ok(())
    }

    fn obstacles(&self, raw: &[ObstacleFile]) -> Result<Vec<Obstacle>, ScenarioError> {
        let mut obstacles = Vec::new();
        for (i, o) in raw.iter().enumerate() {
            let p = self.polygon(format!("obstacles[{i}].polygon"), &o.polygon)?;
            let name = if o.name.is_empty() {
                format!("obstacle {i}")
            } else {
                o.name.clone()
            };
            obstacles.push(Obstacle {
                id: ObstacleId::Named(name),
                kind: o.kind,
                polygon: p,
            });
        }
        Ok(obstacles)
    }

    /// Every space, each checked alone, then for unique ids and no overlap.
    fn spaces(
        &self,
        raw: &ScenarioFile,
        vehicle: &Vehicle,
        drivable: &Polygon,
    ) -> Result<Vec<Space>, ScenarioError> {
        let mut spaces: Vec<Space> = Vec::new();
        let mut ids = BTreeSet::new();
        for (i, sf) in raw.spaces.iter().enumerate() {
            let f = |x: &str| format!("spaces[{i}].{x}");
            if sf.id.trim().is_empty() {
                return Err(self.bad(f("id"), format!("{:?}", sf.id), "must not be empty"));
            }
            if !ids.insert(sf.id.clone()) {
                return Err(self.bad(
                    f("id"),
                    format!("{:?}", sf.id),
                    "must be unique among the spaces",
                ));
            }
            let space = self.space(i, sf, vehicle, &raw.margins, drivable)?;
            // Overlap: shrink by 1 mm so that spaces sharing an edge are allowed.
            let shrunk = OrientedRect {
                center: space.center,
                half: DVec2::new(0.5 * space.length_m - 1e-3, 0.5 * space.width_m - 1e-3),
                axis_u: DVec2::new(space.heading_rad.cos(), space.heading_rad.sin()),
            };
            let reach = |s: &Space| 0.5 * s.length_m.hypot(s.width_m);
            for (j, other) in spaces.iter().enumerate() {
                // Farther apart than their half-diagonals: cannot overlap (keeps a
                // 10 000-space garage's check from building 10^8 outlines).
                if (other.center - space.center).length() > reach(other) + reach(&space) {
                    continue;
                }
                if let Some(op) = other.polygon() {
                    if crate::geometry::rect_intersects_polygon(&shrunk, &op) {
                        return Err(self.bad(
                            f("center"),
                            format!("{:?}", sf.center),
                            &format!("the space overlaps spaces[{j}] ({})", other.id),
                        ));
                    }
                }
            }
            spaces.push(space);
        }
        Ok(spaces)
    }

    /// One space (`spaces[i]`), alone: its numbers, its kind's options, inside the
    /// drivable area and large enough for the car.
    fn space(
        &self,
        i: usize,
        sf: &SpaceFile,
        vehicle: &Vehicle,
        margins: &Margins,
        drivable: &Polygon,
    ) -> Result<Space, ScenarioError> {
        let f = |x: &str| format!("spaces[{i}].{x}");
        self.finite_pos(&f("length_m"), sf.length_m)?;
        self.finite_pos(&f("width_m"), sf.width_m)?;
        if !(sf.center[0].is_finite() && sf.center[1].is_finite()) {
            return Err(self.bad(f("center"), format!("{:?}", sf.center), "must be finite"));
        }
        if !sf.heading_deg.is_finite() {
            return Err(self.bad(
                f("heading_deg"),
                sf.heading_deg.to_string(),
                "must be finite",
            ));
        }
        let mut space = Space {
            id: sf.id.clone(),
            kind: sf.kind,
            center: DVec2::new(sf.center[0], sf.center[1]),
            length_m: sf.length_m,
            width_m: sf.width_m,
            heading_rad: sf.heading_deg.to_radians(),
            aisle_side: sf.aisle_side,
            occupied: sf.occupied,
            goal_offset_m: 0.0,
            bay_angle_rad: match sf.kind {
                SpaceKind::Parallel => 0.0,
                SpaceKind::Perpendicular => std::f64::consts::FRAC_PI_2,
                SpaceKind::Angled => sf.angle_deg.unwrap_or(60.0).to_radians(),
            },
            entry: sf.entry.unwrap_or_default(),
        };
        if sf.kind == SpaceKind::Parallel && sf.entry == Some(Entry::Forward) {
            return Err(self.bad(
                f("entry"),
                "forward".to_string(),
                "a parallel space is entered in reverse; `forward` is for perpendicular and angled bays",
            ));
        }
        if let Some(a) = sf.angle_deg {
            if sf.kind != SpaceKind::Angled {
                return Err(self.bad(f("angle_deg"), a.to_string(), "is only for angled bays"));
            }
            if !(a.is_finite() && (15.0..=89.0).contains(&a)) {
                return Err(self.bad(
                    f("angle_deg"),
                    a.to_string(),
                    "must lie in [15, 89] degrees",
                ));
            }
        }
        if space.kind == SpaceKind::Parallel {
            space.goal_offset_m = space.kerb_goal_offset(vehicle, margins.kerb_m + KERB_ROOM_M);
        }
        if let Some(c) = space.corners().iter().find(|c| !drivable.contains(**c)) {
            return Err(self.bad(
                f("center"),
                format!("{:?}", sf.center),
                &format!("the space must lie inside the drivable area; its corner ({:.3}, {:.3}) does not", c.x, c.y),
            ));
        }
        if sf.width_m < vehicle.width {
            return Err(self.bad(
                f("width_m"),
                sf.width_m.to_string(),
                &format!("must hold the car's width {}", vehicle.width),
            ));
        }
        if sf.length_m < vehicle.length {
            return Err(self.bad(
                f("length_m"),
                sf.length_m.to_string(),
                &format!("must hold the car's length {}", vehicle.length),
            ));
        }
        Ok(space)
    }

    fn events(
        &self,
        raw: &[EventFile],
        ids: &BTreeSet<String>,
    ) -> Result<Vec<Event>, ScenarioError> {
        let mut events = Vec::new();
        for (i, e) in raw.iter().enumerate() {
            let f = |x: &str| format!("events[{i}].{x}");
            if !(e.at_s.is_finite() && e.at_s >= 0.0) {
                return Err(self.bad(
                    f("at_s"),
                    e.at_s.to_string(),
                    "must be a finite time >= 0 s",
                ));
            }
            let kind = match (&e.occupy, &e.obstacle) {
                (Some(id), None) => {
                    if !ids.contains(id) {
                        return Err(self.bad(
                            f("occupy"),
                            format!("{id:?}"),
                            "must name a space of this scenario",
                        ));
                    }
                    EventKind::Occupy(id.clone())
                }
                (None, Some(o)) => {
                    let p = self.polygon(f("obstacle.polygon"), &o.polygon)?;
                    let name = if o.name.is_empty() {
                        format!("event obstacle {i}")
                    } else {
                        o.name.clone()
                    };
                    EventKind::Obstacle(Obstacle {
                        id: ObstacleId::Named(name),
                        kind: o.kind,
                        polygon: p,
                    })
                }
                _ => {
                    return Err(self.bad(
                        format!("events[{i}]"),
                        "{..}".into(),
                        "needs exactly one of `occupy` or `obstacle`",
                    ))
                }
            };
            events.push(Event { at_s: e.at_s, kind });
        }
        events.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        Ok(events)
    }
}
