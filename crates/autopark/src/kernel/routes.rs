//! The decision kernel as the simulator's route source: the Petri net's routes, turned into
//! the regions the optimiser places its waypoints in.
//!
//! A kernel route fires moves between aisle cells, then `approach_k` into RFP_k and
//! `park_k`. The optimiser keeps the cells the moves pass through (a point inside each, not
//! its centre: the GA chooses) and chooses its own point inside RFP_k; the space's
//! manoeuvre then takes over.

use crate::collision::{Margins, ValidityChecker, World};
use crate::kernel::aisle::WAYPOINT_SPREAD;
use crate::kernel::{ConnectEnd, Connection, Kernel, KernelError, LotRoute};
use crate::manoeuvre::cache::CacheSource;
use crate::manoeuvre::join::MAX_START_HEADING_RAD;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use crate::planning::hybrid_astar::{self, HybridOptions};
use crate::planning::route::{ConnectScope, RouteSource};
use crate::planning::route::{Lead, RouteSpec, Waypoint};
use glam::DVec2;
use std::collections::{BTreeMap, BTreeSet};

/// Largest heading difference from the aisle holding the car at which a garage's kernel
/// still routes from the car's cell (see [`KernelRoutes::is_off_aisle`]).
pub const MID_TURN_HEADING_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// Free-space connections are searched to at most this many free spaces, nearest
/// (by Reeds-Shepp length to the goal) first: each search costs milliseconds.
pub const CONNECT_MAX_SPACES: usize = 3;
/// Ready-for-parking entries tried per space before a connection straight to the goal.
pub const CONNECT_ENTRIES_PER_SPACE: usize = 3;
/// Expansion budget of a search to a ready-for-parking entry: most that succeed need a
/// few hundred, and the next entry is often easier than a long search for this one.
/// Budgets in expansions, not seconds, keep runs reproducible from their seed.
pub const CONNECT_ENTRY_EXPANSIONS: usize = 1_500;
/// Expansion budget of a search straight to a space's goal pose.
pub const CONNECT_GOAL_EXPANSIONS: usize = 6_000;
/// Slack over the margins below which a start counts as breaking them (hybrid A*
/// refuses a start within 1e-4 m), metres.
const START_SLACK_M: f64 = 1e-3;

/// The lot's Petri net kernel, kept in step with the run's occupancy.
#[derive(Clone)]
pub struct KernelRoutes {
    kernel: Kernel,
    /// Free spaces the last [`RouteSource::routes`] found no route to.
    unreachable: Vec<String>,
    /// Spaces the last [`RouteSource::routes`] offered routes to.
    reached: usize,
    applied: BTreeSet<String>,
    /// Per aisle: how far a waypoint may move from its cell's centre, along and across.
    half: Vec<DVec2>,
}

impl KernelRoutes {
    /// Builds the lot net of a scenario.
    pub fn new(scenario: &Scenario) -> Result<KernelRoutes, KernelError> {
        let kernel = Kernel::new(scenario)?;
        let half = kernel
            .lot()
            .grid()
            .aisles
            .iter()
            .map(|g| DVec2::new(0.5 * g.col_length_m, 0.5 * g.row_width_m) * WAYPOINT_SPREAD)
            .collect();
        let applied = scenario
            .spaces
            .iter()
            .filter(|s| s.occupied)
            .map(|s| s.id.clone())
            .collect();
        Ok(KernelRoutes {
            kernel,
            unreachable: Vec::new(),
            reached: 0,
            applied,
            half,
        })
    }

