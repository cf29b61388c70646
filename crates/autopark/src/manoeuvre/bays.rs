//! The bay family for perpendicular and angled spaces: reverse in with one arc at full
//! lock, then straight back to the goal; or, for a bay entered nose first
//! ([`Entry::Forward`](crate::model::space::Entry)), drive in the same way forwards.
//!
//! In the bay's design frame the goal is the origin, heading 0, facing out of the bay
//! toward the aisle at +x; a car in the aisle heads at the bay angle alpha (90 deg for a
//! perpendicular bay). Leaving the bay forward, the car drives straight out by `d`, then
//! turns at full lock by alpha onto the aisle's heading and drives on along the aisle;
//! reversed, this parks it. For a start (x_e, y_e) heading alpha the two unknowns follow
//! in closed form: the arc ends at (d + R sin alpha, R (1 - cos alpha)), from which the
//! start lies `t` along the aisle, so `t = (y_e - R (1 - cos alpha)) / sin alpha` and
//! `d = x_e - R sin alpha - t cos alpha`, both of which must be >= 0 (else the start
//! needs more curvature: region 3).
//!
//! Forward bays use the same closed form: their design frame is the goal pose turned by
//! pi (+x still out of the bay), the parked car heads pi in it and the arriving car
//! alpha + pi; leaving backwards by `d`, then reversing at full lock through alpha, ends
//! at the same (x_e, y_e). One forward run, no gear change.

use crate::collision::ValidityChecker;
use crate::collision::{Margins, World};
use crate::manoeuvre::arcs::ArcsFailure;
use crate::model::path::{Gear, Path, Segment};
use crate::model::space::Space;
use crate::model::vehicle::{Pose, Vehicle};

/// Sample spacing, metres.
const SPACING_M: f64 = 0.05;

/// The reverse-in manoeuvre into a bay from a start given in the bay's design frame
/// (heading the bay angle), checked against `world` with `margins`.
pub fn plan(
    vehicle: &Vehicle,
    margins: &Margins,
    world: &World,
    space: &Space,
    start_local: Pose,
) -> Result<Path, ArcsFailure> {
    let a = space.bay_angle_rad;
    let heading_off =
        crate::model::angle::wrap_pi(start_local.theta - space.approach_heading_local());
    if !(a > 0.0 && a < std::f64::consts::PI) || heading_off.abs() > 1e-3 {
        return Err(ArcsFailure::Curvature);
    }
    let r = vehicle.min_turn_radius();
    let t = (start_local.y - r * (1.0 - a.cos())) / a.sin();
    let d = start_local.x - r * a.sin() - t * a.cos();
    if t < -1e-9 || d < -1e-9 {
        return Err(ArcsFailure::Curvature);
    }
    // Built as the car would leave (forward out of a reverse bay, backwards out of a
    // forward one), then reversed. Reversing, the heading turns by -kappa per metre.
    let goal = space.goal_pose(vehicle);
    let m = space.mirror_sign();
    let (gear, kappa) = if space.is_forward_bay() {
        (Gear::Reverse, -m * vehicle.kappa_max())
    } else {
        (Gear::Forward, m * vehicle.kappa_max())
    };
    let out = Segment::line(goal, d.max(0.0), gear, SPACING_M);
    let p1 = out.end().unwrap_or(goal);
    let arc = Segment::arc(p1, kappa, r * a, gear, SPACING_M);
    let p2 = arc.end().unwrap_or(p1);
    let along = Segment::line(p2, t.max(0.0), gear, SPACING_M);
    let leaving = Path::new(vec![out, arc, along]);
    let path = crate::manoeuvre::arcs::merge_runs(leaving.reversed());
    let checker = ValidityChecker::new(vehicle, world, *margins);
    for (k, seg) in path.segments.iter().enumerate() {
        checker
            .check_segment(seg, k)
            .map_err(|_| ArcsFailure::Collision)?;
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::space::{Entry, Side, SpaceKind};
    use glam::DVec2;

    fn bay(angle_deg: f64) -> Space {
        Space {
            id: "B".into(),
            kind: SpaceKind::Angled,
            center: DVec2::new(0.0, 0.0),
            length_m: 5.5,
            width_m: 2.7,
            heading_rad: 0.0,
            aisle_side: Side::Left,
            occupied: false,
            goal_offset_m: 0.0,
            bay_angle_rad: angle_deg.to_radians(),
            entry: Entry::Reverse,
        }
    }

    #[test]
    fn closed_form_start_is_reached_exactly() {
        let car = Vehicle::camry();
        for angle in [45.0, 60.0, 90.0] {
            let space = bay(angle);
            let a = space.bay_angle_rad;
            let r = car.min_turn_radius();
            let (d, t) = (1.5, 3.0);
            let start = Pose::new(
                d + r * a.sin() + t * a.cos(),
                r * (1.0 - a.cos()) + t * a.sin(),
                a,
            );
            let world = World::default();
            let path = plan(&car, &Margins::ZERO, &world, &space, start).unwrap();
            assert_eq!(path.gear_runs(), 1, "one reverse run");
            let s = path.start().unwrap().to_local(&space.goal_pose(&car));
            assert!(
                (s.x - start.x).abs() < 1e-9 && (s.y - start.y).abs() < 1e-9,
                "{s:?}"
            );
            let e = path.end().unwrap();
            assert!((e.position() - space.goal_pose(&car).position()).length() < 1e-9);
            assert!((path.length_m() - (d + r * a + t)).abs() < 1e-6);
            // Too close to the bay: more curvature than the car has.
            let near = Pose::new(0.5, 0.5, a);
            assert_eq!(
                plan(&car, &Margins::ZERO, &world, &space, near).unwrap_err(),
                ArcsFailure::Curvature
            );
        }
    }

    /// Forward bays: the same closed form in the turned frame, one forward run, ending
    /// on the goal facing into the bay; the start pose in the world is the one the
    /// design frame gives, heading alpha + pi there.
    #[test]
    fn forward_bays_are_driven_in_one_forward_run() {
        let car = Vehicle::camry();
        for (angle, side) in [(45.0, Side::Left), (60.0, Side::Right), (90.0, Side::Left)] {
            let mut space = bay(angle);
            space.entry = Entry::Forward;
            space.aisle_side = side;
            space.heading_rad = 0.3;
            let a = space.bay_angle_rad;
            let r = car.min_turn_radius();
            let (d, t) = (1.2, 2.5);
            let start = Pose::new(
                d + r * a.sin() + t * a.cos(),
                r * (1.0 - a.cos()) + t * a.sin(),
                space.approach_heading_local(),
            );
            let world = World::default();
            let path = plan(&car, &Margins::ZERO, &world, &space, start).unwrap();
            assert_eq!(path.gear_runs(), 1);
            assert_eq!(path.segments[0].gear, Gear::Forward);
            let want = space.local_to_world(&car, start);
            let got = path.start().unwrap();
            assert!(
                (got.position() - want.position()).length() < 1e-9,
                "{angle}: {got:?} vs {want:?}"
            );
            assert!(crate::model::angle::wrap_pi(got.theta - want.theta).abs() < 1e-9);
            let goal = space.goal_pose(&car);
            let end = path.end().unwrap();
            assert!((end.position() - goal.position()).length() < 1e-9);
            assert!(crate::model::angle::wrap_pi(end.theta - goal.theta).abs() < 1e-9);
            assert!((path.length_m() - (d + r * a + t)).abs() < 1e-6);
            assert!(path.max_abs_kappa() <= car.kappa_max() + 1e-12);
        }
    }
}
