//! The steering laws the one tracker can drive with, behind one interface, so that they
//! are compared on the same paths, speed profile, stops and plant.
//!
//! All laws work in the *motion frame*: the direction of travel `psi` is the heading, plus
//! pi in reverse, and a law's answer `delta` (the steering that turns the direction of
//! travel to the left) becomes the wheel angle `phi = sign(v) delta`. That is what Eq. 1
//! gives: `d psi / d|s| = sign(v) tan(phi) / l`. So each geometric law is written once,
//! as its forward form, and reversing is the same law on the mirrored motion.
//!
//! - **Pure pursuit** (Coulter 1992) on the rear axle: the arc through the look-ahead
//!   point, `delta = atan(2 l sin(alpha) / L_d)`.
//! - **Stanley** (Thrun et al. 2006): heading error plus `atan(k e / v)` of the
//!   cross-track error, both at the point `l` ahead of the rear axle in the direction
//!   of travel. Forward that point is the front axle, as in the original; in reverse it
//!   is the mirror point, whose motion `delta` turns directly (the rear axle then trails
//!   it and is stable, where the front axle would be pushed).
//! - **Rear-wheel feedback** (Samson 1995; the PythonRobotics form): the path's
//!   curvature, less `k_theta |v| theta_e` and `k_e |v| sinc(theta_e) e`.
//! - **Feed-forward**: `atan(l kappa)` of the reference at the preview point, no feedback.
//! - **Fuzzy**: the paper's two-stage controller toward the look-ahead goal, alone; and
//!   **fuzzy with feed-forward**, where the fuzzy answer for the car minus its answer
//!   for a car on the reference is the feedback (see [`super::tracker`]).

use super::two_stage::Steering;
use crate::model::angle::wrap_pi;
use crate::model::path::{Gear, Segment};
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A steering law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteeringLaw {
    /// The paper's seek-the-goal pursuit with end corrections (`autopark drive`, the
    /// paper's figures): its own loop, no speed profile.
    FuzzyPursuit,
    /// The two-stage fuzzy controller alone, toward the look-ahead goal.
    Fuzzy,
    /// Curvature feed-forward with the fuzzy controller as feedback (the simulator's).
    FuzzyFf,
    /// Curvature feed-forward alone: the baseline a feedback law must beat.
    Ff,
    /// Pure pursuit on the rear axle.
    PurePursuit,
    /// Stanley on the point a wheelbase ahead in the direction of travel.
    Stanley,
    /// Rear-wheel feedback.
    RearWheel,
}

/// The laws `track-bench` compares, in its table's order.
pub const BENCH_LAWS: [SteeringLaw; 6] = [
    SteeringLaw::FuzzyFf,
    SteeringLaw::Fuzzy,
    SteeringLaw::Ff,
    SteeringLaw::PurePursuit,
    SteeringLaw::Stanley,
    SteeringLaw::RearWheel,
];

impl SteeringLaw {
    /// Its name on the command line and in tables.
    pub fn name(self) -> &'static str {
        match self {
            SteeringLaw::FuzzyPursuit => "fuzzy-pursuit",
            SteeringLaw::Fuzzy => "fuzzy",
            SteeringLaw::FuzzyFf => "fuzzy-ff",
            SteeringLaw::Ff => "ff",
            SteeringLaw::PurePursuit => "pure-pursuit",
            SteeringLaw::Stanley => "stanley",
            SteeringLaw::RearWheel => "rear-wheel",
        }
    }
}

impl std::str::FromStr for SteeringLaw {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [SteeringLaw::FuzzyPursuit]
            .into_iter()
            .chain(BENCH_LAWS)
            .find(|l| l.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown controller `{s}`: expected one of fuzzy-ff, fuzzy, ff, \
                     pure-pursuit, stanley, rear-wheel, fuzzy-pursuit"
                )
            })
    }
}

/// Stanley's cross-track gain, 1/s (PythonRobotics' value).
pub const STANLEY_K: f64 = 0.5;
/// Rear-wheel feedback's heading gain (PythonRobotics' value).
pub const REAR_WHEEL_K_THETA: f64 = 1.0;
/// Rear-wheel feedback's lateral gain, 1/m (PythonRobotics' value).
pub const REAR_WHEEL_K_E: f64 = 0.5;
/// Speed added under Stanley's `e / v`, so that it stays bounded when starting, m/s.
const STANLEY_SOFT_MPS: f64 = 0.3;

