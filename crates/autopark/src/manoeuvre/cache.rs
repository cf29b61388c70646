//! The per-space manoeuvre caches: a space's manoeuvre from every ready-for-parking point,
//! computed once per lot and shared by every plan (and, in a batch, by every run).
//!
//! A cache is built lazily ([`LazyCaches`]), only for the spaces a plan considers, and
//! against the part of the world near the space (`World::near`): its cost does not grow
//! with the lot, so a 1,000-space garage costs what its candidate spaces cost.

use crate::collision::World;
use crate::geometry::Polygon;
use crate::manoeuvre::cache_key::{cache_key, move_pose, CacheKey};
use crate::manoeuvre::regions::{world_for_space, Grid, Manoeuvre};
use crate::model::path::Path;
use crate::model::scenario::Scenario;
use crate::model::settings::Family;
use crate::model::space::Space;
use crate::model::vehicle::Pose;
use glam::DVec2;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Grid step of the ready-for-parking points the GA chooses from, metres.
pub const RFP_STEP_M: f64 = 0.25;
/// Everything per space that does not change between plans: its manoeuvre from every
/// ready-for-parking point, computed once. Cloning is cheap (the entries are shared).
#[derive(Debug, Clone)]
pub struct SpaceCache {
    /// Space id.
    pub space: String,
    /// Ready-for-parking start poses (world) and the manoeuvre from each.
    pub entries: Arc<Vec<(Pose, Path)>>,
    /// Outlines of the obstacles the manoeuvres were checked against; a world with any
    /// other obstacle (within `near_box`, when set) makes the optimiser check them again.
    pub checked_against: Arc<Vec<Polygon>>,
    /// The world box (min, max) outside which no obstacle can come within a margin of
    /// any entry's manoeuvre; `None`: anywhere.
    pub near_box: Option<(DVec2, DVec2)>,
}

impl SpaceCache {
    /// Whether `world` holds an obstacle, other than the space's own parked car, that
    /// the manoeuvres were not checked against and that could come within a margin of
    /// them: then each manoeuvre must be checked again before it is used.
    pub fn needs_recheck(&self, world: &World) -> bool {
        let own = crate::model::world::ObstacleId::ParkedCar(self.space.clone());
        world.boundary.is_none()
            || world
                .obstacles
                .iter()
                .filter(|o| o.id != own)
                .filter(|o| {
                    self.near_box.is_none_or(|(lo, hi)| {
                        let (a, b) = (o.polygon.aabb_min(), o.polygon.aabb_max());
                        a.x <= hi.x && b.x >= lo.x && a.y <= hi.y && b.y >= lo.y
                    })
                })
                .any(|o| !self.checked_against.contains(&o.polygon))
    }
}

/// Rear-axle positions, in the space's design frame, that the manoeuvres from the
/// ready-for-parking grid pass through: the grid itself, and the space (with a metre
/// around it for the in-space corrections).
fn design_window(space: &Space, grid: &Grid) -> (DVec2, DVec2) {
    let reach = space.length_m.max(space.width_m) + 1.0;
    (
        DVec2::new(grid.x_min - reach, -reach),
        DVec2::new(grid.x_max + 1.0, grid.y_max + 1.0),
    )
}

/// The world bounding box of a box given in the space's design frame.
fn world_box(scenario: &Scenario, space: &Space, lo: DVec2, hi: DVec2) -> (DVec2, DVec2) {
    [(lo.x, lo.y), (hi.x, lo.y), (hi.x, hi.y), (lo.x, hi.y)]
        .iter()
        .fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(a, b), &(x, y)| {
                let w = space
                    .local_to_world(&scenario.vehicle, Pose::new(x, y, 0.0))
                    .position();
                (a.min(w), b.max(w))
            },
        )
}

impl SpaceCache {
    /// Computes the ready-for-parking points of `space` on a [`RFP_STEP_M`] grid.
    pub fn new(scenario: &Scenario, world: &World, space: &Space, family: Family) -> SpaceCache {
        let m = Manoeuvre::new(&scenario.vehicle, &scenario.margins, world, space, family);
        let grid = Grid {
            step_m: RFP_STEP_M,
            ..Grid::default()
        };
        // Every manoeuvre is checked from its start pose on, so a start that breaks a
        // margin has none: skipping it first saves planning one (about half the grid
        // lies over the rows of spaces).
        let checker = scenario.checker(world);
        let mut entries = Vec::new();
        for y in grid.ys() {
            for x in grid.xs() {
                let start = space.local_to_world(
                    &scenario.vehicle,
                    Pose::new(x, y, space.approach_heading_local()),
                );
                if !checker.is_valid(start) {
                    continue;
                }
                if let Ok(path) = m.try_from(DVec2::new(x, y)) {
                    entries.push((start, path));
                }
            }
        }
        SpaceCache {
            space: space.id.clone(),
            entries: Arc::new(entries),
            checked_against: Arc::new(world.obstacles.iter().map(|o| o.polygon.clone()).collect()),
            near_box: None,
        }
    }

