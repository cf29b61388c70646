//! Routes: what the decision kernel offers the optimiser (the aisle regions to cross to a
//! space, or a fixed lead planned by hybrid A*), and the [`RouteSource`] trait through which
//! the planner asks for them. It sits below both the kernel and the simulator, so that
//! neither depends on the other.

use crate::collision::{Margins, World};
use crate::manoeuvre::cache::CacheSource;
use crate::model::path::Path;
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// An aisle region a route passes through: the car crosses it at some point inside.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    /// The region's centre pose (heading along the aisle).
    pub center: Pose,
    /// Half size of the box the GA may move the point in, along and across the heading.
    pub half_extent: DVec2,
}

/// A route to one space, as the optimiser needs it: the regions to cross, in order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RouteSpec {
    /// Target space id.
    pub space: String,
    /// The kernel's transition names, for reports.
    pub transitions: Vec<String>,
    /// Regions crossed between the start and the ready-for-parking region.
    pub waypoints: Vec<Waypoint>,
    /// A fixed path from the start, planned outside the paper's pieces (the kernel's
    /// `connect_k`, hybrid A*): when present, the waypoints and the GA's
    /// ready-for-parking point are not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead: Option<Lead>,
}

/// A route's fixed first part (see [`RouteSpec::lead`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lead {
    /// From the start pose to a ready-for-parking pose, or to the goal.
    pub path: Path,
    /// The space's manoeuvre from where `path` ends, or `None` when `path` ends parked.
    pub manoeuvre: Option<Path>,
    /// Margins the lead was planned with when smaller than the optimiser's (a start
    /// already closer than those to something); the whole route is checked with them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margins: Option<Margins>,
}

impl Lead {
    /// The whole path: the lead, then the manoeuvre, runs of one gear merged.
    pub fn full_path(&self) -> Path {
        let mut p = self.path.clone();
        if let Some(m) = &self.manoeuvre {
            p.extend(m.clone());
        }
        crate::manoeuvre::arcs::merge_runs(p)
    }
}

/// Which free spaces [`RouteSource::connect_routes`] searches connections to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ConnectScope {
    /// The free spaces the paper's routes do not reach.
    Unreachable,
    /// Any free space (the paper's routes gave no feasible plan).
    All,
}

/// Where routes come from: the decision kernel (or a stand-in for tests).
pub trait RouteSource {
    /// Routes from `pose` to every free space, given which spaces are occupied.
    fn routes(
        &mut self,
        scenario: &Scenario,
        pose: Pose,
        occupied: &BTreeMap<String, bool>,
    ) -> Vec<RouteSpec>;
    /// Routes through free-space connections (the kernel's `connect_k`): for the free
    /// spaces the last [`routes`](Self::routes) could not reach, or, asked for when those
    /// routes give no feasible plan, for any free space. `world` is the world as it
    /// stands, `caches` the spaces' manoeuvres. None by default.
    fn connect_routes(
        &mut self,
        _scenario: &Scenario,
        _world: &World,
        _caches: &dyn CacheSource,
        _pose: Pose,
        _occupied: &BTreeMap<String, bool>,
        _scope: ConnectScope,
    ) -> Vec<RouteSpec> {
        Vec::new()
    }
    /// A cheap fingerprint of what [`marking`](Self::marking) would return for `pose` and
    /// `occupied`: equal fingerprints mean equal markings, so a recorder polling every
    /// step need not build the marking of a large lot each time. `None`: no fingerprint,
    /// build the marking.
    fn marking_fingerprint(&self, _pose: Pose, _occupied: &BTreeMap<String, bool>) -> Option<u64> {
        None
    }
    /// The marking to record: tokens by place name.
    fn marking(
        &self,
        scenario: &Scenario,
        pose: Pose,
        occupied: &BTreeMap<String, bool>,
    ) -> BTreeMap<String, u32>;
}

/// A route source without a kernel: one direct route (no aisle waypoints) to every free
/// space. For tests and for lots too small for a net.
pub struct DirectRoutes;

impl RouteSource for DirectRoutes {
    fn routes(
        &mut self,
        scenario: &Scenario,
        _pose: Pose,
        occupied: &BTreeMap<String, bool>,
    ) -> Vec<RouteSpec> {
        scenario
            .spaces
            .iter()
            .filter(|s| !occupied.get(&s.id).copied().unwrap_or(s.occupied))
            .map(|s| RouteSpec {
                space: s.id.clone(),
                transitions: vec![format!("approach_{}", s.id), format!("park_{}", s.id)],
                waypoints: vec![],
                lead: None,
            })
            .collect()
    }
    fn marking(
        &self,
        scenario: &Scenario,
        _pose: Pose,
        occupied: &BTreeMap<String, bool>,
    ) -> BTreeMap<String, u32> {
        scenario
            .spaces
            .iter()
            .map(|s| {
                (
                    format!("Free_{}", s.id),
                    u32::from(!occupied.get(&s.id).copied().unwrap_or(s.occupied)),
                )
            })
            .collect()
    }
}
