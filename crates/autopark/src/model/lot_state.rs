//! The lot as it stands during a run: which spaces are occupied, since when, and the
//! obstacles that appeared. Held once: the world the planner and every check see, and
//! the kernel's `Free` tokens, are derived from it (the scenario keeps the lot as it was
//! at the start).

use crate::model::scenario::Scenario;
use crate::model::world::{Obstacle, World};
use std::collections::BTreeMap;

pub use crate::model::space_state::SpaceState;

/// Occupancy and appeared obstacles of one run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LotState {
    occupied: BTreeMap<String, bool>,
    occupied_at_s: BTreeMap<String, f64>,
    appeared: Vec<Obstacle>,
}

impl LotState {
    /// The lot at the start of a run: the scenario's occupancy, nothing appeared.
    pub fn new(scenario: &Scenario) -> LotState {
        LotState {
            occupied: scenario
                .spaces
                .iter()
                .map(|s| (s.id.clone(), s.occupied))
                .collect(),
            occupied_at_s: BTreeMap::new(),
            appeared: Vec::new(),
        }
    }

    /// Occupancy by space id (every space of the scenario).
    pub fn occupancy(&self) -> &BTreeMap<String, bool> {
        &self.occupied
    }

    /// Whether the space is occupied now.
    pub fn is_occupied(&self, id: &str) -> bool {
        self.occupied.get(id).copied().unwrap_or(false)
    }

    /// When the space became occupied during the run, s (`None` if it was at the start
    /// or never was).
    pub fn occupied_at_s(&self, id: &str) -> Option<f64> {
        self.occupied_at_s.get(id).copied()
    }

    /// A car parks in the space at `t_s`.
    pub fn occupy(&mut self, id: &str, t_s: f64) {
        self.occupied.insert(id.to_string(), true);
        self.occupied_at_s.insert(id.to_string(), t_s);
    }

    /// The space is empty again (a sensor said so): the world loses its parked car and
    /// the kernel gets its `Free` token back.
    pub fn free(&mut self, id: &str) {
        self.occupied.insert(id.to_string(), false);
        self.occupied_at_s.remove(id);
    }

    /// An obstacle appears.
    pub fn add_obstacle(&mut self, obstacle: Obstacle) {
        self.appeared.push(obstacle);
    }

    /// The world as it stands: the scenario's boundary and obstacles, a parked car in
    /// every occupied space, then the obstacles that appeared, in that order.
    pub fn world(&self, scenario: &Scenario) -> World {
        let mut w = scenario.world_where(|s| self.is_occupied(&s.id));
        w.obstacles.extend(self.appeared.iter().cloned());
        w
    }
}
