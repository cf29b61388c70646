//! Cases of TPCAP, the Trajectory Planning Competition for Automated Parking (IEEE ITSC
//! 2022, Bai Li et al.): reading the case files and turning them into a planning problem.
//!
//! A case file is one flat list of comma-separated numbers, on one line or several
//! (LF or CRLF): start `x, y, theta`; goal `x, y, theta` (rear-axle centre, metres,
//! radians, not wrapped); the obstacle count `m`; `m` vertex counts; then the vertices
//! as `x, y` pairs, polygon by polygon, each ring closing implicitly.
//!
//! Real cases carry absolute map coordinates (up to about 1e9 m in some releases), where
//! an f64 keeps only about 1e-7 m and products of coordinates lose far more, so every
//! geometric computation happens in a local frame translated to the goal position
//! ([`LocalProblem`]); only the solution file goes back to the case's coordinates.
//!
//! [`solve`] plans a case with hybrid A* ([`crate::planning::hybrid_astar`]), drives the plan with
//! the two-stage controller and records the run as `run.json` does.

use crate::collision::{Margins, Obstacle, ObstacleId, ObstacleKind, ValidityChecker, World};
use crate::control::{ControllerError, Tolerance, TrackOptions, TrackRun, TwoStageController};
use crate::geometry::polygon::PolygonError;
use crate::geometry::Polygon;
use crate::io::run_record::{
    EventRecord, Outcome, PlanRecord, RunRecord, SegmentRecord, SimStep, SpaceRecord,
    VehicleRecord, WorldRecord,
};
use crate::model::angle::heading_error;
use crate::model::vehicle::{Pose, Vehicle};
use crate::planning::hybrid_astar::{self, HybridOptions, HybridPlan, PlanError};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Most obstacles a case may declare: far above any published case, low enough that a
/// corrupt count cannot make the reader allocate much.
pub const MAX_OBSTACLES: usize = 10_000;

/// Most vertices one obstacle may declare.
pub const MAX_VERTICES_PER_OBSTACLE: usize = 100_000;

/// The competition's vehicle (TPCAP rules): wheelbase 2.8 m, front overhang 0.96 m,
/// rear overhang 0.929 m, width 1.942 m, steering limit 0.75 rad, driven here at the
/// paper's 5 km/h.
///
/// ```
/// let car = autopark::sim::tpcap::tpcap_vehicle();
/// assert!((car.length - 4.689).abs() < 1e-12);
/// assert!((car.kappa_max() - 0.75f64.tan() / 2.8).abs() < 1e-15);
/// assert!(car.validate().is_ok());
/// ```
pub fn tpcap_vehicle() -> Vehicle {
    Vehicle {
        length: 0.96 + 2.8 + 0.929,
        width: 1.942,
        wheelbase: 2.8,
        front_overhang: 0.96,
        rear_overhang: 0.929,
        phi_max_rad: 0.75,
        speed_mps: 5.0 / 3.6,
    }
}

/// A case as read from its file, in the file's coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TpcapCase {
    /// Where it came from (file name), for reports.
    pub name: String,
    /// Start pose (heading as given, not wrapped).
    pub start: Pose,
    /// Goal pose (heading as given, not wrapped).
    pub goal: Pose,
    /// Obstacle outlines as given: vertex lists, either winding, ring closing implicitly.
    pub obstacles: Vec<Vec<[f64; 2]>>,
}

/// Where in a file an error is: 1-based index of the number (token) and 1-based line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Position {
    /// 1-based index of the token among the file's numbers.
    pub token: usize,
    /// 1-based line.
    pub line: usize,
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "token {} (line {})", self.token, self.line)
    }
}

