//! A run fed live: the seam through which a clock and the lot's sensors reach the closed
//! loop, with no network or clock of its own here (the domain does no I/O).
//!
//! The closed loop drives a plan ahead and reads the drive back step by step
//! (`closed_loop.rs`); with a [`LiveFeed`] it asks the feed at every step read back. The
//! feed waits until that step is due on its clock, and answers with what the sensors
//! said meanwhile. Each change becomes a timed event at that step, applied exactly as
//! the scenario's own events are (`events.rs`): the marking follows, and a change that
//! takes the target cuts the drive and the car plans again from where it stands.

use super::closed_loop::{ClosedLoop, SimOptions};
use crate::control::TwoStageController;
use crate::io::run_record::RunRecord;
use crate::manoeuvre::cache::LazyCaches;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use crate::planning::route::RouteSource;

pub use super::live_feed::{LiveFeed, SpaceChange, Tick};

/// [`simulate`](super::simulate) with occupancy and the clock from `feed` (the
/// scenario's own events still apply; the caller clears them when the sensors alone
/// should speak).
pub fn simulate_live(
    scenario: &Scenario,
    controller: &mut TwoStageController,
    source: &mut dyn RouteSource,
    opts: &SimOptions,
    feed: &mut dyn LiveFeed,
) -> RunRecord {
    let wall = std::time::Instant::now();
    let mut run = ClosedLoop::new(scenario, source, opts);
    run.feed = Some(feed);
    run.run(controller, &LazyCaches::new());
    run.tell_recorded();
    run.record(wall.elapsed().as_secs_f64() * 1e3)
}

impl ClosedLoop<'_> {
    /// Asks the feed (if any) at the step at `abs_t`; its changes become events due now.
    /// Returns whether the link is down.
    pub(super) fn poll_feed(&mut self, abs_t: f64, pose: Pose, v_mps: f64) -> bool {
        if self.feed.is_none() {
            return false;
        }
        self.tell_recorded();
        let Some(feed) = self.feed.as_mut() else {
            return false;
        };
        let tick = feed.tick(abs_t, pose, v_mps);
        for (k, c) in tick.changes.into_iter().enumerate() {
            self.pending.insert(
                k,
                crate::model::scenario::Event {
                    at_s: abs_t,
                    kind: crate::model::scenario::EventKind::Sensor(c.space, c.state),
                },
            );
        }
        tick.link_lost
    }

    /// Tells the feed (if any) of the markings and events recorded since it was last told.
    pub(super) fn tell_recorded(&mut self) {
        let Some(feed) = self.feed.as_mut() else {
            return;
        };
        let (m, e) = self.told;
        feed.recorded(
            self.markings.get(m..).unwrap_or_default(),
            self.events.get(e..).unwrap_or_default(),
        );
        self.told = (self.markings.len(), self.events.len());
    }

    /// Tells the feed of the plan just recorded.
    pub(super) fn tell_plan(&mut self) {
        self.tell_recorded();
        let taken = self.target_taken.take();
        if let (Some(feed), Some(p)) = (self.feed.as_mut(), self.plans.last()) {
            feed.planned(self.t, p, taken.as_deref());
        }
    }

    /// The car stopped for the link: waits for it, the car standing still (recorded).
    /// Returns whether to go on.
    pub(super) fn wait_link(&mut self) -> bool {
        let Some(feed) = self.feed.as_mut() else {
            return true;
        };
        match feed.wait_for_link(self.t) {
            Some(resume_s) => {
                let resume_s = resume_s.max(self.t);
                self.event(resume_s, "link-back", "the sensors' link is back".into());
                if let Some(mut still) = self.steps.last().cloned() {
                    still.t = resume_s;
                    still.v = 0.0;
                    self.steps.push(still);
                }
                self.stood_s += resume_s - self.t;
                self.t = resume_s;
                true
            }
            None => {
                self.reason = "the sensors' link did not come back".into();
                self.event(self.t, "failed", self.reason.clone());
                false
            }
        }
    }
}
