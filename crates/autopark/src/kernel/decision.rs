//! The decision kernel: the lot net, the current marking, and the routes to the free
//! spaces read off the engine's reachability graph (paper §3.2, docs/design.md §4.6.5).
//!
//! When a space is taken, its `Free` token goes: every route to its `PG` is disabled
//! and the kernel answers from the current marking with the routes that remain, the
//! paper's "the token is transferred from the original place to an alternative
//! position".

use super::connection::Connection;
use super::lot_net::{LotError, LotNet};
use crate::model::path::Gear;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use petri::{FiringSequence, Marking, ReachabilityGraph, SearchError};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why the kernel has no answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KernelError {
    /// The lot net could not be built.
    #[error(transparent)]
    Lot(#[from] LotError),
    /// The engine refused the search.
    #[error("reachability search: {0}")]
    Search(#[from] SearchError),
    /// No firing sequence from the current marking puts a token in any free space's
    /// `PG` (all taken, or none reachable from where the car is).
    #[error("no free space reachable from {from} ({} free: {})", free.len(), if free.is_empty() { "none".to_string() } else { free.join(", ") })]
    NoFreeSpaceReachable {
        /// The car's place.
        from: String,
        /// The spaces still free (unreachable).
        free: Vec<String>,
    },
    /// A space id the scenario does not have.
    #[error("no space '{id}' in the lot (it has {})", known.join(", "))]
    UnknownSpace {
        /// The id asked for.
        id: String,
        /// The ids there are.
        known: Vec<String>,
    },
}

/// Bounds on the route search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RouteLimits {
    /// Routes up to this many firings longer than the shortest one are enumerated.
    pub extra_len: usize,
    /// No route longer than this is enumerated (the shortest is always found).
    pub max_len: usize,
    /// At most this many routes per space are returned, shortest first.
    pub max_routes: usize,
    /// Bound on the reachability graph's markings.
    pub max_markings: usize,
    /// If more candidate sequences than this could exist (counted as walks in the
    /// graph, an upper bound) the length bound is lowered, down to the shortest
    /// length; if even that is too many, only the shortest route is returned.
    pub max_enumerated: u64,
    /// Routes are enumerated to at most this many free spaces, the nearest (fewest
    /// firings) first: the candidate spaces. A garage has hundreds of free spaces; a
    /// plan takes one of the nearest, and each candidate costs a manoeuvre cache.
    #[serde(default = "default_max_spaces")]
    pub max_spaces: usize,
}

fn default_max_spaces() -> usize {
    8
}

impl Default for RouteLimits {
    /// Shortest + 2 firings, at most 16; 6 routes per space; 200 000 markings; 50 000
    /// candidate sequences; the 8 nearest free spaces.
    fn default() -> Self {
        RouteLimits {
            extra_len: 2,
            max_len: 16,
            max_routes: 6,
            max_markings: 200_000,
            max_enumerated: 50_000,
            max_spaces: default_max_spaces(),
        }
    }
}

/// A maximal run of moves in one gear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct GearRun {
    /// The gear.
    pub gear: Gear,
    /// How many consecutive transitions are driven in it.
    pub transitions: usize,
}

/// One route: a firing sequence from the current marking to `PG_k` marked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LotRoute {
    /// The space parked in.
    pub space: String,
    /// Transition ids, in firing order (the last is `park_k`).
    pub transitions: Vec<String>,
    /// Places the car visits, starting with its own: one more than `transitions`.
    pub places: Vec<String>,
    /// Gear of each transition.
    pub gears: Vec<Gear>,
    /// N_g as docs/design.md §2 counts it: the number of maximal runs of one gear.
    pub gear_changes: usize,
    /// The maximal runs of one gear.
    pub gear_runs: Vec<GearRun>,
    /// Rear-axle poses: the start cell's centre pose, then each transition's end
    /// (the last is the space's goal pose).
    pub waypoints: Vec<Pose>,
}