/// What is wrong with a case file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TpcapErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(String),
    /// A field is not a number.
    #[error("{at}: {text:?} is not a number")]
    NotANumber {
        /// Where.
        at: Position,
        /// The field as written.
        text: String,
    },
    /// A field is empty (two commas in a row).
    #[error("{at}: empty field between two commas")]
    EmptyField {
        /// Where.
        at: Position,
    },
    /// A number is NaN or infinite.
    #[error("{at}: {text:?} is not finite; every number must be finite")]
    NonFinite {
        /// Where.
        at: Position,
        /// The field as written.
        text: String,
    },
    /// The file ends before the numbers its counts announce.
    #[error("{at}: the file ends after {got} numbers, but {needed} are needed ({what})")]
    TooFewNumbers {
        /// Just past the last number.
        at: Position,
        /// Numbers present.
        got: usize,
        /// Numbers needed.
        needed: usize,
        /// What was being read.
        what: String,
    },
    /// A count is not a whole number in its range.
    #[error("{at}: {what} = {value} is invalid: {rule}")]
    BadCount {
        /// Where.
        at: Position,
        /// Which count.
        what: String,
        /// Value given.
        value: f64,
        /// The rule it breaks.
        rule: String,
    },
    /// Numbers left after the last vertex.
    #[error("{at}: {extra} numbers after the last vertex (trailing junk)")]
    TrailingJunk {
        /// The first extra number.
        at: Position,
        /// How many extra numbers.
        extra: usize,
    },
}

/// A case file error: the file and what is wrong where.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}: {kind}")]
pub struct TpcapError {
    /// The file (or name) read.
    pub file: String,
    /// What is wrong.
    pub kind: TpcapErrorKind,
}

struct Token {
    value: f64,
    at: Position,
}

fn tokenize(text: &str) -> Result<(Vec<Token>, Position), TpcapErrorKind> {
    let mut out = Vec::new();
    let mut line_no = 0;
    for (i, line) in text.lines().enumerate() {
        line_no = i + 1;
        let fields: Vec<&str> = line.split(',').collect();
        let n = fields.len();
        for (j, raw) in fields.into_iter().enumerate() {
            let t = raw.trim();
            let at = Position {
                token: out.len() + 1,
                line: line_no,
            };
            if t.is_empty() {
                // A trailing comma, or a blank line, is tolerated; a hole is not.
                if j + 1 == n || (j == 0 && n == 1) {
                    continue;
                }
                return Err(TpcapErrorKind::EmptyField { at });
            }
            let value: f64 = t.parse().map_err(|_| TpcapErrorKind::NotANumber {
                at,
                text: t.chars().take(40).collect(),
            })?;
            if !value.is_finite() {
                return Err(TpcapErrorKind::NonFinite {
                    at,
                    text: t.to_string(),
                });
            }
            out.push(Token { value, at });
        }
    }
    let end = Position {
        token: out.len() + 1,
        line: line_no.max(1),
    };
    Ok((out, end))
}

fn count(tok: &Token, what: String, max: usize, min: usize) -> Result<usize, TpcapErrorKind> {
    let v = tok.value;
    let bad = |rule: String| TpcapErrorKind::BadCount {
        at: tok.at,
        what: what.clone(),
        value: v,
        rule,
    };
    if v.fract() != 0.0 {
        return Err(bad("must be a whole number".into()));
    }
    if v < min as f64 {
        return Err(bad(format!("must be at least {min}")));
    }
    if v > max as f64 {
        return Err(bad(format!("must be at most {max}")));
    }
    Ok(v as usize)
}

/// Parses a case from its text; `name` is used in errors and reports.
///
/// ```
/// use autopark::sim::tpcap::{parse, TpcapErrorKind};
/// let text = "0,0,0, 5,1,0.1, 1, 4, 10,10, 11,10, 11,11, 10,11\r\n";
/// let case = parse("tiny.csv", text).unwrap();
/// assert_eq!(case.obstacles.len(), 1);
/// assert_eq!(case.obstacles[0][2], [11.0, 11.0]);
/// // The vertex count promises 4 vertices, the file holds 3.
/// let err = parse("short.csv", "0,0,0,5,1,0.1,1,4,10,10,11,10,11,11").unwrap_err();
/// assert!(err.to_string().starts_with("short.csv: token 15 (line 1)"));
/// assert!(matches!(err.kind, TpcapErrorKind::TooFewNumbers { got: 14, needed: 16, .. }));
/// ```
pub fn parse(name: &str, text: &str) -> Result<TpcapCase, TpcapError> {
    parse_kind(name, text).map_err(|kind| TpcapError {
        file: name.to_string(),
        kind,
    })
}

