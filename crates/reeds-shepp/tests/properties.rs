//! Properties over random queries: every candidate word really reaches the goal, the
//! shortest is minimal, and the length obeys the problem's symmetries and bounds.

use proptest::prelude::*;
use reeds_shepp::{all_paths, shortest_path, RsPath};
use std::collections::BTreeSet;
use std::f64::consts::{PI, TAU};

/// Distance between two headings on the circle.
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

fn pose_error(p: &RsPath, start: (f64, f64, f64), goal: (f64, f64, f64), r: f64) -> (f64, f64) {
    let e = p
        .end_pose(start, r)
        .unwrap_or((f64::NAN, f64::NAN, f64::NAN));
    ((e.0 - goal.0).hypot(e.1 - goal.1), angle_gap(e.2, goal.2))
}

fn pose() -> impl Strategy<Value = (f64, f64, f64)> {
    (-15.0..15.0, -15.0..15.0, -PI..PI)
}

proptest! {
    #![proptest_config(ProptestConfig {
        rng_seed: proptest::test_runner::RngSeed::Fixed(3),
        ..ProptestConfig::with_cases(2000)
    })]

    #[test]
    fn every_candidate_ends_on_the_goal(a in pose(), b in pose(), r in 0.3f64..8.0) {
        let all = all_paths(a, b, r);
        prop_assert!(!all.is_empty());
        for p in &all {
            let (dp, dth) = pose_error(p, a, b, r);
            prop_assert!(dp < 1e-9 && dth < 1e-9, "{}: {dp} m, {dth} rad", p.word());
        }
    }

    #[test]
    fn the_sampled_shortest_path_ends_on_the_goal(a in pose(), b in pose(), r in 0.3f64..8.0) {
        let p = shortest_path(a, b, r).ok_or_else(|| TestCaseError::fail("no path"))?;
        let s = p.sample(a, r, 0.37).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let last = s.last().ok_or_else(|| TestCaseError::fail("no samples"))?;
        prop_assert!((last.x - b.0).hypot(last.y - b.1) < 1e-9);
        prop_assert!(angle_gap(last.theta, b.2) < 1e-9);
        prop_assert!((last.s - p.length).abs() < 1e-9);
        // Consecutive samples are at most one step apart along the path (chord <= arc).
        for w in s.windows(2) {
            prop_assert!((w[1].x - w[0].x).hypot(w[1].y - w[0].y) <= 0.37 + 1e-12);
            prop_assert!(w[1].s - w[0].s <= 0.37 + 1e-12);
        }
    }

    #[test]
    fn the_shortest_is_no_longer_than_any_candidate(a in pose(), b in pose(), r in 0.3f64..8.0) {
        let best = shortest_path(a, b, r).ok_or_else(|| TestCaseError::fail("no path"))?;
        for p in all_paths(a, b, r) {
            prop_assert!(best.length <= p.length, "{} {} > {} {}", best.word(), best.length, p.word(), p.length);
        }
    }

    #[test]
    fn a_to_b_is_as_long_as_b_to_a(a in pose(), b in pose(), r in 0.3f64..8.0) {
        let ab = shortest_path(a, b, r).map(|p| p.length).unwrap_or(f64::NAN);
        let ba = shortest_path(b, a, r).map(|p| p.length).unwrap_or(f64::NAN);
        prop_assert!((ab - ba).abs() <= 1e-9 * ab.max(1.0), "{ab} vs {ba}");
    }

    #[test]
    fn length_respects_the_distance_and_heading_bounds(a in pose(), b in pose(), r in 0.3f64..8.0) {
        let len = shortest_path(a, b, r).map(|p| p.length).unwrap_or(f64::NAN);
        prop_assert!(len >= (b.0 - a.0).hypot(b.1 - a.1) - 1e-9);
        prop_assert!(len >= r * angle_gap(a.2, b.2) - 1e-9);
    }

    #[test]
    fn length_is_invariant_under_rigid_motion_and_scales_with_r(
        a in pose(), b in pose(), r in 0.3f64..8.0,
        (tx, ty, rot) in (-50.0..50.0, -50.0..50.0, -PI..PI), k in 0.1f64..10.0,
    ) {
        let len = shortest_path(a, b, r).map(|p| p.length).unwrap_or(f64::NAN);
        let (s, c) = rot.sin_cos();
        let m = |p: (f64, f64, f64)| (c * p.0 - s * p.1 + tx, s * p.0 + c * p.1 + ty, p.2 + rot);
        let moved = shortest_path(m(a), m(b), r).map(|p| p.length).unwrap_or(f64::NAN);
        prop_assert!((len - moved).abs() <= 1e-9 * len.max(1.0), "{len} vs {moved}");
        let sc = |p: (f64, f64, f64)| (k * p.0, k * p.1, p.2);
        let scaled = shortest_path(sc(a), sc(b), k * r).map(|p| p.length).unwrap_or(f64::NAN);
        prop_assert!((k * len - scaled).abs() <= 1e-9 * scaled.max(1.0), "{} vs {scaled}", k * len);
    }
}

