//! Deadlock avoidance by Dijkstra's banker's algorithm (Habermann 1969) for the fleet's
//! step-by-step policy ([`Policy::Banker`](crate::kernel::reservation::Policy)).
//!
//! Every car's claim is known: the resources of the rest of its route. A state is
//! *safe* when the cars on their routes can be ordered so that each, in turn, could
//! drive the rest of its route with the resources that are free, its own, and those the
//! cars before it give back when done (a parked car keeps its space for good). A step
//! that takes resources is granted only if the state after it is safe.
//!
//! **Why this cannot deadlock.** In a safe state the first car of the order finds all it
//! will need free or its own, so each of its steps is enabled, and the state after each
//! is safe by the same order: that car can always move. Every grant keeps the state
//! safe, so in every reachable state some car on a route can move: no deadlock. Cars
//! not yet granted hold nothing another route needs (the argument of
//! [`crate::kernel::reservation`]), so they do not enter the check. The check is
//! polynomial (cars squared times the route's resources), not a search of the
//! reachable markings, so it is sound for large lots too. Unlike whole-route
//! reservation, a car may enter while the end of its route is still held, when the
//! others can finish first.

use super::{Fleet, Phase};
use crate::kernel::banker::{safe_order, Claim};
use std::collections::BTreeSet;

impl Fleet<'_> {
    /// Whether car `i` may fire its next transition: always when it takes nothing,
    /// else when the state after it is safe ([`safe_order`] over car `i` and every car
    /// on its route).
    pub(super) fn banker_allows(&self, i: usize) -> bool {
        let c = &self.cars[i];
        let Some(a) = &c.route else { return true };
        let Some(after) = a.net.held_after.get(c.fired) else {
            return true;
        };
        let after: BTreeSet<usize> = after.iter().copied().collect();
        if after.is_subset(&c.held) {
            return true;
        }
        let mut free: BTreeSet<usize> = (0..self.holder.len())
            .filter(|&r| self.net.is_free(r))
            .collect();
        free.extend(c.held.difference(&after).copied());
        for r in after.difference(&c.held) {
            if !free.remove(r) {
                return false;
            }
        }
        let mut claims = Vec::new();
        for (j, car) in self.cars.iter().enumerate() {
            if !(car.phase == Phase::Moving || j == i) {
                continue;
            }
            let Some(route) = &car.route else { continue };
            let (held, from) = if j == i {
                (after.clone(), car.fired + 1)
            } else {
                (car.held.clone(), car.fired)
            };
            let sets = &route.net.held_after;
            claims.push(Claim {
                held,
                claims: sets.iter().skip(from).flatten().copied().collect(),
                keeps: sets
                    .last()
                    .map(|k| k.iter().copied().collect())
                    .unwrap_or_default(),
            });
        }
        safe_order(&claims, &free).is_some()
    }
}