fn parse_kind(name: &str, text: &str) -> Result<TpcapCase, TpcapErrorKind> {
    let (tokens, end) = tokenize(text)?;
    let need = |needed: usize, what: &str| -> Result<(), TpcapErrorKind> {
        if tokens.len() < needed {
            Err(TpcapErrorKind::TooFewNumbers {
                at: end,
                got: tokens.len(),
                needed,
                what: what.to_string(),
            })
        } else {
            Ok(())
        }
    };
    need(7, "start x, y, theta; goal x, y, theta; obstacle count")?;
    let v = |i: usize| tokens.get(i).map_or(0.0, |t| t.value);
    let start = Pose::new(v(0), v(1), v(2));
    let goal = Pose::new(v(3), v(4), v(5));
    let m = match tokens.get(6) {
        Some(t) => count(t, "obstacle count".into(), MAX_OBSTACLES, 0)?,
        None => 0,
    };
    need(7 + m, &format!("{m} vertex counts"))?;
    let mut sizes = Vec::with_capacity(m);
    for k in 0..m {
        if let Some(t) = tokens.get(7 + k) {
            sizes.push(count(
                t,
                format!("vertex count of obstacle {}", k + 1),
                MAX_VERTICES_PER_OBSTACLE,
                3,
            )?);
        }
    }
    let total: usize = sizes.iter().sum();
    need(
        7 + m + 2 * total,
        &format!("{total} vertices of {m} obstacles as x, y pairs"),
    )?;
    let mut obstacles = Vec::with_capacity(m);
    let mut i = 7 + m;
    for n in sizes {
        let mut ring = Vec::with_capacity(n);
        for _ in 0..n {
            ring.push([v(i), v(i + 1)]);
            i += 2;
        }
        obstacles.push(ring);
    }
    if let Some(t) = tokens.get(i) {
        return Err(TpcapErrorKind::TrailingJunk {
            at: t.at,
            extra: tokens.len() - i,
        });
    }
    Ok(TpcapCase {
        name: name.to_string(),
        start,
        goal,
        obstacles,
    })
}

/// Reads and parses a case file.
pub fn read(path: &std::path::Path) -> Result<TpcapCase, TpcapError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| TpcapError {
        file: file.clone(),
        kind: TpcapErrorKind::Io(e.to_string()),
    })?;
    parse(&file, &text)
}

/// An obstacle that [`Polygon::new`] refused (zero signed area, or fewer than three
/// distinct vertices) and that was replaced rather than dropped, since a degenerate
/// outline still marks ground the car must not cross: by its convex hull when that has
/// an area (a self-crossing outline), else by a thin rectangle (collinear points).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Thickened {
    /// 0-based obstacle index in the file.
    pub index: usize,
    /// Why the outline was refused.
    pub reason: String,
}

/// Width of the rectangle that replaces a degenerate outline, metres.
pub const THICKENED_WIDTH_M: f64 = 0.01;

/// A case in the local frame, ready for planning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocalProblem {
    /// The case's coordinates of the local origin (the goal position).
    pub origin: [f64; 2],
    /// Start, local, heading wrapped to (-pi, pi].
    pub start: Pose,
    /// Goal, local (position zero), heading wrapped.
    pub goal: Pose,
    /// Obstacles (kind [`ObstacleKind::Other`]) and the drivable area.
    pub world: World,
    /// Obstacles replaced by thin rectangles.
    pub thickened: Vec<Thickened>,
}

impl LocalProblem {
    /// A local pose in the case's coordinates.
    pub fn to_case(&self, p: Pose) -> Pose {
        Pose::new(p.x + self.origin[0], p.y + self.origin[1], p.theta)
    }
}

/// Why a case cannot become a planning problem.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LocalError {
    /// The boundary margin is not a finite non-negative number.
    #[error("boundary margin {0} must be finite and >= 0")]
    BadMargin(f64),
    /// The drivable area could not be built.
    #[error("drivable area: {0}")]
    Boundary(PolygonError),
}

