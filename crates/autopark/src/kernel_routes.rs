//! The decision kernel as the simulator's route source: the Petri net's routes, turned into
//! the regions the optimiser places its waypoints in.
//!
//! A kernel route fires moves between aisle cells, then `approach_k` into RFP_k and
//! `park_k`. The optimiser keeps the cells the moves pass through (a point inside each, not
//! its centre: the GA chooses) and chooses its own point inside RFP_k; the space's
//! manoeuvre then takes over.

use crate::kernel::{Kernel, KernelError, LotRoute};
use crate::optimiser::{RouteSpec, Waypoint};
use crate::scenario::Scenario;
use crate::sim::RouteSource;
use crate::vehicle::Pose;
use glam::DVec2;
use std::collections::{BTreeMap, BTreeSet};

/// Fraction of a cell's half size a waypoint may move from the centre.
const WAYPOINT_SPREAD: f64 = 0.6;

/// The lot's Petri net kernel, kept in step with the run's occupancy.
pub struct KernelRoutes {
    kernel: Kernel,
    applied: BTreeSet<String>,
    half: DVec2,
}

impl KernelRoutes {
    /// Builds the lot net of a scenario.
    pub fn new(scenario: &Scenario) -> Result<KernelRoutes, KernelError> {
        let kernel = Kernel::new(scenario)?;
        let g = kernel.lot().grid();
        let half = DVec2::new(0.5 * g.col_length_m, 0.5 * g.row_width_m) * WAYPOINT_SPREAD;
        let applied = scenario
            .spaces
            .iter()
            .filter(|s| s.occupied)
            .map(|s| s.id.clone())
            .collect();
        Ok(KernelRoutes {
            kernel,
            applied,
            half,
        })
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// One kernel route as the optimiser's route: the cells between the car's cell and
    /// RFP_k.
    pub fn to_spec(&self, r: &LotRoute) -> RouteSpec {
        let n = r.waypoints.len();
        let cells: Vec<Waypoint> = if n >= 3 {
            r.waypoints[1..n - 2]
                .iter()
                .map(|p| Waypoint {
                    center: *p,
                    half_extent: self.half,
                })
                .collect()
        } else {
            Vec::new()
        };
        RouteSpec {
            space: r.space.clone(),
            transitions: r.transitions.clone(),
            waypoints: cells,
        }
    }
}

impl RouteSource for KernelRoutes {
    fn routes(
        &mut self,
        _scenario: &Scenario,
        pose: Pose,
        occupied: &BTreeMap<String, bool>,
    ) -> Vec<RouteSpec> {
        for (id, occ) in occupied {
            if *occ && !self.applied.contains(id) && self.kernel.occupy(id).is_ok() {
                self.applied.insert(id.clone());
            }
        }
        match self.kernel.routes_from(pose) {
            Ok(set) => set
                .all_routes()
                .into_iter()
                .map(|r| self.to_spec(r))
                .collect(),
            Err(_) => Vec::new(),
        }
    }

    /// The kernel's marking, with the car's token in the cell it stands in now (between
    /// re-plans the token follows the car from region to region, as the paper's does),
    /// and every space's Free and PG places.
    fn marking(
        &self,
        _scenario: &Scenario,
        pose: Pose,
        _occupied: &BTreeMap<String, bool>,
    ) -> BTreeMap<String, u32> {
        let lot = self.kernel.lot();
        let net = lot.net();
        let m = self.kernel.marking();
        let here = self.kernel.locate(pose).and_then(|c| lot.cell_place(c));
        net.places()
            .filter_map(|(id, p)| {
                let name = p.id();
                let car_place = lot.cell_of_place(id).is_some() || name.starts_with("RFP_");
                let n = match (car_place, here) {
                    (true, Some(h)) => u32::from(h == id),
                    _ => m.tokens(id),
                };
                (n > 0 || name.starts_with("Free_") || name.starts_with("PG_"))
                    .then(|| (name.to_string(), n))
            })
            .collect()
    }
}
