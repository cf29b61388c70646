//! Whole-footprint collision: what the paper's corner test misses, and the swept check.

use autopark::collision::{Margins, Obstacle, ObstacleId, ObstacleKind, ValidityChecker, World};
use autopark::geometry::{rect_intersects_polygon, Polygon};
use autopark::model::path::{Gear, Path, Segment};
use autopark::model::vehicle::{Pose, Vehicle};
use glam::DVec2;

#[test]
fn side_crossing_an_obstacle_corner_is_a_collision_with_all_corners_outside() {
    let car = Vehicle::camry();
    let pose = Pose::new(0.0, 0.0, 0.0);
    // A post whose corner pokes 5 cm into the car's right side, midway along it.
    let post = Polygon::rect(DVec2::new(1.0, -1.5), DVec2::new(1.4, -0.86)).unwrap();
    let corners = car.corners(pose);
    assert!(
        corners.iter().all(|c| !post.contains(*c)),
        "no corner is inside the post"
    );
    let rect = car.footprint(pose);
    assert!(rect_intersects_polygon(&rect, &post));
}

#[test]
fn swept_test_finds_contact_between_sparse_samples() {
    let car = Vehicle::camry();
    // The path has only its two end samples 10 m apart; a thin pole stands halfway.
    let pole = Polygon::rect(DVec2::new(5.0, 0.0), DVec2::new(5.05, 0.05)).unwrap();
    let world = World {
        boundary: None,
        obstacles: vec![Obstacle {
            id: ObstacleId::Named("pole".into()),
            kind: ObstacleKind::Other,
            polygon: pole,
        }],
    };
    let seg = Segment::line(Pose::new(-2.0, 0.0, 0.0), 10.0, Gear::Forward, 20.0);
    assert_eq!(seg.points.len(), 2);
    let contact = ValidityChecker::new(&car, &world, Margins::ZERO)
        .check_path(&Path::new(vec![seg]))
        .unwrap_err();
    // The front bumper (3.725 m ahead of the rear axle) meets the pole at x = 5.0.
    assert!(
        (contact.pose.x + 3.725 - 5.0).abs() < 1e-3,
        "{:?}",
        contact.pose
    );
    assert_eq!(contact.obstacle, Some(0));
}

#[test]
fn swept_test_respects_margins_and_passes_clear_paths() {
    let car = Vehicle::camry();
    let wall = Polygon::rect(DVec2::new(-10.0, 1.11), DVec2::new(20.0, 2.0)).unwrap();
    let world = World {
        boundary: None,
        obstacles: vec![Obstacle {
            id: ObstacleId::Named("wall".into()),
            kind: ObstacleKind::Wall,
            polygon: wall,
        }],
    };
    // The car's left side is at y = 0.91: 0.2 m from the wall.
    let path = Path::new(vec![Segment::line(
        Pose::new(0.0, 0.0, 0.0),
        8.0,
        Gear::Forward,
        0.5,
    )]);
    let slack = ValidityChecker::new(&car, &world, Margins::uniform(0.1))
        .check_path(&path)
        .unwrap();
    assert!((slack - 0.1).abs() < 1e-9);
    assert!(ValidityChecker::new(&car, &world, Margins::uniform(0.3))
        .check_path(&path)
        .is_err());
}

#[test]
fn box_boundary_fast_path_equals_the_general_ring_distance() {
    let car = Vehicle::camry();
    let fast = World {
        boundary: Some(Polygon::rect(DVec2::new(-5.0, -3.0), DVec2::new(25.0, 9.0)).unwrap()),
        obstacles: vec![],
    };
    // The same box with a fifth, collinear vertex takes the general path.
    let general = World {
        boundary: Some(
            Polygon::new(vec![
                DVec2::new(-5.0, -3.0),
                DVec2::new(10.0, -3.0),
                DVec2::new(25.0, -3.0),
                DVec2::new(25.0, 9.0),
                DVec2::new(-5.0, 9.0),
            ])
            .unwrap(),
        ),
        obstacles: vec![],
    };
    for i in 0..400 {
        let t = i as f64;
        let pose = Pose::new(-6.0 + (t * 0.37) % 33.0, -4.0 + (t * 0.61) % 15.0, t * 0.3);
        let rect = car.footprint(pose);
        let (a, b) = (
            fast.slack(&rect, &Margins::default()),
            general.slack(&rect, &Margins::default()),
        );
        assert!(
            (a.slack_m - b.slack_m).abs() < 1e-9 && (a.distance_m - b.distance_m).abs() < 1e-9,
            "{pose:?} {a:?} {b:?}"
        );
    }
}
