//! Path optimisation by a binary GA (the paper's §3.3, Eq. 11).
//!
//! A chromosome holds the route (an index into the routes the kernel offers, which also
//! fixes the target space), a point inside each aisle region the route visits, and the
//! start point inside the space's ready-for-parking region (the paper's (x_p, y_p)).
//! Decoding builds the path: start to the first waypoint by trajectory1 (a quintic, or a
//! quintic then a line), waypoint to waypoint the same way, and from the ready-for-parking
//! point the space's own manoeuvre (trajectory0: quintic or arcs). A decoded path that
//! breaks kappa_max or touches a margin scores zero, and the reason is kept.
//!
//! Eq. 11: `fitness = 1 / (W1 D/D_max + W2 N_g/N_g,max + W3 sum|phi|/(sum|phi|)_max)`,
//! maxima over the current population, by [`genetic::NormalisedCost`].

use crate::collision::{Margins, ValidityChecker, World};
use crate::manoeuvre::cache::SpaceCache;
use crate::manoeuvre::fillet::Fillet;
use crate::manoeuvre::join::{
    join, join_from_any, MAX_START_HEADING_RAD, SPACING_M as JOIN_SPACING_M,
};
use crate::model::path::{Path, Segment};
use crate::model::scenario::Scenario;
use crate::model::vehicle::{Pose, Vehicle};
use crate::planning::route::{Lead, RouteSpec};
use genetic::{
    BinaryCrossover, BinaryLayout, BinarySpace, Coding, Field, Ga, GaConfig, NormalisedCost, Value,
};
use serde::{Deserialize, Serialize};

/// Most chromosome evaluations (population x generations) one plan may ask for: about
/// 6.5 us each on the paper's lot (the plan benchmark), so 10^6 take some seconds; the
/// paper's GA asks for 20 x 50 = 1000.
pub const MAX_GA_EVALUATIONS: usize = 1_000_000;

/// Spacing of the steering samples of Eq. 11's third term, metres.
pub const STEER_SAMPLE_SPACING_M: f64 = 0.5;
/// Bits per waypoint coordinate.
const WAYPOINT_BITS: u32 = 5;

/// Why a decoded chromosome is infeasible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Infeasible {
    /// The space has no ready-for-parking point for its family.
    NoReadyRegion {
        /// Space id.
        space: String,
    },
    /// Two consecutive points cannot be joined within kappa_max.
    Join {
        /// Index of the leg (0 = from the start).
        leg: usize,
        /// The reason.
        reason: String,
    },
    /// The swept footprint breaks a margin.
    Collision {
        /// Segment index.
        segment: usize,
        /// Where.
        at: [f64; 2],
        /// The obstacle's name (or the boundary).
        obstacle: String,
    },
}

/// Eq. 11's objectives of one path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Objectives {
    /// Total length D, metres.
    pub length_m: f64,
    /// Gear changes N_g (runs of one gear).
    pub gear_changes: usize,
    /// Summed |phi| over samples every [`STEER_SAMPLE_SPACING_M`], radians.
    pub steer_sum_rad: f64,
}

/// One generation of the history, for the paper's Fig. 26.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GenerationRecord {
    /// Generation, 0 first.
    pub generation: usize,
    /// Best fitness.
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Worst fitness.
    pub worst: f64,
    /// The best's D, metres (NaN when infeasible).
    pub best_length_m: f64,
    /// The best's N_g.
    pub best_gear_changes: f64,
    /// The best's sum |phi|, radians.
    pub best_steer_sum_rad: f64,
}

/// The optimiser's answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Target space.
    pub space: String,
    /// Index of the route among those offered.
    pub route_index: usize,
    /// The kernel's transitions of that route.
    pub route: Vec<String>,
    /// The path.
    pub path: Path,
    /// Eq. 11's objectives.
    pub objectives: Objectives,
    /// Fitness within the final population.
    pub fitness: f64,
    /// Per-generation history.
    pub history: Vec<GenerationRecord>,
}

