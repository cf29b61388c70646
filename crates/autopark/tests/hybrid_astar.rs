//! Hybrid A*: results with hand-checkable values, the typed failures and budgets,
//! determinism.

use autopark::collision::{Margins, Obstacle, ObstacleId, ObstacleKind, ValidityChecker, World};
use autopark::geometry::Polygon;
use autopark::model::vehicle::Pose;
use autopark::planning::hybrid_astar::{search, HybridOptions, PlanError};
use autopark::sim::tpcap::tpcap_vehicle;
use glam::DVec2;

fn wall(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle {
        id: ObstacleId::Named("wall".into()),
        kind: ObstacleKind::Wall,
        polygon: Polygon::rect(DVec2::new(x0, y0), DVec2::new(x1, y1)).expect("box"),
    }
}

fn margins() -> Margins {
    Margins::uniform(0.1)
}

#[test]
fn straight_ahead_in_a_corridor_is_the_straight_line() {
    // A 4 m corridor; the goal 12 m straight ahead. The Reeds-Shepp path from the start
    // is the straight line and it is clear, so the first expansion returns it.
    let world = World {
        boundary: None,
        obstacles: vec![wall(-5.0, -3.0, 20.0, -2.0), wall(-5.0, 2.0, 20.0, 3.0)],
    };
    let car = tpcap_vehicle();
    let p = search(
        &world,
        &car,
        &margins(),
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(12.0, 0.0, 0.0),
        &HybridOptions::default(),
    )
    .expect("plan");
    assert_eq!(p.stats.expansions, 1);
    assert!((p.path.length_m() - 12.0).abs() < 1e-9);
    assert_eq!(p.path.gear_runs(), 1);
    // Half the corridor width less half the car's width, less the margin: 2 - 0.971 - 0.1.
    assert!((p.stats.min_clearance_m - (2.0 - 0.971 - 0.1)).abs() < 1e-9);
}

#[test]
fn a_wall_across_the_way_forces_a_longer_clear_path() {
    let world = World {
        boundary: None,
        obstacles: vec![wall(5.0, -4.0, 6.0, 1.5)],
    };
    let car = tpcap_vehicle();
    let start = Pose::new(0.0, 0.0, 0.0);
    let goal = Pose::new(12.0, 0.0, 0.0);
    let p = search(
        &world,
        &car,
        &margins(),
        start,
        goal,
        &HybridOptions::default(),
    )
    .expect("plan");
    // Independent check of the whole path with the swept-footprint test.
    assert!(ValidityChecker::new(&car, &world, margins())
        .check_path(&p.path)
        .is_ok());
    // The footprint holds the disc of radius 0.929 m (the rear overhang) about the rear
    // axle, so when the axle passes x = 5.5 it is at least 0.929 + 0.1 m above the
    // wall's top (y = 1.5), or farther below its bottom: the path is longer than the two
    // straight legs through (5.5, 1.5 + 1.029).
    let via = DVec2::new(5.5, 1.5 + 0.929 + 0.1);
    let lower = via.length() + (DVec2::new(12.0, 0.0) - via).length();
    assert!(
        p.path.length_m() > lower,
        "{} <= {lower}",
        p.path.length_m()
    );
    let end = p.path.end().expect("end");
    assert!((end.position() - goal.position()).length() < 1e-9);
    // Primitive curvatures are fractions of kappa_max; Reeds-Shepp uses 0 and +-kappa_max.
    let k = car.kappa_max();
    for q in p.path.segments.iter().flat_map(|s| &s.points) {
        let f = q.kappa / k;
        assert!(
            [-1.0, -0.5, 0.0, 0.5, 1.0]
                .iter()
                .any(|a| (f - a).abs() < 1e-12),
            "{f}"
        );
    }
}

