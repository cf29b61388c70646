//! The lot-wide Petri net (docs/design.md §4.6.3): one place per free cell of the aisle, and per
//! space k a ready-for-parking place `RFP_k`, a parked place `PG_k` and a resource
//! place `Free_k` holding one token while the space is free.
//!
//! Transitions are the feasible manoeuvres of [`LotGeometry`]: `T1..T6` between
//! cells, approaches from a cell into `RFP_k`, and `park_k` (`RFP_k + Free_k ->
//! PG_k`). The engine stays general: what a transition means for the car (its kind,
//! gear, places and geometry) lives in a side table here, indexed like the net's
//! transitions.

use super::aisle::AisleError;
use super::aisle_network::AisleNetwork;
use super::connection::{sanitise, ConnectEnd, Connection};
use super::lot_geometry::{LotGeometry, LotMove, MoveKind, Node, Shape};
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use petri::{Marking, Net, NetError, PlaceId, TransitionId};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a lot net could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LotError {
    /// The aisle could not be cut into cells.
    #[error(transparent)]
    Aisle(#[from] AisleError),
    /// The engine refused a node or arc, e.g. two spaces whose ids sanitise to the
    /// same place id.
    #[error("building the lot net: {0}")]
    Net(#[from] NetError),
}

/// A transition of the lot net with what it means for the car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LotTransition {
    /// The transition in [`LotNet::net`].
    pub transition: TransitionId,
    /// Its id in the net (and in PNML / DOT).
    pub id: String,
    /// Input place (the car's place before).
    pub from: PlaceId,
    /// Output place (the car's place after).
    pub to: PlaceId,
    /// Kind, gear, nodes and geometry.
    pub step: LotMove,
}

/// The places of one space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpacePlaces {
    /// The space's id in the scenario.
    pub id: String,
    /// `RFP_k`: the car in the space's ready-for-parking region.
    pub ready: PlaceId,
    /// `PG_k`: the car parked in the space.
    pub parked: PlaceId,
    /// `Free_k`: one token while the space is free.
    pub free: PlaceId,
    /// `park_k`.
    pub park: TransitionId,
    /// Why no approach leads to `RFP_k`, if the geometry skipped the space.
    pub skipped: Option<String>,
}

/// The lot net, its side table and the geometry it was built from.
#[derive(Debug, Clone)]
pub struct LotNet {
    net: Net,
    geometry: LotGeometry,
    cells: Vec<PlaceId>,
    spaces: Vec<SpacePlaces>,
    transitions: Vec<LotTransition>,
    /// The `Off` place, in a net built by [`with_connections`](LotNet::with_connections)
    /// for a car off the aisle.
    off: Option<PlaceId>,
}

