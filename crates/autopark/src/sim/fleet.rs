//! Many cars in one lot, one clock (issue #15, "Many cars").
//!
//! Every car of the scenario's `[[cars]]` is planned by the single-car planner in the
//! lot as it stands (parked cars are obstacles; moving cars are not: they are the net's
//! business) and its path cut into resource steps ([`crate::kernel::resources`]). The
//! fleet net ([`crate::kernel::reservation`]) decides: a car moves into its next step
//! only when the net says that step's transition is enabled, and fires it; otherwise it
//! stands and waits. All cars move in one clock of the scenario's `controller.dt_s`.
//! A car reacts to the others only through the net.
//!
//! Each car follows its planned path exactly (the planner's model car, not the fuzzy
//! tracker): cruise speed, standing `CUSP_DWELL_S` at every gear change. That is a
//! limit of this first version (docs/fleet.md). Contacts are counted every step, with
//! zero margin and no guard: every pair of cars in the lot (moving and parked ones) and
//! every moving car against the static world.
//!
//! Deadlock: a step at which some car is on its route, no car moved or fired, and no
//! car stands at a cusp. The run then ends with the stuck cars' outcome `deadlock`; it
//! never hangs.

use crate::io::fleet_record::{CarOutcome, CarRecord, FleetRecord, FleetStep, HeldRecord};
use crate::io::run_record::EventRecord;
use crate::kernel::reservation::{FleetNet, Policy, RouteNet, RouteRequest};
use crate::kernel::resources::{ResourceMap, ResourceRoute};
use crate::kernel::routes::KernelRoutes;
use crate::manoeuvre::cache::{CacheSource, LazyCaches};
use crate::model::fleet::{CarKind, CarTask};
use crate::model::path::Gear;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use crate::model::world::World;
use petri::{PlaceId, TransitionId};
use std::collections::{BTreeMap, BTreeSet};

mod banker;
mod motion;

/// Time a car stands at a gear change (steering at standstill), s.
pub const CUSP_DWELL_S: f64 = 1.0;
/// Most plans after the first before a car gives up.
pub const MAX_FLEET_REPLANS: usize = 20;
/// A car with no plan tries again after this long, s.
pub const RETRY_S: f64 = 2.0;

/// Why a fleet run cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FleetError {
    /// The scenario has no `[[cars]]`.
    #[error("the scenario has no [[cars]]")]
    NoCars,
    /// The lot cannot be cut into cells, or its net built.
    #[error("building the lot: {0}")]
    Lot(String),
    /// The fleet net refused a place or transition.
    #[error("fleet net: {0}")]
    Net(#[from] petri::NetError),
}

/// Fleet simulation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetOptions {
    /// Reservation policy.
    pub policy: Policy,
    /// Clock step, s.
    pub dt_s: f64,
    /// Longest simulated time, s.
    pub max_time_s: f64,
    /// Cruise speed, m/s.
    pub speed_mps: f64,
}

