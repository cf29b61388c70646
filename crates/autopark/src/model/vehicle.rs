//! The car: its dimensions, the kinematic model of the paper's Eq. 1 and its footprint.
//!
//! Eq. 1 is written for a speed `v` measured at the front wheels:
//! `x' = v cos(theta) cos(phi)`, `y' = v sin(theta) cos(phi)`, `theta' = v sin(phi) / l`.
//! For constant `v` and `phi` the rear-axle centre moves on a circle of curvature
//! `tan(phi) / l` at speed `v cos(phi)`, so one step can be integrated exactly.

use crate::geometry::OrientedRect;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A pose of the rear-axle centre: position in metres and heading in radians,
/// counter-clockwise from +x.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// x of the rear-axle centre, metres.
    pub x: f64,
    /// y of the rear-axle centre, metres.
    pub y: f64,
    /// Heading, radians, counter-clockwise from +x.
    pub theta: f64,
}

impl Pose {
    /// A pose from its parts.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }
    /// The position as a vector.
    pub fn position(&self) -> DVec2 {
        DVec2::new(self.x, self.y)
    }
    /// The unit heading vector.
    pub fn heading(&self) -> DVec2 {
        DVec2::new(self.theta.cos(), self.theta.sin())
    }
    /// Expresses `self` (a pose in the world) in the frame of `frame`.
    pub fn to_local(&self, frame: &Pose) -> Pose {
        let d = self.position() - frame.position();
        let (s, c) = frame.theta.sin_cos();
        Pose::new(
            c * d.x + s * d.y,
            -s * d.x + c * d.y,
            crate::model::angle::wrap_pi(self.theta - frame.theta),
        )
    }
    /// Maps `self` (a pose in the frame of `frame`) to the world.
    pub fn to_world(&self, frame: &Pose) -> Pose {
        let (s, c) = frame.theta.sin_cos();
        Pose::new(
            frame.x + c * self.x - s * self.y,
            frame.y + s * self.x + c * self.y,
            crate::model::angle::wrap_pi(self.theta + frame.theta),
        )
    }
    /// Mirrors the pose across the local x axis (y -> -y, theta -> -theta): how a manoeuvre
    /// designed for a space on the right becomes the one for a space on the left.
    pub fn mirrored_y(&self) -> Pose {
        Pose::new(self.x, -self.y, -self.theta)
    }
    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// A car-like vehicle. Lengths in metres, the steering limit in radians.
///
/// The default is the paper's Toyota Camry 2008 (L = 4.825 m, W = 1.82 m, l = 2.755 m,
/// phi_max = 45 deg) with the overhangs the paper does not give: front 0.97 m, rear 1.10 m.
///
/// ```
/// use autopark::model::vehicle::Vehicle;
/// let car = Vehicle::camry();
/// assert!((car.front_overhang + car.wheelbase + car.rear_overhang - car.length).abs() < 1e-12);
/// assert!((car.kappa_max() - 1.0 / 2.755).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Overall length L, metres.
    pub length: f64,
    /// Overall width W, metres.
    pub width: f64,
    /// Wheelbase l, metres.
    pub wheelbase: f64,
    /// Front axle to front bumper L1, metres.
    pub front_overhang: f64,
    /// Rear axle to rear bumper L2, metres.
    pub rear_overhang: f64,
    /// Largest front-wheel angle phi_max, radians.
    pub phi_max_rad: f64,
    /// Manoeuvring speed, metres per second (the paper's 5 km/h).
    pub speed_mps: f64,
}

impl Default for Vehicle {
    fn default() -> Self {
        Self::camry()
    }
}

impl Vehicle {
    /// The paper's Toyota Camry 2008.
    pub fn camry() -> Self {
        Self {
            length: 4.825,
            width: 1.82,
            wheelbase: 2.755,
            front_overhang: 0.97,
            rear_overhang: 1.10,
            phi_max_rad: 45f64.to_radians(),
            speed_mps: 5.0 / 3.6,
        }
    }

    /// Largest curvature of the rear-axle path, `tan(phi_max) / l`.
    pub fn kappa_max(&self) -> f64 {
        self.phi_max_rad.tan() / self.wheelbase
    }

    /// Smallest turning radius of the rear-axle centre.
    pub fn min_turn_radius(&self) -> f64 {
        1.0 / self.kappa_max()
    }

    /// Steering angle that gives rear-axle curvature `kappa`: `atan(l kappa)`.
    pub fn steer_for_curvature(&self, kappa: f64) -> f64 {
        (self.wheelbase * kappa).atan()
    }

    /// Half the diagonal of the footprint's bounding circle around its centre.
    pub fn half_diagonal(&self) -> f64 {
        0.5 * (self.length * self.length + self.width * self.width).sqrt()
    }

