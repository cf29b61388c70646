//! Driving the car: the two-stage fuzzy controller of the paper (§4) and its rule tables,
//! the one path tracker, goal seeking and GA tuning of the membership functions
//! (Eqs. 16-18).

mod at_rest;
pub mod curvature_gain;
pub mod goal_seek;
pub mod plant;
pub mod rules;
pub mod speed_profile;
pub mod steering_law;
pub mod step_record;
pub mod track_run;
pub mod tracker;
pub mod tuning;
pub mod two_stage;

pub use goal_seek::{
    objective_e, seek_goal, seek_goal_on, DriveOptions, Run, StepRecord, Tolerance,
};
pub use plant::{ActuatorModel, Applied, Command, Ideal, Measurement, Plant};
pub use rules::{
    combined_engine, distance_terms, rule_texts, seven_terms, ANGLE_RANGE_DEG, ANGLE_TERMS,
    DISTANCE_RANGE_M, DISTANCE_TERMS, PHI_RANGE_DEG, TABLE1, TABLE2,
};
pub use steering_law::{SteeringLaw, BENCH_LAWS};
pub use track_run::{SegmentRun, TrackRun};
pub use tracker::{track_path, track_path_near_obstacles, TrackOptions};
pub use two_stage::{
    control_inputs, ControlInputs, ControllerError, StageOutputs, Steering, TwoStageController,
};