impl LotRoute {
    /// Builds the gear bookkeeping from the gears.
    pub fn with_gears(
        space: String,
        transitions: Vec<String>,
        places: Vec<String>,
        gears: Vec<Gear>,
        waypoints: Vec<Pose>,
    ) -> LotRoute {
        let gear_runs = gear_runs(&gears);
        LotRoute {
            space,
            transitions,
            places,
            gear_changes: gear_runs.len(),
            gear_runs,
            gears,
            waypoints,
        }
    }

    /// Number of firings.
    pub fn len(&self) -> usize {
        self.transitions.len()
    }

    /// True for a route of no firings (never produced: parking takes one).
    pub fn is_empty(&self) -> bool {
        self.transitions.is_empty()
    }

    /// `C2_1 -T5_C2_1_C2_2-> C2_2 ...`: the places joined by the transitions.
    pub fn describe(&self) -> String {
        let mut s = self.places.first().cloned().unwrap_or_default();
        for (t, p) in self.transitions.iter().zip(self.places.iter().skip(1)) {
            s.push_str(&format!(" -{t}-> {p}"));
        }
        s
    }
}

/// The maximal runs of one gear in a list of gears.
///
/// ```
/// use autopark::kernel::gear_runs;
/// use autopark::model::path::Gear::{Forward, Reverse};
/// // The paper's P8 -T3-> P4 -T5-> P5 -park-> PG: reverse, forward, reverse.
/// let runs = gear_runs(&[Reverse, Forward, Reverse]);
/// assert_eq!(runs.len(), 3); // two gear changes
/// let runs = gear_runs(&[Forward, Forward, Reverse]);
/// assert_eq!((runs[0].transitions, runs[1].transitions), (2, 1));
/// ```
pub fn gear_runs(gears: &[Gear]) -> Vec<GearRun> {
    let mut runs: Vec<GearRun> = Vec::new();
    for &g in gears {
        match runs.last_mut() {
            Some(r) if r.gear == g => r.transitions += 1,
            _ => runs.push(GearRun {
                gear: g,
                transitions: 1,
            }),
        }
    }
    runs
}

/// The routes to one free space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpaceRoutes {
    /// The space.
    pub space: String,
    /// Firings of the shortest route (parking included).
    pub shortest_len: usize,
    /// Routes, shortest first, then by transition order.
    pub routes: Vec<LotRoute>,
    /// Simple sequences found up to `max_len` firings (before the cut to
    /// `max_routes`).
    pub found: usize,
    /// The length bound the enumeration used.
    pub max_len: usize,
    /// True when more routes were found than returned.
    pub cut_by_count: bool,
    /// True when `max_len` in [`RouteLimits`] kept the enumeration below
    /// `shortest + extra_len` firings.
    pub cut_by_length: bool,
    /// True when the enumeration was limited to fewer firings than
    /// `shortest + extra_len` (or to the shortest route alone) because too many
    /// candidates could exist.
    pub cut_by_enumeration: bool,
}

/// Every space's routes from one marking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RouteSet {
    /// The car's place.
    pub from: String,
    /// Markings in the reachability graph.
    pub markings: usize,
    /// Firings (edges) in the reachability graph.
    pub firings: usize,
    /// Whether the graph holds every reachable marking.
    pub graph_complete: bool,
    /// Reachable free spaces, nearest (fewest firings) first, then scenario order.
    pub spaces: Vec<SpaceRoutes>,
    /// Free spaces no route reaches.
    pub unreachable: Vec<String>,
    /// Reachable free spaces beyond the [`RouteLimits::max_spaces`] nearest, whose routes
    /// were not enumerated.
    #[serde(default)]
    pub not_enumerated: usize,
}

impl RouteSet {
    /// The first route of the nearest space.
    pub fn best(&self) -> Option<&LotRoute> {
        self.spaces.first().and_then(|s| s.routes.first())
    }

    /// The routes to one space.
    pub fn for_space(&self, id: &str) -> Option<&SpaceRoutes> {
        self.spaces.iter().find(|s| s.space == id)
    }

