//! One run's variation of the scenario: start pose, occupancy, an occupancy event while
//! driving, each drawn from the run's own seed.

use super::config::BatchConfig;
use crate::collision::{Margins, Obstacle, ObstacleId, ObstacleKind, World};
use crate::io::run_record::RunRecord;
use crate::kernel::Kernel;
use crate::model::scenario::{Event, EventKind, Scenario};
use crate::model::vehicle::Pose;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Largest deviation of a random start heading from the scenario's start heading.
pub const START_HEADING_SPREAD_DEG: f64 = 5.0;
/// Clearance a random start keeps from every obstacle and every space outline, metres.
pub const START_CLEARANCE_M: f64 = 0.3;
/// Clearance between the car and a space taken by an event, metres.
pub const EVENT_CLEARANCE_M: f64 = 0.5;
/// Attempts at drawing a clear random start before the run keeps the scenario's own.
const START_ATTEMPTS: usize = 1000;

/// The seed of run `index` of a batch seeded `seed`: SplitMix64 of both, so neighbouring
/// runs get unrelated streams.
pub fn run_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One run's variation of the scenario, for reproducing it alone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variation {
    /// Run seed (planner and faults).
    pub seed: u64,
    /// Start pose.
    pub start: Pose,
    /// Occupancy at the start by space id.
    pub occupied: BTreeMap<String, bool>,
    /// When the run gets an occupancy event: where in the first plan's eligible window
    /// (0..1) it fires; see [`event_for`].
    pub event_u: Option<f64>,
}

/// Draws run `index`'s variation.
pub fn variation(
    base: &Scenario,
    cfg: &BatchConfig,
    index: u64,
    kernel: Option<&Kernel>,
) -> Variation {
    let seed = run_seed(cfg.seed, index);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut occupied: BTreeMap<String, bool> = base
        .spaces
        .iter()
        .map(|s| (s.id.clone(), s.occupied))
        .collect();
    if let Some(p) = cfg.random_occupancy {
        // File order, so the draws do not depend on id spelling.
        for s in &base.spaces {
            occupied.insert(s.id.clone(), rng.random_bool(p));
        }
    }
    let start = if cfg.random_start {
        random_start(base, &mut rng, kernel).unwrap_or(base.start)
    } else {
        base.start
    };
    let event_u = (cfg.events_rate > 0.0 && rng.random_bool(cfg.events_rate))
        .then(|| rng.random_range(0.0..1.0));
    Variation {
        seed,
        start,
        occupied,
        event_u,
    }
}

/// The occupancy event of a run, from its event-free drive: the first plan's target is
/// taken at a step of the first plan chosen by `u`, among the steps where the car's
/// footprint is still more than [`EVENT_CLEARANCE_M`] from the target's outline (another
/// driver cannot take a space the car is already in, and would not cut in closer).
/// `None` when the first drive never had such a step.
///
/// Taking the target rather than a random free space is the hard case (the car must stop
/// and re-plan), and it is the only kind the simulator re-plans for: an occupancy of
/// another space is not checked against the rest of the path.
pub fn event_for(sc: &Scenario, first: &RunRecord, u: f64) -> Option<(f64, String)> {
    let plan = first.plans.first()?;
    let space = sc.space(&plan.space)?;
    let outline = World {
        boundary: None,
        obstacles: vec![Obstacle {
            id: ObstacleId::Named(space.id.clone()),
            kind: ObstacleKind::ParkedCar,
            polygon: space.polygon()?,
        }],
    };
    let mut eligible = Vec::new();
    for st in first.steps.iter().filter(|st| st.plan == 0) {
        let fp = sc.vehicle.footprint(Pose::new(st.x, st.y, st.theta));
        if outline.slack(&fp, &Margins::ZERO).distance_m <= EVENT_CLEARANCE_M {
            break;
        }
        eligible.push(st.t);
    }
    let k =
        ((u.clamp(0.0, 1.0) * eligible.len() as f64) as usize).min(eligible.len().checked_sub(1)?);
    eligible.get(k).map(|&t| (t, space.id.clone()))
}

/// A start pose in the aisle: inside the drivable area, clear of every obstacle and of
/// every space outline (taken or not) by [`START_CLEARANCE_M`], heading along the
/// scenario's start heading within [`START_HEADING_SPREAD_DEG`], and (when a kernel is
/// given) with the footprint's centre inside its aisle band (between the rows), so the
/// kernel places the car in an aisle cell.
pub fn random_start(
    base: &Scenario,
    rng: &mut ChaCha8Rng,
    kernel: Option<&Kernel>,
) -> Option<Pose> {
    let mut world = World {
        boundary: Some(base.drivable.clone()),
        obstacles: base.obstacles.clone(),
    };
    for s in &base.spaces {
        if let Some(p) = s.polygon() {
            world.obstacles.push(Obstacle {
                id: ObstacleId::Named(format!("space {}", s.id)),
                kind: ObstacleKind::ParkedCar,
                polygon: p,
            });
        }
    }
    let vs = base.drivable.vertices();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for v in vs {
        x0 = x0.min(v.x);
        x1 = x1.max(v.x);
        y0 = y0.min(v.y);
        y1 = y1.max(v.y);
    }
    if !(x0 < x1 && y0 < y1) {
        return None;
    }
    let spread = START_HEADING_SPREAD_DEG.to_radians();
    for _ in 0..START_ATTEMPTS {
        let p = Pose::new(
            rng.random_range(x0..x1),
            rng.random_range(y0..y1),
            base.start.theta + rng.random_range(-spread..spread),
        );
        let fp = base.vehicle.footprint(p);
        if world.slack(&fp, &Margins::ZERO).distance_m <= START_CLEARANCE_M {
            continue;
        }
        if kernel.is_some_and(|k| !k.lot().grid().holds(p)) {
            continue;
        }
        return Some(p);
    }
    None
}

/// The scenario of one variation: occupancy and start applied, and `event` (time, space)
/// added.
pub fn apply(base: &Scenario, v: &Variation, event: Option<&(f64, String)>) -> Scenario {
    let mut sc = base.clone();
    sc.seed = v.seed;
    sc.start = v.start;
    for s in &mut sc.spaces {
        s.occupied = v.occupied.get(&s.id).copied().unwrap_or(s.occupied);
    }
    if let Some((t, id)) = event {
        sc.events.push(Event {
            at_s: *t,
            kind: EventKind::Occupy(id.clone()),
        });
        sc.events.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
    }
    sc
}