    /// Takes the `Free` token of every space newly occupied.
    fn apply(&mut self, occupied: &BTreeMap<String, bool>) {
        for (id, occ) in occupied {
            if *occ && !self.applied.contains(id) && self.kernel.occupy(id).is_ok() {
                self.applied.insert(id.clone());
            }
        }
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// One kernel route as the optimiser's route: the cells between the car's cell and
    /// RFP_k.
    pub fn to_spec(&self, r: &LotRoute) -> RouteSpec {
        let n = r.waypoints.len();
        let cells: Vec<Waypoint> = if n >= 3 {
            r.waypoints[1..n - 2]
                .iter()
                .map(|p| Waypoint {
                    center: *p,
                    half_extent: self.half_extent(*p),
                })
                .collect()
        } else {
            Vec::new()
        };
        RouteSpec {
            space: r.space.clone(),
            transitions: r.transitions.clone(),
            waypoints: cells,
            lead: None,
        }
    }

    /// How far a waypoint at the cell centre pose `p` may move: by the aisle that holds
    /// it (the first when none does).
    fn half_extent(&self, p: Pose) -> DVec2 {
        let g = self.kernel.lot().grid();
        let pos = g.holding(p).unwrap_or(0);
        self.half.get(pos).copied().unwrap_or(DVec2::ZERO)
    }

    /// The car's place as the record shows it: `Off` when the kernel holds it there, else
    /// the cell the car stands in now (between re-plans the token follows the car).
    fn recorded_place(&self, pose: Pose) -> Option<petri::PlaceId> {
        let lot = self.kernel.lot();
        let m = self.kernel.marking();
        let off = lot.off_place().filter(|&p| m.tokens(p) > 0);
        off.or_else(|| self.kernel.locate(pose).and_then(|c| lot.cell_place(c)))
    }

    /// Whether no paper move can start at `pose`: the footprint centre outside every
    /// aisle's band, or the heading further from the holding aisle's than a first leg bends
    /// ([`MAX_START_HEADING_RAD`]; in a garage of declared aisles
    /// [`MID_TURN_HEADING_RAD`], as a fillet bends).
    pub fn is_off_aisle(&self, pose: Pose) -> bool {
        let g = self.kernel.lot().grid();
        // In a garage a car that re-plans part-way through a junction's turn heads up to
        // a right angle from the aisle it is in; the optimiser's first leg is then a
        // fillet, not a start-slope quintic.
        let bend = if g.single().is_some_and(|a| a.aisle == 0) {
            MAX_START_HEADING_RAD
        } else {
            MID_TURN_HEADING_RAD
        };
        match g.holding(pose).and_then(|pos| g.aisles.get(pos)) {
            Some(a) => crate::model::angle::wrap_pi(pose.theta - a.frame.theta).abs() > bend,
            None => true,
        }
    }

    /// Free-space connections from `pose` (hybrid A* in `world`) to those of `spaces`
    /// that are free, the [`CONNECT_MAX_SPACES`] nearest by Reeds-Shepp length: to the
    /// best [`CONNECT_ENTRIES_PER_SPACE`] entries of the space's ready-for-parking region
    /// (`caches`), else straight to its goal. Each comes with the manoeuvre that follows
    /// it and the margins it was planned with when smaller than the scenario's.
    pub fn connections(
        &self,
        scenario: &Scenario,
        world: &World,
        caches: &dyn CacheSource,
        pose: Pose,
        spaces: &[String],
    ) -> Vec<(
        Connection,
        Option<crate::model::path::Path>,
        Option<Margins>,
    )> {
        let v = &scenario.vehicle;
        let radius = 1.0 / v.kappa_max();
        let rs_len = |a: Pose, b: Pose| {
            reeds_shepp::shortest_path((a.x, a.y, a.theta), (b.x, b.y, b.theta), radius)
                .map_or(f64::INFINITY, |p| p.length)
        };
        let free = self.kernel.free_spaces();
        let mut targets: Vec<(f64, &crate::model::space::Space)> = scenario
            .spaces
            .iter()
            .filter(|s| free.contains(&s.id) && spaces.contains(&s.id))
            .map(|s| (rs_len(pose, s.goal_pose(v)), s))
            .collect();
        targets.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.id.cmp(&b.1.id)));
        let entry_opts = HybridOptions {
            max_expansions: CONNECT_ENTRY_EXPANSIONS,
            max_time_s: 60.0,
            ..HybridOptions::default()
        };
        let goal_opts = HybridOptions {
            max_expansions: CONNECT_GOAL_EXPANSIONS,
            ..entry_opts.clone()
        };
        // Entries with room around them are reached more easily: up to 0.5 m of
        // clearance counts against the length (2 m per metre of clearance).
        let checker = scenario.checker(world);
        let clearance = |p: Pose| checker.slack(p).slack_m.clamp(0.0, 0.5);
        // A car stopped closer than the margins to something (a re-plan part-way into a
        // space) is planned with margins capped at half its clearance; any other keeps
        // the scenario's margins.
        let margins = if checker.slack(pose).slack_m > START_SLACK_M {
            scenario.margins
        } else {
            let clear = ValidityChecker::contact(v, world).slack(pose).slack_m;
            scenario.margins.capped(0.5 * clear.max(0.0))
        };
        let reduced = (margins != scenario.margins).then_some(margins);
        let mut out = Vec::new();
        targets.truncate(CONNECT_MAX_SPACES);
        let ids: Vec<String> = targets.iter().map(|(_, s)| s.id.clone()).collect();
        let caches = caches.caches(scenario, &ids);
        for (_, space) in targets {
            let mut entries: Vec<(f64, &(Pose, crate::model::path::Path))> = caches
                .iter()
                .find(|c| c.space == space.id)
                .map(|c| {
                    c.entries
                        .iter()
                        .map(|e| {
                            let cost = rs_len(pose, e.0) + 3.0 * e.1.gear_runs() as f64
                                - 2.0 * clearance(e.0);
                            (cost, e)
                        })
                        .collect()
                })
                .unwrap_or_default();
            entries.sort_by(|a, b| {
                a.0.total_cmp(&b.0)
                    .then_with(|| a.1 .0.x.total_cmp(&b.1 .0.x))
            });
            let mut found = None;
            // The caches' manoeuvres were checked against the space's neighbours only; an
            // entry counts when its manoeuvre is clear in the world as it stands.
            let usable = entries
                .into_iter()
                .filter(|(_, (_, m))| checker.check_path(m).is_ok())
                .take(CONNECT_ENTRIES_PER_SPACE);
            for (_, (entry, manoeuvre)) in usable {
                if let Ok(p) = hybrid_astar::search(world, v, &margins, pose, *entry, &entry_opts) {
                    found = Some((ConnectEnd::Ready, p.path, Some(manoeuvre.clone())));
                    break;
                }
            }
            if found.is_none() {
                let goal = space.goal_pose(v);
                if let Ok(p) = hybrid_astar::search(world, v, &margins, pose, goal, &goal_opts) {
                    found = Some((ConnectEnd::Parked, p.path, None));
                }
            }
            if let Some((end, path, manoeuvre)) = found {
                out.push((
                    Connection {
                        space: space.id.clone(),
                        end,
                        path,
                    },
                    manoeuvre,
                    reduced,
                ));
            }
        }
        out
    }
}

