//! The checked scenario: a lot, its spaces, the car, the settings and timed events, in SI
//! units. Files are read by [`crate::io::scenario_toml`], which checks every field once.

use crate::geometry::Polygon;
use crate::model::settings::{ControllerSettings, PlannerSettings};
use crate::model::space::Space;
use crate::model::vehicle::{Pose, Vehicle};
use crate::model::world::{Margins, Obstacle, ObstacleId, ObstacleKind, World};
use serde::{Deserialize, Serialize};

/// Room kept beyond the kerb margin between the parked car and the kerb, metres: what the
/// rear corner dips when the car turns in the space (at most about 0.17 m for the Camry).
pub const KERB_ROOM_M: f64 = 0.2;

/// A bad scenario: where, what and which rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Not TOML, or a field of the wrong type or name.
    #[error("{file}: {message}")]
    Parse {
        /// File path.
        file: String,
        /// The TOML parser's message, with line and column.
        message: String,
    },
    /// A value that breaks a rule.
    #[error("{file}: field `{field}` = {value}: {rule}")]
    Invalid {
        /// File path.
        file: String,
        /// Dotted field path, e.g. `spaces[2].width_m`.
        field: String,
        /// The offending value as written.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
}

impl ScenarioError {
    /// The [`ScenarioError::Invalid`] of `file`: the readers' one way to name a field, its
    /// value and the rule.
    pub fn invalid(file: &str, field: String, value: String, rule: &str) -> Self {
        ScenarioError::Invalid {
            file: file.to_string(),
            field,
            value,
            rule: rule.to_string(),
        }
    }
}

/// What happens during a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum EventKind {
    /// A space becomes occupied.
    Occupy(String),
    /// An obstacle appears.
    Obstacle(Obstacle),
    /// A sensor of the lot reports a space (live runs; not in scenario files).
    Sensor(String, crate::model::space_state::SpaceState),
}

/// A checked timed event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time, s.
    pub at_s: f64,
    /// What happens.
    pub kind: EventKind,
}

/// A checked scenario, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// The lot it happens in, as its sensors name it (the scenario's name unless the
    /// file says otherwise): the scenarios on one geometry share it.
    #[serde(default)]
    pub lot: String,
    /// Description.
    pub description: String,
    /// Seed.
    pub seed: u64,
    /// The car.
    pub vehicle: Vehicle,
    /// Start pose.
    pub start: Pose,
    /// Drivable area.
    pub drivable: Polygon,
    /// Static obstacles (not the occupied spaces).
    pub obstacles: Vec<Obstacle>,
    /// Spaces in file order.
    pub spaces: Vec<Space>,
    /// Margins.
    pub margins: Margins,
    /// Planner settings.
    pub planner: PlannerSettings,
    /// Controller settings.
    pub controller: ControllerSettings,
    /// The car driven in simulation (the `[plant]` table; realistic by default).
    #[serde(default)]
    pub plant: crate::model::plant::PlantParams,
    /// Events sorted by time.
    pub events: Vec<Event>,
    /// Many cars (the `[[cars]]` tables, [`crate::sim::fleet`]); empty for the
    /// single-car scenario, which then runs exactly as before.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cars: Vec<crate::model::fleet::CarTask>,
    /// The declared aisles of a garage (the `[[aisles]]` tables); empty for a lot whose
    /// one aisle the kernel takes from its rows of spaces.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aisles: Vec<crate::model::aisle::Aisle>,
    /// The motion limits a timed trajectory of the plan keeps (the `[limits]` table,
    /// `io::scenario_toml::LimitsFile`): `autopark plan` times its path under them.
    #[serde(default)]
    pub limits: crate::model::limits::Limits,
}

impl Scenario {
    /// The world: drivable boundary, static obstacles, and a parked car in every occupied
    /// space (the whole space rectangle: we do not know where in it the car stands).
    pub fn world(&self) -> World {
        self.world_where(|s| s.occupied)
    }

    /// The world with a parked car in every space for which `occupied` holds (see
    /// [`crate::model::lot_state::LotState::world`]).
    pub fn world_where(&self, occupied: impl Fn(&Space) -> bool) -> World {
        let mut obstacles = self.obstacles.clone();
        for s in self.spaces.iter().filter(|s| occupied(s)) {
            if let Some(p) = s.polygon() {
                obstacles.push(Obstacle {
                    id: ObstacleId::ParkedCar(s.id.clone()),
                    kind: ObstacleKind::ParkedCar,
                    polygon: p,
                });
            }
        }
        World {
            boundary: Some(self.drivable.clone()),
            obstacles,
        }
    }

    /// The car as driven: the planner's car with the whole lock, without the planner's
    /// curvature reserve.
    pub fn driven_vehicle(&self) -> Vehicle {
        let r = self.planner.curvature_reserve;
        Vehicle {
            phi_max_rad: (self.vehicle.phi_max_rad.tan() / (1.0 - r)).atan(),
            ..self.vehicle
        }
    }

    /// Plans with curvature reserve `r` from now on (see
    /// [`PlannerSettings::curvature_reserve`]); the driven car keeps its whole lock.
    pub fn set_curvature_reserve(&mut self, r: f64) {
        let lock = self.driven_vehicle().phi_max_rad;
        self.planner.curvature_reserve = r;
        self.vehicle.phi_max_rad = ((1.0 - r) * lock.tan()).atan();
    }

    /// The space with this id.
    pub fn space(&self, id: &str) -> Option<&Space> {
        self.spaces.iter().find(|s| s.id == id)
    }
}
