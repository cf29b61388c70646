//! When two spaces can share one manoeuvre cache: the space's shape and everything of the
//! world near it, seen from the space's own design frame, are the same.
//!
//! A garage's spaces are one geometry moved along its rows: with the same neighbours
//! taken, two spaces see the same world around them, so the manoeuvres of one, moved by
//! the rigid motion between the two design frames, are the manoeuvres of the other. The
//! key is that local world made exact data: every obstacle and the drivable area clipped
//! to the box in which an obstacle can matter (the design window grown by the crop pad),
//! in design-frame coordinates rounded to a micrometre, in a canonical order.
//!
//! Why the moved cache is the member's own: the cache of a space is computed, and its
//! entries verified to stay in the design window, against the obstacles near that
//! window only (`SpaceCache::for_space`); no footprint whose rear axle is in the window
//! reaches beyond the grown box, so two spaces with equal keys put every footprint of
//! every tried manoeuvre among the same obstacles and within the same drivable area,
//! and every test gives the same answer. Spaces are mirrored only with their own kind
//! (the mirror side is part of the key), so the motion between them is proper: poses
//! move, curvatures and gears do not change. A representative whose entries left its
//! window is not shared (see `LazyCaches`).

use crate::geometry::clip::clip_to_box;
use crate::manoeuvre::regions::world_for_space;
use crate::model::scenario::Scenario;
use crate::model::space::Space;
use crate::model::vehicle::Pose;
use glam::DVec2;

/// Coordinates are compared to a micrometre.
const UNITS_PER_M: f64 = 1e6;

/// The congruence class of a space's neighbourhood: equal keys, shared cache.
pub type CacheKey = Vec<i64>;

fn q(x: f64) -> i64 {
    (x * UNITS_PER_M).round() as i64
}

/// A clipped outline in canonical form: counter-clockwise, starting at its smallest
/// vertex (by x, then y).
fn canonical(points: Vec<DVec2>) -> Vec<i64> {
    let n = points.len();
    let twice_area: f64 = (0..n)
        .map(|i| points[i].perp_dot(points[(i + 1) % n]))
        .sum();
    let mut v: Vec<(i64, i64)> = points.iter().map(|p| (q(p.x), q(p.y))).collect();
    if twice_area < 0.0 {
        v.reverse();
    }
    v.dedup();
    while v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    if let Some(start) = (0..v.len()).min_by_key(|&i| v[i]) {
        v.rotate_left(start);
    }
    let mut out = vec![v.len() as i64];
    out.extend(v.into_iter().flat_map(|(x, y)| [x, y]));
    out
}

/// The key of `space`'s neighbourhood, for a design window `[dlo, dhi]` (design frame)
/// grown by `pad`.
pub fn cache_key(scenario: &Scenario, space: &Space, dlo: DVec2, dhi: DVec2, pad: f64) -> CacheKey {
    let v = &scenario.vehicle;
    let (lo, hi) = (dlo - DVec2::splat(pad), dhi + DVec2::splat(pad));
    let local = |p: DVec2| space.world_to_local(v, Pose::new(p.x, p.y, 0.0)).position();
    let mut key = vec![
        space.kind as i64,
        q(space.length_m),
        q(space.width_m),
        q(space.goal_offset_m),
        q(space.bay_angle_rad),
        space.entry as i64,
        space.mirror_sign() as i64,
        scenario.planner.family as i64,
    ];
    let world = world_for_space(scenario, space);
    let mut parts: Vec<Vec<i64>> = world
        .obstacles
        .iter()
        .filter_map(|o| {
            let pts: Vec<DVec2> = o.polygon.vertices().iter().map(|&p| local(p)).collect();
            let c = clip_to_box(&pts, lo, hi);
            (!c.is_empty()).then(|| {
                let mut k = vec![o.kind as i64];
                k.extend(canonical(c));
                k
            })
        })
        .collect();
    parts.sort();
    key.push(parts.len() as i64);
    for p in parts {
        key.extend(p);
    }
    // The drivable area within the box (-1 marks "no boundary").
    match &world.boundary {
        Some(b) => {
            let pts: Vec<DVec2> = b.vertices().iter().map(|&p| local(p)).collect();
            key.extend(canonical(clip_to_box(&pts, lo, hi)));
        }
        None => key.push(-1),
    }
    key
}

/// The pose of `from`'s design frame moved to `to`'s: the rigid motion between two
/// spaces of one class, applied to a world pose.
pub fn move_pose(v: &crate::model::vehicle::Vehicle, from: &Space, to: &Space, p: Pose) -> Pose {
    to.local_to_world(v, from.world_to_local(v, p))
}
