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
        crate::planning::plan(&mut source, sc, world, &caches, start, occupied, &cfg);
    match planned {
        Ok(p) => Ok(Planned {
            path: p.path,
            space: p.space,
        }),
        Err(e) if routes.is_empty() => Err(format!("no free space reachable ({e})")),
        Err(e) => Err(e.to_string()),
    }
}

/// Ready-for-parking entries a leaving car tries before the direct search.
const LEAVE_ENTRIES: usize = 4;
/// Expansion budget of the search from an entry to the exit.
const LEAVE_ENTRY_EXPANSIONS: usize = 4_000;

/// A leaving car's path from its parked pose in `space` to `exit`: the space's own
/// manoeuvre (from the caches) driven backwards out to a ready-for-parking entry, then
/// hybrid A* from there to the exit, trying the entries nearest the exit first (as the
/// kernel's `connect_k` does); else hybrid A* from the exit into the space (its escapes
/// are for tight goals), driven backwards.
pub(super) fn plan_departure(
    sc: &Scenario,
    world: &World,
    caches: &[SpaceCache],
    space: &str,
    exit: Pose,
) -> Result<Planned, String> {
    let s = sc.space(space).ok_or_else(|| format!("no space {space}"))?;
    let home = s.goal_pose(&sc.vehicle);
    let radius = 1.0 / sc.vehicle.kappa_max();
    let rs_len = |a: Pose| {
        reeds_shepp::shortest_path((a.x, a.y, a.theta), (exit.x, exit.y, exit.theta), radius)
            .map_or(f64::INFINITY, |p| p.length)
    };
    let checker = sc.checker(world);
    let mut entries: Vec<(f64, &(Pose, Path))> = caches
        .iter()
        .filter(|c| c.space == space)
        .flat_map(|c| c.entries.iter())
        .map(|e| (rs_len(e.0), e))
        .collect();
    entries.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1 .0.x.total_cmp(&b.1 .0.x)));
    let entry_opts = HybridOptions {
        max_expansions: LEAVE_ENTRY_EXPANSIONS,
        max_time_s: 60.0,
        ..HybridOptions::default()
    };
    let usable = entries
        .into_iter()
        .filter(|(_, (_, m))| checker.check_path(m).is_ok())
        .take(LEAVE_ENTRIES);
    for (_, (entry, manoeuvre)) in usable {
        if let Ok(p) =
            hybrid_astar::search(world, &sc.vehicle, &sc.margins, *entry, exit, &entry_opts)
        {
            let mut path = manoeuvre.reversed();
            path.extend(p.path);
            return Ok(Planned {
                path,
                space: space.to_string(),
            });
        }
    }
    let opts = HybridOptions {
        max_expansions: LEAVE_EXPANSIONS,
        ..entry_opts
    };
    let p = hybrid_astar::search(world, &sc.vehicle, &sc.margins, exit, home, &opts)
        .map_err(|e| format!("no way out of {space}: {e}"))?;
    Ok(Planned {
        path: p.path.reversed(),
        space: space.to_string(),
    })
}