    /// The cache of `space` in the scenario's world, computed against the obstacles near
    /// the space only, with the same entries as against the whole world.
    ///
    /// Why that holds: every manoeuvre tried starts on the ready-for-parking grid and
    /// ends in the space, and a footprint whose rear axle lies in the design window is
    /// farther than any margin from an obstacle the crop dropped (the crop keeps what
    /// comes within the car's reach plus the largest margin plus 0.5 m). Dropping
    /// obstacles can only make more manoeuvres feasible, never fewer; so an entry whose
    /// path stays in the window is exactly as feasible as in the whole world, and an
    /// entry whose path leaves it is checked again against the whole world and dropped
    /// if it touches there.
    pub fn for_space(scenario: &Scenario, space: &Space) -> SpaceCache {
        let full = world_for_space(scenario, space);
        let grid = Grid {
            step_m: RFP_STEP_M,
            ..Grid::default()
        };
        let (dlo, dhi) = design_window(space, &grid);
        let (lo, hi) = world_box(scenario, space, dlo, dhi);
        let pad = crop_pad(scenario);
        let near = full.near(lo, hi, pad);
        let mut cache = SpaceCache::new(scenario, &near, space, scenario.planner.family);
        cache.near_box = Some((lo - DVec2::splat(pad), hi + DVec2::splat(pad)));
        let inside = |p: &Path| {
            p.segments.iter().flat_map(|s| &s.points).all(|q| {
                let l = space.world_to_local(&scenario.vehicle, q.pose);
                (dlo.x..=dhi.x).contains(&l.x) && (dlo.y..=dhi.y).contains(&l.y)
            })
        };
        if cache.entries.iter().any(|(_, p)| !inside(p)) {
            let checker = scenario.checker(&full);
            let kept: Vec<(Pose, Path)> = cache
                .entries
                .iter()
                .filter(|(_, p)| inside(p) || checker.check_path(p).is_ok())
                .cloned()
                .collect();
            cache.entries = Arc::new(kept);
            cache.checked_against =
                Arc::new(full.obstacles.iter().map(|o| o.polygon.clone()).collect());
            cache.near_box = None;
        }
        cache
    }
}

/// How far around a box of rear-axle positions an obstacle can matter: the car's reach
/// from its rear axle, the largest margin, and 0.5 m.
pub fn crop_pad(scenario: &Scenario) -> f64 {
    let m = &scenario.margins;
    scenario.vehicle.max_reach_from_rear_axle()
        + m.wall_m
            .max(m.kerb_m)
            .max(m.parked_car_m)
            .max(m.other_m)
            .max(0.0)
        + 0.5
}

/// Where a plan gets the caches of the spaces it considers.
pub trait CacheSource: Sync {
    /// The caches of the spaces `ids` of `scenario` that exist, in the order asked.
    fn caches(&self, scenario: &Scenario, ids: &[String]) -> Vec<SpaceCache>;
}

/// Caches computed beforehand (every space of a lot, as [`space_caches`] builds them).
impl CacheSource for [SpaceCache] {
    fn caches(&self, _scenario: &Scenario, ids: &[String]) -> Vec<SpaceCache> {
        ids.iter()
            .filter_map(|id| self.iter().find(|c| &c.space == id).cloned())
            .collect()
    }
}

impl CacheSource for Vec<SpaceCache> {
    fn caches(&self, scenario: &Scenario, ids: &[String]) -> Vec<SpaceCache> {
        self.as_slice().caches(scenario, ids)
    }
}

/// A class's cache, built once by its first space (its id kept: the representative).
type ClassCell = Arc<OnceLock<(String, SpaceCache)>>;

/// Caches built on first use, each at most once (concurrent plans that need one wait
/// for the first), for one lot; spaces whose neighbourhoods are congruent
/// ([`cache_key`]) share one computation, moved into place.
#[derive(Debug)]
pub struct LazyCaches {
    built: Mutex<BTreeMap<String, Arc<OnceLock<SpaceCache>>>>,
    classes: Mutex<BTreeMap<CacheKey, ClassCell>>,
    share: bool,
    computed: AtomicUsize,
    moved: AtomicUsize,
}

impl Default for LazyCaches {
    fn default() -> Self {
        LazyCaches::new()
    }
}