    /// Every route, nearest space first.
    pub fn all_routes(&self) -> Vec<&LotRoute> {
        self.spaces.iter().flat_map(|s| &s.routes).collect()
    }
}

/// The decision kernel: the lot net with the car's current marking.
#[derive(Debug, Clone)]
pub struct Kernel {
    /// The lot net as built, without connections.
    base: LotNet,
    /// The net routes are read from: `base`, or `base` with the connections of the
    /// last [`connect`](Kernel::connect).
    lot: LotNet,
    marking: Marking,
    limits: RouteLimits,
}

impl Kernel {
    /// Builds the lot net of a scenario; the car starts in the cell of the scenario's
    /// start pose and every free space has its `Free` token.
    pub fn new(scenario: &Scenario) -> Result<Kernel, KernelError> {
        Ok(Kernel::from_lot(LotNet::build(scenario)?))
    }

    /// A kernel over a built lot net, from its M0.
    pub fn from_lot(lot: LotNet) -> Kernel {
        let marking = lot.net().initial_marking();
        Kernel {
            base: lot.clone(),
            lot,
            marking,
            limits: RouteLimits::default(),
        }
    }

    /// Replaces the route search bounds.
    pub fn with_limits(mut self, limits: RouteLimits) -> Kernel {
        self.limits = limits;
        self
    }

    /// The bounds in use.
    pub fn limits(&self) -> RouteLimits {
        self.limits
    }

    /// The lot net.
    pub fn lot(&self) -> &LotNet {
        &self.lot
    }

    /// The current marking.
    pub fn marking(&self) -> &Marking {
        &self.marking
    }

    /// The cell (index into the lot's cells) that holds a car at `pose`: the cell
    /// whose box contains the footprint's centre, or the nearest free cell.
    pub fn locate(&self, pose: Pose) -> Option<usize> {
        self.lot.grid().locate(pose)
    }

    /// The place id holding the car in the current marking.
    pub fn car_place(&self) -> String {
        self.marking
            .as_slice()
            .iter()
            .enumerate()
            .filter(|(_, &n)| n > 0)
            .filter_map(|(i, _)| self.lot.net().places().nth(i))
            .map(|(_, p)| p.id().to_string())
            .find(|id| !id.starts_with("Free_"))
            .unwrap_or_else(|| "nowhere".to_string())
    }

    /// Moves the car token to the cell of `pose` (the car's current region); returns
    /// that cell's index.
    pub fn place_car(&mut self, pose: Pose) -> Option<usize> {
        let cell = self.locate(pose)?;
        let free = self.free_flags();
        self.marking = self
            .lot
            .marking(cell, |k| free.get(k).copied().unwrap_or(false));
        Some(cell)
    }

    /// Per space of the lot, whether its `Free` place holds a token now (the base net
    /// and a connected one share those places).
    fn free_flags(&self) -> Vec<bool> {
        self.base
            .spaces()
            .iter()
            .map(|s| self.marking.tokens(s.free) > 0)
            .collect()
    }

    /// Space `id` is taken: its `Free` token goes, and with it every route to it.
    pub fn occupy(&mut self, id: &str) -> Result<(), KernelError> {
        let k = self
            .lot
            .space_index(id)
            .ok_or_else(|| KernelError::UnknownSpace {
                id: id.to_string(),
                known: self.lot.spaces().iter().map(|s| s.id.clone()).collect(),
            })?;
        if let Some(s) = self.lot.spaces().get(k) {
            let _ = self.marking.set(s.free, 0);
        }
        Ok(())
    }

    /// Ids of the spaces free in the current marking, in scenario order.
    pub fn free_spaces(&self) -> Vec<String> {
        self.lot
            .spaces()
            .iter()
            .filter(|s| self.marking.tokens(s.free) > 0)
            .map(|s| s.id.clone())
            .collect()
    }