impl FleetOptions {
    /// The scenario's clock and car, with the reservation policy.
    pub fn from_scenario(sc: &Scenario) -> FleetOptions {
        FleetOptions {
            policy: Policy::Reservation,
            dt_s: sc.controller.dt_s,
            max_time_s: sc.controller.max_time_s,
            speed_mps: sc.vehicle.speed_mps,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Its time has not come (an arriving car is outside; a leaving one parked).
    NotYet,
    /// Asked to move, not granted: outside the lot (arriving) or in its space.
    Waiting,
    /// On its route.
    Moving,
    /// Finished (parked, left, or failed).
    Done,
}

struct Active {
    rr: ResourceRoute,
    net: RouteNet,
    space: String,
    /// Target space resource (arriving cars).
    target: Option<usize>,
}

struct CarSim {
    task: CarTask,
    phase: Phase,
    wait: PlaceId,
    arrive: TransitionId,
    route: Option<Active>,
    /// Transitions of the route fired so far.
    fired: usize,
    sample: usize,
    carry_m: f64,
    dwell_s: f64,
    next_plan_s: f64,
    plans: usize,
    pose: Pose,
    gear: Gear,
    record: CarRecord,
    /// Resources the car holds.
    held: BTreeSet<usize>,
    /// In the lot and standing still for good (parked, or parked waiting to leave).
    parked: bool,
    /// Speed of its last step, m/s.
    last_v: f64,
    /// The lot's [`Fleet::epoch`] when it last planned.
    planned_epoch: usize,
}

/// Runs a fleet scenario, each space's manoeuvre cache built when a car first needs it.
pub fn simulate_fleet(sc: &Scenario, opts: &FleetOptions) -> Result<FleetRecord, FleetError> {
    simulate_fleet_with_caches(sc, opts, &LazyCaches::new())
}

/// Runs a fleet scenario to the end (every car done, a deadlock, or the time limit).
pub fn simulate_fleet_with_caches(
    sc: &Scenario,
    opts: &FleetOptions,
    caches: &dyn CacheSource,
) -> Result<FleetRecord, FleetError> {
    let wall = std::time::Instant::now();
    let mut f = Fleet::new(sc, opts, caches)?;
    f.run();
    Ok(f.record(wall.elapsed().as_secs_f64() * 1e3))
}

pub(super) struct Fleet<'a> {
    sc: &'a Scenario,
    opts: &'a FleetOptions,
    caches: &'a dyn CacheSource,
    map: ResourceMap,
    net: FleetNet,
    template: KernelRoutes,
    cars: Vec<CarSim>,
    /// Spaces occupied at the start by cars that are not in the fleet.
    fixed: BTreeSet<String>,
    holder: Vec<Option<usize>>,
    /// Counts the changes of the static world (a car parked, a leaving car set off or
    /// left): a car blocked by a parked car, or with no plan, plans again only after one.
    epoch: usize,
    /// The static world of the contact test: the fixed parked cars, kerbs, walls.
    fixed_world: World,
    t: f64,
    deadlocks: usize,
    events: Vec<EventRecord>,
    markings: Vec<HeldRecord>,
    steps: Vec<FleetStep>,
}

impl<'a> Fleet<'a> {
    fn new(
        sc: &'a Scenario,
        opts: &'a FleetOptions,
        caches: &'a dyn CacheSource,
    ) -> Result<Fleet<'a>, FleetError> {
        if sc.cars.is_empty() {
            return Err(FleetError::NoCars);
        }
        let mut all_free = sc.clone();
        all_free.spaces.iter_mut().for_each(|s| s.occupied = false);
        all_free.cars.clear();
        let template = KernelRoutes::new(&all_free).map_err(|e| FleetError::Lot(e.to_string()))?;
        let map = ResourceMap::for_network(sc, template.kernel().lot().grid());
        let mut homes = BTreeSet::new();
        for c in &sc.cars {
            if let CarKind::Leave { space, .. } = &c.kind {
                homes.insert(space.clone());
            }
        }
        let fixed: BTreeSet<String> = sc
            .spaces
            .iter()
            .filter(|s| s.occupied && !homes.contains(&s.id))
            .map(|s| s.id.clone())
            .collect();
        // Every occupied space's resource is held: by its fleet car, or for good.
        let held: BTreeSet<usize> = sc
            .spaces
            .iter()
            .filter(|s| s.occupied)
            .filter_map(|s| map.space(&s.id))
            .collect();
        let mut net = FleetNet::new(&map, &held, opts.policy)?;
        let mut holder = vec![None; map.resources().len()];
        let mut cars = Vec::new();
        for (i, task) in sc.cars.iter().enumerate() {
            let (arrive, wait) = net.add_car(&task.id)?;
            let (pose, parked, mine) = match &task.kind {
                CarKind::Park { start } => (*start, false, BTreeSet::new()),
                CarKind::Leave { space, .. } => {
                    let home = sc.space(space).map(|s| s.goal_pose(&sc.vehicle));
                    let r: BTreeSet<usize> = map.space(space).into_iter().collect();
                    (home.unwrap_or_default(), true, r)
                }
            };
            for r in &mine {
                holder[*r] = Some(i);
            }
            cars.push(CarSim {
                phase: Phase::NotYet,
                wait,
                arrive,
                route: None,
                fired: 0,
                sample: 0,
                carry_m: 0.0,
                dwell_s: 0.0,
                next_plan_s: task.arrive_s,
                plans: 0,
                pose,
                gear: Gear::Forward,
                record: CarRecord {
                    id: task.id.clone(),
                    outcome: CarOutcome::NotStarted,
                    reason: String::new(),
                    space: None,
                    waited_s: 0.0,
                    replans: 0,
                    gear_changes: 0,
                    length_m: 0.0,
                    collisions: 0,
                    car_contacts: 0,
                    arrive_s: task.arrive_s,
                    done_s: None,
                    out_through_cells: false,
                },
                held: mine,
                parked,
                last_v: 0.0,
                planned_epoch: usize::MAX,
                task: task.clone(),
            });
        }
        let fixed_world = sc.world_where(|s| fixed.contains(&s.id));
        let mut f = Fleet {
            fixed_world,
            sc,
            opts,
            caches,
            map,
            net,
            template,
            cars,
            fixed,
            holder,
            epoch: 0,
            t: 0.0,
            deadlocks: 0,
            events: Vec::new(),
            markings: Vec::new(),
            steps: Vec::new(),
        };
        f.note_marking();
        Ok(f)
    }

