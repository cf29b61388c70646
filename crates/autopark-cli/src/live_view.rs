//! What the live page shows (`live_http.rs` serves it, `assets/live.html` draws it): the
//! run so far as the feed sees it ([`Progress`], written by `live_feed.rs` at every
//! step), beside the link's last report of every space (`live_link.rs`).
//!
//! Why a snapshot under a mutex rather than a channel of events to each page: the
//! control loop must never wait for a browser. The feed takes a short lock per step;
//! each page's stream reads the snapshot at its own pace and sends what changed since
//! it last looked ([`Cursor`]), so a slow or stalled client costs the loop nothing, and
//! memory is bounded by the run (the trail and the events kept are capped), not by the
//! clients.

use crate::live_link::{lock, Counters, SharedLink};
use autopark::io::run_record::{EventRecord, MarkingRecord};
use autopark::model::lot_state::SpaceState;
use serde_json::{json, Value};
use std::collections::VecDeque;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

/// Trail points kept (one per 0.1 s simulated: 2000 s of driving); past it every other
/// point is dropped, so a long run keeps its whole path, coarser.
pub const MAX_TRAIL: usize = 20_000;

/// Run events kept for the page (the newest); `run.json` has them all.
pub const MAX_EVENTS: usize = 1000;

/// The car's pose as the page draws it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarPose {
    /// Simulated time, s.
    pub t: f64,
    /// Rear-axle centre, m.
    pub x: f64,
    /// Rear-axle centre, m.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
    /// Speed, m/s (negative in reverse).
    pub v: f64,
}

/// The run so far, as the feed writes it.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    /// Simulated time of the last step, s.
    pub t_s: f64,
    /// The car at the last step.
    pub pose: Option<CarPose>,
    /// The driven path, `[x, y]` every 0.1 s simulated.
    pub trail: Vec<[f64; 2]>,
    /// Times the trail was thinned (a stream then sends it whole again).
    pub trail_epoch: u64,
    /// Every plan as the plan topic carries it (target, route, segments).
    pub plans: Vec<Value>,
    /// The kernel's marking now.
    pub marking: Option<MarkingRecord>,
    /// The newest run events.
    pub events: VecDeque<EventRecord>,
    /// Events recorded in all (the kept ones are the last of them).
    pub events_total: usize,
    /// The last status published (`state`, `t`, `space`, `replans`, ...).
    pub status: Value,
    /// Waiting for the link now.
    pub waiting_for_link: bool,
}

impl Progress {
    /// Adds a trail point, thinning the trail when it is full.
    pub fn push_trail(&mut self, x: f64, y: f64) {
        if self.trail.len() >= MAX_TRAIL {
            let kept: Vec<[f64; 2]> = self.trail.iter().step_by(2).copied().collect();
            self.trail = kept;
            self.trail_epoch += 1;
        }
        self.trail.push([x, y]);
    }

    /// Takes what the run recorded since the last call.
    pub fn recorded(&mut self, markings: &[MarkingRecord], events: &[EventRecord]) {
        if let Some(m) = markings.last() {
            self.marking = Some(m.clone());
        }
        for e in events {
            if self.events.len() >= MAX_EVENTS {
                self.events.pop_front();
            }
            self.events.push_back(e.clone());
        }
        self.events_total += events.len();
    }
}

/// What a page's stream has sent so far.
#[derive(Debug, Default)]
pub struct Cursor {
    pose_t: Option<f64>,
    trail: (u64, usize),
    plans: usize,
    events: usize,
    marking: Option<MarkingRecord>,
    spaces: Value,
    status: Value,
}

/// The run and the lot's sensors, shared by the feed and the HTTP threads.
#[derive(Clone)]
pub struct LiveView {
    progress: Arc<Mutex<Progress>>,
    link: SharedLink,
    lot: Arc<Value>,
    started: Instant,
}

impl LiveView {
    /// A view of the lot `lot` (`report::lot_json`, with the lot's name) whose sensors
    /// `link` hears.
    pub fn new(lot: Value, link: SharedLink) -> LiveView {
        let progress = Progress {
            status: json!({ "state": "connecting" }),
            ..Progress::default()
        };
        LiveView {
            progress: Arc::new(Mutex::new(progress)),
            link,
            lot: Arc::new(lot),
            started: Instant::now(),
        }
    }