/// Over many seeded queries the candidates span exactly the 48 words of Reeds & Shepp
/// (counting only candidates with no degenerate, zero-length segment), which shows that
/// every formula and every symmetry is live and that nothing outside the family appears.
#[test]
fn the_candidates_span_the_48_words() {
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut words = BTreeSet::new();
    for _ in 0..20_000 {
        let b = (
            rng.random_range(-6.0..6.0),
            rng.random_range(-6.0..6.0),
            rng.random_range(-PI..PI),
        );
        for p in all_paths((0.0, 0.0, 0.0), b, 1.0) {
            let full = match p.segments.len() {
                3 => p.segments.iter().filter(|s| s.length.abs() > 1e-9).count() == 3,
                n => n >= 4,
            };
            if full && p.segments.len() >= 3 {
                words.insert(p.word());
            }
        }
    }
    assert_eq!(words.len(), 48, "{words:?}");
}

/// A random path of one to five segments, in metres for the given radius.
fn random_path() -> impl Strategy<Value = Vec<(u8, f64)>> {
    prop::collection::vec((0u8..3, -8.0f64..8.0), 1..=5)
}

proptest! {
    // A fixed seed: CI runs the same 3000 cases every time.
    #![proptest_config(ProptestConfig {
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        ..ProptestConfig::with_cases(3000)
    })]

    /// Any drivable path is an upper bound on the optimum between its ends. Paths built
    /// this way often sit exactly on a word's boundary (e.g. `L+ R+`, which is `L+ S+ R+`
    /// with a zero line), where a formula's square root or sign test decides by rounding.
    /// Without the formulas' tolerance (`formulas::TOL`) about one case in a few
    /// thousand missed the optimum (e.g. `L- R+ L+ R-` 7.968 > `L- S-` 7.939); with it,
    /// 400 000 cases passed once by hand (`with_cases(400000)`).
    #[test]
    fn the_shortest_is_no_longer_than_any_drivable_path(
        a in pose(), segs in random_path(), r in 0.3f64..8.0,
    ) {
        let kinds = [reeds_shepp::Steer::Left, reeds_shepp::Steer::Straight, reeds_shepp::Steer::Right];
        let path = RsPath::new(
            segs.iter()
                .map(|&(k, l)| reeds_shepp::RsSegment { kind: kinds[usize::from(k)], length: l })
                .collect(),
        );
        let b = path.end_pose(a, r).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let best = shortest_path(a, b, r).ok_or_else(|| TestCaseError::fail("no path"))?;
        prop_assert!(best.length <= path.length + 1e-9, "{} {} > {} {}", best.word(), best.length, path.word(), path.length);
        let (dp, dth) = pose_error(&best, a, b, r);
        prop_assert!(dp < 1e-9 && dth < 1e-9, "{}: {dp} m, {dth} rad", best.word());
    }
}
