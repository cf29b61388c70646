//! The world as data: the drivable boundary and the obstacles, each with a kind that
//! selects its margin.
//!
//! Margins (the paper's eps_safe) differ by what the obstacle is: 0.3 m is right for walls,
//! kerbs and the aisle, but measured against a 6.5 m space between two parked cars it leaves
//! no way in, so parked cars get a smaller default. The queries on a world (clearance,
//! validity) are in [`crate::collision`].

use crate::geometry::Polygon;
use serde::{Deserialize, Serialize};

/// What an obstacle is; selects its margin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleKind {
    /// A wall or building edge.
    Wall,
    /// A kerb at the back of a space.
    Kerb,
    /// A car parked in a space (every occupied space becomes one).
    ParkedCar,
    /// Anything else (a pillar, a cone, an obstacle that appears during a run).
    Other,
}

/// Margins by obstacle kind, metres. The clearance a footprint must keep from each.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Margins {
    /// Walls and the drivable area's boundary.
    pub wall_m: f64,
    /// Kerbs.
    pub kerb_m: f64,
    /// Parked cars.
    pub parked_car_m: f64,
    /// Other obstacles.
    pub other_m: f64,
}

impl Default for Margins {
    /// eps_safe = 0.3 m for walls, kerbs and others; 0.1 m for parked cars, the largest
    /// margin with which the arcs family still enters a 6.5 m space between two of them.
    fn default() -> Self {
        Margins {
            wall_m: 0.3,
            kerb_m: 0.3,
            parked_car_m: 0.1,
            other_m: 0.3,
        }
    }
}

impl Margins {
    /// No margin at all: the contact test.
    pub const ZERO: Margins = Margins {
        wall_m: 0.0,
        kerb_m: 0.0,
        parked_car_m: 0.0,
        other_m: 0.0,
    };
    /// The margin for one kind.
    pub fn for_kind(&self, kind: ObstacleKind) -> f64 {
        match kind {
            ObstacleKind::Wall => self.wall_m,
            ObstacleKind::Kerb => self.kerb_m,
            ObstacleKind::ParkedCar => self.parked_car_m,
            ObstacleKind::Other => self.other_m,
        }
    }
    /// Every margin at most `c`: for a plan from a pose already closer than the margins
    /// to something, which then keeps that smaller margin everywhere.
    ///
    /// ```
    /// use autopark::collision::Margins;
    /// let m = Margins::default().capped(0.2);
    /// assert_eq!((m.wall_m, m.parked_car_m), (0.2, 0.1));
    /// ```
    pub fn capped(&self, c: f64) -> Margins {
        self.min(&Margins::uniform(c))
    }

    /// The smaller of two margins, kind by kind.
    pub fn min(&self, other: &Margins) -> Margins {
        Margins {
            wall_m: self.wall_m.min(other.wall_m),
            kerb_m: self.kerb_m.min(other.kerb_m),
            parked_car_m: self.parked_car_m.min(other.parked_car_m),
            other_m: self.other_m.min(other.other_m),
        }
    }

    /// The same margin for every kind.
    pub fn uniform(m: f64) -> Margins {
        Margins {
            wall_m: m,
            kerb_m: m,
            parked_car_m: m,
            other_m: m,
        }
    }
}

/// Which obstacle: the car parked in a space is known by the space, so that a space's
/// own car can be told from the others without reading a display string.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleId {
    /// The car parked in the space with this id (every occupied space becomes one).
    ParkedCar(String),
    /// An obstacle by its name ("kerb", "pillar", a TPCAP outline).
    Named(String),
}

impl std::fmt::Display for ObstacleId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ObstacleId::ParkedCar(space) => write!(f, "parked car in {space}"),
            ObstacleId::Named(name) => f.write_str(name),
        }
    }
}

/// One obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    /// Which obstacle; its `Display` is the name reports use.
    pub id: ObstacleId,
    /// What it is.
    pub kind: ObstacleKind,
    /// Its outline.
    pub polygon: Polygon,
}

/// Where a footprint may be: inside the drivable boundary and away from the obstacles.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct World {
    /// The drivable area; `None` means unbounded.
    pub boundary: Option<Polygon>,
    /// Obstacles.
    pub obstacles: Vec<Obstacle>,
}
