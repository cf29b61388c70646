//! How fast a rate-limited car may drive a gear run, and where it must stop to steer.
//!
//! A path whose curvature jumps (the arcs family's full-lock flips, the joins of
//! Reeds-Shepp and hybrid A* pieces) cannot be followed by wheels that turn at 0.5 rad/s:
//! a flip from lock to lock takes 3.1 s, 4.4 m at 5 km/h. We stop at each jump and steer
//! at standstill (the time is in the trajectory), rather than replace the paths with
//! continuous-curvature ones: every planner's paths stay exactly as they were checked
//! against the obstacles, and a stop costs a few seconds, not a new steering function
//! per family. Where the curvature changes continuously (Eq. 6's quintic, hybrid A*
//! within a primitive) the speed is held to what the steering rate can follow, and
//! braking before each stop and the run's end keeps within the acceleration limit.
//!
//! With no steering-rate limit in the [`ActuatorModel`] the profile is empty: cruise
//! everywhere and no stops, the tracker's behaviour on the ideal car.

use super::plant::ActuatorModel;
use crate::model::angle::wrap_pi;
use crate::model::path::Segment;
use crate::model::vehicle::Vehicle;

/// A change of reference steering between two neighbouring samples above which the car
/// stops and steers at standstill, radians (0.2 rad takes 0.4 s at 0.5 rad/s). Smaller
/// steps (a curvature ramp sampled as short arcs) are driven through at the speed the
/// rate allows over [`RAMP_WINDOW_M`].
pub const JUMP_RAD: f64 = 0.2;
/// Half the window over which the steering's rate of change along the path is read, m.
pub const RAMP_WINDOW_M: f64 = 0.25;
/// Share of the steering rate the speed limit leaves to the feedback.
const RATE_SHARE: f64 = 0.7;
/// Share of the acceleration limit used for braking (the lag needs the rest).
pub const BRAKE_SHARE: f64 = 0.5;

/// A place where the car stops and turns its wheels to a new angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerStop {
    /// Arc length along the run, metres.
    pub s: f64,
    /// Wheel angle to take before driving on, radians.
    pub phi_rad: f64,
}

/// The speed limit along a run and its steering stops.
#[derive(Debug, Clone, Default)]
pub struct SpeedProfile {
    s: Vec<f64>,
    v_max: Vec<f64>,
    /// The stops in driving order; the first is at the start (the tracker steers there
    /// only when the wheels are not yet at its angle).
    pub stops: Vec<SteerStop>,
}

impl SpeedProfile {
    /// The profile of `seg` for a car cruising at `cruise_mps` with actuators `act`.
    /// `clearance_m`, when given, is the footprint's clearance at each sample of `seg`.
    pub fn new(
        seg: &Segment,
        vehicle: &Vehicle,
        cruise_mps: f64,
        act: &ActuatorModel,
        clearance_m: Option<&[f64]>,
    ) -> Self {
        let Some(rate) = act.steer_rate_rad_s else {
            return SpeedProfile::default();
        };
        let pts = &seg.points;
        let sign = seg.gear.sign();
        // Reference steering of each piece, from its heading change (as the feed-forward
        // reads it).
        let mut phi: Vec<f64> = Vec::with_capacity(pts.len());
        for w in pts.windows(2) {
            let ds = w[1].s - w[0].s;
            let p = if ds > 1e-6 {
                vehicle
                    .steer_for_curvature(wrap_pi(w[1].pose.theta - w[0].pose.theta) / (sign * ds))
            } else {
                phi.last().copied().unwrap_or(0.0)
            };
            phi.push(p);
        }
        let mut stops = Vec::new();
        let mut v_max = vec![cruise_mps; phi.len()];
        let s: Vec<f64> = pts.iter().take(phi.len()).map(|p| p.s).collect();
        for (i, &p) in phi.iter().enumerate() {
            let prev = if i == 0 { 0.0 } else { phi[i - 1] };
            if i == 0 || (p - prev).abs() > JUMP_RAD {
                stops.push(SteerStop {
                    s: s[i],
                    phi_rad: p,
                });
            }
        }
        // The rate of change of steering along the path, read over a window that does
        // not reach across a stop.
        let stop_at: Vec<f64> = stops.iter().map(|st| st.s).collect();
        for i in 0..phi.len() {
            let first = stop_at.partition_point(|&x| x <= s[i]);
            let lo_s = (s[i] - RAMP_WINDOW_M).max(first.checked_sub(1).map_or(0.0, |k| stop_at[k]));
            let hi_s =
                (s[i] + RAMP_WINDOW_M).min(stop_at.get(first).copied().unwrap_or(f64::INFINITY));
            let lo = s.partition_point(|&x| x < lo_s).min(i);
            let hi = s.partition_point(|&x| x < hi_s).saturating_sub(1).max(i);
            let span = s[hi] - s[lo];
            if span > 1e-6 {
                let dphi_ds = (phi[hi] - phi[lo]).abs() / span;
                if dphi_ds > 1e-9 {
                    v_max[i] = v_max[i].min(RATE_SHARE * rate / dphi_ds);
                }
            }
        }
        if let Some(c) = clearance_m {
            for (v, &c) in v_max.iter_mut().zip(c) {
                *v = v.min(clearance_speed(c, cruise_mps));
            }
        }
        // Braking into the slow places within the acceleration limit.
        if let Some(a) = act.accel_mps2 {
            let a = BRAKE_SHARE * a;
            for i in (0..v_max.len().saturating_sub(1)).rev() {
                let ds = s[i + 1] - s[i];
                v_max[i] = v_max[i].min((v_max[i + 1].powi(2) + 2.0 * a * ds).sqrt());
            }
        }
        SpeedProfile { s, v_max, stops }
    }

