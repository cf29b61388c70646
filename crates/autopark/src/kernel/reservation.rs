//! The fleet net: many cars sharing the lot's resources, as a Petri net (the classic
//! resource-allocation net, S3PR, Ezpeleta, Colom & Martinez 1995), on the general
//! `petri` engine.
//!
//! Every resource of [`ResourceMap`] is a place `R_...` with one token: the token is there
//! while nobody holds the resource (the complementary place of "held"). Per car: `Out_c`
//! (not yet asking), `arrive_c` (fired by the simulator at the car's time), `Wait_c`, and
//! per planned route `v` the progress places `c_v<v>_p<j>` of its steps and `Done_c`.
//! Transition `j` of a route takes progress place `j - 1` (`Wait_c` for the first, the
//! grant) plus the resources it needs that step `j - 1` did not hold, and gives back the
//! ones it no longer needs; `finish` gives back all but what the car keeps (a parked car
//! keeps its space). A car moves into its next step only when the engine says that
//! transition is enabled, and fires it.
//!
//! **Policies.** [`Policy::Reservation`]: the grant takes every resource of the whole
//! route at once (and the target space); later steps only give back. [`Policy::Naive`]:
//! each step takes its own resources as the car gets there (and the grant the target
//! space): the policy that deadlocks two cars head-on in a narrow aisle.
//!
//! **Why the reservation policy cannot deadlock, for any lot size, without exploring
//! the state space.** A granted car holds every resource it will need, so all of its
//! later transitions are enabled whatever the others do: it never waits, reaches its
//! end in finite time, and gives its resources back. A car that waits (not granted)
//! holds nothing that another route needs: an arriving car waits outside the lot and
//! holds nothing; a leaving car holds only its own space, which no other route holds
//! (the others were planned with that space occupied, so their sets leave it out, see
//! [`crate::kernel::resources`], and no one may target it). So every wait is for a
//! granted car, and granted cars wait for nobody: the wait-for graph has no cycle, and
//! whenever no car is granted every waiting car's resources are free except those held
//! by parked cars, which the simulator answers by planning again in the world as it now
//! stands. For small nets, tests also check it by the engine's reachability graph: no
//! reachable dead marking other than all cars done ([`FleetNet::reachable_deadlocks`]).

use crate::kernel::resources::{ResourceMap, ResourceRoute};
use petri::{Marking, Net, NetError, PlaceId, SearchError, TransitionId};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// How a car's route takes resources.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Policy {
    /// The whole route at once, on entering (deadlock-free).
    Reservation,
    /// Step by step as the car goes (`--no-reservation`; can deadlock).
    Naive,
    /// Step by step, each taking step granted only when the state stays safe in the
    /// sense of Dijkstra's banker's algorithm (`--banker`; see `sim::fleet`).
    Banker,
}

/// A car's route in the net.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteNet {
    /// Transition of each step (the first is the grant), then `finish`.
    pub transitions: Vec<TransitionId>,
    /// The resources the car holds after each transition (sorted).
    pub held_after: Vec<Vec<usize>>,
}

/// Where a car's new route starts and what it keeps.
#[derive(Debug, Clone, Copy)]
pub struct RouteRequest<'a> {
    /// Car id.
    pub car: &'a str,
    /// Route version (plans of this car so far).
    pub version: usize,
    /// The car's `Wait` place, where the grant takes its token from.
    pub from: PlaceId,
    /// Resources the car holds when it starts (a leaving car's space).
    pub held: &'a BTreeSet<usize>,
    /// Held from the grant to the end (the target space).
    pub keep_during: &'a BTreeSet<usize>,
    /// Kept after the end (a parked car's space).
    pub keep_end: &'a BTreeSet<usize>,
}

/// The fleet's Petri net and its marking.
#[derive(Debug, Clone)]
pub struct FleetNet {
    net: Net,
    marking: Marking,
    resources: Vec<PlaceId>,
    names: Vec<String>,
    policy: Policy,
}

impl FleetNet {
    /// The resource places of `map`, every one free except those in `held`.
    pub fn new(
        map: &ResourceMap,
        held: &BTreeSet<usize>,
        policy: Policy,
    ) -> Result<FleetNet, NetError> {
        let names = map.resources().iter().map(|r| r.name.clone()).collect();
        FleetNet::with_resources(names, held, policy)
    }

    /// Resource places by name (each should start with `R_`), every one free except
    /// those in `held`: for nets without a lot (tests, other resource models).
    pub fn with_resources(
        names: Vec<String>,
        held: &BTreeSet<usize>,
        policy: Policy,
    ) -> Result<FleetNet, NetError> {
        let mut net = Net::new();
        net.set_id("fleet");
        let mut resources = Vec::new();
        for (i, name) in names.iter().enumerate() {
            resources.push(net.add_place(name, u32::from(!held.contains(&i)))?);
        }
        let marking = net.initial_marking();
        Ok(FleetNet {
            net,
            marking,
            resources,
            names,
            policy,
        })
    }

    /// The engine's net.
    pub fn net(&self) -> &Net {
        &self.net
    }

    /// The current marking.
    pub fn marking(&self) -> &Marking {
        &self.marking
    }

    /// The policy routes are built with.
    pub fn policy(&self) -> Policy {
        self.policy
    }

    /// Names of the resource places, in the map's order.
    pub fn resource_names(&self) -> &[String] {
        &self.names
    }

    /// Whether resource `i` is free.
    pub fn is_free(&self, i: usize) -> bool {
        self.resources
            .get(i)
            .is_some_and(|p| self.marking.tokens(*p) > 0)
    }

