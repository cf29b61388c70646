//! Random hard TPCAP-style cases: parallel, perpendicular and angled spaces as tight as
//! 0.6 m longer (parallel) or 0.5 m wider (bays) than the car, neighbours that are
//! parked cars, a kerb or wall behind the space, a row of cars across the aisle, and a
//! random start in the aisle at any heading. Seeded: case `i` of seed `s` is always
//! the same, so a set of them is a regression set.

use crate::collision::{Margins, ValidityChecker};
use crate::io::tpcap_csv::TpcapCase;
use crate::model::vehicle::{Pose, Vehicle};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// The kind of space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpaceKind {
    /// Along the kerb.
    Parallel,
    /// A bay at 90 degrees to the aisle.
    Perpendicular,
    /// A bay at 45 or 60 degrees.
    Angled,
}

/// A generated case and how it was drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct HardCase {
    /// The case (name `hard-<seed>-<index>`).
    pub case: TpcapCase,
    /// The kind of space.
    pub kind: SpaceKind,
    /// How much longer (parallel) or wider (bays) the space is than the car, m.
    pub slack_m: f64,
    /// Bay angle to the aisle, degrees (0 for parallel).
    pub angle_deg: f64,
}

/// Parked cars around the space: 4.7 m x 1.9 m.
const PARKED: (f64, f64) = (4.7, 1.9);
/// Clearance a start keeps from everything, m.
const START_CLEARANCE_M: f64 = 0.3;

/// A rectangle `len` x `wid` centred at `(cx, cy)` along `heading`.
fn rect(cx: f64, cy: f64, len: f64, wid: f64, heading: f64) -> Vec<[f64; 2]> {
    let (c, s) = (heading.cos(), heading.sin());
    [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
        .iter()
        .map(|(u, v)| {
            let (a, b) = (u * len / 2.0, v * wid / 2.0);
            [cx + a * c - b * s, cy + a * s + b * c]
        })
        .collect()
}

/// The rear-axle pose of a car of `vehicle` whose footprint is centred at `(cx, cy)`.
fn axle_of(vehicle: &Vehicle, cx: f64, cy: f64, heading: f64) -> Pose {
    let back = vehicle.length / 2.0 - vehicle.rear_overhang;
    Pose::new(
        cx - back * heading.cos(),
        cy - back * heading.sin(),
        heading,
    )
}

/// Case `index` of the set seeded by `seed`, for `vehicle`. The kinds take turns
/// (parallel, perpendicular, angled).
pub fn hard_case(vehicle: &Vehicle, seed: u64, index: u64) -> HardCase {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index);
    let kind = match index % 3 {
        0 => SpaceKind::Parallel,
        1 => SpaceKind::Perpendicular,
        _ => SpaceKind::Angled,
    };
    let (l, w) = (vehicle.length, vehicle.width);
    let aisle = rng.random_range(5.5..7.5);
    let mut obstacles = Vec::new();
    let (goal, slack_m, angle_deg, space_half_y) = match kind {
        SpaceKind::Parallel => {
            let slack = rng.random_range(0.6..1.3);
            let gap = l + slack;
            let x0 = -gap / 2.0;
            obstacles.push(rect(
                x0 - PARKED.0 / 2.0,
                rng.random_range(-0.1..0.1),
                PARKED.0,
                PARKED.1,
                rng.random_range(-0.04..0.04),
            ));
            obstacles.push(rect(
                -x0 + PARKED.0 / 2.0,
                rng.random_range(-0.1..0.1),
                PARKED.0,
                PARKED.1,
                rng.random_range(-0.04..0.04),
            ));
            let kerb_y = w / 2.0 + rng.random_range(0.25..0.6);
            obstacles.push(rect(
                0.0,
                kerb_y + 0.1,
                gap + 2.0 * PARKED.0 + 6.0,
                0.2,
                0.0,
            ));
            let heading = if rng.random_bool(0.5) { 0.0 } else { PI };
            let shift = rng.random_range(-0.2..0.2) * slack;
            (axle_of(vehicle, shift, 0.0, heading), slack, 0.0, w / 2.0)
        }
        SpaceKind::Perpendicular | SpaceKind::Angled => {
            let alpha = if kind == SpaceKind::Perpendicular {
                FRAC_PI_2
            } else if rng.random_bool(0.5) {
                PI / 4.0
            } else {
                PI / 3.0
            };
            let slack = rng.random_range(0.5..1.0);
            let bay_w = w + slack;
            let depth = l + rng.random_range(0.3..0.8);
            // Bays open to -y; their axis at alpha to the aisle (+x).
            let axis = (alpha.cos(), alpha.sin());
            let pitch = bay_w / alpha.sin();
            let centre = |k: f64| (k * pitch + axis.0 * depth / 2.0, axis.1 * depth / 2.0);
            for k in [-2.0f64, -1.0, 1.0, 2.0] {
                if k.abs() > 1.5 && rng.random_bool(0.5) {
                    continue;
                }
                let (cx, cy) = centre(k);
                let jitter = rng.random_range(-0.15..0.15);
                obstacles.push(rect(
                    cx + jitter * axis.0,
                    cy + jitter * axis.1,
                    PARKED.0,
                    PARKED.1,
                    alpha + rng.random_range(-0.03..0.03),
                ));
            }
            // The wall at the bays' far end, beyond the far corners of a car in the bay.
            let back_y = axis.1 * (depth / 2.0 + PARKED.0 / 2.0 + 0.15)
                + axis.0.abs() * PARKED.1.max(w) / 2.0
                + rng.random_range(0.2..0.5);
            obstacles.push(rect(0.0, back_y + 0.1, 6.0 * pitch + 10.0, 0.2, 0.0));
            let heading = if rng.random_bool(0.5) {
                alpha
            } else {
                alpha + PI
            };
            let (cx, cy) = centre(0.0);
            let along = rng.random_range(-0.15..0.15);
            (
                axle_of(vehicle, cx + along * axis.0, cy + along * axis.1, heading),
                slack,
                alpha.to_degrees(),
                0.0,
            )
        }
    };
    // The row across the aisle: parked cars with gaps, and a pillar or two.
    let far_y = -space_half_y - aisle - PARKED.1 / 2.0;
    let mut x = -20.0;
    while x < 20.0 {
        if rng.random_bool(0.8) {
            obstacles.push(rect(
                x,
                far_y + rng.random_range(-0.2..0.2),
                PARKED.0,
                PARKED.1,
                rng.random_range(-0.05..0.05),
            ));
        }
        x += PARKED.0 + rng.random_range(0.5..2.5);
    }
    for _ in 0..rng.random_range(0..3) {
        let px = rng.random_range(-15.0..15.0);
        obstacles.push(rect(px, far_y + PARKED.1 / 2.0 + 0.6, 0.6, 0.6, 0.0));
    }
    let name = format!("hard-{seed}-{index}");
    let mut case = TpcapCase {
        name,
        start: goal,
        goal,
        obstacles,
    };
    case.start = draw_start(
        vehicle,
        &case,
        &mut rng,
        -space_half_y - aisle,
        -space_half_y,
    );
    HardCase {
        case,
        kind,
        slack_m,
        angle_deg,
    }
}