    fn event(&mut self, kind: &str, detail: String) {
        self.events.push(EventRecord {
            t: self.t,
            kind: kind.into(),
            detail,
        });
    }

    /// Spaces that are obstacles now: fixed cars, fleet cars standing in them.
    fn static_spaces(&self) -> BTreeSet<String> {
        let mut s = self.fixed.clone();
        for c in self.cars.iter().filter(|c| c.parked) {
            match &c.task.kind {
                CarKind::Leave { space, .. } => {
                    s.insert(space.clone());
                }
                CarKind::Park { .. } => {
                    if let Some(a) = &c.route {
                        s.insert(a.space.clone());
                    }
                }
            }
        }
        s
    }

    fn run(&mut self) {
        let order = self.order();
        let mut tick: u64 = 0;
        loop {
            if self.cars.iter().all(|c| c.phase == Phase::Done) {
                break;
            }
            if self.t > self.opts.max_time_s {
                for c in self.cars.iter_mut().filter(|c| c.phase != Phase::Done) {
                    if c.phase != Phase::NotYet {
                        c.record.outcome = CarOutcome::Timeout;
                        c.record.reason = format!("not done in {} s", self.opts.max_time_s);
                    }
                }
                break;
            }
            let mut progress = false;
            for &i in &order {
                progress |= self.tick_car(i);
            }
            self.note_marking();
            self.record_steps();
            self.count_contacts();
            if !progress && self.stalled() {
                break;
            }
            if !progress && self.is_deadlock() {
                self.deadlocks += 1;
                let stuck: Vec<String> = self
                    .cars
                    .iter()
                    .filter(|c| matches!(c.phase, Phase::Moving | Phase::Waiting))
                    .map(|c| c.task.id.clone())
                    .collect();
                self.event("deadlock", format!("no car can move: {}", stuck.join(", ")));
                for c in self
                    .cars
                    .iter_mut()
                    .filter(|c| matches!(c.phase, Phase::Moving | Phase::Waiting))
                {
                    c.record.outcome = CarOutcome::Deadlock;
                    c.record.reason = "no car could move".into();
                }
                break;
            }
            // Times as tick x dt, not a running sum: no drift in the records.
            tick += 1;
            self.t = tick as f64 * self.opts.dt_s;
        }
    }

