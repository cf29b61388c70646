//! Timed events during a run: a space taken, an obstacle appearing. Each is applied to
//! the lot state when the drive reaches its time; one that takes the target space or
//! blocks the rest of the path cuts the drive there.

use super::closed_loop::ClosedLoop;
use crate::collision::ValidityChecker;
use crate::io::run_record::MarkingRecord;
use crate::model::lot_state::SpaceState;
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
                    if let Some(why) = self.take_space(t, pose, id, "occupy", "is taken") {
                        interrupt = Some(why);
                    }
                }
                EventKind::Sensor(id, SpaceState::Occupied) => {
                    let detail = "is taken (sensor)";
                    if let Some(why) = self.take_space(t, pose, id, "occupy", detail) {
                        interrupt = Some(why);
                    }
                }
                EventKind::Sensor(id, SpaceState::Unknown) => {
                    // No fresh report: held as taken, so it is not planned into.
                    let detail = "is unknown (no fresh report): held as taken";
                    if let Some(why) = self.take_space(t, pose, id, "unknown", detail) {
                        interrupt = Some(why);
                    }
                }
                EventKind::Sensor(id, SpaceState::Free) => {
                    self.lot.free(id);
                    self.event(t, "free", format!("{id} is free (sensor)"));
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

    /// Takes space `id` at `t` (the car at `pose`), recorded as `kind` with `detail`;
    /// returns why the drive must stop when it was the target.
    fn take_space(
        &mut self,
        t: f64,
        pose: Pose,
        id: &str,
        kind: &str,
        detail: &str,
    ) -> Option<String> {
        // Nobody can park where our car stands: such an event is refused.
        let ours = self.scenario.vehicle.footprint(pose);
        let under_us = self
            .scenario
            .space(id)
            .and_then(|s| s.polygon())
            .is_some_and(|p| crate::geometry::rect_polygon_distance(&ours, &p) <= 0.0);
        if under_us {
            let detail = format!("{id} cannot be taken: our car stands in it");
            self.event(t, "occupy-refused", detail);
            return None;
        }
        self.lot.occupy(id, t);
        self.event(t, kind, format!("{id} {detail}"));
        if self.target.as_deref() != Some(id) {
            return None;
        }
        self.target_taken = Some(id.to_string());
        Some(format!("target {id} taken"))
    }
}
