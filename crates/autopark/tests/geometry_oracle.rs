//! Our SAT and clearance distance against parry2d-f64, on random rectangles and convex
//! polygons. parry is an independent implementation; it is a dev-dependency only.

use autopark::geometry::{rect_intersects_polygon, rect_polygon_distance, OrientedRect, Polygon};
use glam::DVec2;
use parry2d_f64::na::{Isometry2, Point2, Vector2};
use parry2d_f64::query;
use parry2d_f64::shape::{ConvexPolygon, Cuboid};
use proptest::prelude::*;

fn shapes() -> impl Strategy<Value = (OrientedRect, Vec<DVec2>)> {
    (
        (
            -5.0..5.0f64,
            -5.0..5.0f64,
            0.2..3.0f64,
            0.2..1.5f64,
            -3.2..3.2f64,
        ),
        prop::collection::vec((-6.0..6.0f64, -6.0..6.0f64), 3..9),
    )
        .prop_map(|((cx, cy, hx, hy, a), pts)| {
            let rect = OrientedRect {
                center: DVec2::new(cx, cy),
                half: DVec2::new(hx, hy),
                axis_u: DVec2::new(a.cos(), a.sin()),
            };
            (
                rect,
                pts.into_iter().map(|(x, y)| DVec2::new(x, y)).collect(),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn sat_and_distance_agree_with_parry((rect, pts) in shapes()) {
        let hull = ConvexPolygon::from_convex_hull(&pts.iter().map(|p| Point2::new(p.x, p.y)).collect::<Vec<_>>());
        prop_assume!(hull.is_some());
        let hull = hull.unwrap();
        let ours = Polygon::new(hull.points().iter().map(|p| DVec2::new(p.x, p.y)).collect());
        prop_assume!(ours.is_ok());
        let ours = ours.unwrap();
        prop_assert!(ours.is_convex());
        let cub = Cuboid::new(Vector2::new(rect.half.x, rect.half.y));
        let iso = Isometry2::new(Vector2::new(rect.center.x, rect.center.y), rect.axis_u.y.atan2(rect.axis_u.x));
        let id = Isometry2::identity();
        let d_parry = query::distance(&iso, &cub, &id, &hull).unwrap();
        let d_ours = rect_polygon_distance(&rect, &ours);
        prop_assert!((d_parry - d_ours).abs() < 1e-7, "distance parry {d_parry} ours {d_ours}");
        if d_parry > 1e-7 {
            prop_assert!(!rect_intersects_polygon(&rect, &ours));
        }
        let hit = query::intersection_test(&iso, &cub, &id, &hull).unwrap();
        if hit && d_parry == 0.0 {
            // parry reports overlap: we must too (touching counts as overlap in both).
            prop_assert!(rect_intersects_polygon(&rect, &ours));
        }
    }

    #[test]
    fn non_convex_edge_test_agrees_with_its_convex_pieces(
        (cx, cy, a) in (-4.0..4.0f64, -4.0..4.0f64, -3.2..3.2f64)
    ) {
        // An L shape is the union of two rectangles; the rectangle overlaps the L exactly
        // when it overlaps one of them.
        let rect = OrientedRect { center: DVec2::new(cx, cy), half: DVec2::new(1.2, 0.4), axis_u: DVec2::new(a.cos(), a.sin()) };
        let l = Polygon::new(vec![
            DVec2::new(0.0, 0.0), DVec2::new(3.0, 0.0), DVec2::new(3.0, 1.0),
            DVec2::new(1.0, 1.0), DVec2::new(1.0, 3.0), DVec2::new(0.0, 3.0),
        ]).unwrap();
        let p1 = Polygon::rect(DVec2::new(0.0, 0.0), DVec2::new(3.0, 1.0)).unwrap();
        let p2 = Polygon::rect(DVec2::new(0.0, 0.0), DVec2::new(1.0, 3.0)).unwrap();
        let pieces = rect_intersects_polygon(&rect, &p1) || rect_intersects_polygon(&rect, &p2);
        prop_assert_eq!(rect_intersects_polygon(&rect, &l), pieces);
        let d = rect_polygon_distance(&rect, &p1).min(rect_polygon_distance(&rect, &p2));
        prop_assert!((rect_polygon_distance(&rect, &l) - d).abs() < 1e-9);
    }
}
