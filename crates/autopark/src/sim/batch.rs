//! Batch evaluation: many randomised variations of one scenario, run in parallel, and
//! their statistics.
//!
//! A single run says little about reliability; a success rate with its confidence
//! interval over thousands of varied runs does. Each run's variation (start pose, which
//! spaces are taken, a space taken while driving, the seed of the planner and of the
//! faults) is drawn from its own generator seeded by `(batch seed, run index)` only, so
//! the results do not depend on the number of threads or on the order runs finish in.
//!
//! The per-space manoeuvre caches dominate a run's cost (~0.2 s a space), so they are
//! shared between runs ([`CacheStrategy`]). A cache computed with fewer obstacles than a
//! run meets stays safe: the optimiser re-checks every decoded path against the world as
//! it stands, so a shared cache can only cost plans, never contact.

use crate::collision::{Margins, Obstacle, ObstacleId, ObstacleKind, World};
use crate::control::TwoStageController;
use crate::io::run_record::{Outcome, RunRecord};
use crate::kernel::routes::KernelRoutes;
use crate::kernel::Kernel;
use crate::manoeuvre::cache::SpaceCache;
use crate::manoeuvre::regions::world_for_space;
use crate::model::scenario::{Event, EventKind, Scenario};
use crate::model::vehicle::Pose;
use crate::sim::faults::Noise;
use crate::sim::{simulate_with_caches, SimOptions};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Largest deviation of a random start heading from the scenario's start heading.
pub const START_HEADING_SPREAD_DEG: f64 = 5.0;
/// Clearance a random start keeps from every obstacle and every space outline, metres.
pub const START_CLEARANCE_M: f64 = 0.3;
/// Clearance between the car and a space taken by an event, metres.
pub const EVENT_CLEARANCE_M: f64 = 0.5;
/// Attempts at drawing a clear random start before the run keeps the scenario's own.
const START_ATTEMPTS: usize = 1000;

/// Why a batch cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// An argument is out of its range or unreadable.
    #[error("argument `{argument}` = `{value}`: {rule}")]
    BadArgument {
        /// The argument's name.
        argument: String,
        /// The value given.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
}

fn bad(argument: &str, value: impl ToString, rule: &str) -> BatchError {
    BatchError::BadArgument {
        argument: argument.to_string(),
        value: value.to_string(),
        rule: rule.to_string(),
    }
}

/// How runs share the per-space manoeuvre caches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CacheStrategy {
    /// One cache set for the lot with every space free, shared by every run: the fewest
    /// cache builds, but manoeuvres that a parked neighbour blocks are only found out (and
    /// discarded) when decoded, so fewer usable ready-for-parking points remain.
    AllFree,
    /// Each space's cache keyed by the occupancy of the spaces whose centres lie within
    /// `radius_m` of its own: at most `2^neighbours` builds a space, each with exactly the
    /// neighbours a manoeuvre can reach.
    Neighbours {
        /// Centre distance below which a space counts as a neighbour, metres.
        radius_m: f64,
    },
}

impl Default for CacheStrategy {
    fn default() -> Self {
        // 7 m takes the adjacent spaces of a row of 6.5 m parallel spaces and leaves the
        // other row, across a 6 m aisle, out.
        CacheStrategy::Neighbours { radius_m: 7.0 }
    }
}

/// What to vary and how many runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchConfig {
    /// Number of runs.
    pub runs: usize,
    /// Batch seed; run `i` draws from `(seed, i)`.
    pub seed: u64,
    /// Faults while driving, the same settings for every run (each run its own draws).
    pub noise: Noise,
    /// Draw the start pose in the aisle (else the scenario's start).
    pub random_start: bool,
    /// Probability that each space is occupied at the start (`None`: the scenario's).
    pub random_occupancy: Option<f64>,
    /// Probability (0..=1) that a run gets one occupancy event while driving.
    pub events_rate: f64,
    /// How caches are shared.
    pub cache: CacheStrategy,
    /// Stop starting runs after this many seconds (`None`: run them all). Runs go in
    /// chunks of consecutive indices, so the runs done are always `0..k`, the same
    /// prefix whatever the thread count.
    #[serde(default)]
    pub time_limit_s: Option<f64>,
}

