//! Planning one car of a fleet in the lot as it stands: the single-car planner
//! ([`crate::planning::plan`], kernel + GA) for an arriving car, hybrid A* from the exit
//! to the car's own space, driven backwards, for a leaving car.

use crate::collision::World;
use crate::kernel::routes::KernelRoutes;
use crate::kernel::LotGeometry;
use crate::manoeuvre::cache::CacheSource;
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
    /// A leaving car's way out went through the lot net's cells ([`through_cells`]),
    /// hybrid A* having found none: counted in the car's record.
    pub through_cells: bool,
}

/// An arriving car's plan from `start` to one of the spaces `occupied` leaves free.
pub(super) fn plan_arrival(
    template: &KernelRoutes,
    sc: &Scenario,
    world: &World,
    caches: &dyn CacheSource,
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
            through_cells: false,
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
/// are for tight goals), driven backwards; in a garage of several aisles, else through
/// the lot net's cells ([`through_cells`]), which is longer but never runs out of
/// expansions across the garage.
pub(super) fn plan_departure(
    template: &KernelRoutes,
    sc: &Scenario,
    world: &World,
    caches: &dyn CacheSource,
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
    let own = caches.caches(sc, &[space.to_string()]);
    let mut entries: Vec<(f64, &(Pose, Path))> = own
        .iter()
        .flat_map(|c| c.entries.iter())
        .map(|e| (rs_len(e.0), e))
        .collect();
    entries.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1 .0.x.total_cmp(&b.1 .0.x)));
    let entry_opts = HybridOptions {
        max_expansions: LEAVE_ENTRY_EXPANSIONS,
        max_time_s: 60.0,
        ..HybridOptions::default()
    };
    let usable: Vec<_> = entries
        .into_iter()
        .filter(|(_, (_, m))| checker.check_path(m).is_ok())
        .take(LEAVE_ENTRIES)
        .collect();
    for (_, (entry, manoeuvre)) in &usable {
        if let Ok(p) =
            hybrid_astar::search(world, &sc.vehicle, &sc.margins, *entry, exit, &entry_opts)
        {
            let mut path = manoeuvre.reversed();
            path.extend(p.path);
            return Ok(Planned {
                path,
                space: space.to_string(),
                through_cells: false,
            });
        }
    }
    let opts = HybridOptions {
        max_expansions: LEAVE_EXPANSIONS,
        ..entry_opts.clone()
    };
    let searched = hybrid_astar::search(world, &sc.vehicle, &sc.margins, exit, home, &opts);
    let why = match searched {
        Ok(p) => {
            return Ok(Planned {
                path: p.path.reversed(),
                space: space.to_string(),
                through_cells: false,
            })
        }
        Err(e) => e,
    };
    if !sc.aisles.is_empty() {
        let g = template.kernel().lot().geometry();
        let mut moves = CellMoves::new(g);
        for (_, (entry, manoeuvre)) in &usable {
            let Some(out) = through_cells(g, &mut moves, sc, world, *entry, exit, &entry_opts)
            else {
                continue;
            };
            let mut path = manoeuvre.reversed();
            path.extend(out);
            if checker.check_path(&path).is_ok() {
                return Ok(Planned {
                    path,
                    space: space.to_string(),
                    through_cells: true,
                });
            }
        }
    }
    Err(format!("no way out of {space}: {}", untimed(&why)))
}

/// A search failure without its wall time: the fleet's records (and a batch's counted
/// reasons) are the same from the same seed on any machine.
fn untimed(e: &hybrid_astar::PlanError) -> String {
    use hybrid_astar::PlanError;
    match e {
        PlanError::ExpansionBudget { limit, .. } => format!("expansion budget of {limit} reached"),
        PlanError::Exhausted { expansions, .. } => {
            format!("no path: search space exhausted after {expansions} expansions")
        }
        other => other.to_string(),
    }
}

/// Cells a leaving car tries to join the aisle at, and to leave it from.
const CELL_TRIES: usize = 3;
/// How far from its entry pose a leaving car joins the aisle's cells, metres: room for
/// the search between the two poses, and near enough for it to be short.
const JOIN_M: std::ops::RangeInclusive<f64> = 3.0..=12.0;
/// Largest heading difference between a cell and the pose it is joined from or to, rad.
const JOIN_HEADING_RAD: f64 = 0.5;

