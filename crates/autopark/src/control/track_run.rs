//! What tracking a path gave: per gear run and for the whole path. Plain data, apart from
//! the tracker so that the records read on their own (`sim` and the CLI consume them).

use super::step_record::StepRecord;
use crate::model::path::Gear;
use crate::model::vehicle::Pose;
use serde::{Deserialize, Serialize};

/// The outcome of tracking one segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentRun {
    /// Gear of the segment.
    pub gear: Gear,
    /// Control steps, then a final record with `v = 0`.
    pub steps: Vec<StepRecord>,
    /// Whether the stop was within the segment's tolerance.
    pub reached: bool,
    /// Distance from the segment's end at the stop, metres.
    pub final_distance_m: f64,
    /// Heading error from the segment's end heading at the stop, radians.
    pub final_heading_error_rad: f64,
    /// Largest distance of the rear axle from the reference polyline, metres.
    pub max_deviation_m: f64,
    /// True for a correction manoeuvre (not part of the reference path).
    pub correction: bool,
    /// Times a stop or a steering change at standstill was cut by the 20 s cap
    /// (`at_rest::rest`): a safety net, counted, not hidden.
    #[serde(default)]
    pub rest_caps: usize,
}

/// The outcome of tracking a whole path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackRun {
    /// One entry per segment driven (stops early after a segment that failed).
    pub segments: Vec<SegmentRun>,
    /// Whether the final stop is within the final tolerance as the car measures it (what
    /// it decides on).
    pub reached: bool,
    /// Whether it truly is (judged on the true pose).
    pub reached_true: bool,
    /// Pose at the final stop.
    pub final_pose: Pose,
    /// Distance from the path's end at the final stop, metres.
    pub final_distance_m: f64,
    /// Heading error from the path's end heading at the final stop, radians.
    pub final_heading_error_rad: f64,
    /// Largest deviation from the reference over the path's own segments, metres.
    pub max_deviation_m: f64,
    /// Number of correction manoeuvres driven (each is two segments).
    pub corrections: usize,
}

impl TrackRun {
    /// Every step record of every segment, in time order.
    pub fn steps(&self) -> impl Iterator<Item = &StepRecord> {
        self.segments.iter().flat_map(|s| s.steps.iter())
    }

    /// Rests cut by the cap over every segment.
    pub fn rest_caps(&self) -> usize {
        self.segments.iter().map(|s| s.rest_caps).sum()
    }
}