/// A start in the aisle (`y` in `lo..hi`), any heading, clear by [`START_CLEARANCE_M`];
/// the aisle's middle facing along it when 200 draws find none.
fn draw_start(vehicle: &Vehicle, case: &TpcapCase, rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> Pose {
    let Ok(local) = case.local(vehicle, 5.0) else {
        return Pose::new(0.0, 0.5 * (lo + hi), 0.0);
    };
    let checker = ValidityChecker::new(vehicle, &local.world, Margins::uniform(START_CLEARANCE_M));
    let o = local.origin;
    for _ in 0..200 {
        let p = Pose::new(
            rng.random_range(-10.0..14.0),
            rng.random_range(lo..hi),
            rng.random_range(-PI..PI),
        );
        if checker.is_valid(Pose::new(p.x - o[0], p.y - o[1], p.theta)) {
            return p;
        }
    }
    Pose::new(6.0, 0.5 * (lo + hi), 0.0)
}

/// The case as TPCAP's file text.
pub fn to_text(case: &TpcapCase) -> String {
    let mut v: Vec<String> = Vec::new();
    for p in [case.start, case.goal] {
        v.extend([p.x, p.y, p.theta].iter().map(|x| format!("{x}")));
    }
    v.push(case.obstacles.len().to_string());
    v.extend(case.obstacles.iter().map(|o| o.len().to_string()));
    for o in &case.obstacles {
        for [x, y] in o {
            v.push(format!("{x}"));
            v.push(format!("{y}"));
        }
    }
    v.join(",") + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::tpcap::tpcap_vehicle;

    #[test]
    fn cases_are_seeded_tight_and_round_trip_through_the_file_format() {
        let car = tpcap_vehicle();
        for i in 0..30 {
            let a = hard_case(&car, 7, i);
            assert_eq!(a, hard_case(&car, 7, i));
            match a.kind {
                SpaceKind::Parallel => assert!((0.6..1.3).contains(&a.slack_m)),
                _ => assert!((0.5..1.0).contains(&a.slack_m)),
            }
            let text = to_text(&a.case);
            let back = crate::io::tpcap_csv::parse(&a.case.name, &text).expect("parses");
            assert_eq!(back.obstacles, a.case.obstacles);
            assert_eq!(back.goal, a.case.goal);
            // The goal is clear of every obstacle (zero margin) and the start of 0.3 m.
            let local = a.case.local(&car, 5.0).expect("local");
            let contact = ValidityChecker::contact(&car, &local.world);
            assert!(contact.is_valid(local.goal), "case {i}: goal in contact");
            assert!(
                contact.slack(local.start).distance_m >= START_CLEARANCE_M - 1e-9,
                "case {i}"
            );
        }
        assert_ne!(hard_case(&car, 7, 0), hard_case(&car, 8, 0));
    }
}
