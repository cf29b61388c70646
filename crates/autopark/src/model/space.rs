//! Parking spaces and the frame each manoeuvre is designed in.
//!
//! A space's frame has its origin at the goal pose of the rear axle (the car centred in
//! the space, facing along the space's heading) and +y toward the aisle. Manoeuvres are
//! designed for the aisle on the space's left (the car drives past with the space on its
//! right); a space whose aisle is on its right uses the mirrored manoeuvre (y -> -y).

use crate::geometry::Polygon;
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// How a space is laid out relative to its aisle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpaceKind {
    /// Along the aisle.
    Parallel,
    /// At right angles to the aisle.
    Perpendicular,
    /// At another angle to the aisle.
    Angled,
}

/// Which side of the space (seen facing along its heading) the aisle is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The aisle is on the space's left (+y of its frame).
    Left,
    /// The aisle is on the space's right.
    Right,
}

/// How a car enters a bay (perpendicular or angled space). Parallel spaces are always
/// entered in reverse by the paper's families.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Entry {
    /// Backed in: the parked car faces the aisle (the space's heading points out).
    #[default]
    Reverse,
    /// Driven in nose first: the parked car faces away from the aisle (the space's
    /// heading points into the bay).
    Forward,
}

/// A parking space: a rectangle with the heading a parked car faces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Space {
    /// Identifier, unique in a scenario ("S1").
    pub id: String,
    /// Layout.
    pub kind: SpaceKind,
    /// Centre of the rectangle.
    pub center: DVec2,
    /// Length along the heading, metres.
    pub length_m: f64,
    /// Width across the heading, metres.
    pub width_m: f64,
    /// Heading a parked car faces, radians.
    pub heading_rad: f64,
    /// Side the aisle is on, seen along the heading.
    pub aisle_side: Side,
    /// Whether a car stands in it.
    pub occupied: bool,
    /// How far the goal's centre line sits from the space's centre line toward the aisle,
    /// metres. Zero centres the car; a parallel space with a kerb needs some, because with
    /// the kerb margin (0.3 m) and the car centred in a 2.5 m space, only 4 cm would be left
    /// and no turning motion could reach the goal (the rear corner dips as the car turns).
    #[serde(default)]
    pub goal_offset_m: f64,
    /// For a bay (perpendicular or angled), the angle between the bay's axis and the
    /// aisle's direction, radians: 90 deg for a perpendicular bay. Zero for parallel spaces.
    #[serde(default)]
    pub bay_angle_rad: f64,
    /// How a bay is entered; always [`Entry::Reverse`] for parallel spaces.
    #[serde(default)]
    pub entry: Entry,
}

impl Space {
    /// The rear-axle pose of a car centred in the space.
    pub fn goal_pose(&self, vehicle: &Vehicle) -> Pose {
        let offset = 0.5 * (vehicle.wheelbase + vehicle.front_overhang - vehicle.rear_overhang);
        let u = DVec2::new(self.heading_rad.cos(), self.heading_rad.sin());
        let side = u.perp() * self.mirror_sign();
        let p = self.center - u * offset + side * self.goal_offset_m;
        Pose::new(p.x, p.y, self.heading_rad)
    }
    /// Heading of a car in the aisle about to start this space's manoeuvre, in the space's
    /// design frame: 0 for a parallel space (along it), the bay angle for a bay.
    pub fn approach_heading_local(&self) -> f64 {
        match self.kind {
            SpaceKind::Parallel => 0.0,
            SpaceKind::Perpendicular | SpaceKind::Angled => match self.entry {
                Entry::Reverse => self.bay_angle_rad,
                // The design frame of a forward bay points out of the bay (see
                // `design_frame`) while the parked car faces in (heading pi there): the
                // car arrives turned by the bay angle from that.
                Entry::Forward => {
                    crate::model::angle::wrap_pi(self.bay_angle_rad + std::f64::consts::PI)
                }
            },
        }
    }

    /// Whether this is a bay entered nose first.
    pub fn is_forward_bay(&self) -> bool {
        self.kind != SpaceKind::Parallel && self.entry == Entry::Forward
    }

    /// The origin and axes of the design frame: the goal pose, or for a forward bay the
    /// goal pose turned by pi, so that in every bay's frame +x points out of the bay
    /// toward the aisle and the same closed forms describe entering it.
    pub fn design_frame(&self, vehicle: &Vehicle) -> Pose {
        let g = self.goal_pose(vehicle);
        if self.is_forward_bay() {
            Pose::new(
                g.x,
                g.y,
                crate::model::angle::wrap_pi(g.theta + std::f64::consts::PI),
            )
        } else {
            g
        }
    }
    /// The same heading in the world.
    pub fn approach_heading_world(&self, vehicle: &Vehicle) -> f64 {
        self.local_to_world(vehicle, Pose::new(0.0, 0.0, self.approach_heading_local()))
            .theta
    }
    /// The goal offset that keeps `clearance_m` between the car's side and the space's far
    /// (kerb) edge, never moving the car out of the space, never below centred.
    pub fn kerb_goal_offset(&self, vehicle: &Vehicle, clearance_m: f64) -> f64 {
        let spare = 0.5 * (self.width_m - vehicle.width);
        (clearance_m - spare).clamp(0.0, spare.max(0.0))
    }
    /// +1 when the aisle is on the left (the design case), -1 when mirrored.
    pub fn mirror_sign(&self) -> f64 {
        match self.aisle_side {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
    /// A pose given in the space's design frame (aisle at +y) mapped to the world.
    pub fn local_to_world(&self, vehicle: &Vehicle, local: Pose) -> Pose {
        let l = if self.mirror_sign() < 0.0 {
            local.mirrored_y()
        } else {
            local
        };
        l.to_world(&self.design_frame(vehicle))
    }
    /// A world pose expressed in the space's design frame.
    pub fn world_to_local(&self, vehicle: &Vehicle, world: Pose) -> Pose {
        let l = world.to_local(&self.design_frame(vehicle));
        if self.mirror_sign() < 0.0 {
            l.mirrored_y()
        } else {
            l
        }
    }
    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [DVec2; 4] {
        let u = DVec2::new(self.heading_rad.cos(), self.heading_rad.sin());
        let v = u.perp();
        let (a, b) = (u * 0.5 * self.length_m, v * 0.5 * self.width_m);
        [
            self.center - a - b,
            self.center + a - b,
            self.center + a + b,
            self.center - a + b,
        ]
    }
    /// The outline as a polygon (the obstacle an occupied space becomes).
    pub fn polygon(&self) -> Option<Polygon> {
        Polygon::new(self.corners().to_vec()).ok()
    }
    /// The midpoint of the edge that faces the aisle and the unit normal into the aisle:
    /// the long side for parallel spaces, the front edge (along the heading) for bays.
    pub fn entrance(&self) -> (DVec2, DVec2) {
        let u = DVec2::new(self.heading_rad.cos(), self.heading_rad.sin());
        match self.kind {
            SpaceKind::Parallel => {
                let n = u.perp() * self.mirror_sign();
                (self.center + n * 0.5 * self.width_m, n)
            }
            SpaceKind::Perpendicular | SpaceKind::Angled => {
                let out = if self.entry == Entry::Forward { -u } else { u };
                (self.center + out * 0.5 * self.length_m, out)
            }
        }
    }
    /// Depth h of the space seen from the aisle (Eq. 7): its width for a parallel space,
    /// its length for a bay.
    pub fn depth_m(&self) -> f64 {
        match self.kind {
            SpaceKind::Parallel => self.width_m,
            SpaceKind::Perpendicular | SpaceKind::Angled => self.length_m,
        }
    }
}