    /// Largest distance from the rear-axle centre to any point of the footprint: how far a
    /// point of the car can move per radian of heading change about the rear axle.
    pub fn max_reach_from_rear_axle(&self) -> f64 {
        let front = self.wheelbase + self.front_overhang;
        let back = self.rear_overhang;
        let half_w = 0.5 * self.width;
        (front.max(back).powi(2) + half_w * half_w).sqrt()
    }

    /// One step of Eq. 1 for constant speed `v_mps` (front-wheel speed, negative in reverse)
    /// and steering `phi_rad`, integrated exactly: the rear axle follows an arc of curvature
    /// `tan(phi)/l` at speed `v cos(phi)`.
    pub fn step_exact(&self, pose: Pose, v_mps: f64, phi_rad: f64, dt_secs: f64) -> Pose {
        let ds = v_mps * phi_rad.cos() * dt_secs; // signed arc length of the rear axle
        let dtheta = v_mps * phi_rad.sin() / self.wheelbase * dt_secs;
        advance_arc(pose, ds, dtheta)
    }

    /// One classical Runge-Kutta step of Eq. 1; kept for comparison with [`Self::step_exact`]
    /// and for models whose inputs vary within a step.
    pub fn step_rk4(&self, pose: Pose, v_mps: f64, phi_rad: f64, dt_secs: f64) -> Pose {
        let f = |p: Pose| -> (f64, f64, f64) {
            (
                v_mps * p.theta.cos() * phi_rad.cos(),
                v_mps * p.theta.sin() * phi_rad.cos(),
                v_mps * phi_rad.sin() / self.wheelbase,
            )
        };
        let add = |p: Pose, k: (f64, f64, f64), h: f64| {
            Pose::new(p.x + h * k.0, p.y + h * k.1, p.theta + h * k.2)
        };
        let k1 = f(pose);
        let k2 = f(add(pose, k1, dt_secs / 2.0));
        let k3 = f(add(pose, k2, dt_secs / 2.0));
        let k4 = f(add(pose, k3, dt_secs));
        Pose::new(
            pose.x + dt_secs / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
            pose.y + dt_secs / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
            pose.theta + dt_secs / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2),
        )
    }

    /// The footprint at a rear-axle pose: the rectangle every collision query tests.
    pub fn footprint(&self, pose: Pose) -> OrientedRect {
        let u = pose.heading();
        let ahead = self.wheelbase + self.front_overhang;
        let offset = 0.5 * (ahead - self.rear_overhang);
        OrientedRect {
            center: pose.position() + u * offset,
            half: DVec2::new(0.5 * (ahead + self.rear_overhang), 0.5 * self.width),
            axis_u: u,
        }
    }

    /// The four footprint corners for a rear-axle pose, in the order rear-right, front-right,
    /// front-left, rear-left (counter-clockwise). Rear-right and front-right are the paper's
    /// Eqs. 9 and 10; the left ones follow by symmetry.
    ///
    /// ```
    /// use autopark::model::vehicle::{Pose, Vehicle};
    /// let car = Vehicle::camry();
    /// let c = car.corners(Pose::new(0.0, 0.0, 0.0));
    /// assert!((c[0].x + 1.10).abs() < 1e-12 && (c[0].y + 0.91).abs() < 1e-12);
    /// assert!((c[1].x - 3.725).abs() < 1e-12 && (c[1].y + 0.91).abs() < 1e-12);
    /// ```
    pub fn corners(&self, pose: Pose) -> [DVec2; 4] {
        let (s, c) = pose.theta.sin_cos();
        let hw = 0.5 * self.width;
        let front = self.front_overhang + self.wheelbase;
        let back = self.rear_overhang;
        let p = pose.position();
        [
            // Eq. 9: rear-right.
            p + DVec2::new(-back * c + hw * s, -back * s - hw * c),
            // Eq. 10: front-right.
            p + DVec2::new(front * c + hw * s, front * s - hw * c),
            // front-left
            p + DVec2::new(front * c - hw * s, front * s + hw * c),
            // rear-left
            p + DVec2::new(-back * c - hw * s, -back * s + hw * c),
        ]
    }

    /// Checks the dimensions: all positive and finite, overhangs adding up to the length
    /// within 1 mm, phi_max in (0, 90) degrees.
    pub fn validate(&self) -> Result<(), String> {
        let fields = [
            ("length", self.length),
            ("width", self.width),
            ("wheelbase", self.wheelbase),
            ("speed_mps", self.speed_mps),
        ];
        for (name, v) in fields {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: must be a positive finite number"));
            }
        }
        for (name, v) in [
            ("front_overhang", self.front_overhang),
            ("rear_overhang", self.rear_overhang),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: must be a finite number >= 0"));
            }
        }
        let sum = self.front_overhang + self.wheelbase + self.rear_overhang;
        if (sum - self.length).abs() > 1e-3 {
            return Err(format!(
                "front_overhang + wheelbase + rear_overhang = {sum:.4} but length = {}: they must add up",
                self.length
            ));
        }
        let deg = self.phi_max_rad.to_degrees();
        if !(deg.is_finite() && deg > 0.0 && deg < 90.0) {
            return Err(format!("phi_max_deg = {deg}: must lie in (0, 90) degrees"));
        }
        Ok(())
    }
}