    /// The run so far (the feed writes it).
    pub fn progress(&self) -> MutexGuard<'_, Progress> {
        self.progress.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Every space as the sensors report it: `occupied`, `free` or `unknown` (no report
    /// within `--ttl-s`), and whether a sensor reported it at all (else the scenario's
    /// state at the start); with the report's age when `ages`.
    fn spaces(&self, ages: bool) -> Value {
        let g = lock(&self.link);
        let now = Instant::now();
        let mut out = serde_json::Map::new();
        for sp in self.lot["spaces"].as_array().into_iter().flatten() {
            let Some(id) = sp["id"].as_str() else {
                continue;
            };
            let v = match g.spaces.get(id) {
                Some(k) => {
                    let state = match k.state {
                        SpaceState::Occupied => "occupied",
                        SpaceState::Free => "free",
                        SpaceState::Unknown => "unknown",
                    };
                    let mut v = json!({ "state": state, "reported": true });
                    if ages {
                        v["age_s"] = json!(now.duration_since(k.seen).as_secs_f64());
                    }
                    v
                }
                None => {
                    let taken = sp["occupied_at_start"].as_bool().unwrap_or(false);
                    json!({ "state": if taken { "occupied" } else { "free" }, "reported": false })
                }
            };
            out.insert(id.to_string(), v);
        }
        Value::Object(out)
    }

    /// The link's state and counters now (taken before the progress, so that no thread
    /// holds both locks).
    fn link_now(&self) -> (bool, Counters) {
        let g = lock(&self.link);
        (g.link_up, g.counters.clone())
    }

    /// `GET /state`: the lot, the car, its trail, the plans, the marking, the spaces as
    /// the sensors report them, the events kept, the status.
    pub fn state(&self) -> Value {
        let spaces = self.spaces(true);
        let link = self.link_now();
        let p = self.progress();
        json!({
            "lot": *self.lot,
            "uptime_s": self.started.elapsed().as_secs_f64(),
            "t": p.t_s,
            "pose": p.pose.map(pose_json),
            "trail": p.trail,
            "plans": p.plans,
            "marking": p.marking,
            "events": p.events,
            "events_total": p.events_total,
            "spaces": spaces,
            "status": status(&p, link),
        })
    }

    /// What changed since `c` last looked, as `(event name, data)` for the page's event
    /// stream: `pose` (with the new trail points), `plan` (each new one with its index),
    /// `marking`, `spaces`, `event` (each new run event with its index), `status`; `c`
    /// moves on. A fresh cursor gets everything, so a page that (re)connects is whole.
    pub fn changes(&self, c: &mut Cursor) -> Vec<(&'static str, Value)> {
        let spaces = self.spaces(false);
        let link = self.link_now();
        let p = self.progress();
        let mut out = Vec::new();
        if let Some(pose) = p.pose.filter(|q| c.pose_t != Some(q.t)) {
            let (epoch, sent) = c.trail;
            let from = if epoch == p.trail_epoch {
                sent.min(p.trail.len())
            } else {
                0
            };
            let mut v = pose_json(pose);
            v["trail"] = json!(&p.trail[from..]);
            v["trail_reset"] = json!(from == 0);
            out.push(("pose", v));
            c.pose_t = Some(pose.t);
            c.trail = (p.trail_epoch, p.trail.len());
        }
        for (index, plan) in p.plans.iter().enumerate().skip(c.plans) {
            out.push(("plan", json!({ "index": index, "plan": plan })));
        }
        c.plans = p.plans.len();
        if p.marking.is_some() && p.marking != c.marking {
            out.push(("marking", json!(p.marking)));
            c.marking.clone_from(&p.marking);
        }
        let new_events = p.events_total.saturating_sub(c.events).min(p.events.len());
        let first = p.events_total - new_events;
        for (k, e) in p
            .events
            .iter()
            .skip(p.events.len() - new_events)
            .enumerate()
        {
            out.push(("event", json!({ "index": first + k, "event": e })));
        }
        c.events = p.events_total;
        if spaces != c.spaces {
            out.push(("spaces", spaces.clone()));
            c.spaces = spaces;
        }
        let status = status(&p, link);
        // The publications' count grows at every pose: not a change worth sending.
        let mut key = status.clone();
        if let Some(counters) = key["counters"].as_object_mut() {
            counters.remove("published");
        }
        if key != c.status {
            out.push(("status", status));
            c.status = key;
        }
        out
    }
}

/// The last published status with the link's state and counters now (the published
/// status holds the counters of its own time).
fn status(p: &Progress, (up, counters): (bool, Counters)) -> Value {
    let mut s = p.status.clone();
    s["link_up"] = json!(up);
    s["waiting_for_link"] = json!(p.waiting_for_link);
    s["counters"] = json!(counters);
    s
}

/// The pose as JSON: the pose topic's payload and the page's `pose` event.
pub(crate) fn pose_json(p: CarPose) -> Value {
    json!({ "t": p.t, "x": p.x, "y": p.y, "theta": p.theta, "v": p.v })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Condvar;

    fn view() -> LiveView {
        let lot = json!({ "spaces": [
            { "id": "S1", "occupied_at_start": true },
            { "id": "S2", "occupied_at_start": false },
        ] });
        let link: SharedLink = Arc::new((Mutex::new(Default::default()), Condvar::new()));
        LiveView::new(lot, link)
    }

    fn names(ch: &[(&'static str, Value)]) -> Vec<&'static str> {
        ch.iter().map(|c| c.0).collect()
    }

    fn step(v: &LiveView, t: f64) {
        let mut p = v.progress();
        p.t_s = t;
        p.pose = Some(CarPose {
            t,
            x: t,
            y: 0.0,
            theta: 0.0,
            v: 1.0,
        });
        p.push_trail(t, 0.0);
    }

    #[test]
    fn a_stream_gets_everything_once_then_only_what_changed() {
        let v = view();
        step(&v, 0.0);
        v.progress().plans.push(json!({ "space": "S2" }));
        v.progress().recorded(
            &[MarkingRecord {
                t: 0.0,
                tokens: [("P1".to_string(), 1)].into(),
            }],
            &[],
        );
        let mut c = Cursor::default();
        let first = v.changes(&mut c);
        assert_eq!(
            names(&first),
            ["pose", "plan", "marking", "spaces", "status"]
        );
        assert_eq!(first[3].1["S1"]["state"], "occupied");
        assert_eq!(first[3].1["S1"]["reported"], false);
        assert!(v.changes(&mut c).is_empty(), "nothing changed");
        step(&v, 0.1);
        step(&v, 0.2);
        let next = v.changes(&mut c);
        assert_eq!(names(&next), ["pose"]);
        assert_eq!(next[0].1["trail"], json!([[0.1, 0.0], [0.2, 0.0]]));
        assert_eq!(next[0].1["trail_reset"], false);
        // A sensor's report changes the spaces, and only them.
        lock(&v.link).spaces.insert(
            "S2".into(),
            crate::live_link::Known {
                state: SpaceState::Occupied,
                seq: None,
                seen: Instant::now(),
            },
        );
        let next = v.changes(&mut c);
        assert_eq!(names(&next), ["spaces"]);
        assert_eq!(
            next[0].1["S2"],
            json!({ "state": "occupied", "reported": true })
        );
    }

    #[test]
    fn the_trail_and_the_events_are_bounded() {
        let v = view();
        let mut c = Cursor::default();
        for k in 0..MAX_TRAIL + 10 {
            step(&v, k as f64 * 0.1);
        }
        let n = v.progress().trail.len();
        assert!(n <= MAX_TRAIL / 2 + 11, "{n}");
        let ch = v.changes(&mut c);
        assert_eq!(ch[0].1["trail_reset"], true);
        let e = EventRecord {
            t: 1.0,
            kind: "free".into(),
            detail: "S2".into(),
        };
        v.progress().recorded(&[], &vec![e; MAX_EVENTS + 5]);
        assert_eq!(v.progress().events.len(), MAX_EVENTS);
        let events = v.changes(&mut c).iter().filter(|x| x.0 == "event").count();
        assert_eq!(events, MAX_EVENTS, "the kept ones, each once");
    }
}
