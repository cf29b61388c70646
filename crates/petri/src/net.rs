//! The place/transition net itself and its builder API.
//!
//! Nodes are addressed by small copyable ids ([`PlaceId`], [`TransitionId`]) that
//! index dense vectors, so that firing and state-space search never hash strings;
//! the string ids live alongside for lookups, PNML and DOT.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::error::NetError;
use crate::marking::Marking;

/// Handle of a place in the [`Net`] that created it.
///
/// It is an index: a handle from one net used on another net is either rejected
/// (out of range) or silently names another place, so keep handles with their net.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct PlaceId(pub(crate) usize);

impl PlaceId {
    /// Row of this place in the incidence matrices and entry in a [`Marking`].
    pub fn index(self) -> usize {
        self.0
    }
}

/// Handle of a transition in the [`Net`] that created it (see [`PlaceId`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct TransitionId(pub(crate) usize);

impl TransitionId {
    /// Column of this transition in the incidence matrices and entry in a firing vector.
    pub fn index(self) -> usize {
        self.0
    }
}

/// A place: a condition or a resource, holding tokens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    id: String,
    name: Option<String>,
    capacity: Option<u32>,
    initial: u32,
}

impl Place {
    /// Unique id (shared namespace with transitions, as in PNML).
    pub fn id(&self) -> &str {
        &self.id
    }
    /// Human-readable name, if one was given.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    /// Name if given, else the id: what a drawing should show.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.id)
    }
    /// Maximum number of tokens firing may leave here; `None` = unbounded.
    pub fn capacity(&self) -> Option<u32> {
        self.capacity
    }
    /// Tokens in the initial marking M0.
    pub fn initial_tokens(&self) -> u32 {
        self.initial
    }
}

/// A transition: an event that consumes and produces tokens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Transition {
    id: String,
    name: Option<String>,
    pub(crate) pre: Vec<(PlaceId, u32)>,
    pub(crate) post: Vec<(PlaceId, u32)>,
}

impl Transition {
    /// Unique id (shared namespace with places, as in PNML).
    pub fn id(&self) -> &str {
        &self.id
    }
    /// Human-readable name, if one was given.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    /// Name if given, else the id: what a drawing should show.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.id)
    }
    /// Input places with their arc weights (the column of W-), sorted by place.
    pub fn inputs(&self) -> &[(PlaceId, u32)] {
        &self.pre
    }
    /// Output places with their arc weights (the column of W+), sorted by place.
    pub fn outputs(&self) -> &[(PlaceId, u32)] {
        &self.post
    }
}

/// Direction of an [`Arc`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ArcDirection {
    /// Place to transition (an entry of W-).
    Input,
    /// Transition to place (an entry of W+).
    Output,
}

/// One weighted arc, as listed by [`Net::arcs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Arc {
    /// The transition end.
    pub transition: TransitionId,
    /// Input (place to transition) or output (transition to place).
    pub direction: ArcDirection,
    /// The place end.
    pub place: PlaceId,
    /// Tokens moved per firing (>= 1).
    pub weight: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Node {
    Place(usize),
    Transition(usize),
}

/// A place/transition net with weighted arcs, optional place capacities and an
/// initial marking M0.
///
/// ```
/// use petri::Net;
/// let mut net = Net::new();
/// let idle = net.add_place("idle", 1)?;
/// let busy = net.add_place("busy", 0)?;
/// let start = net.add_transition("start")?;
/// net.add_arc_in(idle, start, 1)?;
/// net.add_arc_out(start, busy, 1)?;
/// let m1 = net.fire(&net.initial_marking(), start)?;
/// assert_eq!(m1.tokens(busy), 1);
/// assert_eq!(m1.tokens(idle), 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Net {
    id: String,
    name: Option<String>,
    places: Vec<Place>,
    transitions: Vec<Transition>,
    index: HashMap<String, Node>,
}

impl Default for Net {
    fn default() -> Self {
        Self::new()
    }
}

