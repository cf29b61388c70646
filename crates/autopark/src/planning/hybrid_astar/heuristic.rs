//! The obstacle-aware half of hybrid A*'s heuristic: a 2-D Dijkstra distance to the goal
//! on a grid whose obstacles are inflated by the radius of the largest disc about the
//! rear axle that lies in the footprint. A cell it cannot reach cannot hold the rear axle
//! on any feasible path, so the search prunes such cells.

use super::options::MAX_GRID_CELLS;
use super::queue::QItem;
use super::PlanError;
use crate::collision::{Margins, World};
use crate::geometry::segment::point_segment_distance;
use crate::geometry::Polygon;
use crate::model::vehicle::{Pose, Vehicle};
use glam::DVec2;
use std::collections::BinaryHeap;

/// The 2-D grid: cell geometry and the obstacle-aware distance to the goal.
pub(super) struct Grid {
    pub(super) origin: DVec2,
    pub(super) res: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) dist: Vec<f64>,
}

impl Grid {
    pub(super) fn cell(&self, p: DVec2) -> Option<(usize, usize)> {
        let q = (p - self.origin) / self.res;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (ix, iy) = (q.x as usize, q.y as usize);
        (ix < self.nx && iy < self.ny).then_some((ix, iy))
    }
    pub(super) fn centre(&self, ix: usize, iy: usize) -> DVec2 {
        self.origin + DVec2::new(ix as f64 + 0.5, iy as f64 + 0.5) * self.res
    }
    pub(super) fn dist_at(&self, p: DVec2) -> f64 {
        self.cell(p)
            .and_then(|(ix, iy)| self.dist.get(iy * self.nx + ix).copied())
            .unwrap_or(f64::INFINITY)
    }
}

/// Radius of the largest disc about the rear axle that lies inside the footprint: a
/// rear axle closer than this (plus the margin) to an obstacle is infeasible.
pub(super) fn inner_radius(v: &Vehicle) -> f64 {
    (0.5 * v.width)
        .min(v.rear_overhang)
        .min(v.wheelbase + v.front_overhang)
}

/// The search area: the boundary's box, or the box of everything grown by a margin.
pub(super) fn search_area(world: &World, start: Pose, goal: Pose, margin: f64) -> (DVec2, DVec2) {
    if let Some(b) = &world.boundary {
        return (b.aabb_min(), b.aabb_max());
    }
    let mut lo = start.position().min(goal.position());
    let mut hi = start.position().max(goal.position());
    for ob in &world.obstacles {
        lo = lo.min(ob.polygon.aabb_min());
        hi = hi.max(ob.polygon.aabb_max());
    }
    (lo - DVec2::splat(margin), hi + DVec2::splat(margin))
}

fn polygon_distance(p: DVec2, poly: &Polygon) -> f64 {
    if poly.contains(p) {
        return 0.0;
    }
    poly.edges().fold(f64::INFINITY, |m, (a, b)| {
        m.min(point_segment_distance(p, a, b))
    })
}

#[allow(clippy::too_many_arguments)]
pub(super) fn build_grid(
    world: &World,
    vehicle: &Vehicle,
    margins: &Margins,
    lo: DVec2,
    hi: DVec2,
    res: f64,
    goal: DVec2,
) -> Result<Grid, PlanError> {
    let span = (hi - lo) / res;
    let (nxf, nyf) = (span.x.ceil().max(1.0), span.y.ceil().max(1.0));
    if !(nxf * nyf).is_finite() || nxf * nyf > MAX_GRID_CELLS as f64 {
        return Err(PlanError::GridTooLarge {
            nx: nxf.min(usize::MAX as f64) as usize,
            ny: nyf.min(usize::MAX as f64) as usize,
        });
    }
    let (nx, ny) = (nxf as usize, nyf as usize);
    let mut grid = Grid {
        origin: lo,
        res,
        nx,
        ny,
        dist: vec![f64::INFINITY; nx * ny],
    };
    // A cell is blocked when no point of it can hold the rear axle: its centre is closer
    // than the inner radius plus the margin, less half the cell diagonal.
    let slack = 0.5 * res * std::f64::consts::SQRT_2;
    let r_in = inner_radius(vehicle);
    let mut blocked = vec![false; nx * ny];
    for ob in &world.obstacles {
        let reach = r_in + margins.for_kind(ob.kind) - slack;
        if reach <= 0.0 {
            continue;
        }
        let (a, b) = (ob.polygon.aabb_min(), ob.polygon.aabb_max());
        let c0 = ((a.x - reach - lo.x) / res).floor().max(0.0) as usize;
        let r0 = ((a.y - reach - lo.y) / res).floor().max(0.0) as usize;
        let c1 = (((b.x + reach - lo.x) / res).ceil().max(0.0) as usize).min(nx);
        let r1 = (((b.y + reach - lo.y) / res).ceil().max(0.0) as usize).min(ny);
        for iy in r0..r1 {
            for ix in c0..c1 {
                if polygon_distance(grid.centre(ix, iy), &ob.polygon) < reach {
                    if let Some(bl) = blocked.get_mut(iy * nx + ix) {
                        *bl = true;
                    }
                }
            }
        }
    }
    if let Some(bound) = &world.boundary {
        let reach = r_in + margins.wall_m - slack;
        for iy in 0..ny {
            for ix in 0..nx {
                let c = grid.centre(ix, iy);
                let out = !bound.contains(c)
                    || bound
                        .edges()
                        .any(|(a, b)| point_segment_distance(c, a, b) < reach);
                if out {
                    if let Some(bl) = blocked.get_mut(iy * nx + ix) {
                        *bl = true;
                    }
                }
            }
        }
    }
    let Some((gx, gy)) = grid.cell(goal) else {
        return Err(PlanError::OutsideArea { which: "goal" });
    };
    // The goal cell is the source even if the inflation covers it: the goal footprint
    // has been checked exactly.
    let src = gy * nx + gx;
    if let Some(b) = blocked.get_mut(src) {
        *b = false;
    }
    // The cell index is the tie-break (`seq`): the same order as before, by distance
    // then index.
    let item = |d: f64, i: usize| QItem {
        f: d,
        seq: i as u64,
        node: i,
    };
    let mut heap = BinaryHeap::new();
    let d0 = (goal - grid.centre(gx, gy)).length();
    if let Some(d) = grid.dist.get_mut(src) {
        *d = d0;
    }
    heap.push(item(grid.dist.get(src).copied().unwrap_or(0.0), src));
    let diag = res * std::f64::consts::SQRT_2;
    let moves: [(i64, i64, f64); 8] = [
        (1, 0, res),
        (-1, 0, res),
        (0, 1, res),
        (0, -1, res),
        (1, 1, diag),
        (1, -1, diag),
        (-1, 1, diag),
        (-1, -1, diag),
    ];
    while let Some(QItem { f: d, node: i, .. }) = heap.pop() {
        if grid.dist.get(i).is_some_and(|&di| d > di) {
            continue;
        }
        let (ix, iy) = ((i % nx) as i64, (i / nx) as i64);
        for (dx, dy, c) in moves {
            let (jx, jy) = (ix + dx, iy + dy);
            if jx < 0 || jy < 0 || jx >= nx as i64 || jy >= ny as i64 {
                continue;
            }
            let j = jy as usize * nx + jx as usize;
            if blocked.get(j).copied().unwrap_or(true) {
                continue;
            }
            let nd = d + c;
            if let Some(dj) = grid.dist.get_mut(j) {
                if nd < *dj {
                    *dj = nd;
                    heap.push(item(nd, j));
                }
            }
        }
    }
    Ok(grid)
}