    fn add_place(&mut self, id: &str, tokens: u32) -> Result<PlaceId, NetError> {
        let p = self.net.add_place(id, tokens)?;
        let mut m = self.marking.clone().into_vec();
        m.push(tokens);
        self.marking = Marking::new(m);
        Ok(p)
    }

    /// A car's `Out_c -> arrive_c -> Wait_c`; returns (arrive transition, Wait place).
    pub fn add_car(&mut self, car: &str) -> Result<(TransitionId, PlaceId), NetError> {
        let out = self.add_place(&format!("Out_{car}"), 1)?;
        let wait = self.add_place(&format!("Wait_{car}"), 0)?;
        let t = self.net.add_transition(&format!("arrive_{car}"))?;
        self.net.add_arc_in(out, t, 1)?;
        self.net.add_arc_out(t, wait, 1)?;
        Ok((t, wait))
    }

    /// Adds a route (see [`RouteRequest`]) to the net.
    pub fn add_route(
        &mut self,
        req: &RouteRequest<'_>,
        route: &ResourceRoute,
    ) -> Result<RouteNet, NetError> {
        let RouteRequest {
            car,
            version,
            from,
            held,
            keep_during,
            keep_end,
        } = *req;
        let n = route.steps.len();
        let mut need: Vec<BTreeSet<usize>> = Vec::with_capacity(n);
        let mut ahead: BTreeSet<usize> = BTreeSet::new();
        for j in (0..n).rev() {
            ahead.extend(route.steps[j].set.iter().copied());
            let mut s: BTreeSet<usize> = match self.policy {
                Policy::Reservation => ahead.clone(),
                Policy::Naive | Policy::Banker => route.steps[j].set.iter().copied().collect(),
            };
            s.extend(keep_during.iter().copied());
            need.push(s);
        }
        need.reverse();
        let mut prev_place = from;
        let mut prev = held.clone();
        let mut out = RouteNet {
            transitions: Vec::new(),
            held_after: Vec::new(),
        };
        let done = self.add_place(&format!("Done_{car}_v{version}"), 0)?;
        let mut next_sets = need;
        next_sets.push(keep_end.clone());
        for (j, now) in next_sets.iter().enumerate() {
            let last = j == n;
            let name = if j == 0 {
                format!("grant_{car}_v{version}")
            } else if last {
                format!("finish_{car}_v{version}")
            } else {
                format!("{car}_v{version}_t{j}")
            };
            let t = self.net.add_transition(&name)?;
            self.net.add_arc_in(prev_place, t, 1)?;
            let place = if last {
                done
            } else {
                self.add_place(&format!("{car}_v{version}_p{j}"), 0)?
            };
            self.net.add_arc_out(t, place, 1)?;
            for r in now.difference(&prev) {
                self.net.add_arc_in(self.resources[*r], t, 1)?;
            }
            for r in prev.difference(now) {
                self.net.add_arc_out(t, self.resources[*r], 1)?;
            }
            out.transitions.push(t);
            out.held_after.push(now.iter().copied().collect());
            prev_place = place;
            prev = now.clone();
        }
        Ok(out)
    }

    /// Whether `t` is enabled now.
    pub fn is_enabled(&self, t: TransitionId) -> bool {
        self.net.is_enabled(&self.marking, t).unwrap_or(false)
    }

    /// Fires `t` if enabled; returns whether it fired.
    pub fn fire(&mut self, t: TransitionId) -> bool {
        match self.net.fire(&self.marking, t) {
            Ok(m) => {
                self.marking = m;
                true
            }
            Err(_) => false,
        }
    }

    /// The resource inputs of `t` that are empty now (what it waits for).
    pub fn missing(&self, t: TransitionId) -> Vec<usize> {
        let Some(tr) = self.net.transition(t) else {
            return Vec::new();
        };
        tr.inputs()
            .iter()
            .filter(|(p, w)| self.marking.tokens(*p) < *w)
            .filter_map(|(p, _)| self.resources.iter().position(|r| r == p))
            .collect()
    }

    /// The reachable dead markings, from the net's initial marking (every car out),
    /// where some car has not finished: a token on a `Wait_` or progress place. Searches
    /// at most `max_markings`; `Err` when the engine refuses.
    pub fn reachable_deadlocks(
        &self,
        max_markings: usize,
    ) -> Result<(Vec<Marking>, bool), SearchError> {
        let g = self
            .net
            .reachability(&self.net.initial_marking(), max_markings)?;
        let busy: Vec<PlaceId> = self
            .net
            .places()
            .filter(|(_, p)| {
                let id = p.id();
                !(id.starts_with("R_") || id.starts_with("Out_") || id.starts_with("Done_"))
            })
            .map(|(i, _)| i)
            .collect();
        let dead = g.deadlocks(&self.net).value;
        let stuck = dead
            .into_iter()
            .filter_map(|i| g.marking(i).cloned())
            .filter(|m| busy.iter().any(|p| m.tokens(*p) > 0))
            .collect();
        Ok((stuck, g.is_complete()))
    }

    /// Sets the current marking as the net's initial one (so that a test explores from
    /// the state the run began in).
    pub fn freeze_initial(&mut self) -> Result<(), NetError> {
        let places: Vec<PlaceId> = self.net.places().map(|(i, _)| i).collect();
        for p in places {
            self.net.set_initial_tokens(p, self.marking.tokens(p))?;
        }
        Ok(())
    }
}