    /// The engine's reachability graph from the current marking.
    pub fn reachability(&self) -> Result<ReachabilityGraph, KernelError> {
        Ok(self
            .lot
            .net()
            .reachability(&self.marking, self.limits.max_markings)?)
    }

    /// Relocates the car to `pose` and returns the routes from there (over the lot net
    /// without connections).
    pub fn routes_from(&mut self, pose: Pose) -> Result<RouteSet, KernelError> {
        self.disconnect();
        let _ = self.place_car(pose);
        self.routes()
    }

    /// Adds free-space connections (`connect_k` transitions) and puts the car where they
    /// start: in the cell of `pose`, or, with `off_aisle`, in a place `Off` from which
    /// only connections lead (the paper's moves need the car in a cell heading along
    /// the aisle). Replaces the connections of an earlier call; `Free` tokens are kept.
    /// Routes are then read by [`routes`](Self::routes) as usual.
    pub fn connect(
        &mut self,
        pose: Pose,
        off_aisle: bool,
        connections: &[Connection],
    ) -> Result<(), KernelError> {
        let free = self.free_flags();
        let is_free = |k: usize| free.get(k).copied().unwrap_or(false);
        let cell = if off_aisle { None } else { self.locate(pose) };
        let lot = self.base.with_connections(cell, connections)?;
        let marking = match cell {
            Some(c) => lot.marking(c, is_free),
            None => lot
                .marking_off(is_free)
                .unwrap_or_else(|| lot.marking(usize::MAX, is_free)),
        };
        self.lot = lot;
        self.marking = marking;
        Ok(())
    }

    /// Drops the connections of [`connect`](Self::connect), keeping `Free` tokens; the
    /// car token goes nowhere until [`place_car`](Self::place_car).
    pub fn disconnect(&mut self) {
        if self.lot.off_place().is_none()
            && self.lot.net().transition_count() == self.base.net().transition_count()
        {
            return;
        }
        let free = self.free_flags();
        self.lot = self.base.clone();
        self.marking = self
            .lot
            .marking(usize::MAX, |k| free.get(k).copied().unwrap_or(false));
    }

    /// For each of the [`RouteLimits::max_spaces`] nearest free spaces, the simple firing
    /// sequences from the current marking to a marking with a token in its `PG`, from the
    /// engine's reachability graph (`shortest_sequence` for the length, `simple_sequences`
    /// for the routes), within [`RouteLimits`]. Fails with [`KernelError::NoFreeSpaceReachable`] when no free
    /// space has a route.
    pub fn routes(&self) -> Result<RouteSet, KernelError> {
        let graph = self.reachability()?;
        let mut nearest = Vec::new();
        let mut unreachable = Vec::new();
        for (k, s) in self.lot.spaces().iter().enumerate() {
            if self.marking.tokens(s.free) == 0 {
                continue;
            }
            let parked = s.parked;
            match graph
                .shortest_sequence(|m: &Marking| m.tokens(parked) > 0)
                .value
            {
                Some(shortest) => nearest.push((shortest.len(), k, shortest)),
                None => unreachable.push(s.id.clone()),
            }
        }
        if nearest.is_empty() {
            return Err(KernelError::NoFreeSpaceReachable {
                from: self.car_place(),
                free: unreachable,
            });
        }
        // Stable: equally near spaces stay in scenario order.
        nearest.sort_by_key(|&(len, k, _)| (len, k));
        let not_enumerated = nearest.len().saturating_sub(self.limits.max_spaces.max(1));
        nearest.truncate(self.limits.max_spaces.max(1));
        let spaces = nearest
            .into_iter()
            .map(|(_, k, shortest)| self.space_routes(&graph, k, shortest))
            .collect();
        Ok(RouteSet {
            from: self.car_place(),
            markings: graph.len(),
            firings: graph.edges().len(),
            graph_complete: graph.is_complete(),
            spaces,
            unreachable,
            not_enumerated,
        })
    }

