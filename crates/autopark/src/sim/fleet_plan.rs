//! Planning one car of a fleet in the lot as it stands: the single-car planner
//! ([`crate::planning::plan`], kernel + GA) for an arriving car, hybrid A* from the exit
//! to the car's own space, driven backwards, for a leaving car.

use crate::collision::World;
use crate::kernel::routes::KernelRoutes;
use crate::manoeuvre::cache::SpaceCache;
use crate::model::path::Path;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use crate::planning::hybrid_astar::{self, HybridOptions};
use crate::planning::optimiser::OptimiserConfig;
use std::collections::BTreeMap;

/// Expansion budget of a leaving car's search (budgets in expansions keep runs
/// reproducible from their seed).
pub const LEAVE_EXPANSIONS: usize = 20_000;

/// A planned path and the space it ends in (arriving) or leaves (leaving).
pub(super) struct Planned {
    pub path: Path,
    pub space: String,
}

/// An arriving car's plan from `start` to one of the spaces `occupied` leaves free.
pub(super) fn plan_arrival(
    template: &KernelRoutes,
    sc: &Scenario,
    world: &World,
    caches: &[SpaceCache],
    start: Pose,
    occupied: &BTreeMap<String, bool>,
    seed: u64,
) -> Result<Planned, String> {
    let mut source = template.clone();
    let mut cfg = OptimiserConfig::from_scenario(sc);
    cfg.seed = seed;
    let (routes, planned) =
        crate::planning::plan(&mut source, sc, world, caches, start, occupied, &cfg);
    match planned {
        Ok(p) => Ok(Planned {
            path: p.path,
            space: p.space,
        }),
        Err(e) if routes.is_empty() => Err(format!("no free space reachable ({e})")),
        Err(e) => Err(e.to_string()),
    }
}

/// A leaving car's path from its parked pose in `space` to `exit`: searched from the
/// exit into the space (hybrid A*'s escapes are for tight goals) and driven backwards.
pub(super) fn plan_departure(
    sc: &Scenario,
    world: &World,
    space: &str,
    exit: Pose,
) -> Result<Planned, String> {
    let s = sc.space(space).ok_or_else(|| format!("no space {space}"))?;
    let home = s.goal_pose(&sc.vehicle);
    let opts = HybridOptions {
        max_expansions: LEAVE_EXPANSIONS,
        max_time_s: 60.0,
        ..HybridOptions::default()
    };
    let p = hybrid_astar::search(world, &sc.vehicle, &sc.margins, exit, home, &opts)
        .map_err(|e| format!("no way out of {space}: {e}"))?;
    Ok(Planned {
        path: p.path.reversed(),
        space: space.to_string(),
    })
}
