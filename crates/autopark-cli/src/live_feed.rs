//! The feed of `autopark serve`: the simulator's real-time clock (scaled by `--speed`)
//! and the sensors as the broker delivers them (`live_link.rs`), behind the domain's
//! [`LiveFeed`] seam; it publishes the car's pose, plans and status.

use crate::live_link::{lock, Counters, Link};
use crate::live_topics::Topics;
use crate::live_view::{CarPose, LiveView, Progress};
use autopark::io::run_record::{EventRecord, MarkingRecord, PlanRecord};
use autopark::model::lot_state::SpaceState;
use autopark::model::vehicle::Pose;
use autopark::sim::{LiveFeed, Tick};
use serde_json::json;
use std::time::{Duration, Instant};

/// Simulated time between two pose messages, s (10 Hz at `--speed 1`).
pub const POSE_PERIOD_S: f64 = 0.1;

/// The first multiple of [`POSE_PERIOD_S`] after `t_s`.
fn next_period(t_s: f64) -> f64 {
    (t_s / POSE_PERIOD_S).floor() * POSE_PERIOD_S + POSE_PERIOD_S
}

/// A step later than this on the clock re-anchors it rather than rushing the steps
/// after it (planning takes wall time during which the car stands still), wall s.
const LATE_S: f64 = 0.1;

/// How the feed runs.
#[derive(Debug, Clone)]
pub struct FeedOptions {
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// A space whose last report is older than this (wall time) is unknown.
    pub ttl: Option<Duration>,
    /// Longest wait for a lost link before the run gives up.
    pub link_timeout: Duration,
}

/// The feed of one run.
pub struct MqttFeed<'a> {
    link: &'a Link,
    topics: &'a Topics,
    opts: FeedOptions,
    /// Wall instant and simulated time of the clock's anchor.
    anchor: (Instant, f64),
    next_pose_s: f64,
    next_trail_s: f64,
    /// Arrival of the last change taken, by space (at most one per space).
    arrived: std::collections::BTreeMap<String, Instant>,
    /// Arrival to publication of each re-plan a sensor's change caused, ms.
    pub replan_latency_ms: Vec<f64>,
    /// What the run has done so far, for the live page.
    view: LiveView,
    last_status: Instant,
    last_counters: Counters,
}

impl<'a> MqttFeed<'a> {
    /// A feed on `link` whose clock starts now at simulated 0, telling `view` what the
    /// run does.
    pub fn new(link: &'a Link, topics: &'a Topics, opts: FeedOptions, view: LiveView) -> Self {
        MqttFeed {
            link,
            topics,
            opts,
            anchor: (Instant::now(), 0.0),
            next_pose_s: 0.0,
            next_trail_s: 0.0,
            arrived: Default::default(),
            replan_latency_ms: Vec::new(),
            view,
            last_status: Instant::now(),
            last_counters: Counters::default(),
        }
    }

    /// Publishes the retained status: `state`, and the counters.
    pub fn publish_status(&mut self, state: &str, extra: serde_json::Value) {
        let counters = lock(self.link.shared()).counters.clone();
        let mut body = json!({ "state": state, "counters": counters });
        if let (Some(b), Some(e)) = (body.as_object_mut(), extra.as_object()) {
            b.extend(e.clone());
        }
        self.last_counters = counters.faults();
        self.last_status = Instant::now();
        let payload = body.to_string().into_bytes();
        self.progress().status = body;
        self.link.publish(&self.topics.car("status"), payload, true);
    }