impl LotNet {
    /// Geometry and net for a scenario, with its manoeuvre family. M0 puts the car
    /// in the cell of the scenario's start and a `Free` token in every free space.
    ///
    /// ```no_run
    /// use autopark::kernel::LotNet;
    /// use autopark::io::scenario_toml;
    /// let text = std::fs::read_to_string("scenarios/paper-lot.toml")?;
    /// let scenario = scenario_toml::parse(&text, "scenarios/paper-lot.toml")?;
    /// let lot = LotNet::build(&scenario)?;
    /// let g = lot.net().reachability(&lot.net().initial_marking(), 10_000)?;
    /// assert!(g.is_complete());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn build(scenario: &Scenario) -> Result<LotNet, LotError> {
        let geometry = LotGeometry::compute(scenario)?;
        let mut lot = LotNet::from_geometry(geometry)?;
        lot.set_car(scenario.start)?;
        Ok(lot)
    }

    /// The net of precomputed geometry (no geometry is checked here). M0 has the
    /// `Free` tokens of the scenario's free spaces and no car: see
    /// [`set_car`](Self::set_car).
    pub fn from_geometry(geometry: LotGeometry) -> Result<LotNet, LotError> {
        let mut net = Net::new();
        net.set_id("lot_net");
        net.set_name(Some(format!(
            "Lot net: {} aisle cells, {} spaces (Lee, Lin & Shiu 2009, §3.2)",
            geometry.grid.cells.len(),
            geometry.spaces.len()
        )));
        let mut cells = Vec::with_capacity(geometry.grid.cells.len());
        for c in &geometry.grid.cells {
            let p = net.add_place(&c.label(), 0)?;
            net.set_place_capacity(p, Some(1))?;
            cells.push(p);
        }
        let mut spaces = Vec::with_capacity(geometry.spaces.len());
        let mut parks = Vec::with_capacity(geometry.spaces.len());
        for s in &geometry.spaces {
            let id = sanitise(&s.id);
            let ready = net.add_place(&format!("RFP_{id}"), 0)?;
            net.set_place_capacity(ready, Some(1))?;
            let parked = net.add_place(&format!("PG_{id}"), 0)?;
            let free = net.add_place(&format!("Free_{id}"), u32::from(!s.occupied))?;
            net.set_place_capacity(free, Some(1))?;
            parks.push((ready, parked, free));
        }

        let mut transitions = Vec::new();
        let place_of = |node: Node, parks: &[(PlaceId, PlaceId, PlaceId)]| match node {
            Node::Cell(i) => cells.get(i).copied(),
            Node::Ready(k) => parks.get(k).map(|p| p.0),
            Node::Parked(k) => parks.get(k).map(|p| p.1),
            Node::Off => None,
        };
        let label_of = |node: Node, net: &Net, parks: &[(PlaceId, PlaceId, PlaceId)]| {
            place_of(node, parks)
                .and_then(|p| net.place(p))
                .map(|p| p.id().to_string())
                .unwrap_or_default()
        };
        for step in geometry.moves.iter().chain(&geometry.approaches) {
            let (Some(from), Some(to)) = (place_of(step.from, &parks), place_of(step.to, &parks))
            else {
                continue;
            };
            let id = format!(
                "{}_{}_{}",
                step.kind.label(),
                label_of(step.from, &net, &parks),
                label_of(step.to, &net, &parks)
            );
            let t = net.add_transition(&id)?;
            net.add_arc_in(from, t, 1)?;
            net.add_arc_out(t, to, 1)?;
            transitions.push(LotTransition {
                transition: t,
                id,
                from,
                to,
                step: *step,
            });
        }
        for (k, (s, step)) in geometry.spaces.iter().zip(&geometry.parks).enumerate() {
            let Some(&(ready, parked, free)) = parks.get(k) else {
                continue;
            };
            let id = format!("park_{}", sanitise(&s.id));
            let t = net.add_transition(&id)?;
            net.add_arc_in(ready, t, 1)?;
            net.add_arc_in(free, t, 1)?;
            net.add_arc_out(t, parked, 1)?;
            transitions.push(LotTransition {
                transition: t,
                id,
                from: ready,
                to: parked,
                step: *step,
            });
            spaces.push(SpacePlaces {
                id: s.id.clone(),
                ready,
                parked,
                free,
                park: t,
                skipped: s.skipped.clone(),
            });
        }
        Ok(LotNet {
            net,
            geometry,
            cells,
            spaces,
            transitions,
            off: None,
        })
    }

    /// This net with free-space connections added as `connect_k` transitions, from the
    /// car's cell (`from = Some(cell)`) or from a new place `Off` (`None`: the car is
    /// where no aisle move starts). A connection ending in PG_k also takes `Free_k`, as
    /// `park_k` does, so it is disabled once the space is taken. Connections to spaces
    /// the lot does not have are skipped. The base net is unchanged.
    pub fn with_connections(
        &self,
        from: Option<usize>,
        connections: &[Connection],
    ) -> Result<LotNet, LotError> {
        let mut lot = self.clone();
        let (from_place, from_node) = match from {
            Some(cell) => match lot.cells.get(cell) {
                Some(&p) => (p, Node::Cell(cell)),
                None => return Ok(lot),
            },
            None => {
                let p = match lot.off {
                    Some(p) => p,
                    None => {
                        let p = lot.net.add_place("Off", 0)?;
                        lot.net.set_place_capacity(p, Some(1))?;
                        lot.off = Some(p);
                        p
                    }
                };
                (p, Node::Off)
            }
        };
        for c in connections {
            let Some(k) = lot.space_index(&c.space) else {
                continue;
            };
            let Some(sp) = lot.spaces.get(k).cloned() else {
                continue;
            };
            let (Some(start), Some(end)) = (c.path.start(), c.path.end()) else {
                continue;
            };
            let id = c.transition_id();
            let t = lot.net.add_transition(&id)?;
            lot.net.add_arc_in(from_place, t, 1)?;
            let (to, to_node) = match c.end {
                ConnectEnd::Ready => (sp.ready, Node::Ready(k)),
                ConnectEnd::Parked => {
                    lot.net.add_arc_in(sp.free, t, 1)?;
                    (sp.parked, Node::Parked(k))
                }
            };
            lot.net.add_arc_out(t, to, 1)?;
            lot.transitions.push(LotTransition {
                transition: t,
                id,
                from: from_place,
                to,
                step: LotMove {
                    kind: MoveKind::Connect,
                    gear: c.first_gear(),
                    from: from_node,
                    to: to_node,
                    start,
                    end,
                    shape: Shape::Planned,
                },
            });
        }
        Ok(lot)
    }

    /// The `Off` place, if this net has one.
    pub fn off_place(&self) -> Option<PlaceId> {
        self.off
    }

    /// A marking with the car in `Off` (see [`with_connections`](Self::with_connections))
    /// and a `Free` token in each space for which `free` says so; `None` when the net
    /// has no `Off` place.
    pub fn marking_off(&self, free: impl Fn(usize) -> bool) -> Option<Marking> {
        let off = self.off?;
        let mut m = Marking::zeros(self.net.place_count());
        let _ = m.set(off, 1);
        for (k, s) in self.spaces.iter().enumerate() {
            let _ = m.set(s.free, u32::from(free(k)));
        }
        Some(m)
    }

    /// Puts the car (in M0) in the cell that holds `pose`, and returns that cell's
    /// index. Any car token elsewhere in M0 is removed.
    pub fn set_car(&mut self, pose: Pose) -> Result<usize, LotError> {
        let cell = self
            .geometry
            .grid
            .locate(pose)
            .ok_or(AisleError::NoFreeCell {
                rows: super::aisle::ROWS,
                cols: self.geometry.grid.first().map_or(0, |g| g.cols),
            })?;
        let car_places: Vec<PlaceId> = self
            .cells
            .iter()
            .copied()
            .chain(self.spaces.iter().flat_map(|s| [s.ready, s.parked]))
            .chain(self.off)
            .collect();
        for p in car_places {
            self.net.set_initial_tokens(p, 0)?;
        }
        if let Some(&p) = self.cells.get(cell) {
            self.net.set_initial_tokens(p, 1)?;
        }
        Ok(cell)
    }

    /// The place/transition net (M0 as set by [`build`](Self::build) or
    /// [`set_car`](Self::set_car)).
    pub fn net(&self) -> &Net {
        &self.net
    }

    /// The geometry the net was built from.
    pub fn geometry(&self) -> &LotGeometry {
        &self.geometry
    }

    /// The aisles and their cells.
    pub fn grid(&self) -> &AisleNetwork {
        &self.geometry.grid
    }

    /// The place of cell `index` (into [`AisleNetwork::cells`]).
    pub fn cell_place(&self, index: usize) -> Option<PlaceId> {
        self.cells.get(index).copied()
    }

    /// The cell a place stands for, if it is a cell place.
    pub fn cell_of_place(&self, place: PlaceId) -> Option<usize> {
        // The cells are the net's first places, in order (`from_geometry`).
        match self.cells.get(place.index()) {
            Some(&p) if p == place => Some(place.index()),
            _ => self.cells.iter().position(|&p| p == place),
        }
    }

    /// Spaces in scenario order, with their places.
    pub fn spaces(&self) -> &[SpacePlaces] {
        &self.spaces
    }

    /// Index of the space with this id.
    pub fn space_index(&self, id: &str) -> Option<usize> {
        self.spaces.iter().position(|s| s.id == id)
    }

    /// The side table, in the net's transition order.
    pub fn transitions(&self) -> &[LotTransition] {
        &self.transitions
    }

    /// What a transition means for the car.
    pub fn transition(&self, t: TransitionId) -> Option<&LotTransition> {
        self.transitions
            .get(t.index())
            .filter(|lt| lt.transition == t)
            .or_else(|| self.transitions.iter().find(|lt| lt.transition == t))
    }

    /// Number of transitions of each kind: cell moves (a junction's turns among them),
    /// approaches, parks (connections are not counted).
    pub fn transition_counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for t in &self.transitions {
            match t.step.kind {
                MoveKind::Move(_) | MoveKind::Turn => c.0 += 1,
                MoveKind::Approach(_) => c.1 += 1,
                MoveKind::Park => c.2 += 1,
                MoveKind::Connect => {}
            }
        }
        c
    }

    /// A marking with the car in cell `cell` and a `Free` token in each space for
    /// which `free` says so.
    pub fn marking(&self, cell: usize, free: impl Fn(usize) -> bool) -> Marking {
        let mut m = Marking::zeros(self.net.place_count());
        if let Some(&p) = self.cells.get(cell) {
            let _ = m.set(p, 1);
        }
        for (k, s) in self.spaces.iter().enumerate() {
            let _ = m.set(s.free, u32::from(free(k)));
        }
        m
    }
}
