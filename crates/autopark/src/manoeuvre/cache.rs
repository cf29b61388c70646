//! The per-space manoeuvre caches: a space's manoeuvre from every ready-for-parking point,
//! computed once per lot and shared by every plan (and, in a batch, by every run).

use crate::collision::World;
use crate::geometry::Polygon;
use crate::manoeuvre::regions::{world_for_space, Grid, Manoeuvre};
use crate::model::path::Path;
use crate::model::scenario::Scenario;
use crate::model::settings::Family;
use crate::model::space::Space;
use crate::model::vehicle::Pose;
use glam::DVec2;

/// Grid step of the ready-for-parking points the GA chooses from, metres.
pub const RFP_STEP_M: f64 = 0.25;
/// Everything per space that does not change between plans: its manoeuvre from every
/// ready-for-parking point, computed once.
#[derive(Debug, Clone)]
pub struct SpaceCache {
    /// Space id.
    pub space: String,
    /// Ready-for-parking start poses (world) and the manoeuvre from each.
    pub entries: Vec<(Pose, Path)>,
    /// Outlines of the obstacles the manoeuvres were checked against; a world with any
    /// other obstacle makes the optimiser check them again.
    pub checked_against: Vec<Polygon>,
}

impl SpaceCache {
    /// Computes the ready-for-parking points of `space` on a [`RFP_STEP_M`] grid.
    pub fn new(scenario: &Scenario, world: &World, space: &Space, family: Family) -> SpaceCache {
        let m = Manoeuvre::new(&scenario.vehicle, &scenario.margins, world, space, family);
        let grid = Grid {
            step_m: RFP_STEP_M,
            ..Grid::default()
        };
        let mut entries = Vec::new();
        for y in grid.ys() {
            for x in grid.xs() {
                if let Ok(path) = m.try_from(DVec2::new(x, y)) {
                    entries.push((
                        space.local_to_world(
                            &scenario.vehicle,
                            Pose::new(x, y, space.approach_heading_local()),
                        ),
                        path,
                    ));
                }
            }
        }
        SpaceCache {
            space: space.id.clone(),
            entries,
            checked_against: world.obstacles.iter().map(|o| o.polygon.clone()).collect(),
        }
    }
}

/// Caches for every space of a scenario (occupied ones included: they may be freed).
pub fn space_caches(scenario: &Scenario) -> Vec<SpaceCache> {
    use rayon::prelude::*;
    scenario
        .spaces
        .par_iter()
        .map(|s| {
            let w = world_for_space(scenario, s);
            SpaceCache::new(scenario, &w, s, scenario.planner.family)
        })
        .collect()
}