impl Net {
    /// An empty net with id `"net"` (the id PNML export writes).
    pub fn new() -> Self {
        Net {
            id: "net".to_string(),
            name: None,
            places: Vec::new(),
            transitions: Vec::new(),
            index: HashMap::new(),
        }
    }

    /// The net's own id (PNML `<net id>`).
    pub fn id(&self) -> &str {
        &self.id
    }
    /// Set the net's own id; it does not share the node namespace.
    pub fn set_id(&mut self, id: impl Into<String>) {
        self.id = id.into();
    }
    /// The net's name, if any.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    /// Set or clear the net's name.
    pub fn set_name(&mut self, name: Option<String>) {
        self.name = name;
    }

    fn claim_id(&mut self, id: &str, node: Node) -> Result<(), NetError> {
        if id.is_empty() {
            return Err(NetError::EmptyId);
        }
        if self.index.contains_key(id) {
            return Err(NetError::DuplicateId { id: id.to_string() });
        }
        self.index.insert(id.to_string(), node);
        Ok(())
    }

    /// Add a place holding `initial_tokens` in M0. Ids must be unique across
    /// places and transitions.
    pub fn add_place(&mut self, id: &str, initial_tokens: u32) -> Result<PlaceId, NetError> {
        let index = self.places.len();
        self.claim_id(id, Node::Place(index))?;
        self.places.push(Place {
            id: id.to_string(),
            name: None,
            capacity: None,
            initial: initial_tokens,
        });
        Ok(PlaceId(index))
    }

    /// Add a transition with no arcs yet.
    pub fn add_transition(&mut self, id: &str) -> Result<TransitionId, NetError> {
        let index = self.transitions.len();
        self.claim_id(id, Node::Transition(index))?;
        self.transitions.push(Transition {
            id: id.to_string(),
            name: None,
            pre: Vec::new(),
            post: Vec::new(),
        });
        Ok(TransitionId(index))
    }

    fn check_arc(
        &self,
        place: PlaceId,
        transition: TransitionId,
        weight: u32,
    ) -> Result<(), NetError> {
        let p = self.place_ref(place)?;
        let t = self.transition_ref(transition)?;
        if weight == 0 {
            return Err(NetError::ZeroWeight {
                place: p.id.clone(),
                transition: t.id.clone(),
            });
        }
        Ok(())
    }

    fn insert_arc(list: &mut Vec<(PlaceId, u32)>, place: PlaceId, weight: u32) -> Result<(), ()> {
        match list.binary_search_by_key(&place, |&(p, _)| p) {
            Ok(_) => Err(()),
            Err(pos) => {
                list.insert(pos, (place, weight));
                Ok(())
            }
        }
    }

    fn duplicate_arc(
        &self,
        place: PlaceId,
        transition: TransitionId,
        direction: &'static str,
    ) -> NetError {
        NetError::DuplicateArc {
            place: self
                .places
                .get(place.0)
                .map(|p| p.id.clone())
                .unwrap_or_default(),
            transition: self
                .transitions
                .get(transition.0)
                .map(|t| t.id.clone())
                .unwrap_or_default(),
            direction,
        }
    }

    /// Add an input arc place -> transition of the given weight (entry of W-).
    pub fn add_arc_in(
        &mut self,
        place: PlaceId,
        transition: TransitionId,
        weight: u32,
    ) -> Result<(), NetError> {
        self.check_arc(place, transition, weight)?;
        let t = self
            .transitions
            .get_mut(transition.0)
            .ok_or(NetError::UnknownTransition {
                index: transition.0,
            })?;
        Self::insert_arc(&mut t.pre, place, weight)
            .map_err(|()| self.duplicate_arc(place, transition, "input"))
    }

    /// Add an output arc transition -> place of the given weight (entry of W+).
    pub fn add_arc_out(
        &mut self,
        transition: TransitionId,
        place: PlaceId,
        weight: u32,
    ) -> Result<(), NetError> {
        self.check_arc(place, transition, weight)?;
        let t = self
            .transitions
            .get_mut(transition.0)
            .ok_or(NetError::UnknownTransition {
                index: transition.0,
            })?;
        Self::insert_arc(&mut t.post, place, weight)
            .map_err(|()| self.duplicate_arc(place, transition, "output"))
    }