/// What a law sees at one step.
pub struct LawInput<'a> {
    /// The measured pose.
    pub seen: Pose,
    /// Gear of the run.
    pub gear: Gear,
    /// Commanded speed magnitude, m/s.
    pub speed_mps: f64,
    /// The reference (extended past its end by its end heading).
    pub seg: &'a Segment,
    /// Arc length of the car's projection on the reference.
    pub s_car: f64,
    /// The reference pose at the projection.
    pub p_ref: Pose,
    /// The look-ahead goal (position `look_ahead_m` ahead, heading of `p_ref`).
    pub goal: Pose,
    /// Reference curvature `d theta / ds` at the preview point, 1/m.
    pub kappa_m: f64,
    /// Feed-forward steering at the preview point, radians.
    pub phi_ff: f64,
    /// The fuzzy controller's answer for the car toward the goal.
    pub fuzzy_car: &'a Steering,
    /// The fuzzy controller's answer for a car on the reference toward the goal (only
    /// computed for [`SteeringLaw::FuzzyFf`]).
    pub fuzzy_ref: Option<&'a Steering>,
    /// Estimated true over believed curvature gain (1 without adaptation): the laws that
    /// turn a wanted curvature into a wheel angle divide by it.
    pub curvature_gain: f64,
}

fn motion_heading(theta: f64, gear: Gear) -> f64 {
    match gear {
        Gear::Forward => theta,
        Gear::Reverse => wrap_pi(theta + std::f64::consts::PI),
    }
}

fn unit(a: f64) -> DVec2 {
    DVec2::new(a.cos(), a.sin())
}

/// The wheel angle `law` asks for (before the lock), radians.
pub fn steer(law: SteeringLaw, vehicle: &Vehicle, x: &LawInput) -> f64 {
    let sign = x.gear.sign();
    let l = vehicle.wheelbase;
    let psi = motion_heading(x.seen.theta, x.gear);
    let v = x.speed_mps.max(1e-3);
    let delta = match law {
        SteeringLaw::FuzzyPursuit | SteeringLaw::Fuzzy => return x.fuzzy_car.phi_rad,
        SteeringLaw::FuzzyFf => {
            let ideal = x.fuzzy_ref.map_or(x.fuzzy_car.phi_rad, |s| s.phi_rad);
            return x.phi_ff + x.fuzzy_car.phi_rad - ideal;
        }
        SteeringLaw::Ff => return x.phi_ff,
        SteeringLaw::PurePursuit => {
            let to_goal = x.goal.position() - x.seen.position();
            let ld = to_goal.length().max(1e-3);
            let alpha = wrap_pi(to_goal.y.atan2(to_goal.x) - psi);
            (2.0 * l * alpha.sin() / ld / x.curvature_gain).atan()
        }
        SteeringLaw::Stanley => {
            let front = x.seen.position() + l * unit(psi);
            let mut j = 0usize;
            let (mut s_f, _) = x.seg.project(front, &mut j, x.seg.points.len());
            let len = x.seg.length_m();
            if let Some(end) = x.seg.end() {
                // Beyond the end the reference runs on along the end heading.
                let past = x.gear.sign() * Pose::new(front.x, front.y, 0.0).to_local(&end).x;
                if s_f >= len - 1e-9 && past > 0.0 {
                    s_f = len + past;
                }
            }
            let r = x.seg.pose_along(s_f).unwrap_or(x.p_ref);
            let psi_ref = motion_heading(r.theta, x.gear);
            let e_left = unit(psi).perp_dot(r.position() - front);
            wrap_pi(psi_ref - psi) + (STANLEY_K * e_left).atan2(v + STANLEY_SOFT_MPS)
        }
        SteeringLaw::RearWheel => {
            let psi_ref = motion_heading(x.p_ref.theta, x.gear);
            let th_e = wrap_pi(psi - psi_ref);
            let e = unit(psi_ref).perp_dot(x.seen.position() - x.p_ref.position());
            let sinc = if th_e.abs() < 1e-6 {
                1.0
            } else {
                th_e.sin() / th_e
            };
            let k = x.kappa_m;
            let omega_per_v = k * th_e.cos() / (1.0 - k * e).max(0.1)
                - REAR_WHEEL_K_THETA * th_e
                - REAR_WHEEL_K_E * sinc * e;
            (l * omega_per_v / x.curvature_gain).atan()
        }
    };
    sign * delta
}