/// Why no plan came out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The kernel offered no route.
    #[error("no route to a free space")]
    NoRoutes,
    /// Every individual of the final population was infeasible.
    #[error("no feasible path found; the best individual failed: {0}")]
    NoFeasiblePath(String),
    /// The GA rejected its settings.
    #[error("GA settings: {0}")]
    Ga(String),
}

impl Infeasible {
    /// The same reason for a piece checked on its own that starts after `offset`
    /// segments of the whole path: a collision's segment index is shifted.
    fn after_segments(self, offset: usize) -> Infeasible {
        match self {
            Infeasible::Collision {
                segment,
                at,
                obstacle,
            } => Infeasible::Collision {
                segment: segment + offset,
                at,
                obstacle,
            },
            other => other,
        }
    }
}

/// GA settings of the optimiser.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimiserConfig {
    /// Population (paper: 20).
    pub population: usize,
    /// Generations (paper: 50).
    pub generations: usize,
    /// W1, W2, W3.
    pub weights: [f64; 3],
    /// Seed.
    pub seed: u64,
    /// Wall-time limit of the GA, seconds (`None`: the generations alone bound it; see
    /// [`genetic::GaConfig::time_limit_s`]).
    #[serde(default)]
    pub time_limit_s: Option<f64>,
}

impl OptimiserConfig {
    /// The scenario's planner settings.
    pub fn from_scenario(sc: &Scenario) -> Self {
        OptimiserConfig {
            population: sc.planner.population,
            generations: sc.planner.generations,
            weights: sc.planner.weights,
            seed: sc.seed,
            time_limit_s: None,
        }
    }
}

/// Pieces of decoded paths shared between the chromosomes of one plan. A leg depends
/// only on its two end points and a manoeuvre's re-check only on its entry, and a
/// converging population repeats those far more often than whole genomes: the GA decodes
/// about a thousand chromosomes per plan, most of which share their legs.
#[derive(Default)]
struct DecodeMemo {
    legs: std::sync::Mutex<LegTable>,
    manoeuvres: std::sync::Mutex<std::collections::HashMap<(usize, usize), Result<(), Infeasible>>>,
}

type LegTable = std::collections::HashMap<([u64; 6], usize), Result<Vec<Segment>, Infeasible>>;

/// Plans with the GA over the routes offered.
pub struct Optimiser<'a> {
    vehicle: Vehicle,
    margins: Margins,
    world: &'a World,
    caches: &'a [SpaceCache],
    /// Per cache: whether the world holds an obstacle its manoeuvres were not checked
    /// against (then decoding checks the manoeuvre too, not only the approach).
    recheck: Vec<bool>,
    /// Whether legs between poses of different headings are junction turns (a garage of
    /// declared aisles); in a lot of one aisle such a leg stays infeasible, as the
    /// paper's pieces make it.
    turns: bool,
}

impl<'a> Optimiser<'a> {
    /// An optimiser over a world (obstacles as they stand now) and per-space caches.
    pub fn new(
        vehicle: &Vehicle,
        margins: &Margins,
        world: &'a World,
        caches: &'a [SpaceCache],
    ) -> Self {
        let recheck = caches.iter().map(|c| c.needs_recheck(world)).collect();
        Optimiser {
            vehicle: *vehicle,
            margins: *margins,
            world,
            caches,
            recheck,
            turns: false,
        }
    }

    /// This optimiser with junction turns (fillets) between legs of different headings:
    /// for a garage whose kernel routes cross junctions.
    pub fn with_turns(mut self, turns: bool) -> Self {
        self.turns = turns;
        self
    }

    fn layout(routes: &[RouteSpec]) -> Result<BinaryLayout, PlanError> {
        let max_wp = routes.iter().map(|r| r.waypoints.len()).max().unwrap_or(0);
        let mut fields = vec![Field::Choice {
            count: routes.len() as u64,
        }];
        for _ in 0..max_wp {
            fields.push(Field::Real {
                lo: -1.0,
                hi: 1.0,
                bits: WAYPOINT_BITS,
            });
            fields.push(Field::Real {
                lo: -1.0,
                hi: 1.0,
                bits: WAYPOINT_BITS,
            });
        }
        fields.push(Field::Real {
            lo: 0.0,
            hi: 1.0,
            bits: 12,
        });
        BinaryLayout::new(fields, Coding::Gray).map_err(|e| PlanError::Ga(e.to_string()))
    }

