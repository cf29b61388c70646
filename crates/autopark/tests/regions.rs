//! Ready-for-parking regions of the shipped scenarios.

use autopark::manoeuvre::regions::{region_map, Grid, StartRegion};
use autopark::model::scenario::Scenario;
use autopark::model::settings::Family;

fn load(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    autopark::io::scenario_toml::parse(
        &std::fs::read_to_string(&path).expect("readable scenario file"),
        &path.display().to_string(),
    )
    .unwrap()
}

fn coarse() -> Grid {
    Grid {
        step_m: 0.25,
        ..Grid::default()
    }
}

#[test]
fn arcs_region_one_is_not_empty_between_parked_cars() {
    let sc = load("paper-single-space.toml");
    let space = sc.space("S2").unwrap();
    let map = region_map(&sc, space, Family::Arcs, &coarse());
    let c = map.counts();
    println!("arcs counts {c:?}");
    assert!(c[1] > 0, "region 1 must not be empty: {c:?}");
    // Every feasible cell is in the aisle, above the space.
    for cell in map
        .cells
        .iter()
        .filter(|c| c.region == StartRegion::Feasible)
    {
        assert!(cell.local.y > 0.9);
    }
}

#[test]
fn quintic_between_parked_cars_and_without_neighbours() {
    let sc = load("paper-single-space.toml");
    let map = region_map(&sc, sc.space("S2").unwrap(), Family::Quintic, &coarse());
    let between = map.counts();
    let sc2 = load("single-space-no-neighbours.toml");
    let map2 = region_map(&sc2, sc2.space("S1").unwrap(), Family::Quintic, &coarse());
    let free = map2.counts();
    println!("quintic between {between:?} free {free:?}");
    // With no neighbours the paper's single reverse quintic has room.
    assert!(free[1] > 0);
    // Between parked cars in a 6.5 m space it has none (docs/design.md §4.3: about 7.5-8 m is needed).
    assert_eq!(between[1], 0);
    // Curvature rules out the starts close behind the goal in both.
    assert!(between[3] > 0 && free[3] > 0);
}

/// The quintic family's regions 1-4 against a brute-force computation that shares no code
/// with the classifier: Eq. 8's curvature on Eq. 6 by a dense scan, region 4 from the centre
/// line's distance (parry2d-f64), and region 2 from the footprint swept every 1 cm along the
/// quintic, its clearance to each obstacle (parry2d-f64) and to the drivable area's edges
/// compared with that obstacle kind's margin. On the shipped spaces they agree on every cell.
#[test]
fn quintic_regions_agree_with_a_brute_force_sweep() {
    use autopark::model::vehicle::Pose;
    use parry2d_f64::na::{Isometry2, Point2, Vector2};
    use parry2d_f64::query;
    use parry2d_f64::shape::{ConvexPolygon, Cuboid, Segment as PSegment};

    for (file, id) in [
        ("single-space-no-neighbours.toml", "S1"),
        ("paper-single-space.toml", "S2"),
    ] {
        let sc = load(file);
        let space = sc.space(id).unwrap();
        assert!(
            space.mirror_sign() > 0.0,
            "the sweep below is for the unmirrored frame"
        );
        let grid = Grid {
            step_m: 0.5,
            ..Grid::default()
        };
        let map = region_map(&sc, space, Family::Quintic, &grid);
        let world = autopark::manoeuvre::regions::world_for_space(&sc, space);
        let v = sc.vehicle;
        let obstacles: Vec<(ConvexPolygon, f64)> = world
            .obstacles
            .iter()
            .map(|o| {
                let pts: Vec<Point2<f64>> = o
                    .polygon
                    .vertices()
                    .iter()
                    .map(|p| Point2::new(p.x, p.y))
                    .collect();
                let hull = ConvexPolygon::from_convex_hull(&pts).expect("convex obstacles");
                (hull, sc.margins.for_kind(o.kind))
            })
            .collect();
        let area = world.boundary.as_ref().expect("a drivable area");
        let (lo, hi) = (area.aabb_min(), area.aabb_max());
        let id_iso = Isometry2::identity();
        let footprint_clear = |p: Pose| -> bool {
            let corners = v.corners(p);
            let centre = corners.iter().fold(glam::DVec2::ZERO, |a, c| a + *c) / 4.0;
            let cub = Cuboid::new(Vector2::new(0.5 * v.length, 0.5 * v.width));
            let iso = Isometry2::new(Vector2::new(centre.x, centre.y), p.theta);
            let to_area = corners
                .iter()
                .map(|c| (c.x - lo.x).min(hi.x - c.x).min(c.y - lo.y).min(hi.y - c.y))
                .fold(f64::INFINITY, f64::min);
            to_area > sc.margins.wall_m
                && obstacles
                    .iter()
                    .all(|(o, m)| query::distance(&iso, &cub, &id_iso, o).unwrap() > *m)
        };
        let too_close = |p: Pose| -> bool {
            let u = glam::DVec2::new(p.theta.cos(), p.theta.sin());
            let rear = p.position() - u * v.rear_overhang;
            let front = p.position() + u * (v.wheelbase + v.front_overhang);
            let seg = PSegment::new(Point2::new(rear.x, rear.y), Point2::new(front.x, front.y));
            let to_area = [rear, front]
                .iter()
                .map(|c| (c.x - lo.x).min(hi.x - c.x).min(c.y - lo.y).min(hi.y - c.y))
                .fold(f64::INFINITY, f64::min);
            to_area < 0.5 * v.width
                || obstacles.iter().any(|(o, _)| {
                    query::distance(&id_iso, &seg, &id_iso, o).unwrap() < 0.5 * v.width
                })
        };
        let goal = space.goal_pose(&v);
        let k_max = v.kappa_max();
        let mut counts = [0usize; 5];
        let mut differ = 0usize;
        for cell in &map.cells {
            let (xe, ye) = (cell.local.x, cell.local.y);
            let d1 = |x: f64| {
                let s = x / xe;
                30.0 * ye * s * s * (s - 1.0) * (s - 1.0) / xe
            };
            let d2 = |x: f64| {
                let s = x / xe;
                60.0 * ye * s * (2.0 * s - 1.0) * (s - 1.0) / (xe * xe)
            };
            let y = |x: f64| {
                let s = x / xe;
                ye * s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
            };
            let at = |x: f64| Pose::new(x, y(x), d1(x).atan()).to_world(&goal);
            let region = if xe <= 1e-3 {
                3
            } else {
                let k = (0..=2000)
                    .map(|i| xe * i as f64 / 2000.0)
                    .map(|x| d2(x).abs() / (1.0 + d1(x) * d1(x)).powf(1.5))
                    .fold(0.0f64, f64::max);
                if k >= k_max * (1.0 - 1e-3) {
                    3
                } else if too_close(at(xe)) {
                    4
                } else {
                    let n = ((xe + ye.abs()) / 0.01).ceil() as usize;
                    if (0..=n).all(|i| footprint_clear(at(xe * (1.0 - i as f64 / n as f64)))) {
                        1
                    } else {
                        2
                    }
                }
            };
            counts[region] += 1;
            if region != cell.region.number() as usize {
                differ += 1;
            }
        }
        let ours = map.counts();
        println!("{file}: ours {ours:?}, brute force {counts:?}, {differ} cells differ");
        // Measured: both agree on every cell of both spaces.
        assert_eq!(differ, 0, "{file}: ours {ours:?}, brute force {counts:?}");
        assert_eq!(&ours[1..], &counts[1..], "{file}");
    }
}