impl TpcapCase {
    /// The case in the frame translated to the goal position, with the drivable area the
    /// bounding box of every obstacle vertex and the start and goal footprints of
    /// `vehicle`, grown by `boundary_margin_m`.
    ///
    /// ```
    /// use autopark::sim::tpcap::{parse, tpcap_vehicle};
    /// let case = parse("far.csv",
    ///     "1e9,1e9,0, 1000000010,1000000002,0, 1, 4, \
    ///      1000000005,999999990, 1000000006,999999990, 1000000006,999999991, 1000000005,999999991").unwrap();
    /// let local = case.local(&tpcap_vehicle(), 5.0).unwrap();
    /// assert_eq!((local.start.x, local.start.y), (-10.0, -2.0));
    /// assert_eq!(local.world.obstacles[0].polygon.aabb_min().to_array(), [-5.0, -12.0]);
    /// assert_eq!(local.to_case(local.goal).x, 1000000010.0);
    /// ```
    pub fn local(
        &self,
        vehicle: &Vehicle,
        boundary_margin_m: f64,
    ) -> Result<LocalProblem, LocalError> {
        if !(boundary_margin_m.is_finite() && boundary_margin_m >= 0.0) {
            return Err(LocalError::BadMargin(boundary_margin_m));
        }
        let o = DVec2::new(self.goal.x, self.goal.y);
        let shift =
            |p: Pose| Pose::new(p.x - o.x, p.y - o.y, crate::model::angle::wrap_pi(p.theta));
        let (start, goal) = (shift(self.start), shift(self.goal));
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for c in vehicle
            .corners(start)
            .into_iter()
            .chain(vehicle.corners(goal))
        {
            lo = lo.min(c);
            hi = hi.max(c);
        }
        let mut obstacles = Vec::new();
        let mut thickened = Vec::new();
        for (index, ring) in self.obstacles.iter().enumerate() {
            let pts: Vec<DVec2> = ring
                .iter()
                .map(|[x, y]| DVec2::new(x - o.x, y - o.y))
                .collect();
            for p in &pts {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            let polygon = match Polygon::new(pts.clone()) {
                Ok(p) => p,
                Err(e) => {
                    thickened.push(Thickened {
                        index,
                        reason: e.to_string(),
                    });
                    match convex_hull(&pts).or_else(|| thicken(&pts)) {
                        Some(p) => p,
                        None => continue,
                    }
                }
            };
            obstacles.push(Obstacle {
                id: ObstacleId::Named(format!("obstacle {}", index + 1)),
                kind: ObstacleKind::Other,
                polygon,
            });
        }
        let grow = DVec2::splat(boundary_margin_m);
        let boundary = Polygon::rect(lo - grow, hi + grow).map_err(LocalError::Boundary)?;
        Ok(LocalProblem {
            origin: [o.x, o.y],
            start,
            goal,
            world: World {
                boundary: Some(boundary),
                obstacles,
            },
            thickened,
        })
    }
}

/// The convex hull of the points, when it has an area: what replaces an outline whose
/// signed area vanishes although its points are not collinear (a self-crossing "bow
/// tie"). The hull covers every point of the outline, so nothing the outline marks is
/// lost.
fn convex_hull(pts: &[DVec2]) -> Option<Polygon> {
    let mut v: Vec<DVec2> = pts.to_vec();
    v.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    v.dedup();
    if v.len() < 3 {
        return None;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * v.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(v.iter())
        } else {
            Box::new(v.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 {
                let (Some(&a), Some(&b)) = (hull.get(hull.len() - 2), hull.last()) else {
                    break;
                };
                if cross(a, b, p) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        hull.pop();
    }
    Polygon::new(hull).ok()
}

/// A rectangle [`THICKENED_WIDTH_M`] wide around the extent of collinear (or
/// coincident) points: the segment between the two points farthest apart.
fn thicken(pts: &[DVec2]) -> Option<Polygon> {
    let first = *pts.first()?;
    let a = pts.iter().copied().fold(first, |m, p| {
        if (p - first).length() > (m - first).length() {
            p
        } else {
            m
        }
    });
    let b = pts.iter().copied().fold(a, |m, p| {
        if (p - a).length() > (m - a).length() {
            p
        } else {
            m
        }
    });
    let h = 0.5 * THICKENED_WIDTH_M;
    let d = b - a;
    let (u, v) = if d.length() > 1e-9 {
        let u = d.normalize();
        (u * h, u.perp() * h)
    } else {
        (DVec2::new(h, 0.0), DVec2::new(0.0, h))
    };
    Polygon::new(vec![a - u - v, b + u - v, b + u + v, a - u + v]).ok()
}

/// How a case is solved: planning margins, search settings, tracking step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolveOptions {
    /// Margins the plan keeps (obstacles are [`ObstacleKind::Other`], the drivable area
    /// uses `wall_m`). The driven run is checked for contact with no margin.
    pub margins: Margins,
    /// How far the drivable area extends beyond everything in the case, metres.
    pub boundary_margin_m: f64,
    /// Hybrid A* settings.
    pub search: HybridOptions,
    /// Control step of the tracking run, seconds.
    pub dt_s: f64,
    /// Uniform margins to fall back on, in order, when the search fails with
    /// `margins` (budget or exhausted): a space too tight for 0.1 m may take 0.05 m.
    pub fallback_margins_m: Vec<f64>,
    /// Expansion budget of every search but the last, so that a margin that is too
    /// large fails quickly; the last search has `search.max_expansions`.
    pub fallback_after_expansions: usize,
}

impl Default for SolveOptions {
    /// 0.1 m margins (small next to the competition's parking spaces, large next to the
    /// tracking error of a few millimetres), 5 m around the case, 0.05 s steps.
    fn default() -> Self {
        SolveOptions {
            margins: Margins::uniform(0.1),
            boundary_margin_m: 5.0,
            search: HybridOptions::default(),
            dt_s: 0.05,
            fallback_margins_m: vec![0.05, 0.02],
            fallback_after_expansions: 30_000,
        }
    }
}

/// A solved case: the local problem, the plan, the driven run and its record.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// The case in the local frame.
    pub local: LocalProblem,
    /// The hybrid A* plan (local frame).
    pub plan: HybridPlan,
    /// The driven run (local frame).
    pub track: TrackRun,
    /// Driven steps whose footprint touches an obstacle or leaves the area (no margin).
    pub contacts: usize,
    /// The margins the plan kept (see [`solve`]).
    pub margins: Margins,
    /// Searches that failed before the one that succeeded: margins and why.
    pub failed_attempts: Vec<(Margins, String)>,
    /// The whole run as `run.json` holds it (local frame).
    pub record: RunRecord,
}

impl Solved {
    /// The driven trajectory in the case's coordinates, as the competition's solution
    /// rows `(t, x, y, theta)`: one per control step, strictly increasing in time (the
    /// stop record that closes a segment and the first step of the next share a time,
    /// and only the first is kept).
    pub fn solution_rows(&self) -> Vec<[f64; 4]> {
        let mut rows: Vec<[f64; 4]> = Vec::new();
        for st in self.track.steps() {
            if rows.last().is_some_and(|r| st.t <= r[0] + 1e-9) {
                continue;
            }
            let p = self.local.to_case(st.pose);
            rows.push([st.t, p.x, p.y, p.theta]);
        }
        rows
    }
}

/// Why a case could not be solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The local problem could not be built.
    #[error("building the local problem failed")]
    Local(#[from] LocalError),
    /// Hybrid A* found no plan.
    #[error("planning failed")]
    Plan(#[from] PlanError),
    /// The controller refused the path or its settings.
    #[error("tracking failed")]
    Track(#[from] ControllerError),
}

/// `margins` capped at half the zero-margin clearance of the start and goal footprints,
/// so that a case whose start or goal is closer to an obstacle than the margin is still
/// planned (every other pose then keeps that smaller margin).
fn capped(m: Margins, local: &LocalProblem, vehicle: &Vehicle) -> Margins {
    let contact = ValidityChecker::contact(vehicle, &local.world);
    let clear = |p: Pose| contact.slack(p).slack_m;
    m.capped(0.5 * clear(local.start).min(clear(local.goal)).max(0.0))
}

type Attempts = Vec<(Margins, String)>;

/// Hybrid A* with `opts.margins`, then with each fallback margin while the search runs
/// out of budget or of nodes.
fn plan_with_fallbacks(
    local: &LocalProblem,
    vehicle: &Vehicle,
    opts: &SolveOptions,
) -> Result<(HybridPlan, Margins, Attempts), SolveError> {
    let ladder = std::iter::once(opts.margins)
        .chain(opts.fallback_margins_m.iter().map(|&m| Margins::uniform(m)));
    let mut failed = Vec::new();
    let mut last = None;
    for m in ladder {
        let m = capped(m, local, vehicle);
        if failed.iter().any(|(f, _)| *f == m) {
            continue;
        }
        match hybrid_astar::plan(
            &local.world,
            vehicle,
            &m,
            local.start,
            local.goal,
            &opts.search,
        ) {
            Ok(p) => return Ok((p, m, failed)),
            Err(
                e @ (PlanError::Exhausted { .. }
                | PlanError::ExpansionBudget { .. }
                | PlanError::TimeBudget { .. }),
            ) => {
                failed.push((m, e.to_string()));
                last = Some(e);
            }
            Err(e) => return Err(e.into()),
        }
    }
    Err(last
        .unwrap_or(PlanError::Exhausted {
            expansions: 0,
            elapsed_s: 0.0,
        })
        .into())
}

/// Plans the case with hybrid A* and drives the plan with the two-stage controller
/// (curvature feed-forward plus fuzzy feedback), checking every step for contact.
///
/// The plan keeps `opts.margins`, capped at half the clearance of the start and goal
/// footprints; when the search fails with them, the fallback margins are tried in turn.
pub fn solve(
    case: &TpcapCase,
    vehicle: &Vehicle,
    ctrl: &mut TwoStageController,
    opts: &SolveOptions,
) -> Result<Solved, SolveError> {
    let t0 = std::time::Instant::now();
    let local = case.local(vehicle, opts.boundary_margin_m)?;
    let (plan, margins, failed_attempts) = plan_with_fallbacks(&local, vehicle, opts)?;
    let mut track_opts = TrackOptions::feed_forward();
    track_opts.drive.dt_secs = opts.dt_s;
    let track = crate::control::track_path(
        ctrl,
        vehicle,
        local.start,
        &plan.path,
        &track_opts,
        &mut crate::control::Ideal,
    )?;
    let mut contacts = 0;
    let mut steps = Vec::new();
    let mut driven = 0.0;
    let mut prev: Option<Pose> = None;
    let tagged = track
        .segments
        .iter()
        .enumerate()
        .flat_map(|(k, seg)| seg.steps.iter().map(move |st| (k, st)));
    let contact = ValidityChecker::contact(vehicle, &local.world);
    for (segment, st) in tagged {
        if !contact.is_valid(st.pose) {
            contacts += 1;
        }
        if let Some(q) = prev {
            driven += (st.pose.position() - q.position()).length();
        }
        prev = Some(st.pose);
        steps.push(SimStep {
            t: st.t,
            x: st.pose.x,
            y: st.pose.y,
            theta: st.pose.theta,
            phi: st.phi_rad,
            v: st.v_mps,
            gear: st.gear,
            plan: 0,
            segment,
            d_e: st.d_e_m,
            u1: st.u1_rad,
            u2: st.u2_rad,
        });
    }
    let end = track.final_pose;
    let err_m = (end.position() - local.goal.position()).length();
    let err_deg = heading_error(end.theta, local.goal.theta).to_degrees();
    let within = Tolerance::at_space().contains(err_m, err_deg.to_radians());
    let (outcome, reason) = if contacts > 0 {
        (
            Outcome::Failed,
            format!("{contacts} steps touched an obstacle"),
        )
    } else if !within {
        (
            Outcome::Failed,
            format!("stopped {err_m:.3} m, {err_deg:.2} deg from the goal"),
        )
    } else {
        (Outcome::Parked, String::new())
    };
    let t_end = steps.last().map_or(0.0, |s| s.t);
    let record = RunRecord {
        scenario: case.name.clone(),
        outcome,
        reason: reason.clone(),
        space: Some("goal".into()),
        replans: 0,
        gear_changes: plan.path.gear_changes(),
        length_m: driven,
        collisions: contacts,
        final_error_m: err_m,
        final_error_deg: err_deg,
        events: vec![EventRecord {
            t: t_end,
            kind: if outcome == Outcome::Parked {
                "parked".into()
            } else {
                "failed".into()
            },
            detail: if reason.is_empty() {
                "within 0.1 m and 2 deg of the goal".into()
            } else {
                reason
            },
        }],
        vehicle: VehicleRecord {
            length: vehicle.length,
            width: vehicle.width,
            wheelbase: vehicle.wheelbase,
            front_overhang: vehicle.front_overhang,
            rear_overhang: vehicle.rear_overhang,
            phi_max_deg: vehicle.phi_max_rad.to_degrees(),
        },
        world: WorldRecord {
            obstacles: local
                .world
                .obstacles
                .iter()
                .map(|o| o.polygon.vertices().iter().map(|v| [v.x, v.y]).collect())
                .collect(),
        },
        spaces: vec![SpaceRecord {
            id: "goal".into(),
            corners: vehicle
                .corners(local.goal)
                .iter()
                .map(|c| [c.x, c.y])
                .collect(),
            occupied: false,
            occupied_at_s: None,
        }],
        plans: vec![PlanRecord {
            t: 0.0,
            space: "goal".into(),
            route: vec!["hybrid A*".into()],
            length_m: plan.path.length_m(),
            gear_changes: plan.path.gear_changes(),
            steer_sum_rad: plan.path.steer_sum_rad(vehicle, 0.1),
            fitness: plan.stats.cost,
            segments: SegmentRecord::from_path(&plan.path, 5),
            history: Vec::new(),
            plan_ms: plan.stats.elapsed_ms,
        }],
        markings: Vec::new(),
        steps,
        wall_ms: t0.elapsed().as_secs_f64() * 1e3,
    };
    Ok(Solved {
        local,
        plan,
        track,
        contacts,
        margins,
        failed_attempts,
        record,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> TpcapErrorKind {
        match parse("t.csv", text) {
            Err(e) => e.kind,
            Ok(c) => panic!("parsed {c:?}"),
        }
    }

    #[test]
    fn multi_line_crlf_and_trailing_commas_are_accepted() {
        let c = parse("t.csv", "1,2,3,\r\n4,5,6\r\n0\r\n").expect("valid");
        assert_eq!(c.start, Pose::new(1.0, 2.0, 3.0));
        assert_eq!(c.goal, Pose::new(4.0, 5.0, 6.0));
        assert!(c.obstacles.is_empty());
    }

    #[test]
    fn errors_name_token_and_line() {
        assert_eq!(
            err("1,2,3\n4,x,6,0"),
            TpcapErrorKind::NotANumber {
                at: Position { token: 5, line: 2 },
                text: "x".into()
            }
        );
        assert!(matches!(
            err("1,2,3,4,5,NaN,0"),
            TpcapErrorKind::NonFinite {
                at: Position { token: 6, line: 1 },
                ..
            }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,-1"),
            TpcapErrorKind::BadCount {
                at: Position { token: 7, .. },
                ..
            }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,1e12"),
            TpcapErrorKind::BadCount { .. }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,1,2.5"),
            TpcapErrorKind::BadCount {
                at: Position { token: 8, .. },
                ..
            }
        ));
        assert!(matches!(
            err("1,2,3,4,5,6,1,3,0,0,1,0,0,1,9\n"),
            TpcapErrorKind::TrailingJunk {
                at: Position { token: 15, line: 1 },
                extra: 1
            }
        ));
        assert!(matches!(
            err("1,2,3,,5,6,0"),
            TpcapErrorKind::EmptyField {
                at: Position { token: 4, line: 1 }
            }
        ));
        assert!(matches!(
            err("1,2,3"),
            TpcapErrorKind::TooFewNumbers {
                got: 3,
                needed: 7,
                ..
            }
        ));
    }

    #[test]
    fn a_bow_tie_with_zero_area_becomes_its_hull() {
        // (0,0) (2,2) (2,0) (0,2): two triangles of opposite winding, signed area 0.
        let c = parse("t.csv", "10,10,0, 10,10,0, 1, 4, 0,0, 2,2, 2,0, 0,2").expect("valid");
        let l = c.local(&tpcap_vehicle(), 1.0).expect("local");
        assert_eq!(l.thickened.len(), 1);
        let p = &l.world.obstacles[0].polygon;
        assert!((p.area() - 4.0).abs() < 1e-12);
        assert_eq!(p.vertices().len(), 4);
    }

    #[test]
    fn a_collinear_outline_becomes_a_thin_rectangle() {
        let c = parse("t.csv", "0,0,0, 0,0,0, 1, 3, 5,5, 6,5, 7,5").expect("valid");
        let l = c.local(&tpcap_vehicle(), 1.0).expect("local");
        assert_eq!(l.thickened.len(), 1);
        let p = &l.world.obstacles[0].polygon;
        assert!((p.area() - 2.01 * THICKENED_WIDTH_M).abs() < 1e-9);
    }
}