    /// Decodes gene values into a path, or why it is infeasible.
    pub fn decode(
        &self,
        start: Pose,
        routes: &[RouteSpec],
        values: &[f64],
    ) -> Result<(usize, Path), Infeasible> {
        self.decode_with(start, routes, values, None, None)
    }

    /// Leg `leg` of an approach, from `from` to `to`, joined (a start-slope quintic for
    /// the first leg) and checked against the world; looked up in `memo` first.
    fn leg(
        &self,
        from: Pose,
        to: Pose,
        leg: usize,
        memo: Option<&DecodeMemo>,
    ) -> Result<Vec<Segment>, Infeasible> {
        let key = (
            [
                from.x.to_bits(),
                from.y.to_bits(),
                from.theta.to_bits(),
                to.x.to_bits(),
                to.y.to_bits(),
                to.theta.to_bits(),
            ],
            leg,
        );
        if let Some(hit) = memo
            .and_then(|m| m.legs.lock().ok())
            .and_then(|m| m.get(&key).cloned())
        {
            return hit;
        }
        let k = self.vehicle.kappa_max();
        // Poses of two aisles (a junction's turn) are joined by a fillet; poses of one
        // heading by the paper's pieces.
        let dtheta = crate::model::angle::wrap_pi(to.theta - from.theta).abs();
        let bend = if leg == 0 {
            MAX_START_HEADING_RAD
        } else {
            1e-6
        };
        let joined = if self.turns && dtheta > bend {
            Fillet::between(from, to, 1.0 / k)
                .map(|f| vec![f.segment(JOIN_SPACING_M)])
                .ok_or_else(|| {
                    format!(
                        "no forward turn of radius >= {:.2} m joins headings {:.1} deg apart",
                        1.0 / k,
                        dtheta.to_degrees()
                    )
                })
        } else if leg == 0 {
            join_from_any(from, to, k).map_err(|e| e.to_string())
        } else {
            join(from, to, k).map_err(|e| e.to_string())
        };
        let out = joined
            .map_err(|reason| Infeasible::Join { leg, reason })
            .and_then(|segs| {
                let path = Path { segments: segs };
                self.check(&path).map(|()| path.segments)
            });
        if let Some(mut m) = memo.and_then(|m| m.legs.lock().ok()) {
            m.insert(key, out.clone());
        }
        out
    }

    /// Whether entry `pick` of cache `cache_index` (its manoeuvre) keeps the margins in
    /// the world as it stands; looked up in `memo` first.
    fn manoeuvre_clear(
        &self,
        cache_index: usize,
        pick: usize,
        manoeuvre: &Path,
        memo: Option<&DecodeMemo>,
    ) -> Result<(), Infeasible> {
        let key = (cache_index, pick);
        if let Some(hit) = memo
            .and_then(|m| m.manoeuvres.lock().ok())
            .and_then(|m| m.get(&key).cloned())
        {
            return hit;
        }
        let out = self.check(manoeuvre);
        if let Some(mut m) = memo.and_then(|m| m.manoeuvres.lock().ok()) {
            m.insert(key, out.clone());
        }
        out
    }

