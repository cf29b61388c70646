//! Queries whose optimal length is known by hand.
//!
//! The lower bounds used: a path is never shorter than the straight-line distance, and,
//! since `|d theta / d s| <= 1/r`, never shorter than `r` times the heading change
//! (wrapped to `[0, pi]`). A single segment that meets a bound is therefore optimal.

use reeds_shepp::{all_paths, shortest_path, solve, RsError, Steer};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn single(start: (f64, f64, f64), goal: (f64, f64, f64), r: f64) -> (Steer, f64, f64) {
    let p = solve(start, goal, r).expect("valid query");
    assert_eq!(p.segments.len(), 1, "{}: {:?}", p.word(), p.segments);
    (p.segments[0].kind, p.segments[0].length, p.length)
}

#[test]
fn straight_ahead_is_the_distance() {
    let (kind, len, total) = single((0.0, 0.0, 0.0), (7.0, 0.0, 0.0), 2.0);
    assert_eq!(kind, Steer::Straight);
    assert!((len - 7.0).abs() < 1e-12 && (total - 7.0).abs() < 1e-12);
}

#[test]
fn straight_ahead_from_a_rotated_and_moved_start_is_the_distance() {
    let th = 0.7_f64;
    let goal = (1.0 + 5.0 * th.cos(), 2.0 + 5.0 * th.sin(), th + TAU);
    let (kind, len, _) = single((1.0, 2.0, th), goal, 3.0);
    assert_eq!(kind, Steer::Straight);
    assert!((len - 5.0).abs() < 1e-12);
}

#[test]
fn reverse_straight_is_minus_the_distance() {
    let (kind, len, total) = single((0.0, 0.0, FRAC_PI_2), (0.0, -4.5, FRAC_PI_2), 1.0);
    assert_eq!(kind, Steer::Straight);
    assert!((len + 4.5).abs() < 1e-12 && (total - 4.5).abs() < 1e-12);
}

#[test]
fn quarter_turn_left_is_r_pi_over_two() {
    for r in [0.5, 1.0, 5.3] {
        let (kind, len, _) = single((0.0, 0.0, 0.0), (r, r, FRAC_PI_2), r);
        assert_eq!(kind, Steer::Left);
        assert!((len - r * FRAC_PI_2).abs() < 1e-12, "r = {r}: {len}");
    }
}

#[test]
fn quarter_turn_right_in_reverse_is_minus_r_pi_over_two() {
    // Backing up on right lock from heading +x swings the car to (-r, -r) heading +y.
    let r = 2.0;
    let (kind, len, _) = single((0.0, 0.0, 0.0), (-r, -r, FRAC_PI_2), r);
    assert_eq!(kind, Steer::Right);
    assert!((len + r * FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn u_turn_is_a_half_circle_of_length_r_pi() {
    let r = 4.0;
    let p = shortest_path((0.0, 0.0, 0.0), (0.0, 2.0 * r, PI), r).expect("valid");
    assert!(
        (p.length - r * PI).abs() < 1e-12,
        "{} {}",
        p.word(),
        p.length
    );
}

#[test]
fn turning_on_the_spot_meets_the_heading_bound_with_a_three_point_turn() {
    // L+ R- L+ turns the heading the same way on all three arcs (reversing on right lock
    // turns left), so a pure rotation by a quarter turn can cost exactly the r * pi/2
    // lower bound, and therefore that is the optimum.
    let r = 1.5;
    let p = shortest_path((0.0, 0.0, 0.0), (0.0, 0.0, FRAC_PI_2), r).expect("valid");
    assert!(
        (p.length - r * FRAC_PI_2).abs() < 1e-12,
        "{} {}",
        p.word(),
        p.length
    );
    assert_eq!(p.word(), "L+ R- L+");
    assert_eq!(p.cusps(), 2);
    let e = p.end_pose((0.0, 0.0, 0.0), r).expect("valid");
    assert!(e.0.abs() < 1e-12 && e.1.abs() < 1e-12 && (e.2 - FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn the_shortest_is_one_of_the_candidates_and_no_longer_than_any() {
    let (a, b, r) = ((0.3, -1.0, 2.0), (-2.0, 1.5, -0.4), 1.2);
    let best = shortest_path(a, b, r).expect("valid");
    let all = all_paths(a, b, r);
    assert!(all.len() >= 2);
    assert!(all.iter().all(|p| best.length <= p.length));
    assert!(all.iter().any(|p| p == &best));
}

#[test]
fn non_finite_and_non_positive_inputs_are_refused() {
    let o = (0.0, 0.0, 0.0);
    assert!(shortest_path(o, (1.0, 0.0, f64::NAN), 1.0).is_none());
    assert!(shortest_path((f64::NEG_INFINITY, 0.0, 0.0), o, 1.0).is_none());
    assert!(shortest_path(o, o, 0.0).is_none());
    assert_eq!(solve(o, o, -1.0), Err(RsError::NonPositiveRadius(-1.0)));
}

#[test]
fn paths_serialise_with_lowercase_steer_names_and_round_trip() {
    let p = solve((0.0, 0.0, 0.0), (2.0, 2.0, FRAC_PI_2), 2.0).expect("valid");
    let json = serde_json::to_string(&p).expect("serialisable");
    assert_eq!(
        json,
        format!(
            r#"{{"segments":[{{"kind":"left","length":{}}}],"length":{}}}"#,
            PI, PI
        )
    );
    let back: reeds_shepp::RsPath = serde_json::from_str(&json).expect("parses");
    assert_eq!(back, p);
}
