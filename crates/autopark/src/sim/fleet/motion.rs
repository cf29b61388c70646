//! The fleet's motion, contacts and record: each car along its steps, the deadlock
//! test, contacts every step with zero margin, the holders over time.

use super::{CarSim, Fleet, Phase, CUSP_DWELL_S};
use crate::collision::ValidityChecker;
use crate::geometry::sat::rect_intersects_convex;
use crate::geometry::Polygon;
use crate::io::fleet_record::{quantile, CarOutcome, FleetRecord, FleetStep, HeldRecord};
use crate::model::fleet::CarKind;
use std::collections::BTreeMap;

impl Fleet<'_> {
    /// A car on its route moves up to `speed dt` along its samples, firing the next
    /// step's transition where a step begins; it stands when the net refuses. Whether
    /// it moved, fired, or stood at a cusp.
    pub(super) fn drive_step(&mut self, i: usize) -> bool {
        let dt = self.opts.dt_s;
        if self.cars[i].dwell_s > 1e-9 {
            self.cars[i].dwell_s -= dt;
            self.cars[i].last_v = 0.0;
            return true;
        }
        let mut budget = self.cars[i].carry_m + self.opts.speed_mps * dt;
        let mut moved = false;
        self.cars[i].last_v = 0.0;
        loop {
            let c = &self.cars[i];
            let Some(a) = &c.route else { return moved };
            let k = c.sample;
            if k + 1 >= a.rr.samples.len() {
                let finish = a.net.transitions[a.net.transitions.len() - 1];
                self.fire(i, finish);
                self.finish(i);
                return true;
            }
            let step = a.rr.move_step[k];
            let (from, to) = (a.rr.samples[k], a.rr.samples[k + 1]);
            if step + 1 > c.fired {
                let t = a.net.transitions[step];
                if !self.fire(i, t) {
                    let c = &mut self.cars[i];
                    if !moved {
                        c.record.waited_s += dt;
                    }
                    c.carry_m = 0.0;
                    return moved;
                }
            }
            let c = &mut self.cars[i];
            if c.record.gear_changes == 0 {
                c.record.gear_changes = 1;
                c.gear = to.gear;
            } else if to.gear != c.gear {
                c.gear = to.gear;
                c.record.gear_changes += 1;
                c.dwell_s = CUSP_DWELL_S;
                c.carry_m = 0.0;
                return true;
            }
            let len = (to.s_m - from.s_m).max(1e-9);
            if budget < len {
                // Part-way to the next sample: in motion.
                c.carry_m = budget;
                c.last_v = to.gear.sign() * self.opts.speed_mps;
                return true;
            }
            budget -= len;
            c.sample += 1;
            c.pose = to.pose;
            c.record.length_m += len;
            c.last_v = to.gear.sign() * self.opts.speed_mps;
            moved = true;
        }
    }

    fn finish(&mut self, i: usize) {
        let c = &mut self.cars[i];
        c.phase = Phase::Done;
        c.record.done_s = Some(self.t);
        let (outcome, kind) = match c.task.kind {
            CarKind::Park { .. } => (CarOutcome::Parked, "parked"),
            CarKind::Leave { .. } => (CarOutcome::Left, "left"),
        };
        c.record.outcome = outcome;
        c.parked = outcome == CarOutcome::Parked;
        self.epoch += 1;
        let detail = format!(
            "{} {} {}",
            c.task.id,
            if c.parked { "parked in" } else { "left" },
            c.record.space.as_deref().unwrap_or("-")
        );
        self.event(kind, detail);
    }

    /// No car made progress this step (the caller knows) and some car is on its route:
    /// every car on a route waits on a resource that no moving car will give back.
    pub(super) fn is_deadlock(&self) -> bool {
        self.cars.iter().any(|c| c.phase == Phase::Moving)
    }

    /// No car moves or is yet to come, and the waiting ones cannot be granted: the
    /// world will not change again, so they fail (a car waits for cars, never for
    /// nothing). Returns whether the run is over.
    pub(super) fn stalled(&mut self) -> bool {
        let active = self
            .cars
            .iter()
            .any(|c| matches!(c.phase, Phase::Moving | Phase::NotYet));
        // A waiting car that has not planned since the lot last changed (a car parked
        // or left) may find a grantable route now.
        let replans_due = self
            .cars
            .iter()
            .any(|c| c.phase == Phase::Waiting && c.planned_epoch != self.epoch);
        if active || replans_due {
            return false;
        }
        for i in 0..self.cars.len() {
            if self.cars[i].phase == Phase::Waiting {
                let c = &mut self.cars[i];
                c.phase = Phase::Done;
                c.record.outcome = CarOutcome::Failed;
                if c.record.reason.is_empty() {
                    c.record.reason = "no plan that the lot as it stands can grant".into();
                }
                let detail = format!("{}: {}", c.task.id, c.record.reason);
                self.event("failed", detail);
            }
        }
        true
    }

    /// Whether car `c` stands in the lot (moving, or parked there).
    fn present(c: &CarSim) -> bool {
        c.phase == Phase::Moving || c.parked
    }

    /// Contacts with zero margin at this step: every pair of cars in the lot of which
    /// one moves, and every moving car against the static world (the fixed parked cars
    /// as their spaces, kerbs, walls, the boundary).
    pub(super) fn count_contacts(&mut self) {
        let v = self.sc.vehicle;
        let world = &self.fixed_world;
        let present: Vec<usize> = (0..self.cars.len())
            .filter(|&i| Self::present(&self.cars[i]))
            .collect();
        let feet: Vec<_> = present
            .iter()
            .map(|&i| v.footprint(self.cars[i].pose))
            .collect();
        let mut hit = vec![(false, false); self.cars.len()];
        for (a, &i) in present.iter().enumerate() {
            if self.cars[i].phase != Phase::Moving {
                continue;
            }
            if ValidityChecker::contact(&v, world)
                .slack(self.cars[i].pose)
                .distance_m
                <= 0.0
            {
                hit[i].0 = true;
            }
            for (b, &j) in present.iter().enumerate() {
                if a == b || (self.cars[j].phase == Phase::Moving && b < a) {
                    continue;
                }
                let touch = Polygon::new(feet[b].corners().to_vec())
                    .is_ok_and(|p| rect_intersects_convex(&feet[a], &p));
                if touch {
                    hit[i] = (true, true);
                    hit[j] = (true, true);
                }
            }
        }
        for (c, (any, car)) in self.cars.iter_mut().zip(hit) {
            c.record.collisions += usize::from(any);
            c.record.car_contacts += usize::from(car);
        }
    }

    /// The steps of the cars on their routes.
    pub(super) fn record_steps(&mut self) {
        for c in self.cars.iter().filter(|c| c.phase == Phase::Moving) {
            self.steps.push(FleetStep {
                t: self.t,
                car: c.task.id.clone(),
                x: c.pose.x,
                y: c.pose.y,
                theta: c.pose.theta,
                v: c.last_v,
                gear: c.gear,
            });
        }
    }

    /// Records the holders when they changed.
    pub(super) fn note_marking(&mut self) {
        let names = self.net.resource_names();
        let held: BTreeMap<String, String> = self
            .holder
            .iter()
            .enumerate()
            .filter_map(|(r, h)| h.map(|h| (names[r].clone(), self.cars[h].task.id.clone())))
            .collect();
        if self.markings.last().is_none_or(|m| m.held != held) {
            self.markings.push(HeldRecord { t: self.t, held });
        }
    }

    /// What `run.json` holds.
    pub(super) fn record(self, wall_ms: f64) -> FleetRecord {
        let cars: Vec<_> = self.cars.into_iter().map(|c| c.record).collect();
        let collisions = cars.iter().map(|c| c.collisions).sum();
        let parked = cars
            .iter()
            .filter(|c| c.outcome == CarOutcome::Parked)
            .count();
        let first = cars
            .iter()
            .map(|c| c.arrive_s)
            .fold(f64::INFINITY, f64::min);
        let last = cars
            .iter()
            .filter_map(|c| c.done_s)
            .fold(f64::NEG_INFINITY, f64::max);
        let span_h = (last - first) / 3600.0;
        let throughput_per_h = if span_h > 0.0 {
            parked as f64 / span_h
        } else {
            0.0
        };
        let waits: Vec<f64> = cars
            .iter()
            .filter(|c| c.outcome != CarOutcome::NotStarted)
            .map(|c| c.waited_s)
            .collect();
        let all_done = collisions == 0
            && cars
                .iter()
                .all(|c| matches!(c.outcome, CarOutcome::Parked | CarOutcome::Left));
        FleetRecord {
            scenario: self.sc.name.clone(),
            policy: self.opts.policy,
            all_done,
            deadlocks: self.deadlocks,
            collisions,
            throughput_per_h,
            waited_p50_s: quantile(&waits, 0.5),
            waited_p95_s: quantile(&waits, 0.95),
            end_s: self.t,
            cars,
            events: self.events,
            resources: self.net.resource_names().to_vec(),
            markings: self.markings,
            steps: self.steps,
            wall_ms,
        }
    }
}
