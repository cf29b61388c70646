//! Queries: the shortest path between two poses, and every candidate word.

use crate::error::{self, RsError};
use crate::formulas::{mod2pi, Query};
use crate::path::RsPath;
use crate::segment::RsSegment;
use crate::words::{shortest_word, visit_words, Word};

/// Normalised segments shorter than this (in radii) are dropped from returned paths:
/// they come from words whose first or last arc is zero up to rounding, and dropping
/// them moves the end pose by less than `1e-12 r`.
const NEGLIGIBLE: f64 = 1e-12;

/// Largest goal offset handled, in turning radii: far beyond any physical query, far
/// below where squaring it overflows.
const MAX_NORMALISED: f64 = 1e150;

/// Validates the inputs and expresses the goal in the start's frame, scaled to r = 1.
fn normalised_query(
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    turning_radius: f64,
) -> Result<Query, RsError> {
    let (x0, y0, th0) = error::pose(["start.x", "start.y", "start.theta"], start)?;
    let (x1, y1, th1) = error::pose(["goal.x", "goal.y", "goal.theta"], goal)?;
    let r = error::radius(turning_radius)?;
    let (s, c) = th0.sin_cos();
    let (dx, dy) = (x1 - x0, y1 - y0);
    let x = (c * dx + s * dy) / r;
    let y = (-s * dx + c * dy) / r;
    // The formulas square these without overflow protection (see `formulas::norm`).
    if !(x.abs() <= MAX_NORMALISED && y.abs() <= MAX_NORMALISED) {
        return Err(RsError::NoPath);
    }
    Ok(Query::new(x, y, mod2pi(th1 - th0)))
}

/// Scales a normalised word to metres and drops its negligible segments.
///
/// The length is the normalised length times `r`, not the sum of the scaled segments:
/// rounding is monotone, so the path chosen as shortest in normalised units stays no
/// longer than every other candidate in metres, to the last bit.
fn to_path(word: &Word, r: f64) -> RsPath {
    RsPath {
        segments: word
            .segments()
            .filter(|(_, l)| l.abs() > NEGLIGIBLE)
            .map(|(kind, l)| RsSegment {
                kind,
                length: l * r,
            })
            .collect(),
        length: word.length() * r,
    }
}

/// The shortest Reeds-Shepp path from `start` to `goal`, poses `(x, y, theta)` in metres
/// and radians, for a car whose tightest turn has radius `turning_radius` metres.
///
/// Errors name the input that is not finite or the radius that is not positive.
///
/// ```
/// use reeds_shepp::{solve, Steer};
/// // A goal 5 m straight behind is reached by reversing 5 m.
/// let p = solve((0.0, 0.0, 0.0), (-5.0, 0.0, 0.0), 2.0).unwrap();
/// assert_eq!(p.segments.len(), 1);
/// assert_eq!(p.segments[0].kind, Steer::Straight);
/// assert!((p.segments[0].length + 5.0).abs() < 1e-12);
/// ```
pub fn solve(
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    turning_radius: f64,
) -> Result<RsPath, RsError> {
    let q = normalised_query(start, goal, turning_radius)?;
    let best = shortest_word(q)
        .map(|w| to_path(&w, turning_radius))
        .ok_or(RsError::NoPath)?;
    // A goal straight ahead or behind at the same heading is the straight line. For very
    // short lines the words' formulas take the angle of a near-zero vector, which rounding
    // can turn into a full turn, so the line is checked directly (found by the
    // "no longer than any drivable path" property test on a 3 cm line).
    let (s0, c0) = start.2.sin_cos();
    let (dx, dy) = (goal.0 - start.0, goal.1 - start.1);
    let (along, across) = (c0 * dx + s0 * dy, -s0 * dx + c0 * dy);
    let dth = (goal.2 - start.2 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    if across.abs() <= 1e-12 * along.abs().max(1.0)
        && dth.abs() <= 1e-12
        && along.abs() < best.length
    {
        return Ok(RsPath::new(vec![RsSegment {
            kind: crate::segment::Steer::Straight,
            length: along,
        }]));
    }
    Ok(best)
}

/// [`solve`] without the reason for a refusal: `None` for non-finite input or a
/// turning radius that is not positive.
///
/// ```
/// use std::f64::consts::FRAC_PI_2;
/// // A quarter turn left on a 3 m circle is one arc of 3 pi / 2 metres.
/// let p = reeds_shepp::shortest_path((0.0, 0.0, 0.0), (3.0, 3.0, FRAC_PI_2), 3.0).unwrap();
/// assert!((p.length - 3.0 * FRAC_PI_2).abs() < 1e-12);
/// assert!(reeds_shepp::shortest_path((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), -1.0).is_none());
/// ```
pub fn shortest_path(
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    turning_radius: f64,
) -> Option<RsPath> {
    solve(start, goal, turning_radius).ok()
}

/// Every word of the family that solves the query, in a fixed order (CSC, CCC, CCCC,
/// CCSC, CCSCC, each under its symmetries); the shortest path is the first of minimal length among them.
/// Empty for invalid input. Several entries can coincide (e.g. `L+ S+ L+` with zero
/// arcs and the straight line found by another word).
pub fn all_paths(
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    turning_radius: f64,
) -> Vec<RsPath> {
    let Ok(q) = normalised_query(start, goal, turning_radius) else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity(16);
    visit_words(q, &mut |w| out.push(to_path(&w, turning_radius)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_very_short_straight_line_is_found() {
        // The proptest failure that found it: a 2.9 cm line at a heading of -88.4 deg.
        let a = (-10.744323206360086, 0.0, -1.5432384654014704);
        let seg = RsSegment {
            kind: crate::segment::Steer::Straight,
            length: 0.029418473260419253,
        };
        let r = 4.798493633871286;
        let b = RsPath::new(vec![seg]).end_pose(a, r).unwrap();
        let p = solve(a, b, r).unwrap();
        assert!(
            (p.length - 0.029418473260419253).abs() < 1e-12,
            "{}",
            p.length
        );
        // And behind: reversing.
        let p = solve(b, (b.0 - 0.01 * b.2.cos(), b.1 - 0.01 * b.2.sin(), b.2), r).unwrap();
        assert!((p.length - 0.01).abs() < 1e-12 && p.segments[0].length < 0.0);
    }

    #[test]
    fn invalid_inputs_are_named() {
        let o = (0.0, 0.0, 0.0);
        assert_eq!(
            solve(o, (f64::INFINITY, 0.0, 0.0), 1.0),
            Err(RsError::NonFinite {
                field: "goal.x",
                value: f64::INFINITY
            })
        );
        assert_eq!(solve(o, o, -2.0), Err(RsError::NonPositiveRadius(-2.0)));
        assert!(matches!(
            solve(o, o, f64::NAN),
            Err(RsError::NonFinite {
                field: "turning_radius",
                ..
            })
        ));
        assert!(all_paths(o, o, 0.0).is_empty());
    }

    #[test]
    fn overflowing_scaled_coordinates_are_refused_not_panicked_on() {
        let r = solve((0.0, 0.0, 0.0), (1e300, 0.0, 0.0), 1e-300);
        assert_eq!(r, Err(RsError::NoPath));
    }

    #[test]
    fn start_equal_to_goal_gives_the_empty_path() {
        let p = solve((1.0, 2.0, 0.3), (1.0, 2.0, 0.3), 1.5);
        assert_eq!(p, Ok(RsPath::new(vec![])));
    }
}