    fn place_ref(&self, place: PlaceId) -> Result<&Place, NetError> {
        self.places
            .get(place.0)
            .ok_or(NetError::UnknownPlace { index: place.0 })
    }
    fn transition_ref(&self, transition: TransitionId) -> Result<&Transition, NetError> {
        self.transitions
            .get(transition.0)
            .ok_or(NetError::UnknownTransition {
                index: transition.0,
            })
    }

    /// Give a place a display name (PNML `<name>`).
    pub fn set_place_name(
        &mut self,
        place: PlaceId,
        name: impl Into<String>,
    ) -> Result<(), NetError> {
        let p = self
            .places
            .get_mut(place.0)
            .ok_or(NetError::UnknownPlace { index: place.0 })?;
        p.name = Some(name.into());
        Ok(())
    }

    /// Give a transition a display name (PNML `<name>`).
    pub fn set_transition_name(
        &mut self,
        transition: TransitionId,
        name: impl Into<String>,
    ) -> Result<(), NetError> {
        let t = self
            .transitions
            .get_mut(transition.0)
            .ok_or(NetError::UnknownTransition {
                index: transition.0,
            })?;
        t.name = Some(name.into());
        Ok(())
    }

    /// Bound the tokens a place may hold after any firing; `None` removes the bound.
    /// Refused if M0 already exceeds it.
    pub fn set_place_capacity(
        &mut self,
        place: PlaceId,
        capacity: Option<u32>,
    ) -> Result<(), NetError> {
        let p = self
            .places
            .get_mut(place.0)
            .ok_or(NetError::UnknownPlace { index: place.0 })?;
        if let Some(cap) = capacity {
            if p.initial > cap {
                return Err(NetError::InitialExceedsCapacity {
                    place: p.id.clone(),
                    tokens: p.initial,
                    capacity: cap,
                });
            }
        }
        p.capacity = capacity;
        Ok(())
    }

    /// Change a place's tokens in M0 (refused above its capacity).
    pub fn set_initial_tokens(&mut self, place: PlaceId, tokens: u32) -> Result<(), NetError> {
        let p = self
            .places
            .get_mut(place.0)
            .ok_or(NetError::UnknownPlace { index: place.0 })?;
        if let Some(cap) = p.capacity {
            if tokens > cap {
                return Err(NetError::InitialExceedsCapacity {
                    place: p.id.clone(),
                    tokens,
                    capacity: cap,
                });
            }
        }
        p.initial = tokens;
        Ok(())
    }

    /// The place with this id, if any.
    pub fn place_id(&self, id: &str) -> Option<PlaceId> {
        match self.index.get(id) {
            Some(Node::Place(i)) => Some(PlaceId(*i)),
            _ => None,
        }
    }

    /// The transition with this id, if any.
    pub fn transition_id(&self, id: &str) -> Option<TransitionId> {
        match self.index.get(id) {
            Some(Node::Transition(i)) => Some(TransitionId(*i)),
            _ => None,
        }
    }

    /// The place behind a handle (`None` if the handle is not from this net).
    pub fn place(&self, place: PlaceId) -> Option<&Place> {
        self.places.get(place.0)
    }

    /// The transition behind a handle (`None` if the handle is not from this net).
    pub fn transition(&self, transition: TransitionId) -> Option<&Transition> {
        self.transitions.get(transition.0)
    }

    /// Number of places (rows of the incidence matrices, length of a marking).
    pub fn place_count(&self) -> usize {
        self.places.len()
    }

    /// Number of transitions (columns of the incidence matrices).
    pub fn transition_count(&self) -> usize {
        self.transitions.len()
    }