    /// Cars by the time they ask to move, then file order: who is served first.
    fn order(&self) -> Vec<usize> {
        let mut o: Vec<usize> = (0..self.cars.len()).collect();
        o.sort_by(|a, b| {
            self.cars[*a]
                .task
                .arrive_s
                .total_cmp(&self.cars[*b].task.arrive_s)
                .then(a.cmp(b))
        });
        o
    }

    /// One clock step of car `i`; whether it moved, fired or stood at a cusp.
    fn tick_car(&mut self, i: usize) -> bool {
        match self.cars[i].phase {
            Phase::Done => false,
            Phase::NotYet => {
                if self.cars[i].task.arrive_s <= self.t + 1e-9 {
                    let t = self.cars[i].arrive;
                    self.net.fire(t);
                    self.cars[i].phase = Phase::Waiting;
                    self.wait_step(i);
                    return true;
                }
                false
            }
            Phase::Waiting => self.wait_step(i),
            Phase::Moving => self.drive_step(i),
        }
    }

    /// A waiting car: plan if it has no route, re-plan if its target was taken or it
    /// waits on a parked car, else ask for the grant.
    fn wait_step(&mut self, i: usize) -> bool {
        let needs_plan = match &self.cars[i].route {
            None => {
                self.t + 1e-9 >= self.cars[i].next_plan_s
                    && self.cars[i].planned_epoch != self.epoch
            }
            Some(a) => {
                let taken = a.target.is_some_and(|r| !self.net.is_free(r));
                // Any resource of the route held for good (a parked car, a car not in
                // the fleet): the route can never be driven.
                let on_parked = a.net.held_after.iter().flatten().any(|r| {
                    !self.net.is_free(*r)
                        && self.holder[*r].is_none_or(|h| h != i && self.cars[h].parked)
                });
                taken || (on_parked && self.cars[i].planned_epoch != self.epoch)
            }
        };
        if needs_plan && !self.plan(i) {
            self.cars[i].record.waited_s += self.opts.dt_s;
            return false;
        }
        let Some(grant) = self.cars[i].route.as_ref().map(|a| a.net.transitions[0]) else {
            self.cars[i].record.waited_s += self.opts.dt_s;
            return false;
        };
        if self.fire(i, grant) {
            let c = &mut self.cars[i];
            c.phase = Phase::Moving;
            if c.parked {
                self.epoch += 1;
            }
            c.parked = false;
            let detail = format!(
                "enters its route to {}",
                c.route.as_ref().map_or("", |a| &a.space)
            );
            self.event("grant", format!("{}: {detail}", self.cars[i].task.id));
            return true;
        }
        self.cars[i].record.waited_s += self.opts.dt_s;
        false
    }

    /// Fires transition `t` of car `i`'s route and moves the holders; whether it fired.
    fn fire(&mut self, i: usize, t: TransitionId) -> bool {
        if self.opts.policy == Policy::Banker && !self.banker_allows(i) {
            return false;
        }
        if !self.net.fire(t) {
            return false;
        }
        let c = &mut self.cars[i];
        let Some(a) = &c.route else { return true };
        let after: BTreeSet<usize> = a.net.held_after[c.fired].iter().copied().collect();
        for r in c.held.difference(&after) {
            self.holder[*r] = None;
        }
        for r in after.difference(&c.held) {
            self.holder[*r] = Some(i);
        }
        c.held = after;
        c.fired += 1;
        true
    }