    /// [`decode`](Self::decode), with the routes' leads checked beforehand
    /// (`leads[i]` for route i): a lead does not depend on the genes, so a plan checks
    /// each once rather than once per chromosome.
    fn decode_with(
        &self,
        start: Pose,
        routes: &[RouteSpec],
        values: &[f64],
        leads: Option<&[Option<Result<Path, Infeasible>>]>,
        memo: Option<&DecodeMemo>,
    ) -> Result<(usize, Path), Infeasible> {
        let route_index =
            (values.first().copied().unwrap_or(0.0) as usize).min(routes.len().saturating_sub(1));
        let Some(route) = routes.get(route_index) else {
            return Err(Infeasible::NoReadyRegion {
                space: String::new(),
            });
        };
        if let Some(lead) = &route.lead {
            if let Some(Some(done)) = leads.and_then(|l| l.get(route_index)) {
                return done.clone().map(|p| (route_index, p));
            }
            return self.check_lead(lead).map(|p| (route_index, p));
        }
        let cache_index = self
            .caches
            .iter()
            .position(|c| c.space == route.space)
            .unwrap_or(usize::MAX);
        let cache = self.caches.get(cache_index);
        let Some(cache) = cache.filter(|c| !c.entries.is_empty()) else {
            return Err(Infeasible::NoReadyRegion {
                space: route.space.clone(),
            });
        };
        let u = values.last().copied().unwrap_or(0.0).clamp(0.0, 1.0);
        let pick = ((u * cache.entries.len() as f64) as usize).min(cache.entries.len() - 1);
        let Some((rfp, manoeuvre)) = cache.entries.get(pick) else {
            return Err(Infeasible::NoReadyRegion {
                space: route.space.clone(),
            });
        };
        let mut points = vec![start];
        for (i, w) in route.waypoints.iter().enumerate() {
            let dx = values.get(1 + 2 * i).copied().unwrap_or(0.0) * w.half_extent.x;
            let dy = values.get(2 + 2 * i).copied().unwrap_or(0.0) * w.half_extent.y;
            points.push(Pose::new(dx, dy, 0.0).to_world(&w.center));
        }
        points.push(*rfp);
        let mut segments = Vec::new();
        for (leg, pair) in points.windows(2).enumerate() {
            let base = segments.len();
            let segs = self
                .leg(pair[0], pair[1], leg, memo)
                .map_err(|e| e.after_segments(base))?;
            segments.extend(segs);
        }
        let mut path = Path::new(segments);
        let approach_segments = path.segments.len();
        // The cached manoeuvre was checked against the space's own world; it is checked
        // again when an obstacle appeared since.
        if self.recheck.get(cache_index).copied().unwrap_or(true) {
            self.manoeuvre_clear(cache_index, pick, manoeuvre, memo)
                .map_err(|e| e.after_segments(approach_segments))?;
        }
        path.extend(manoeuvre.clone());
        Ok((route_index, crate::manoeuvre::arcs::merge_runs(path)))
    }

    /// A lead's whole path, checked with the lead's margins where they are smaller.
    fn check_lead(&self, lead: &Lead) -> Result<Path, Infeasible> {
        let m = lead.margins.map_or(self.margins, |l| l.min(&self.margins));
        let path = lead.full_path();
        self.check_with(&path, &m).map(|()| path)
    }

    /// Whether `path` stays within kappa_max and keeps the margins in the world as it
    /// stands; if not, where it does not.
    fn check(&self, path: &Path) -> Result<(), Infeasible> {
        self.check_with(path, &self.margins)
    }

    fn check_with(&self, path: &Path, margins: &Margins) -> Result<(), Infeasible> {
        if path.max_abs_kappa() > self.vehicle.kappa_max() + 1e-9 {
            return Err(Infeasible::Join {
                leg: 0,
                reason: format!(
                    "curvature {:.4} 1/m above kappa_max {:.4} 1/m",
                    path.max_abs_kappa(),
                    self.vehicle.kappa_max()
                ),
            });
        }
        let checker = ValidityChecker::new(&self.vehicle, self.world, *margins);
        match checker.check_path(path) {
            Ok(_) => Ok(()),
            Err(c) => Err(Infeasible::Collision {
                segment: c.segment,
                at: [c.pose.x, c.pose.y],
                obstacle: checker.what(c.obstacle),
            }),
        }
    }

    /// Eq. 11's objectives of a path.
    pub fn objectives(&self, path: &Path) -> Objectives {
        Objectives {
            length_m: path.length_m(),
            gear_changes: path.gear_runs(),
            steer_sum_rad: path.steer_sum_rad(&self.vehicle, STEER_SAMPLE_SPACING_M),
        }
    }