/// A garage's way out, from a ready-for-parking entry to `exit`, through the lot net's
/// cells rather than by one long search (which runs out of expansions across a garage
/// of several aisles): hybrid A* a few metres to a nearby cell (ahead of the entry and
/// heading as it does first), the shortest chain of the net's forward moves and turns to a
/// cell heading as the exit does, and hybrid A* from there to the exit. The net was
/// built with every space free, so each move is checked in `world` (the lot as it
/// stands) before the chain uses it; the caller checks the whole path again.
fn through_cells(
    g: &LotGeometry,
    moves: &mut CellMoves,
    sc: &Scenario,
    world: &World,
    entry: Pose,
    exit: Pose,
    opts: &HybridOptions,
) -> Option<Path> {
    use crate::model::angle::wrap_pi;
    let cells = &g.grid.cells;
    let search = |a: Pose, b: Pose| {
        hybrid_astar::search(world, &sc.vehicle, &sc.margins, a, b, opts)
            .ok()
            .map(|p| p.path)
    };
    let heads =
        |i: usize, theta: f64| wrap_pi(cells[i].pose.theta - theta).abs() <= JOIN_HEADING_RAD;
    let by_distance = |v: &mut Vec<(bool, f64, usize)>| {
        v.sort_by(|a, b| {
            (a.0, a.1)
                .partial_cmp(&(b.0, b.1))
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.2.cmp(&b.2))
        })
    };
    let mut joins: Vec<(bool, f64, usize)> = (0..cells.len())
        .filter_map(|i| {
            let to = cells[i].pose.position() - entry.position();
            let (d, behind) = (to.length(), to.dot(entry.heading()) < 0.0);
            JOIN_M
                .contains(&d)
                .then_some((behind || !heads(i, entry.theta), d, i))
        })
        .collect();
    by_distance(&mut joins);
    for &(_, _, c0) in joins.iter().take(CELL_TRIES) {
        let Some(first) = search(entry, cells[c0].pose) else {
            continue;
        };
        let via = moves.cheapest_from(sc, world, g, c0);
        let mut leaves: Vec<(bool, f64, usize)> = (0..cells.len())
            .filter(|&i| i != c0 && via[i].is_some() && heads(i, exit.theta))
            .map(|i| {
                (
                    false,
                    (cells[i].pose.position() - exit.position()).length(),
                    i,
                )
            })
            .collect();
        by_distance(&mut leaves);
        for &(_, _, ct) in leaves.iter().take(CELL_TRIES) {
            let Some(last) = search(cells[ct].pose, exit) else {
                continue;
            };
            let mut chain = Vec::new();
            let mut at = ct;
            while let Some(k) = via[at] {
                chain.push(k);
                match g.moves[k].from {
                    crate::kernel::lot_move::Node::Cell(i) if i != c0 => at = i,
                    _ => break,
                }
            }
            let mut path = first;
            for k in chain.into_iter().rev() {
                let seg = g.moves[k].segment(crate::kernel::lot_move::SPACING_M);
                path.extend(Path::new(seg.into_iter().collect()));
            }
            path.extend(last);
            return Some(path);
        }
    }
    None
}

/// The lot net's forward moves and turns between cells, by leaving cell, and which of
/// them are clear in the lot as it stands (found when first needed): built once per
/// departure plan and shared by the entries it tries.
struct CellMoves {
    out_of: Vec<Vec<usize>>,
    clear: Vec<Option<bool>>,
}

impl CellMoves {
    fn new(g: &LotGeometry) -> CellMoves {
        use crate::kernel::lot_move::Node;
        let mut out_of: Vec<Vec<usize>> = vec![Vec::new(); g.grid.cells.len()];
        for (k, m) in g.moves.iter().enumerate() {
            if let (Node::Cell(i), Node::Cell(_), crate::model::path::Gear::Forward) =
                (m.from, m.to, m.gear)
            {
                if let Some(v) = out_of.get_mut(i) {
                    v.push(k);
                }
            }
        }
        CellMoves {
            out_of,
            clear: vec![None; g.moves.len()],
        }
    }

    /// Dijkstra over the cells from `c0` on the moves' chord lengths, each move used
    /// only once its piece of path is clear in `world`: for each cell reached, the move
    /// that reaches it.
    fn cheapest_from(
        &mut self,
        sc: &Scenario,
        world: &World,
        g: &LotGeometry,
        c0: usize,
    ) -> Vec<Option<usize>> {
        use crate::kernel::lot_move::{Node, SPACING_M};
        let cells = &g.grid.cells;
        let checker = sc.checker(world);
        let mut dist = vec![f64::INFINITY; cells.len()];
        let mut via: Vec<Option<usize>> = vec![None; cells.len()];
        // Distances in micrometres: integer keys for the heap.
        let mut heap = std::collections::BinaryHeap::new();
        dist[c0] = 0.0;
        heap.push((std::cmp::Reverse(0u64), c0));
        while let Some((std::cmp::Reverse(dq), i)) = heap.pop() {
            let d = dq as f64 * 1e-6;
            if d > dist[i] + 1e-6 {
                continue;
            }
            for &k in &self.out_of[i] {
                let m = &g.moves[k];
                let Node::Cell(j) = m.to else { continue };
                let nd = d + (m.end.position() - m.start.position()).length();
                if nd + 1e-6 >= dist[j] {
                    continue;
                }
                let ok = *self.clear[k].get_or_insert_with(|| {
                    m.segment(SPACING_M)
                        .is_some_and(|seg| checker.check_path(&Path::new(vec![seg])).is_ok())
                });
                if ok {
                    dist[j] = nd;
                    via[j] = Some(k);
                    heap.push((std::cmp::Reverse((nd * 1e6) as u64), j));
                }
            }
        }
        via
    }
}