impl RouteSource for KernelRoutes {
    /// The kernel with `connect_k` transitions for the connections hybrid A* finds
    /// from `pose`, from the car's cell or, off the aisle, from `Off`; only routes that
    /// start with a connection are returned, each with its path as the route's lead.
    fn connect_routes(
        &mut self,
        scenario: &Scenario,
        world: &World,
        caches: &dyn CacheSource,
        pose: Pose,
        occupied: &BTreeMap<String, bool>,
        scope: ConnectScope,
    ) -> Vec<RouteSpec> {
        self.apply(occupied);
        let spaces = match scope {
            // With as many spaces reached as the kernel offers, the unreachable ones are
            // not candidates: a search to each would cost milliseconds for nothing.
            ConnectScope::Unreachable if self.reached >= self.kernel.limits().max_spaces => {
                Vec::new()
            }
            ConnectScope::Unreachable => self.unreachable.clone(),
            ConnectScope::All => self.kernel.free_spaces(),
        };
        if spaces.is_empty() {
            return Vec::new();
        }
        let found = self.connections(scenario, world, caches, pose, &spaces);
        if found.is_empty() {
            return Vec::new();
        }
        let conns: Vec<Connection> = found.iter().map(|(c, _, _)| c.clone()).collect();
        let off = self.is_off_aisle(pose);
        if self.kernel.connect(pose, off, &conns).is_err() {
            return Vec::new();
        }
        let Ok(set) = self.kernel.routes() else {
            return Vec::new();
        };
        set.all_routes()
            .into_iter()
            .filter_map(|r| {
                let first = r.transitions.first()?;
                let (c, manoeuvre, margins) =
                    found.iter().find(|(c, _, _)| &c.transition_id() == first)?;
                Some(RouteSpec {
                    space: r.space.clone(),
                    transitions: r.transitions.clone(),
                    waypoints: Vec::new(),
                    lead: Some(Lead {
                        path: c.path.clone(),
                        manoeuvre: manoeuvre.clone(),
                        margins: *margins,
                    }),
                })
            })
            .collect()
    }

    fn routes(
        &mut self,
        _scenario: &Scenario,
        pose: Pose,
        occupied: &BTreeMap<String, bool>,
    ) -> Vec<RouteSpec> {
        self.apply(occupied);
        match self.kernel.routes_from(pose) {
            Ok(set) => {
                self.unreachable = set.unreachable.clone();
                self.reached = set.spaces.len();
                set.all_routes()
                    .into_iter()
                    .map(|r| self.to_spec(r))
                    .collect()
            }
            Err(KernelError::NoFreeSpaceReachable { free, .. }) => {
                self.unreachable = free;
                self.reached = 0;
                Vec::new()
            }
            Err(_) => {
                self.unreachable.clear();
                self.reached = 0;
                Vec::new()
            }
        }
    }

    /// The car's place for the record and the kernel's marking, hashed: the marking
    /// below is a function of these two alone (it does not read `occupied`).
    fn marking_fingerprint(&self, pose: Pose, _occupied: &BTreeMap<String, bool>) -> Option<u64> {
        use std::hash::{Hash, Hasher};
        let here = self.recorded_place(pose);
        let mut h = std::collections::hash_map::DefaultHasher::new();
        here.map(|p| p.index()).hash(&mut h);
        self.kernel.marking().as_slice().hash(&mut h);
        Some(h.finish())
    }

    /// The kernel's marking, with the car's token in the cell it stands in now (between
    /// re-plans the token follows the car from region to region, as the paper's does),
    /// and every space's Free and PG places.
    fn marking(
        &self,
        _scenario: &Scenario,
        pose: Pose,
        _occupied: &BTreeMap<String, bool>,
    ) -> BTreeMap<String, u32> {
        let lot = self.kernel.lot();
        let net = lot.net();
        let m = self.kernel.marking();
        let here = self.recorded_place(pose);
        net.places()
            .filter_map(|(id, p)| {
                let name = p.id();
                let car_place =
                    lot.cell_of_place(id).is_some() || name.starts_with("RFP_") || name == "Off";
                let n = match (car_place, here) {
                    (true, Some(h)) => u32::from(h == id),
                    _ => m.tokens(id),
                };
                (n > 0 || name.starts_with("Free_") || name.starts_with("PG_"))
                    .then(|| (name.to_string(), n))
            })
            .collect()
    }
}