#[test]
fn a_walled_in_goal_is_exhausted_at_once() {
    // The goal sits in a closed box; the 2-D grid proves the start cannot reach it, so
    // every successor of the start is pruned and the open list runs dry after one
    // expansion.
    let world = World {
        boundary: None,
        obstacles: vec![
            wall(6.0, -3.0, 16.0, -2.5),
            wall(6.0, 2.5, 16.0, 3.0),
            wall(6.0, -3.0, 6.5, 3.0),
            wall(15.5, -3.0, 16.0, 3.0),
        ],
    };
    let r = search(
        &world,
        &tpcap_vehicle(),
        &margins(),
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(10.0, 0.0, 0.0),
        &HybridOptions::default(),
    );
    assert!(
        matches!(r, Err(PlanError::Exhausted { expansions: 1, .. })),
        "{r:?}"
    );
}

fn hard_problem() -> (World, Pose, Pose) {
    // A U-turn into the space behind: the goal faces back down a 7 m aisle.
    let world = World {
        boundary: None,
        obstacles: vec![wall(-15.0, -4.0, 25.0, -3.5), wall(-15.0, 3.5, 25.0, 4.0)],
    };
    (
        world,
        Pose::new(0.0, -1.5, 0.0),
        Pose::new(-3.0, 1.5, std::f64::consts::PI),
    )
}

#[test]
fn budgets_are_reported_with_their_counts() {
    let (world, start, goal) = hard_problem();
    let car = tpcap_vehicle();
    let opts = HybridOptions {
        max_expansions: 5,
        ..HybridOptions::default()
    };
    let r = search(&world, &car, &margins(), start, goal, &opts);
    assert!(
        matches!(r, Err(PlanError::ExpansionBudget { limit: 5, .. })),
        "{r:?}"
    );
    let opts = HybridOptions {
        max_time_s: 1e-9,
        ..HybridOptions::default()
    };
    let r = search(&world, &car, &margins(), start, goal, &opts);
    assert!(
        matches!(r, Err(PlanError::TimeBudget { expansions: 0, .. })),
        "{r:?}"
    );
    // With the default budget it is solved.
    let p = search(
        &world,
        &car,
        &margins(),
        start,
        goal,
        &HybridOptions::default(),
    )
    .expect("plan");
    assert!(ValidityChecker::new(&car, &world, margins())
        .check_path(&p.path)
        .is_ok());
}

#[test]
fn the_search_is_deterministic() {
    let (world, start, goal) = hard_problem();
    let car = tpcap_vehicle();
    let a = search(
        &world,
        &car,
        &margins(),
        start,
        goal,
        &HybridOptions::default(),
    )
    .expect("a");
    let b = search(
        &world,
        &car,
        &margins(),
        start,
        goal,
        &HybridOptions::default(),
    )
    .expect("b");
    assert_eq!(a.path, b.path);
    assert_eq!(
        (a.stats.expansions, a.stats.generated, a.stats.cost),
        (b.stats.expansions, b.stats.generated, b.stats.cost)
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let (world, start, goal) = hard_problem();
    let car = tpcap_vehicle();
    let m = margins();
    let bad = HybridOptions {
        xy_resolution_m: 0.0,
        ..HybridOptions::default()
    };
    assert!(matches!(
        search(&world, &car, &m, start, goal, &bad),
        Err(PlanError::InvalidOption {
            field: "xy_resolution_m",
            ..
        })
    ));
    let bad = HybridOptions {
        steer_fractions: vec![0.0, 2.0],
        ..HybridOptions::default()
    };
    assert!(matches!(
        search(&world, &car, &m, start, goal, &bad),
        Err(PlanError::InvalidOption {
            field: "steer_fractions",
            ..
        })
    ));
    let o = HybridOptions::default();
    assert!(matches!(
        search(&world, &car, &m, Pose::new(0.0, -3.0, 0.0), goal, &o),
        Err(PlanError::PoseInCollision {
            which: "start",
            obstacle: Some(0),
            ..
        })
    ));
    assert!(matches!(
        search(&world, &car, &m, start, Pose::new(f64::NAN, 0.0, 0.0), &o),
        Err(PlanError::NonFinitePose { which: "goal", .. })
    ));
    // 1e5 m apart at 0.3 m cells: about 1.1e11 cells.
    assert!(matches!(
        search(
            &World::default(),
            &car,
            &m,
            Pose::default(),
            Pose::new(1e5, 1e5, 0.0),
            &o
        ),
        Err(PlanError::GridTooLarge { .. })
    ));
}