    /// The speed limit at arc length `s` (cruise when the profile is empty).
    pub fn v_at(&self, s: f64, cruise_mps: f64) -> f64 {
        if self.s.is_empty() {
            return cruise_mps;
        }
        let i = self.s.partition_point(|&x| x <= s).saturating_sub(1);
        self.v_max
            .get(i)
            .copied()
            .unwrap_or(cruise_mps)
            .min(cruise_mps)
    }
}

/// Clearance below which the car slows down, metres: about four times the realistic
/// car's p95 tracking error at cruise.
pub const SLOW_WITHIN_M: f64 = 0.4;
/// Share of the cruise speed kept however close the obstacles are.
pub const SLOWEST_SHARE: f64 = 0.25;

/// The speed allowed with the footprint `clearance_m` from the nearest obstacle:
/// cruise from [`SLOW_WITHIN_M`] on, falling linearly to [`SLOWEST_SHARE`] of it at
/// 0.1 m and below. A lagging car's deviation from the path grows with its speed, so it
/// drives slowly where a deviation would touch.
pub fn clearance_speed(clearance_m: f64, cruise_mps: f64) -> f64 {
    let u = ((clearance_m - 0.1) / (SLOW_WITHIN_M - 0.1)).clamp(0.0, 1.0);
    cruise_mps * (SLOWEST_SHARE + (1.0 - SLOWEST_SHARE) * u)
}

/// Speed from which a car braking at `BRAKE_SHARE` of `accel_mps2` stops within
/// `remaining_m` (unlimited without an acceleration limit).
pub fn braking_speed(act: &ActuatorModel, remaining_m: f64) -> f64 {
    match act.accel_mps2 {
        Some(a) => (2.0 * BRAKE_SHARE * a * remaining_m.max(0.0)).sqrt(),
        None => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::path::Gear;
    use crate::model::vehicle::Pose;

    fn act() -> ActuatorModel {
        ActuatorModel {
            steer_rate_rad_s: Some(0.5),
            steer_delay_s: 0.25,
            speed_lag_s: 0.4,
            accel_mps2: Some(1.0),
        }
    }

    /// Full lock left then full lock right: a stop at the start (to take the lock) and
    /// one at the flip, at the flip's arc length, with the other lock.
    #[test]
    fn a_lock_to_lock_flip_is_a_stop() {
        let car = Vehicle::camry();
        let a = Segment::arc(
            Pose::new(0.0, 0.0, 0.0),
            car.kappa_max(),
            2.0,
            Gear::Reverse,
            0.05,
        );
        let end = a.end().unwrap();
        let b = Segment::arc(end, -car.kappa_max(), 2.0, Gear::Reverse, 0.05);
        let mut both = a.points.clone();
        both.extend(b.points.iter().skip(1).map(|p| {
            let mut q = *p;
            q.s += 2.0;
            q
        }));
        let seg = Segment {
            gear: Gear::Reverse,
            points: both,
        };
        let prof = SpeedProfile::new(&seg, &car, 1.39, &act(), None);
        assert_eq!(prof.stops.len(), 2, "{:?}", prof.stops);
        assert!((prof.stops[0].phi_rad - car.phi_max_rad).abs() < 1e-6);
        assert!((prof.stops[1].s - 2.0).abs() < 1e-6);
        assert!((prof.stops[1].phi_rad + car.phi_max_rad).abs() < 1e-6);
        // Constant curvature between the stops: cruise.
        assert_eq!(prof.v_at(1.0, 1.39), 1.39);
        // Without a rate limit: no profile.
        let ideal = SpeedProfile::new(&seg, &car, 1.39, &ActuatorModel::default(), None);
        assert!(ideal.stops.is_empty());
        assert_eq!(ideal.v_at(1.0, 1.39), 1.39);
    }

    #[test]
    fn clearance_speed_is_cruise_far_and_a_quarter_close() {
        assert_eq!(clearance_speed(1.0, 1.4), 1.4);
        assert_eq!(clearance_speed(SLOW_WITHIN_M, 1.4), 1.4);
        assert!((clearance_speed(0.05, 1.4) - 0.35).abs() < 1e-12);
        assert!((clearance_speed(0.25, 1.4) - 1.4 * (0.25 + 0.75 * 0.5)).abs() < 1e-12);
    }

    #[test]
    fn braking_speed_is_the_closed_form() {
        // v = sqrt(2 * 0.5 * 1.0 * 2.0) = sqrt(2)
        assert!((braking_speed(&act(), 2.0) - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(braking_speed(&ActuatorModel::default(), 2.0), f64::INFINITY);
    }
}