impl BatchConfig {
    /// Checks the ranges, naming the argument and the value that breaks them.
    pub fn validate(&self) -> Result<(), BatchError> {
        if self.runs == 0 {
            return Err(bad("runs", self.runs, "must be at least 1"));
        }
        if let Some(p) = self.random_occupancy {
            if !(0.0..=1.0).contains(&p) {
                return Err(bad(
                    "random-occupancy",
                    p,
                    "must be a probability in [0, 1]",
                ));
            }
        }
        if !(0.0..=1.0).contains(&self.events_rate) {
            return Err(bad(
                "events-rate",
                self.events_rate,
                "must be a probability in [0, 1] (at most one event a run)",
            ));
        }
        if let Some(t) = self.time_limit_s {
            if !(t.is_finite() && t > 0.0) {
                return Err(bad("time-limit-s", t, "must be finite and > 0"));
            }
        }
        if let CacheStrategy::Neighbours { radius_m } = self.cache {
            if !(radius_m.is_finite() && radius_m >= 0.0) {
                return Err(bad("cache radius", radius_m, "must be finite and >= 0"));
            }
        }
        let n = &self.noise;
        for (name, v) in [
            ("noise pose_m", n.pose_m),
            ("noise heading", n.heading_rad),
            ("noise steer", n.steer_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(name, v, "must be finite and >= 0"));
            }
        }
        if let Some(r) = n.steer_rate_limit_rad_s {
            if !(r.is_finite() && r > 0.0) {
                return Err(bad("noise steer_rate", r, "must be finite and > 0"));
            }
        }
        Ok(())
    }
}

/// Reads `pose_m=0.05,heading_deg=1,steer_deg=0.5,steer_rate_deg_s=30` (any subset, any
/// order; angles in degrees as people write them).
///
/// ```
/// use autopark::sim::batch::parse_noise;
/// let n = parse_noise("pose_m=0.05, heading_deg=2").unwrap();
/// assert_eq!(n.pose_m, 0.05);
/// assert!((n.heading_rad - 2f64.to_radians()).abs() < 1e-15);
/// assert_eq!(n.steer_rad, 0.0);
/// let e = parse_noise("pose_m=-1").unwrap_err().to_string();
/// assert!(e.contains("pose_m") && e.contains("-1"), "{e}");
/// ```
pub fn parse_noise(text: &str) -> Result<Noise, BatchError> {
    let mut n = Noise::default();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((k, v)) = item.split_once('=') else {
            return Err(bad("noise", item, "expected key=value"));
        };
        let (k, v) = (k.trim(), v.trim());
        let x: f64 = v
            .parse()
            .map_err(|_| bad(&format!("noise {k}"), v, "not a number"))?;
        if !(x.is_finite() && x >= 0.0) {
            return Err(bad(&format!("noise {k}"), v, "must be finite and >= 0"));
        }
        match k {
            "pose_m" => n.pose_m = x,
            "heading_deg" => n.heading_rad = x.to_radians(),
            "steer_deg" => n.steer_rad = x.to_radians(),
            "steer_rate_deg_s" if x > 0.0 => n.steer_rate_limit_rad_s = Some(x.to_radians()),
            "steer_rate_deg_s" => {
                return Err(bad("noise steer_rate_deg_s", v, "must be > 0"));
            }
            _ => {
                return Err(bad(
                    "noise",
                    k,
                    "unknown key (pose_m, heading_deg, steer_deg, steer_rate_deg_s)",
                ))
            }
        }
    }
    Ok(n)
}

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

/// A cache built at most once: concurrent runs that need it wait for the first.
type CacheCell = Arc<OnceLock<Arc<SpaceCache>>>;

/// Per-space caches shared across runs, built on first use under the strategy.
pub struct CacheStore {
    strategy: CacheStrategy,
    neighbours: Vec<Vec<usize>>,
    built: Mutex<BTreeMap<(usize, Vec<bool>), CacheCell>>,
}

impl CacheStore {
    /// A store for a lot.
    pub fn new(base: &Scenario, strategy: CacheStrategy) -> CacheStore {
        let neighbours = base
            .spaces
            .iter()
            .enumerate()
            .map(|(i, s)| match strategy {
                CacheStrategy::AllFree => Vec::new(),
                CacheStrategy::Neighbours { radius_m } => base
                    .spaces
                    .iter()
                    .enumerate()
                    .filter(|(j, o)| *j != i && (o.center - s.center).length() <= radius_m)
                    .map(|(j, _)| j)
                    .collect(),
            })
            .collect();
        CacheStore {
            strategy,
            neighbours,
            built: Mutex::new(BTreeMap::new()),
        }
    }

    /// The strategy.
    pub fn strategy(&self) -> CacheStrategy {
        self.strategy
    }

