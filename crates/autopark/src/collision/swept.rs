//! The swept-footprint test along a sampled path.
//!
//! Conservative advancement: between two poses, no point of the car moves farther than
//! `ds + r |d theta|`, with `r` the largest distance from the rear axle to the footprint.
//! So from a pose whose clearance over the margin is `c`, every pose within that much
//! motion is clear as well, and the next test can be that far on. Far from obstacles the
//! steps are long; near them they shrink, down to a tolerance under which we report a
//! contact. No contact can fall between tests, whatever the path's own sampling.

use crate::model::path::Segment;
use crate::model::vehicle::{Pose, Vehicle};
use crate::model::world::{Margins, World};
use serde::{Deserialize, Serialize};

/// Clearance below which a pose counts as touching the margin, metres.
pub const CONTACT_TOLERANCE_M: f64 = 1e-4;

/// Where a path breaks a margin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Index of the segment.
    pub segment: usize,
    /// Arc length into the segment, metres.
    pub s_m: f64,
    /// The pose there.
    pub pose: Pose,
    /// The obstacle index, `None` for the drivable boundary.
    pub obstacle: Option<usize>,
    /// Clearance over the margin there (negative or within tolerance of zero).
    pub slack_m: f64,
}

/// Sweeps one segment by conservative advancement; `index` is reported in a contact.
/// Called through [`super::ValidityChecker`], which owns the margins. `first_slack_m`,
/// when the caller has it, is the clearance over the margins of the segment's first
/// pose, which is then not measured again (a contact there is measured, for its
/// obstacle).
pub(crate) fn sweep_segment(
    vehicle: &Vehicle,
    world: &World,
    margins: &Margins,
    seg: &Segment,
    index: usize,
    first_slack_m: Option<f64>,
) -> Result<f64, Contact> {
    let r = vehicle.max_reach_from_rear_axle();
    let pts = &seg.points;
    let Some(first) = pts.first() else {
        return Ok(f64::INFINITY);
    };
    let mut min_slack = f64::INFINITY;
    // Current test position: interval i, fraction t in [0, 1].
    let mut i = 0usize;
    let mut t = 0.0f64;
    let mut pose = first.pose;
    let mut s_here = first.s;
    let mut known = first_slack_m.filter(|s| *s >= CONTACT_TOLERANCE_M);
    loop {
        let slack_m = match known.take() {
            Some(s) => s,
            None => {
                let sl = world.slack(&vehicle.footprint(pose), margins);
                if sl.slack_m < CONTACT_TOLERANCE_M {
                    return Err(Contact {
                        segment: index,
                        s_m: s_here,
                        pose,
                        obstacle: sl.obstacle,
                        slack_m: sl.slack_m,
                    });
                }
                sl.slack_m
            }
        };
        min_slack = min_slack.min(slack_m);
        let mut budget = slack_m;
        // Walk forward while the motion stays within the budget.
        loop {
            let (Some(a), Some(b)) = (pts.get(i), pts.get(i + 1)) else {
                return Ok(min_slack);
            };
            let ds = (b.s - a.s)
                .abs()
                .max((b.pose.position() - a.pose.position()).length());
            let dth = crate::model::angle::wrap_pi(b.pose.theta - a.pose.theta).abs();
            let full = ds + r * dth;
            let rest = full * (1.0 - t);
            if rest <= budget {
                budget -= rest;
                i += 1;
                t = 0.0;
                if i + 1 >= pts.len() {
                    // Reached the last sample: it is covered by the budget as well.
                    return Ok(min_slack);
                }
                continue;
            }
            // Stop inside this interval.
            t += if full > 0.0 { budget / full } else { 1.0 };
            t = t.min(1.0);
            let th = a.pose.theta + t * crate::model::angle::wrap_pi(b.pose.theta - a.pose.theta);
            pose = Pose::new(
                a.pose.x + t * (b.pose.x - a.pose.x),
                a.pose.y + t * (b.pose.y - a.pose.y),
                th,
            );
            s_here = a.s + t * (b.s - a.s);
            break;
        }
    }
}