    /// All places in creation order.
    pub fn places(&self) -> impl ExactSizeIterator<Item = (PlaceId, &Place)> + '_ {
        self.places.iter().enumerate().map(|(i, p)| (PlaceId(i), p))
    }

    /// All transitions in creation order.
    pub fn transitions(&self) -> impl ExactSizeIterator<Item = (TransitionId, &Transition)> + '_ {
        self.transitions
            .iter()
            .enumerate()
            .map(|(i, t)| (TransitionId(i), t))
    }

    /// Every arc, ordered by transition, then inputs before outputs, then place.
    pub fn arcs(&self) -> Vec<Arc> {
        let mut out = Vec::new();
        for (ti, t) in self.transitions.iter().enumerate() {
            for &(place, weight) in &t.pre {
                out.push(Arc {
                    transition: TransitionId(ti),
                    direction: ArcDirection::Input,
                    place,
                    weight,
                });
            }
            for &(place, weight) in &t.post {
                out.push(Arc {
                    transition: TransitionId(ti),
                    direction: ArcDirection::Output,
                    place,
                    weight,
                });
            }
        }
        out
    }

    /// Weight of the arc place -> transition, 0 if none: the entry W-(p, t).
    pub fn pre_weight(&self, place: PlaceId, transition: TransitionId) -> u32 {
        weight_in(
            self.transitions.get(transition.0).map(|t| t.pre.as_slice()),
            place,
        )
    }

    /// Weight of the arc transition -> place, 0 if none: the entry W+(p, t).
    pub fn post_weight(&self, place: PlaceId, transition: TransitionId) -> u32 {
        weight_in(
            self.transitions
                .get(transition.0)
                .map(|t| t.post.as_slice()),
            place,
        )
    }

    /// M0, from the places' initial tokens.
    pub fn initial_marking(&self) -> Marking {
        Marking::new(self.places.iter().map(|p| p.initial).collect())
    }

    /// The non-empty places of a marking as `id=tokens`, space separated, in place
    /// order: a compact, readable rendering of a marking of this net.
    pub fn describe_marking(&self, marking: &Marking) -> String {
        let mut parts = Vec::new();
        for (i, &n) in marking.as_slice().iter().enumerate() {
            if n > 0 {
                let id = self.places.get(i).map(|p| p.id.as_str()).unwrap_or("?");
                parts.push(format!("{id}={n}"));
            }
        }
        if parts.is_empty() {
            "(empty)".to_string()
        } else {
            parts.join(" ")
        }
    }
}

fn weight_in(list: Option<&[(PlaceId, u32)]>, place: PlaceId) -> u32 {
    list.and_then(|l| {
        l.binary_search_by_key(&place, |&(p, _)| p)
            .ok()
            .and_then(|i| l.get(i))
            .map(|&(_, w)| w)
    })
    .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builder_rejects_bad_input() {
        let mut net = Net::new();
        let p = net.add_place("p", 0).unwrap();
        let t = net.add_transition("t").unwrap();
        assert_eq!(
            net.add_place("p", 1),
            Err(NetError::DuplicateId { id: "p".into() })
        );
        assert_eq!(
            net.add_transition("p"),
            Err(NetError::DuplicateId { id: "p".into() })
        );
        assert_eq!(net.add_place("", 1), Err(NetError::EmptyId));
        assert!(matches!(
            net.add_arc_in(p, t, 0),
            Err(NetError::ZeroWeight { .. })
        ));
        net.add_arc_in(p, t, 2).unwrap();
        assert!(matches!(
            net.add_arc_in(p, t, 1),
            Err(NetError::DuplicateArc {
                direction: "input",
                ..
            })
        ));
        net.add_arc_out(t, p, 1).unwrap();
        assert_eq!(net.pre_weight(p, t), 2);
        assert_eq!(net.post_weight(p, t), 1);
        assert_eq!(
            net.add_arc_in(PlaceId(9), t, 1),
            Err(NetError::UnknownPlace { index: 9 })
        );
        assert_eq!(net.place_id("p"), Some(p));
        assert_eq!(net.transition_id("p"), None);
        assert_eq!(net.transition_id("t"), Some(t));
        net.set_initial_tokens(p, 3).unwrap();
        assert!(matches!(
            net.set_place_capacity(p, Some(2)),
            Err(NetError::InitialExceedsCapacity {
                tokens: 3,
                capacity: 2,
                ..
            })
        ));
    }
}