/// Moves a pose by signed arc length `ds` while its heading turns by `dtheta` (a circular
/// arc, or a straight line when `dtheta` is zero). Exact; used by the model and by samplers.
pub fn advance_arc(pose: Pose, ds: f64, dtheta: f64) -> Pose {
    // Chord of the arc: length ds * sinc(dtheta/2) along the mean heading.
    let half = 0.5 * dtheta;
    let sinc = if half.abs() < 1e-8 {
        1.0 - half * half / 6.0
    } else {
        half.sin() / half
    };
    let chord = ds * sinc;
    let mid = pose.theta + half;
    Pose::new(
        pose.x + chord * mid.cos(),
        pose.y + chord * mid.sin(),
        pose.theta + dtheta,
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn footprint_corners_equal_vehicle_corners() {
        let car = Vehicle::camry();
        let pose = Pose::new(1.0, 2.0, -0.8);
        let r = car.footprint(pose);
        for (a, b) in r.corners().iter().zip(car.corners(pose)) {
            assert!((*a - b).length() < 1e-12);
        }
    }

    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn exact_step_lies_on_the_closed_form_circle() {
        let car = Vehicle::camry();
        let phi = 0.3_f64;
        let v = 1.4;
        let dt = 0.7;
        let start = Pose::new(1.0, 2.0, 0.4);
        let end = car.step_exact(start, v, phi, dt);
        // Closed form: centre of the turning circle at distance R to the left.
        let r = car.wheelbase / phi.tan();
        let centre = start.position() + r * DVec2::new(-start.theta.sin(), start.theta.cos());
        let omega = v * phi.sin() / car.wheelbase;
        let th = start.theta + omega * dt;
        let expect = centre + r * DVec2::new(th.sin(), -th.cos());
        assert!((end.position() - expect).length() < 1e-9);
        assert_abs_diff_eq!(end.theta, th, epsilon = 1e-12);
    }

    #[test]
    fn exact_step_reverse_and_straight() {
        let car = Vehicle::camry();
        let p = car.step_exact(Pose::new(0.0, 0.0, 0.0), -2.0, 0.0, 1.5);
        assert_abs_diff_eq!(p.x, -3.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.y, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn rk4_agrees_with_exact_for_small_steps() {
        let car = Vehicle::camry();
        let mut a = Pose::new(0.0, 0.0, 0.2);
        let mut b = a;
        for _ in 0..200 {
            a = car.step_exact(a, 1.39, 0.5, 0.05);
            b = car.step_rk4(b, 1.39, 0.5, 0.05);
        }
        assert!((a.position() - b.position()).length() < 1e-7);
    }

    #[test]
    fn corners_follow_eqs_9_and_10() {
        let car = Vehicle::camry();
        let pose = Pose::new(3.0, -1.0, 0.7);
        let c = car.corners(pose);
        let (s, co) = pose.theta.sin_cos();
        let w2 = car.width / 2.0;
        // Eq. 9
        assert_abs_diff_eq!(
            c[0].x,
            pose.x - car.rear_overhang * co + w2 * s,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(
            c[0].y,
            pose.y - car.rear_overhang * s - w2 * co,
            epsilon = 1e-12
        );
        // Eq. 10
        let f = car.front_overhang + car.wheelbase;
        assert_abs_diff_eq!(c[1].x, pose.x + f * co + w2 * s, epsilon = 1e-12);
        assert_abs_diff_eq!(c[1].y, pose.y + f * s - w2 * co, epsilon = 1e-12);
        // Left twins: the right corners mirrored across the centre line.
        assert_abs_diff_eq!((c[2] - c[1]).length(), car.width, epsilon = 1e-12);
        assert_abs_diff_eq!((c[3] - c[0]).length(), car.width, epsilon = 1e-12);
        assert_abs_diff_eq!((c[1] - c[0]).length(), car.length, epsilon = 1e-12);
    }

    #[test]
    fn pose_frames_round_trip() {
        let frame = Pose::new(4.0, -2.0, 1.1);
        let p = Pose::new(-1.0, 3.0, -0.4);
        let back = p.to_local(&frame).to_world(&frame);
        assert_abs_diff_eq!(back.x, p.x, epsilon = 1e-12);
        assert_abs_diff_eq!(back.y, p.y, epsilon = 1e-12);
        assert_abs_diff_eq!(back.theta, p.theta, epsilon = 1e-12);
    }

    #[test]
    fn validation_names_the_field() {
        let mut car = Vehicle::camry();
        car.width = -1.0;
        assert!(car.validate().unwrap_err().contains("width"));
        let mut car = Vehicle::camry();
        car.phi_max_rad = 95f64.to_radians();
        assert!(car.validate().unwrap_err().contains("phi_max_deg"));
    }
}