    /// Cache builds so far.
    pub fn builds(&self) -> usize {
        self.built
            .lock()
            .map(|m| m.values().filter(|c| c.get().is_some()).count())
            .unwrap_or(0)
    }

    /// The caches for a run of `sc` (a variation of the store's lot): each space's cache
    /// built with its neighbours as `sc` has them at the start and every other space free.
    pub fn caches_for(&self, sc: &Scenario) -> Vec<SpaceCache> {
        (0..sc.spaces.len())
            .filter_map(|i| self.cache(sc, i))
            .map(|c| (*c).clone())
            .collect()
    }

    fn cache(&self, sc: &Scenario, i: usize) -> Option<Arc<SpaceCache>> {
        let space = sc.spaces.get(i)?;
        let near = self.neighbours.get(i)?;
        let key_occ: Vec<bool> = near
            .iter()
            .map(|&j| sc.spaces.get(j).is_some_and(|s| s.occupied))
            .collect();
        let cell = {
            let mut m = self.built.lock().ok()?;
            m.entry((i, key_occ.clone())).or_default().clone()
        };
        let c = cell.get_or_init(|| {
            let mut lot = sc.clone();
            for (j, s) in lot.spaces.iter_mut().enumerate() {
                s.occupied = near
                    .iter()
                    .position(|&n| n == j)
                    .and_then(|k| key_occ.get(k).copied())
                    .unwrap_or(false);
            }
            let w = world_for_space(&lot, space);
            Arc::new(SpaceCache::new(&lot, &w, space, lot.planner.family))
        });
        Some(c.clone())
    }
}

/// One run of a batch: the CSV row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchRow {
    /// Run seed (reproduces the run with [`variation`]'s inputs).
    pub seed: u64,
    /// `parked`, `failed` or `timeout`.
    pub outcome: Outcome,
    /// Why it failed (empty when parked).
    pub reason: String,
    /// Space parked in or last targeted.
    pub space: String,
    /// Re-plans.
    pub replans: usize,
    /// Gear changes driven.
    pub gear_changes: usize,
    /// Distance driven, m.
    pub length_m: f64,
    /// Steps in contact.
    pub collisions: usize,
    /// Final distance from the goal, m (NaN when the run never finished a drive).
    pub final_error_m: f64,
    /// Final heading error, degrees.
    pub final_error_deg: f64,
    /// Planning time summed over the run's plans, ms.
    pub plan_ms: f64,
}

impl BatchRow {
    /// The row of a run record.
    pub fn from_record(seed: u64, r: &RunRecord) -> BatchRow {
        BatchRow {
            seed,
            outcome: r.outcome,
            reason: r.reason.clone(),
            space: r.space.clone().unwrap_or_default(),
            replans: r.replans,
            gear_changes: r.gear_changes,
            length_m: r.length_m,
            collisions: r.collisions,
            final_error_m: r.final_error_m,
            final_error_deg: r.final_error_deg,
            plan_ms: r.plans.iter().fold(0.0, |a, p| a + p.plan_ms),
        }
    }
}

/// Runs one variation: builds its kernel and simulates with the shared caches. A run
/// with an event is driven twice: once without, to learn the first plan's target and
/// timeline ([`event_for`]), then with the event (the same seed gives the same first
/// plan and the same drive up to the event).
pub fn run_one(
    base: &Scenario,
    cfg: &BatchConfig,
    index: u64,
    controller: &TwoStageController,
    store: &CacheStore,
    kernel: Option<&Kernel>,
) -> BatchRow {
    let v = variation(base, cfg, index, kernel);
    let sc = apply(base, &v, None);
    let first = match simulate_variation(&sc, &v, cfg, controller, store) {
        Ok(r) => r,
        Err(row) => return *row,
    };
    let event = v.event_u.and_then(|u| event_for(&sc, &first, u));
    let record = match &event {
        None => first,
        Some(e) => {
            let with = apply(base, &v, Some(e));
            match simulate_variation(&with, &v, cfg, controller, store) {
                Ok(r) => r,
                Err(row) => return *row,
            }
        }
    };
    BatchRow::from_record(v.seed, &record)
}