    /// Plans car `i` in the lot as it stands and adds the route to the net; whether
    /// it has a route now.
    fn plan(&mut self, i: usize) -> bool {
        if self.cars[i].plans > MAX_FLEET_REPLANS {
            let why = format!("gave up after {MAX_FLEET_REPLANS} re-plans");
            self.cars[i].next_plan_s = f64::INFINITY;
            return self.plan_failed(i, why);
        }
        self.cars[i].planned_epoch = self.epoch;
        let statics = self.static_spaces();
        let own_home = match &self.cars[i].task.kind {
            CarKind::Leave { space, .. } => Some(space.clone()),
            CarKind::Park { .. } => None,
        };
        let world = self
            .sc
            .world_where(|s| statics.contains(&s.id) && own_home.as_deref() != Some(s.id.as_str()));
        let occupied: BTreeMap<String, bool> = self
            .sc
            .spaces
            .iter()
            .map(|s| {
                let held = self.map.space(&s.id).is_some_and(|r| !self.net.is_free(r));
                (s.id.clone(), held || statics.contains(&s.id))
            })
            .collect();
        let seed = self
            .sc
            .seed
            .wrapping_add(1000 * i as u64)
            .wrapping_add(self.cars[i].plans as u64);
        let planned = match self.cars[i].task.kind.clone() {
            CarKind::Park { start } => super::fleet_plan::plan_arrival(
                &self.template,
                self.sc,
                &world,
                self.caches,
                start,
                &occupied,
                seed,
            ),
            CarKind::Leave { space, exit } => super::fleet_plan::plan_departure(
                &self.template,
                self.sc,
                &world,
                self.caches,
                &space,
                exit,
            ),
        };
        let planned = match planned {
            Ok(p) => p,
            Err(why) => return self.plan_failed(i, why),
        };
        // Spaces that are obstacles in this plan's world: its path keeps out of them.
        let exclude: BTreeSet<usize> = statics
            .iter()
            .filter(|s| own_home.as_deref() != Some(s.as_str()))
            .filter_map(|s| self.map.space(s))
            .collect();
        let rr = self.map.route(&self.sc.vehicle, &planned.path, &exclude);
        let target = match own_home {
            None => self.map.space(&planned.space),
            Some(_) => None,
        };
        let keep: BTreeSet<usize> = target.into_iter().collect();
        let mut keep_end = keep.clone();
        if let (Some(r), Some(last)) = (target, rr.samples.last()) {
            if !self.map.inside(&self.sc.vehicle, last.pose, r) {
                // Parked outside its box: it keeps every box it stands in.
                keep_end.extend(rr.end_set.iter().copied());
            }
        }
        let version = self.cars[i].plans;
        let (wait, held) = (self.cars[i].wait, self.cars[i].held.clone());
        let id = self.cars[i].task.id.clone();
        let req = RouteRequest {
            car: &id,
            version,
            from: wait,
            held: &held,
            keep_during: &keep,
            keep_end: &keep_end,
        };
        let net = match self.net.add_route(&req, &rr) {
            Ok(n) => n,
            Err(e) => return self.plan_failed(i, format!("fleet net: {e}")),
        };
        if rr.samples.len() < 2 || rr.steps.is_empty() {
            return self.plan_failed(i, "the plan has no motion".into());
        }
        let c = &mut self.cars[i];
        if c.plans > 0 {
            c.record.replans += 1;
        }
        c.plans += 1;
        c.record.space = Some(planned.space.clone());
        c.record.out_through_cells = planned.through_cells;
        c.fired = 0;
        c.sample = 0;
        c.route = Some(Active {
            rr,
            net,
            space: planned.space.clone(),
            target,
        });
        if version > 0 {
            self.event("replan", format!("{id}: new route to {}", planned.space));
        }
        true
    }

    /// No plan for car `i`: try again later while something may change, else fail.
    fn plan_failed(&mut self, i: usize, why: String) -> bool {
        let others_busy = self
            .cars
            .iter()
            .enumerate()
            .any(|(j, c)| j != i && matches!(c.phase, Phase::Moving | Phase::NotYet));
        let c = &mut self.cars[i];
        c.route = None;
        c.record.reason = why.clone();
        if others_busy && c.plans <= MAX_FLEET_REPLANS && c.next_plan_s.is_finite() {
            c.next_plan_s = self.t + RETRY_S;
            return false;
        }
        c.phase = Phase::Done;
        c.record.outcome = CarOutcome::Failed;
        c.record.reason = why.clone();
        let id = c.task.id.clone();
        self.event("failed", format!("{id}: {why}"));
        false
    }
}
