//! Timed events during a run: a space taken, an obstacle appearing. Each is applied to
//! the lot state when the drive reaches its time; one that takes the target space or
//! blocks the rest of the path cuts the drive there.

use super::closed_loop::ClosedLoop;
use crate::collision::ValidityChecker;
use crate::io::run_record::MarkingRecord;
use crate::model::scenario::EventKind;
use crate::model::vehicle::Pose;
use crate::planning::optimiser::Plan;

impl ClosedLoop<'_> {
    /// Applies every pending event due by `t` (the car at `pose`, driving `plan`), each
    /// followed by the marking; returns why the drive must stop, if it must.
    pub(super) fn apply_due_events(&mut self, t: f64, pose: Pose, plan: &Plan) -> Option<String> {
        let vehicle = self.scenario.vehicle;
        let mut interrupt = None;
        while self.pending.first().is_some_and(|e| e.at_s <= t) {
            let ev = self.pending.remove(0);
            match &ev.kind {
                EventKind::Occupy(id) => {
                    // Nobody can park where our car stands: such an event is refused.
                    let ours = vehicle.footprint(pose);
                    let under_us = self
                        .scenario
                        .space(id)
                        .and_then(|s| s.polygon())
                        .is_some_and(|p| crate::geometry::rect_polygon_distance(&ours, &p) <= 0.0);
                    if under_us {
                        let detail = format!("{id} cannot be taken: our car stands in it");
                        self.event(t, "occupy-refused", detail);
                        continue;
                    }
                    self.lot.occupy(id, t);
                    self.event(t, "occupy", format!("{id} is taken"));
                    if self.target.as_deref() == Some(id.as_str()) {
                        interrupt = Some(format!("target {id} taken"));
                    }
                }
                EventKind::Obstacle(o) => {
                    self.lot.add_obstacle(o.clone());
                    self.event(t, "obstacle", format!("{} appears", o.id));
                    let w = self.lot.world(self.scenario);
                    if ValidityChecker::contact(&vehicle, &w)
                        .check_path(&plan.path)
                        .is_err()
                    {
                        interrupt = Some(format!("{} blocks the path", o.id));
                    }
                }
            }
            let tokens = self.marking_at(pose);
            self.markings.push(MarkingRecord { t, tokens });
            self.last_fingerprint = None;
        }
        interrupt
    }
}