fn simulate_variation(
    sc: &Scenario,
    v: &Variation,
    cfg: &BatchConfig,
    controller: &TwoStageController,
    store: &CacheStore,
) -> Result<RunRecord, Box<BatchRow>> {
    let mut opts = SimOptions::from_scenario(sc);
    opts.noise = cfg.noise;
    opts.noise_seed = v.seed;
    let mut ctrl = controller.clone();
    match KernelRoutes::new(sc) {
        Ok(mut source) => Ok(simulate_with_caches(
            sc,
            &mut ctrl,
            &mut source,
            &opts,
            store.caches_for(sc),
        )),
        Err(e) => Err(Box::new(BatchRow {
            seed: v.seed,
            outcome: Outcome::Failed,
            reason: format!("kernel: {e}"),
            space: String::new(),
            replans: 0,
            gear_changes: 0,
            length_m: 0.0,
            collisions: 0,
            final_error_m: f64::NAN,
            final_error_deg: f64::NAN,
            plan_ms: 0.0,
        })),
    }
}

/// Runs the batch in parallel (rayon); `on_done` is called once a run finishes (for a
/// progress bar). Rows come back in run order: all `cfg.runs` of them, or under a time
/// limit the first `k`.
pub fn run_batch(
    base: &Scenario,
    cfg: &BatchConfig,
    controller: &TwoStageController,
    on_done: &(dyn Fn() + Sync),
) -> Result<(Vec<BatchRow>, CacheStore), BatchError> {
    use rayon::prelude::*;
    cfg.validate()?;
    let wall = std::time::Instant::now();
    let store = CacheStore::new(base, cfg.cache);
    let kernel = Kernel::new(base).ok();
    let chunk = 64 * rayon::current_num_threads().max(1);
    let mut rows = Vec::with_capacity(cfg.runs);
    let mut next = 0usize;
    while next < cfg.runs {
        if cfg
            .time_limit_s
            .is_some_and(|t| wall.elapsed().as_secs_f64() >= t)
        {
            break;
        }
        let end = (next + chunk).min(cfg.runs);
        let done: Vec<BatchRow> = (next as u64..end as u64)
            .into_par_iter()
            .map(|i| {
                let r = run_one(base, cfg, i, controller, &store, kernel.as_ref());
                on_done();
                r
            })
            .collect();
        rows.extend(done);
        next = end;
    }
    Ok((rows, store))
}

/// Linear-interpolation percentile (Hyndman-Fan type 7, numpy's default) of finite values.
///
/// ```
/// use autopark::sim::batch::percentile;
/// // Ranks 0..4 of [1, 2, 3, 4, 5]: the 25th percentile sits at rank 1, the 10th at 0.4.
/// assert_eq!(percentile(&[5.0, 1.0, 3.0, 2.0, 4.0], 25.0), Some(2.0));
/// assert!((percentile(&[1.0, 2.0, 3.0, 4.0, 5.0], 10.0).unwrap() - 1.4).abs() < 1e-12);
/// assert_eq!(percentile(&[], 50.0), None);
/// ```
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * p / 100.0;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    let (a, b) = (*v.get(lo)?, *v.get(hi)?);
    Some(a + (h - lo as f64) * (b - a))
}

/// The 95% Wilson score interval of `k` successes in `n` trials.
///
/// ```
/// use autopark::sim::batch::wilson_95;
/// // 50 of 100: centre 0.5, half width z sqrt(0.25/100 + z^2/40000)/(1 + z^2/100).
/// let (lo, hi) = wilson_95(50, 100);
/// assert!((lo - 0.4038).abs() < 1e-4 && (hi - 0.5962).abs() < 1e-4);
/// // All successes: the upper end is 1, the lower n/(n + z^2).
/// let (lo, hi) = wilson_95(10, 10);
/// assert!((lo - 10.0 / (10.0 + 1.96f64.powi(2))).abs() < 1e-12 && (hi - 1.0).abs() < 1e-12);
/// ```
pub fn wilson_95(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.96_f64;
    let n_f = n as f64;
    let p = k as f64 / n_f;
    let denom = 1.0 + z * z / n_f;
    let centre = (p + z * z / (2.0 * n_f)) / denom;
    let half = z / denom * (p * (1.0 - p) / n_f + z * z / (4.0 * n_f * n_f)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// p5, p50 and p95 of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl Percentiles {
    /// Of finite values (NaN everywhere when there are none).
    pub fn of(values: &[f64]) -> Percentiles {
        let q = |p| percentile(values, p).unwrap_or(f64::NAN);
        Percentiles {
            p5: q(5.0),
            p50: q(50.0),
            p95: q(95.0),
        }
    }
}

/// What `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchSummary {
    /// Runs done.
    pub runs: usize,
    /// Runs asked for (more than `runs` when a time limit stopped the batch; the
    /// summarising code sets it to `runs`, the caller to what was asked).
    pub runs_requested: usize,
    /// Runs that parked.
    pub parked: usize,
    /// parked / runs.
    pub success_rate: f64,
    /// 95% Wilson interval of the success rate.
    pub success_rate_95: [f64; 2],
    /// Steps in contact, summed over every run.
    pub collisions: usize,
    /// Runs with at least one step in contact.
    pub runs_with_collisions: usize,
    /// Outcomes that are not `parked`, by reason class ([`reason_class`]).
    pub failure_reasons: BTreeMap<String, usize>,
    /// Distance driven by the parked runs, m.
    pub length_m: Percentiles,
    /// Gear changes of the parked runs.
    pub gear_changes: Percentiles,
    /// Planning time of every run, ms.
    pub plan_ms: Percentiles,
    /// Final position error of the parked runs, m.
    pub final_error_m: Percentiles,
    /// Wall time of the batch, s.
    pub wall_s: f64,
    /// runs / wall_s.
    pub runs_per_s: f64,
    /// Cache sets built.
    pub cache_builds: usize,
}