    /// Runs the GA from `start` over `routes`.
    pub fn optimise(
        &self,
        start: Pose,
        routes: &[RouteSpec],
        config: &OptimiserConfig,
    ) -> Result<Plan, PlanError> {
        if routes.is_empty() {
            return Err(PlanError::NoRoutes);
        }
        let layout = Self::layout(routes)?;
        let space = BinarySpace::new(layout.clone(), BinaryCrossover::TwoPoint);
        let ga_cfg = GaConfig {
            population: config.population,
            generations: config.generations,
            seed: config.seed,
            mutation_rate: (1.0 / layout.len_bits() as f64).max(0.01),
            time_limit_s: config.time_limit_s,
            ..GaConfig::default()
        };
        let ga = Ga::new(space, ga_cfg).map_err(|e| PlanError::Ga(e.to_string()))?;
        let scorer = NormalisedCost::new(config.weights.to_vec())
            .map_err(|e| PlanError::Ga(e.to_string()))?;
        let decode_values = |g: &Vec<bool>| -> Vec<f64> {
            layout
                .decode(g)
                .map(|vs| vs.iter().map(Value::as_f64).collect())
                .unwrap_or_default()
        };
        let leads: Vec<Option<Result<Path, Infeasible>>> = routes
            .iter()
            .map(|r| r.lead.as_ref().map(|l| self.check_lead(l)))
            .collect();
        let pieces = DecodeMemo::default();
        type Raw = Result<(usize, Objectives), Infeasible>;
        let memo: std::sync::Mutex<std::collections::HashMap<Vec<bool>, Raw>> = Default::default();
        let out = ga
            .run_scored(
                |g: &Vec<bool>, _ctx| -> Raw {
                    // Decoding is a pure function of the genome: a converging population
                    // repeats genomes, so each is decoded once per plan.
                    if let Some(hit) = memo.lock().ok().and_then(|m| m.get(g).cloned()) {
                        return hit;
                    }
                    let values = decode_values(g);
                    let raw = self
                        .decode_with(start, routes, &values, Some(&leads), Some(&pieces))
                        .map(|(i, p)| (i, self.objectives(&p)));
                    if let Ok(mut m) = memo.lock() {
                        m.insert(g.clone(), raw.clone());
                    }
                    raw
                },
                |raws: &[Raw]| {
                    let obj: Vec<Option<[f64; 3]>> = raws
                        .iter()
                        .map(|r| {
                            r.as_ref()
                                .ok()
                                .map(|(_, o)| [o.length_m, o.gear_changes as f64, o.steer_sum_rad])
                        })
                        .collect();
                    scorer.score(&obj)
                },
            )
            .map_err(|e| PlanError::Ga(e.to_string()))?;
        let history = out
            .history
            .iter()
            .map(|h| {
                let (l, g, s) = match &h.best_raw {
                    Ok((_, o)) => (o.length_m, o.gear_changes as f64, o.steer_sum_rad),
                    Err(_) => (f64::NAN, f64::NAN, f64::NAN),
                };
                GenerationRecord {
                    generation: h.generation,
                    best: h.best,
                    mean: h.mean,
                    worst: h.worst,
                    best_length_m: l,
                    best_gear_changes: g,
                    best_steer_sum_rad: s,
                }
            })
            .collect();
        let values = decode_values(&out.best.genome);
        match self.decode_with(start, routes, &values, Some(&leads), Some(&pieces)) {
            Ok((route_index, path)) => {
                let route = routes.get(route_index).ok_or(PlanError::NoRoutes)?;
                Ok(Plan {
                    space: route.space.clone(),
                    route_index,
                    route: route.transitions.clone(),
                    objectives: self.objectives(&path),
                    path,
                    fitness: out.best.fitness,
                    history,
                })
            }
            Err(why) => Err(PlanError::NoFeasiblePath(format!("{why:?}"))),
        }
    }
}
