//! The one validity checker: whether the car's footprint keeps its margins, at a pose
//! (OMPL's `StateValidityChecker`) and along a path (its `MotionValidator`).
//!
//! Margins are decided once, where a checker is made (the scenario's, a capped set for a
//! start already closer than them, or none for the contact test), and every query of
//! that planner or check then uses the same ones: callers no longer pick margins per call.

use super::swept::{sweep_segment, Contact, CONTACT_TOLERANCE_M};
use super::world::Slack;
use crate::model::angle::wrap_pi;
use crate::model::path::{Path, Segment};
use crate::model::scenario::Scenario;
use crate::model::vehicle::{Pose, Vehicle};
use crate::model::world::{Margins, World};

/// A vehicle's footprint in a world, with margins by obstacle kind.
#[derive(Debug, Clone, Copy)]
pub struct ValidityChecker<'a> {
    vehicle: Vehicle,
    world: &'a World,
    margins: Margins,
}

impl<'a> ValidityChecker<'a> {
    /// A checker keeping `margins`.
    pub fn new(vehicle: &Vehicle, world: &'a World, margins: Margins) -> Self {
        ValidityChecker {
            vehicle: *vehicle,
            world,
            margins,
        }
    }

    /// The contact test: no margin at all.
    pub fn contact(vehicle: &Vehicle, world: &'a World) -> Self {
        ValidityChecker::new(vehicle, world, Margins::ZERO)
    }

    /// The same vehicle and world with other margins.
    pub fn with_margins(&self, margins: Margins) -> Self {
        ValidityChecker { margins, ..*self }
    }

    /// The margins kept.
    pub fn margins(&self) -> Margins {
        self.margins
    }

    /// The world checked against.
    pub fn world(&self) -> &'a World {
        self.world
    }

    /// The vehicle whose footprint is checked.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Clearance of the footprint at `pose`: over the margins, plain, and to what.
    pub fn slack(&self, pose: Pose) -> Slack {
        self.world
            .slack(&self.vehicle.footprint(pose), &self.margins)
    }

    /// Whether the footprint at `pose` keeps every margin (by more than the contact
    /// tolerance, as [`check_pose`](Self::check_pose)).
    pub fn is_valid(&self, pose: Pose) -> bool {
        self.check_pose(pose).is_ok()
    }

    /// The clearance over the margins at `pose`, or the contact.
    pub fn check_pose(&self, pose: Pose) -> Result<f64, Contact> {
        let sl = self.slack(pose);
        if sl.slack_m < CONTACT_TOLERANCE_M {
            return Err(Contact {
                segment: 0,
                s_m: 0.0,
                pose,
                obstacle: sl.obstacle,
                slack_m: sl.slack_m,
            });
        }
        Ok(sl.slack_m)
    }

    /// One segment by conservative advancement (see [`super::swept`]); `index` is
    /// reported in a contact. Returns the smallest clearance over the margins met.
    pub fn check_segment(&self, seg: &Segment, index: usize) -> Result<f64, Contact> {
        sweep_segment(&self.vehicle, self.world, &self.margins, seg, index, None)
    }

    /// [`check_segment`](Self::check_segment) from a first pose whose clearance over the
    /// margins the caller has measured (`slack(first).slack_m`), which it is not measured
    /// again: a search that checks several short moves from the pose it expands saves one
    /// footprint distance of the few each move costs.
    pub fn check_segment_from(
        &self,
        seg: &Segment,
        index: usize,
        first_slack_m: f64,
    ) -> Result<f64, Contact> {
        sweep_segment(
            &self.vehicle,
            self.world,
            &self.margins,
            seg,
            index,
            Some(first_slack_m),
        )
    }

    /// The whole path: the smallest clearance over the margins met, or the first contact.
    pub fn check_path(&self, path: &Path) -> Result<f64, Contact> {
        let mut min_slack = f64::INFINITY;
        for (k, seg) in path.segments.iter().enumerate() {
            min_slack = min_slack.min(self.check_segment(seg, k)?);
        }
        Ok(min_slack)
    }

    /// The first of `rows` whose interval, replayed as the TPCAP evaluator replays it
    /// (position and heading interpolated linearly) and sampled every `step_m`, breaks
    /// the margins; the last row itself is checked too.
    pub fn first_replayed_contact(&self, rows: &[Pose], step_m: f64) -> Option<usize> {
        for (i, w) in rows.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let dth = wrap_pi(b.theta - a.theta);
            let n = (((b.position() - a.position()).length() / step_m).ceil() as usize).max(1);
            for j in 0..n {
                let u = j as f64 / n as f64;
                let p = Pose::new(
                    a.x + u * (b.x - a.x),
                    a.y + u * (b.y - a.y),
                    a.theta + u * dth,
                );
                if !self.is_valid(p) {
                    return Some(i);
                }
            }
        }
        rows.last()
            .filter(|p| !self.is_valid(**p))
            .map(|_| rows.len() - 1)
    }

    /// What the obstacle of a contact is, in words.
    pub fn what(&self, obstacle: Option<usize>) -> String {
        obstacle
            .and_then(|k| self.world.obstacles.get(k))
            .map_or("the drivable boundary".to_string(), |o| o.id.to_string())
    }
}

impl Scenario {
    /// The validity checker of this scenario's car in `world`, with the scenario's
    /// margins.
    pub fn checker<'w>(&self, world: &'w World) -> ValidityChecker<'w> {
        ValidityChecker::new(&self.vehicle, world, self.margins)
    }
}