/// A failure reason with its numbers replaced by `#`, so reasons that differ only in a
/// distance or a coordinate count together.
///
/// ```
/// use autopark::sim::batch::reason_class;
/// assert_eq!(
///     reason_class("tracking stopped 0.412 m and 3.10 deg from the goal"),
///     "tracking stopped # m and # deg from the goal"
/// );
/// assert_eq!(reason_class("target S4 taken"), "target S# taken");
/// ```
pub fn reason_class(reason: &str) -> String {
    let mut out = String::with_capacity(reason.len());
    let mut in_num = false;
    for c in reason.chars() {
        let numeric = c.is_ascii_digit() || (in_num && (c == '.' || c == 'e'));
        if numeric || (c == '-' && !in_num && out.ends_with([' ', '['])) {
            if !in_num {
                out.push('#');
                in_num = true;
            }
        } else {
            in_num = false;
            out.push(c);
        }
    }
    out
}

/// The statistics of a batch.
pub fn summarise(rows: &[BatchRow], wall_s: f64, cache_builds: usize) -> BatchSummary {
    let parked: Vec<&BatchRow> = rows
        .iter()
        .filter(|r| r.outcome == Outcome::Parked)
        .collect();
    let mut failure_reasons = BTreeMap::new();
    for r in rows.iter().filter(|r| r.outcome != Outcome::Parked) {
        let key = match r.outcome {
            Outcome::Timeout => format!("timeout: {}", reason_class(&r.reason)),
            _ => reason_class(&r.reason),
        };
        *failure_reasons.entry(key).or_insert(0) += 1;
    }
    let (lo, hi) = wilson_95(parked.len(), rows.len());
    let f = |g: &dyn Fn(&BatchRow) -> f64, only_parked: bool| -> Vec<f64> {
        if only_parked {
            parked.iter().map(|r| g(r)).collect()
        } else {
            rows.iter().map(g).collect()
        }
    };
    BatchSummary {
        runs: rows.len(),
        runs_requested: rows.len(),
        parked: parked.len(),
        success_rate: if rows.is_empty() {
            0.0
        } else {
            parked.len() as f64 / rows.len() as f64
        },
        success_rate_95: [lo, hi],
        collisions: rows.iter().map(|r| r.collisions).sum(),
        runs_with_collisions: rows.iter().filter(|r| r.collisions > 0).count(),
        failure_reasons,
        length_m: Percentiles::of(&f(&|r| r.length_m, true)),
        gear_changes: Percentiles::of(&f(&|r| r.gear_changes as f64, true)),
        plan_ms: Percentiles::of(&f(&|r| r.plan_ms, false)),
        final_error_m: Percentiles::of(&f(&|r| r.final_error_m, true)),
        wall_s,
        runs_per_s: if wall_s > 0.0 {
            rows.len() as f64 / wall_s
        } else {
            0.0
        },
        cache_builds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lot() -> Scenario {
        let text = include_str!("../../../../scenarios/paper-lot.toml");
        crate::io::scenario_toml::parse(text, "paper-lot.toml").expect("shipped scenario")
    }

    #[test]
    fn run_seeds_differ_and_repeat() {
        assert_eq!(run_seed(1, 2), run_seed(1, 2));
        let seeds: std::collections::BTreeSet<u64> = (0..1000).map(|i| run_seed(42, i)).collect();
        assert_eq!(seeds.len(), 1000);
    }

    #[test]
    fn variations_depend_only_on_seed_and_index() {
        let sc = lot();
        let cfg = BatchConfig {
            runs: 10,
            seed: 3,
            noise: Noise::default(),
            random_start: true,
            random_occupancy: Some(0.5),
            events_rate: 1.0,
            cache: CacheStrategy::default(),
            time_limit_s: None,
        };
        let k = Kernel::new(&sc).ok();
        let a = variation(&sc, &cfg, 7, k.as_ref());
        let b = variation(&sc, &cfg, 7, k.as_ref());
        assert_eq!(a, b);
        assert_ne!(a, variation(&sc, &cfg, 8, k.as_ref()));
        // events_rate 1: every run draws an event position.
        assert!((0..20).all(|i| variation(&sc, &cfg, i, k.as_ref()).event_u.is_some()));
    }

    #[test]
    fn random_starts_are_clear_and_along_the_aisle() {
        let sc = lot();
        let k = Kernel::new(&sc).ok();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let w = sc.world();
        for _ in 0..200 {
            let p = random_start(&sc, &mut rng, k.as_ref()).expect("the aisle has room");
            assert!(p.theta.abs() <= START_HEADING_SPREAD_DEG.to_radians());
            let fp = sc.vehicle.footprint(p);
            assert!(w.slack(&fp, &Margins::ZERO).distance_m > START_CLEARANCE_M);
            // The footprint's centre between the rows (y 2.5..8.5): inside the aisle.
            let c = sc.vehicle.footprint(p).center;
            assert!(c.y > 2.5 && c.y < 8.5, "{p:?}");
        }
    }

    #[test]
    fn neighbours_are_the_adjacent_spaces_of_a_row() {
        let sc = lot();
        let store = CacheStore::new(&sc, CacheStrategy::default());
        // S1 (index 0) has S2; S2 has S1 and S3; S5 (index 4) has S6.
        assert_eq!(store.neighbours[0], vec![1]);
        assert_eq!(store.neighbours[1], vec![0, 2]);
        assert_eq!(store.neighbours[4], vec![5]);
    }

    #[test]
    fn bad_arguments_name_themselves() {
        let mut cfg = BatchConfig {
            runs: 1,
            seed: 0,
            noise: Noise::default(),
            random_start: false,
            random_occupancy: Some(1.5),
            events_rate: 0.0,
            cache: CacheStrategy::AllFree,
            time_limit_s: None,
        };
        let e = cfg.validate().unwrap_err().to_string();
        assert!(e.contains("random-occupancy") && e.contains("1.5"), "{e}");
        cfg.random_occupancy = None;
        cfg.events_rate = f64::NAN;
        let e = cfg.validate().unwrap_err().to_string();
        assert!(e.contains("events-rate") && e.contains("NaN"), "{e}");
        assert!(parse_noise("colour=3")
            .unwrap_err()
            .to_string()
            .contains("colour"));
        assert!(parse_noise("pose_m=abc")
            .unwrap_err()
            .to_string()
            .contains("abc"));
    }

    #[test]
    fn summary_counts_by_hand() {
        let row = |outcome, reason: &str, len, coll| BatchRow {
            seed: 0,
            outcome,
            reason: reason.into(),
            space: "S2".into(),
            replans: 0,
            gear_changes: 3,
            length_m: len,
            collisions: coll,
            final_error_m: 0.01,
            final_error_deg: 0.1,
            plan_ms: 10.0,
        };
        let rows = vec![
            row(Outcome::Parked, "", 20.0, 0),
            row(Outcome::Parked, "", 30.0, 0),
            row(Outcome::Failed, "tracking stopped 0.5 m", 5.0, 0),
            row(Outcome::Failed, "tracking stopped 0.7 m", 6.0, 0),
            row(Outcome::Timeout, "simulated time exceeded 60 s", 9.0, 2),
        ];
        let s = summarise(&rows, 2.0, 4);
        assert_eq!(
            (s.runs, s.parked, s.collisions, s.runs_with_collisions),
            (5, 2, 2, 1)
        );
        assert_eq!(s.success_rate, 0.4);
        assert_eq!(s.failure_reasons.get("tracking stopped # m"), Some(&2));
        assert_eq!(
            s.failure_reasons
                .get("timeout: simulated time exceeded # s"),
            Some(&1)
        );
        // Parked lengths 20 and 30: p50 = 25, p5 = 20 + 0.05 * 10.
        assert_eq!(s.length_m.p50, 25.0);
        assert!((s.length_m.p5 - 20.5).abs() < 1e-12);
        assert_eq!(s.runs_per_s, 2.5);
    }
}