    /// The routes to space `k` within [`RouteLimits`], given its shortest.
    fn space_routes(
        &self,
        graph: &ReachabilityGraph,
        k: usize,
        shortest: FiringSequence,
    ) -> SpaceRoutes {
        let s = &self.lot.spaces()[k];
        let parked = s.parked;
        let target = |m: &Marking| m.tokens(parked) > 0;
        let l0 = shortest.len();
        let wanted = (l0 + self.limits.extra_len)
            .min(self.limits.max_len)
            .max(l0);
        let walks = walks_to_target(graph, &target, wanted);
        let mut bound = None;
        let mut total = 0u64;
        for (len, &n) in walks.iter().enumerate().skip(1) {
            total = total.saturating_add(n);
            if len >= l0 && total <= self.limits.max_enumerated {
                bound = Some(len);
            }
        }
        let (sequences, used, cut_by_enumeration) = match bound {
            Some(b) => (graph.simple_sequences(target, b).value, b, b < wanted),
            None => (vec![shortest], l0, true),
        };
        let found = sequences.len();
        let routes: Vec<LotRoute> = sequences
            .iter()
            .take(self.limits.max_routes)
            .map(|seq| self.route_of(k, seq))
            .collect();
        SpaceRoutes {
            space: s.id.clone(),
            shortest_len: l0,
            cut_by_count: found > routes.len(),
            found,
            max_len: used,
            cut_by_length: wanted < l0 + self.limits.extra_len,
            cut_by_enumeration,
            routes,
        }
    }

    fn route_of(&self, space: usize, seq: &FiringSequence) -> LotRoute {
        let net = self.lot.net();
        let place_id = |p| net.place(p).map(|p| p.id().to_string()).unwrap_or_default();
        let mut transitions = Vec::with_capacity(seq.len());
        let mut places = Vec::with_capacity(seq.len() + 1);
        let mut gears = Vec::with_capacity(seq.len());
        let mut waypoints = Vec::with_capacity(seq.len() + 1);
        for (i, &t) in seq.transitions.iter().enumerate() {
            let Some(lt) = self.lot.transition(t) else {
                continue;
            };
            if i == 0 {
                places.push(place_id(lt.from));
                waypoints.push(lt.step.start);
            }
            transitions.push(lt.id.clone());
            places.push(place_id(lt.to));
            gears.push(lt.step.gear);
            waypoints.push(lt.step.end);
        }
        let id = self
            .lot
            .spaces()
            .get(space)
            .map(|s| s.id.clone())
            .unwrap_or_default();
        LotRoute::with_gears(id, transitions, places, gears, waypoints)
    }
}

/// Number of walks of each length 0..=max_len from M0 that end at their first target
/// marking: an upper bound on the simple sequences `simple_sequences` would list.
fn walks_to_target(
    graph: &ReachabilityGraph,
    target: &impl Fn(&Marking) -> bool,
    max_len: usize,
) -> Vec<u64> {
    let n = graph.len();
    let mut is_target: Vec<bool> = Vec::with_capacity(n);
    graph.for_each_marking(|_, m| {
        is_target.push(target(m));
        true
    });
    let mut out = vec![0u64; max_len + 1];
    let mut cur = vec![0u64; n];
    if is_target.first().copied().unwrap_or(false) {
        if let Some(o) = out.first_mut() {
            *o = 1;
        }
        return out;
    }
    if let Some(c) = cur.first_mut() {
        *c = 1;
    }
    for slot in out.iter_mut().skip(1) {
        let mut next = vec![0u64; n];
        for e in graph.edges() {
            let w = cur.get(e.from).copied().unwrap_or(0);
            if w == 0 {
                continue;
            }
            if let Some(x) = next.get_mut(e.to) {
                *x = x.saturating_add(w);
            }
        }
        for (j, x) in next.iter_mut().enumerate() {
            if is_target.get(j).copied().unwrap_or(false) {
                *slot = slot.saturating_add(*x);
                *x = 0;
            }
        }
        cur = next;
    }
    out
}