impl LazyCaches {
    /// An empty store that shares caches between congruent spaces.
    pub fn new() -> LazyCaches {
        LazyCaches {
            built: Mutex::default(),
            classes: Mutex::default(),
            share: true,
            computed: AtomicUsize::new(0),
            moved: AtomicUsize::new(0),
        }
    }

    /// An empty store that computes every space's cache itself (for checking the shared
    /// ones).
    pub fn unshared() -> LazyCaches {
        LazyCaches {
            share: false,
            ..LazyCaches::new()
        }
    }

    /// Caches handed out so far (computed or moved).
    pub fn builds(&self) -> usize {
        self.built
            .lock()
            .map(|m| m.values().filter(|c| c.get().is_some()).count())
            .unwrap_or(0)
    }

    /// Caches computed, and caches moved from a congruent space's, so far.
    pub fn computed_and_moved(&self) -> (usize, usize) {
        (
            self.computed.load(Ordering::Relaxed),
            self.moved.load(Ordering::Relaxed),
        )
    }

    fn compute(&self, scenario: &Scenario, space: &Space) -> SpaceCache {
        self.computed.fetch_add(1, Ordering::Relaxed);
        SpaceCache::for_space(scenario, space)
    }

    fn build(&self, scenario: &Scenario, space: &Space) -> SpaceCache {
        if !self.share {
            return self.compute(scenario, space);
        }
        let grid = Grid {
            step_m: RFP_STEP_M,
            ..Grid::default()
        };
        let (dlo, dhi) = design_window(space, &grid);
        let pad = crop_pad(scenario);
        let key = cache_key(scenario, space, dlo, dhi, pad);
        let Some(cell) = self
            .classes
            .lock()
            .ok()
            .map(|mut m| m.entry(key).or_default().clone())
        else {
            return self.compute(scenario, space);
        };
        let (rep_id, rep) = cell.get_or_init(|| (space.id.clone(), self.compute(scenario, space)));
        let rep_space = scenario.space(rep_id);
        match rep_space {
            _ if rep_id == &space.id => rep.clone(),
            // Entries that left the window were checked against the representative's
            // whole world, which the key does not cover.
            Some(from) if rep.near_box.is_some() => {
                self.moved.fetch_add(1, Ordering::Relaxed);
                let (lo, hi) = world_box(scenario, space, dlo, dhi);
                moved_cache(scenario, rep, from, space, (lo, hi), pad)
            }
            _ => self.compute(scenario, space),
        }
    }
}

/// `rep`, the cache of `from`, moved to `to` (a space of the same class).
fn moved_cache(
    scenario: &Scenario,
    rep: &SpaceCache,
    from: &Space,
    to: &Space,
    (lo, hi): (DVec2, DVec2),
    pad: f64,
) -> SpaceCache {
    let v = &scenario.vehicle;
    let mv = |p: Pose| move_pose(v, from, to, p);
    let entries = rep
        .entries
        .iter()
        .map(|(start, path)| {
            let segments = path
                .segments
                .iter()
                .map(|seg| crate::model::path::Segment {
                    gear: seg.gear,
                    points: seg
                        .points
                        .iter()
                        .map(|pt| crate::model::path::PathPoint {
                            pose: mv(pt.pose),
                            ..*pt
                        })
                        .collect(),
                })
                .collect();
            (mv(*start), Path::new(segments))
        })
        .collect();
    let near = world_for_space(scenario, to).near(lo, hi, pad);
    SpaceCache {
        space: to.id.clone(),
        entries: Arc::new(entries),
        checked_against: Arc::new(near.obstacles.iter().map(|o| o.polygon.clone()).collect()),
        near_box: Some((lo - DVec2::splat(pad), hi + DVec2::splat(pad))),
    }
}

impl CacheSource for LazyCaches {
    fn caches(&self, scenario: &Scenario, ids: &[String]) -> Vec<SpaceCache> {
        use rayon::prelude::*;
        ids.par_iter()
            .filter_map(|id| {
                let space = scenario.space(id)?;
                let cell = self
                    .built
                    .lock()
                    .ok()?
                    .entry(id.clone())
                    .or_default()
                    .clone();
                Some(cell.get_or_init(|| self.build(scenario, space)).clone())
            })
            .collect()
    }
}

/// Caches for every space of a scenario (occupied ones included: they may be freed).
pub fn space_caches(scenario: &Scenario) -> Vec<SpaceCache> {
    use rayon::prelude::*;
    scenario
        .spaces
        .par_iter()
        .map(|s| SpaceCache::for_space(scenario, s))
        .collect()
}
