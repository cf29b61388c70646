//! The planner's one entry point: the kernel's routes, connections where they do not reach,
//! and the GA over them. The simulator and `autopark plan` both plan through it.

use crate::collision::World;
use crate::manoeuvre::cache::CacheSource;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use crate::planning::optimiser::{Optimiser, OptimiserConfig, Plan};
use crate::planning::route::{ConnectScope, RouteSource, RouteSpec};
use std::collections::BTreeMap;

/// Plans from `pose` as the simulator does: over the source's routes plus connections to
/// the free spaces they do not reach; when none of those gives a feasible path (the car
/// off the aisle, facing away, part-way into a space), over connections to any free
/// space. Returns the routes the plan was chosen from, and the plan.
///
/// The manoeuvre caches are asked for the spaces the routes lead to only (the kernel
/// offers its nearest candidates), so a large lot builds only those.
pub fn plan(
    source: &mut dyn RouteSource,
    scenario: &Scenario,
    world: &World,
    caches: &dyn CacheSource,
    pose: Pose,
    occupied: &BTreeMap<String, bool>,
    cfg: &OptimiserConfig,
) -> (
    Vec<RouteSpec>,
    Result<Plan, crate::planning::optimiser::PlanError>,
) {
    let mut routes = source.routes(scenario, pose, occupied);
    routes.extend(source.connect_routes(
        scenario,
        world,
        caches,
        pose,
        occupied,
        ConnectScope::Unreachable,
    ));
    let mut ids: Vec<String> = Vec::new();
    for r in routes.iter().filter(|r| r.lead.is_none()) {
        if !ids.contains(&r.space) {
            ids.push(r.space.clone());
        }
    }
    let built = caches.caches(scenario, &ids);
    let opt = Optimiser::new(&scenario.vehicle, &scenario.margins, world, &built)
        .with_turns(!scenario.aisles.is_empty());
    match opt.optimise(pose, &routes, cfg) {
        Ok(p) => (routes, Ok(p)),
        Err(e) => {
            let connected =
                source.connect_routes(scenario, world, caches, pose, occupied, ConnectScope::All);
            if connected.is_empty() {
                (routes, Err(e))
            } else {
                let p = opt.optimise(pose, &connected, cfg);
                (connected, p)
            }
        }
    }
}
