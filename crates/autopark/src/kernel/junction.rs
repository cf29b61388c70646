//! Turns at the junctions of a garage's aisles: which cell of one aisle a car can leave
//! by a forward turn ([`Fillet`]) into which cell of another (docs/design.md §4.6.8).
//!
//! Two aisles meet where their centrelines cross within both bands (each stretched by
//! the other's half width, as an aisle ends at the edge of the one it meets). A turn
//! leaves a cell before the crossing and enters a cell after it: per leaving cell and
//! per row of the aisle entered, the first cell whose fillet fits within the smallest
//! turning radius and whose swept footprint keeps every margin. Cars enter an aisle
//! heading along it, as every cell pose does.

use super::aisle::{AisleGrid, WAYPOINT_SPREAD};
use super::aisle_network::AisleNetwork;
use super::lot_move::{LotMove, MoveKind, Node, Shape, SPACING_M};
use crate::collision::World;
use crate::manoeuvre::fillet::{Fillet, MIN_TURN_RAD, PREFERRED_RADIUS_FACTOR};
use crate::model::angle::wrap_pi;
use crate::model::path::Gear;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use glam::DVec2;
use rayon::prelude::*;

/// How far past an aisle's ends (beyond the other's half width) a crossing still counts
/// as a junction, metres.
const JUNCTION_SLACK_M: f64 = 1.0;
/// Columns before the crossing, beyond a turn's tangent, whose cells may start a turn.
const LEAD_COLUMNS: f64 = 2.0;

/// The point where the centrelines of `a` and `b` cross, in `a`'s and `b`'s frames'
/// along-aisle coordinate, if they cross within both (stretched by the other's half
/// width and [`JUNCTION_SLACK_M`]).
fn crossing(a: &AisleGrid, b: &AisleGrid) -> Option<(f64, f64)> {
    let turn = wrap_pi(b.frame.theta - a.frame.theta);
    if turn.abs() < MIN_TURN_RAD || (std::f64::consts::PI - turn.abs()) < MIN_TURN_RAD {
        return None;
    }
    let centre = |g: &AisleGrid| Pose::new(0.0, 0.5 * g.width_m, 0.0).to_world(&g.frame);
    let (pa, pb) = (centre(a), centre(b));
    let (ha, hb) = (pa.heading(), pb.heading());
    let d = pb.position() - pa.position();
    let det = ha.perp_dot(hb);
    let ua = d.perp_dot(hb) / det;
    let ub = -ha.perp_dot(d) / det;
    let within = |u: f64, g: &AisleGrid, other: &AisleGrid| {
        let s = 0.5 * other.width_m + JUNCTION_SLACK_M;
        (-s..=g.length_m + s).contains(&u)
    };
    (ua.is_finite() && within(ua, a, b) && within(ub, b, a)).then_some((ua, ub))
}

/// Every feasible turn between two aisles of `grid`, by leaving cell.
pub fn turns(scenario: &Scenario, world: &World, grid: &AisleNetwork, pad: f64) -> Vec<LotMove> {
    let r_min = 1.0 / scenario.vehicle.kappa_max();
    let n = grid.aisles.len();
    let pairs: Vec<(usize, usize, f64, f64)> = (0..n)
        .flat_map(|a| (0..n).map(move |b| (a, b)))
        .filter(|(a, b)| a != b)
        .filter_map(|(a, b)| {
            let (ga, gb) = (grid.aisles.get(a)?, grid.aisles.get(b)?);
            crossing(ga, gb).map(|(ua, ub)| (a, b, ua, ub))
        })
        .collect();
    pairs
        .par_iter()
        .flat_map_iter(|&(a, b, ua, ub)| {
            junction_turns(scenario, world, grid, (a, ua), (b, ub), r_min, pad)
        })
        .collect()
}

/// The turns from aisle `a` into aisle `b`, whose centrelines cross at `ua` along `a`
/// and `ub` along `b`.
fn junction_turns(
    scenario: &Scenario,
    world: &World,
    grid: &AisleNetwork,
    (a, ua): (usize, f64),
    (b, ub): (usize, f64),
    r_min: f64,
    pad: f64,
) -> Vec<LotMove> {
    let (Some(ga), Some(gb)) = (grid.aisles.get(a), grid.aisles.get(b)) else {
        return Vec::new();
    };
    let turn = wrap_pi(gb.frame.theta - ga.frame.theta).abs();
    let tangent = PREFERRED_RADIUS_FACTOR * r_min * (0.5 * turn).tan();
    let along = |g: &AisleGrid, p: Pose| {
        let c = g.footprint_centre(p);
        Pose::new(c.x, c.y, 0.0).to_local(&g.frame).position().x
    };
    let reach_a = tangent + LEAD_COLUMNS * ga.col_length_m + 0.5 * gb.width_m;
    let reach_b = tangent + LEAD_COLUMNS * gb.col_length_m + 0.5 * ga.width_m;
    let leaving: Vec<usize> = grid
        .cells_of(a)
        .filter(|&i| {
            grid.cells
                .get(i)
                .is_some_and(|c| (0.0..=reach_a).contains(&(ua - along(ga, c.pose))))
        })
        .collect();
    let mut entering: Vec<usize> = grid
        .cells_of(b)
        .filter(|&j| {
            grid.cells
                .get(j)
                .is_some_and(|c| (0.0..=reach_b).contains(&(along(gb, c.pose) - ub)))
        })
        .collect();
    entering.sort_by_key(|&j| grid.cells.get(j).map(|c| (c.row, c.col)));
    let mut out = Vec::new();
    for i in leaving {
        let Some(from) = grid.cells.get(i) else {
            continue;
        };
        for row in 1..=super::aisle::ROWS {
            // The first cell of the row (nearest the crossing) the turn reaches cleanly.
            let found = entering
                .iter()
                .filter_map(|&j| grid.cells.get(j).map(|c| (j, c)))
                .filter(|(_, c)| c.row == row)
                .find_map(|(j, to)| {
                    let f = Fillet::between(from.pose, to.pose, r_min)?;
                    // The optimiser moves each waypoint within its cell (along and
                    // across, `WAYPOINT_SPREAD` of the half cell); the straight runs
                    // leave room for that, so the turn it rebuilds still fits.
                    let spread = |along: &AisleGrid, across: &AisleGrid| {
                        0.5 * WAYPOINT_SPREAD * (along.col_length_m + across.row_width_m)
                    };
                    if f.lead_m < spread(ga, gb) || f.tail_m < spread(gb, ga) {
                        return None;
                    }
                    let mv = LotMove {
                        kind: MoveKind::Turn,
                        gear: Gear::Forward,
                        from: Node::Cell(i),
                        to: Node::Cell(j),
                        start: from.pose,
                        end: to.pose,
                        shape: Shape::Fillet(f),
                    };
                    clear(scenario, world, &mv, pad).then_some(mv)
                });
            out.extend(found);
        }
    }
    out
}

/// Whether the turn's swept footprint keeps every margin in the world near it.
fn clear(scenario: &Scenario, world: &World, mv: &LotMove, pad: f64) -> bool {
    let Some(seg) = mv.segment(SPACING_M) else {
        return false;
    };
    let (lo, hi) = seg.points.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p.pose.position()), hi.max(p.pose.position())),
    );
    let near = world.near(lo, hi, pad);
    scenario.checker(&near).check_segment(&seg, 0).is_ok()
}