    fn progress(&self) -> std::sync::MutexGuard<'_, Progress> {
        self.view.progress()
    }

    /// Waits until simulated `t_s` is due, or a change or a link loss arrives first.
    fn wait_until(&mut self, t_s: f64) {
        let due = self.anchor.0
            + Duration::from_secs_f64(((t_s - self.anchor.1) / self.opts.speed).max(0.0));
        let now = Instant::now();
        if now > due + Duration::from_secs_f64(LATE_S) {
            self.anchor = (now, t_s);
            return;
        }
        let (m, cv) = &**self.link.shared();
        let mut g = m.lock().unwrap_or_else(|p| p.into_inner());
        loop {
            let now = Instant::now();
            if now >= due || !g.changes.is_empty() || !g.link_up {
                return;
            }
            g = cv
                .wait_timeout(g, due - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// Spaces whose last report is older than the time to live become unknown.
    fn expire(&self, now: Instant) {
        let Some(ttl) = self.opts.ttl else {
            return;
        };
        let mut g = lock(self.link.shared());
        let stale: Vec<String> = g
            .spaces
            .iter()
            .filter(|(_, k)| k.state != SpaceState::Unknown && now.duration_since(k.seen) > ttl)
            .map(|(id, _)| id.clone())
            .collect();
        for id in stale {
            if let Some(k) = g.spaces.get_mut(&id) {
                k.state = SpaceState::Unknown;
            }
            g.counters.expired += 1;
            g.log_once("expired", || {
                format!("{id}: no report for {ttl:?}, now unknown")
            });
            g.push_change(&id, SpaceState::Unknown, now);
        }
    }
}

impl LiveFeed for MqttFeed<'_> {
    fn tick(&mut self, t_s: f64, pose: Pose, v_mps: f64) -> Tick {
        self.wait_until(t_s);
        let now = Instant::now();
        self.expire(now);
        let (changes, link_up) = {
            let mut g = lock(self.link.shared());
            let taken = std::mem::take(&mut g.changes);
            (taken, g.link_up)
        };
        for (c, at) in &changes {
            self.arrived.insert(c.space.clone(), *at);
        }
        let car = CarPose {
            t: t_s,
            x: pose.x,
            y: pose.y,
            theta: pose.theta,
            v: v_mps,
        };
        if t_s + 1e-9 >= self.next_pose_s && link_up {
            let body = crate::live_view::pose_json(car);
            self.link.publish(
                &self.topics.car("pose"),
                body.to_string().into_bytes(),
                false,
            );
            self.next_pose_s = next_period(t_s);
        }
        {
            let mut p = self.view.progress();
            p.t_s = t_s;
            p.pose = Some(car);
            // The page's trail at the pose topic's rate, kept while the link is down too.
            if t_s + 1e-9 >= self.next_trail_s {
                p.push_trail(pose.x, pose.y);
                self.next_trail_s = next_period(t_s);
            }
        }
        if now.duration_since(self.last_status) > Duration::from_secs(1) && link_up {
            let counters = lock(self.link.shared()).counters.faults();
            if counters != self.last_counters {
                self.publish_status("driving", json!({ "t": t_s }));
            }
        }
        Tick {
            changes: changes.into_iter().map(|c| c.0).collect(),
            link_lost: !link_up,
        }
    }

    fn planned(&mut self, t_s: f64, plan: &PlanRecord, taken: Option<&str>) {
        let body = json!({
            "t": t_s,
            "space": plan.space,
            "route": plan.route,
            "length_m": plan.length_m,
            "gear_changes": plan.gear_changes,
            "plan_ms": plan.plan_ms,
            "segments": plan.segments,
        });
        self.link.publish(
            &self.topics.car("plan"),
            body.to_string().into_bytes(),
            false,
        );
        if let Some(at) = taken.and_then(|id| self.arrived.get(id)) {
            self.replan_latency_ms
                .push(at.elapsed().as_secs_f64() * 1e3);
        }
        self.progress().plans.push(body);
        self.publish_status("driving", json!({ "t": t_s, "space": plan.space }));
    }

    fn wait_for_link(&mut self, t_s: f64) -> Option<f64> {
        let t0 = Instant::now();
        lock(self.link.shared()).counters.link_stops += 1;
        self.progress().waiting_for_link = true;
        let (m, cv) = &**self.link.shared();
        let mut g = m.lock().unwrap_or_else(|p| p.into_inner());
        while !g.link_up {
            let waited = t0.elapsed();
            if waited >= self.opts.link_timeout {
                return None;
            }
            g = cv
                .wait_timeout(g, self.opts.link_timeout - waited)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        drop(g);
        self.progress().waiting_for_link = false;
        let resume = t_s + t0.elapsed().as_secs_f64() * self.opts.speed;
        self.anchor = (Instant::now(), resume);
        self.next_pose_s = resume;
        Some(resume)
    }

    fn recorded(&mut self, markings: &[MarkingRecord], events: &[EventRecord]) {
        if !markings.is_empty() || !events.is_empty() {
            self.progress().recorded(markings, events);
        }
    }
}
