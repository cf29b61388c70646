//! Commoner's condition: every minimal siphon contains a trap marked at M0.
//!
//! Why it decides something, and exactly what:
//!
//! * **Any ordinary net without capacities, with at least one transition:** the
//!   condition implies *deadlock-freedom* (no reachable marking where nothing is
//!   enabled). At a dead marking every transition has an empty input place, so
//!   the empty places form a non-empty siphon; a trap marked at M0 stays marked,
//!   so a siphon holding one never empties. This is the sound direction and the
//!   one [`CommonerVerdict::DeadlockFree`] stands for.
//! * **Extended free-choice nets (without capacities):** the condition is
//!   equivalent to *liveness* (Commoner 1972, Hack 1972; the Commoner-Hack
//!   theorem in Desel & Esparza, *Free Choice Petri Nets*, 1995): it holds iff every transition can always fire again
//!   ([`CommonerVerdict::Live`]), and it fails iff some transition can be made
//!   dead ([`CommonerVerdict::NotLive`]). Not live is not a deadlock: other
//!   transitions may go on firing.
//! * **Otherwise** a failing condition proves nothing: a non-free-choice net can
//!   have an unmarked-trap siphon and still never deadlock (the siphon is never
//!   emptied, or empties without blocking everything). Weighted arcs break the
//!   "empty input place" step above, and a capacity can block a transition
//!   whose input places are full, so for those nets even a holding condition is
//!   no proof; the verdict is [`CommonerVerdict::Inconclusive`].
//!
//! Checking minimal siphons suffices: every non-empty siphon contains a minimal
//! one, and a trap inside that is inside the bigger siphon. A siphon contains a
//! marked trap iff its largest trap ([`Net::max_trap_in`]) is marked.

use serde::{Deserialize, Serialize};

use crate::net::{Net, PlaceId};
use crate::siphons::DEFAULT_MAX_SIPHON_NODES;

/// What [`Net::commoner`] can conclude, with the strength of each claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CommonerVerdict {
    /// Extended free-choice, no capacities, condition holds: the net is live
    /// (and so, having a transition, deadlock-free). A proof.
    Live,
    /// Ordinary, no capacities, condition holds: no reachable dead marking. A
    /// proof of deadlock-freedom, not of liveness.
    DeadlockFree,
    /// Extended free-choice, no capacities, condition fails: some transition can
    /// be made dead. A proof of non-liveness, not of a deadlock.
    NotLive,
    /// Nothing proved; [`CommonerReport::reason`] says why.
    Inconclusive,
}

/// The outcome of checking Commoner's condition, with the counterexample siphon
/// and the structural facts the verdict rests on.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CommonerReport {
    /// Whether every minimal siphon contains a trap marked at M0; `None` when the
    /// siphon enumeration stopped at its bound before finding a failing one.
    pub holds: Option<bool>,
    /// The first failing minimal siphon (in [`Net::minimal_siphons`] order): no
    /// trap inside it is marked at M0.
    pub counterexample: Option<Vec<PlaceId>>,
    /// Every failing minimal siphon found.
    pub failing: Vec<Vec<PlaceId>>,
    /// Minimal siphons checked.
    pub siphons_checked: usize,
    /// Whether the minimal siphons checked are all of them.
    pub siphons_complete: bool,
    /// Every arc has weight 1.
    pub ordinary: bool,
    /// Ordinary, and a place with several output transitions is their only input.
    pub free_choice: bool,
    /// Ordinary, and two transitions sharing an input place have the same inputs.
    pub extended_free_choice: bool,
    /// Some place has a capacity.
    pub has_capacities: bool,
    /// What follows from all this.
    pub verdict: CommonerVerdict,
    /// Whether `verdict` is a proof (everything but `Inconclusive`).
    pub is_proof: bool,
    /// The verdict in words, with the reason when nothing is proved.
    pub reason: String,
}

impl Net {
    /// Whether every arc has weight 1 (the siphon-trap arguments count places,
    /// not tokens, so they need it).
    pub fn is_ordinary(&self) -> bool {
        self.transitions()
            .all(|(_, t)| t.inputs().iter().chain(t.outputs()).all(|&(_, w)| w == 1))
    }

    /// Whether the net is free-choice: ordinary, and every place with more than
    /// one output transition is the only input place of each of them, so a
    /// conflict is always resolved by one place alone.
    pub fn is_free_choice(&self) -> bool {
        let mut outputs: Vec<usize> = vec![0; self.place_count()];
        for (_, t) in self.transitions() {
            for &(p, _) in t.inputs() {
                if let Some(o) = outputs.get_mut(p.index()) {
                    *o += 1;
                }
            }
        }
        self.is_ordinary()
            && self.transitions().all(|(_, t)| {
                t.inputs().len() == 1
                    || t.inputs()
                        .iter()
                        .all(|&(p, _)| outputs.get(p.index()).copied().unwrap_or(0) <= 1)
            })
    }

    /// Whether the net is extended free-choice: ordinary, and any two
    /// transitions sharing an input place have the same input places. The
    /// Commoner-Hack theorem holds for this larger class.
    pub fn is_extended_free_choice(&self) -> bool {
        let transitions: Vec<_> = self.transitions().map(|(_, t)| t).collect();
        self.is_ordinary()
            && transitions.iter().enumerate().all(|(i, a)| {
                transitions.iter().skip(i + 1).all(|b| {
                    let share = a
                        .inputs()
                        .iter()
                        .any(|&(p, _)| b.inputs().iter().any(|&(q, _)| q == p));
                    let same = a
                        .inputs()
                        .iter()
                        .map(|&(p, _)| p)
                        .eq(b.inputs().iter().map(|&(p, _)| p));
                    !share || same
                })
            })
    }

    /// Check Commoner's condition at M0 over the minimal siphons (searching at
    /// most [`DEFAULT_MAX_SIPHON_NODES`] nodes) and say what it proves.
    ///
    /// ```
    /// use petri::{CommonerVerdict, Net};
    /// // A token going round p -> q -> p: the only siphon {p, q} is a marked trap.
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 1)?;
    /// let q = net.add_place("q", 0)?;
    /// let go = net.add_transition("go")?;
    /// let back = net.add_transition("back")?;
    /// net.add_arc_in(p, go, 1)?;
    /// net.add_arc_out(go, q, 1)?;
    /// net.add_arc_in(q, back, 1)?;
    /// net.add_arc_out(back, p, 1)?;
    /// let r = net.commoner();
    /// assert_eq!(r.verdict, CommonerVerdict::Live);
    /// assert!(r.is_proof);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn commoner(&self) -> CommonerReport {
        self.commoner_bounded(DEFAULT_MAX_SIPHON_NODES)
    }

    /// [`commoner`](Self::commoner) with an explicit bound on siphon search nodes.
    pub fn commoner_bounded(&self, max_nodes: usize) -> CommonerReport {
        let siphons = self.minimal_siphons_bounded(max_nodes);
        let m0 = self.initial_marking();
        let failing: Vec<Vec<PlaceId>> = siphons
            .value
            .iter()
            .filter(|s| !self.max_trap_in(s).iter().any(|&p| m0.tokens(p) > 0))
            .cloned()
            .collect();
        let holds = if !failing.is_empty() {
            Some(false)
        } else if siphons.exact {
            Some(true)
        } else {
            None
        };
        let ordinary = self.is_ordinary();
        let efc = self.is_extended_free_choice();
        let has_capacities = self.places().any(|(_, p)| p.capacity().is_some());
        let (verdict, reason) = self.judge(holds, ordinary, efc, has_capacities);
        CommonerReport {
            holds,
            counterexample: failing.first().cloned(),
            siphons_checked: siphons.value.len(),
            siphons_complete: siphons.exact,
            failing,
            ordinary,
            free_choice: self.is_free_choice(),
            extended_free_choice: efc,
            has_capacities,
            is_proof: verdict != CommonerVerdict::Inconclusive,
            verdict,
            reason,
        }
    }

    fn judge(
        &self,
        holds: Option<bool>,
        ordinary: bool,
        efc: bool,
        capacities: bool,
    ) -> (CommonerVerdict, String) {
        use CommonerVerdict::*;
        let inconclusive = |why: &str| (Inconclusive, format!("not a proof: {why}"));
        if self.transition_count() == 0 {
            return inconclusive("the net has no transitions, so M0 is dead whatever the siphons");
        }
        if capacities {
            return inconclusive(
                "a place has a capacity, which can block a transition whose inputs are marked (check with_complementary_places() instead)",
            );
        }
        if !ordinary {
            return inconclusive("an arc has weight > 1, so an unemptied siphon may still block");
        }
        match (holds, efc) {
            (None, _) => inconclusive("the siphon enumeration stopped at its bound"),
            (Some(true), true) => (
                Live,
                "every minimal siphon contains a marked trap and the net is extended free-choice: live (Commoner-Hack)".to_string(),
            ),
            (Some(true), false) => (
                DeadlockFree,
                "every minimal siphon contains a marked trap in an ordinary net: no reachable dead marking".to_string(),
            ),
            (Some(false), true) => (
                NotLive,
                "a minimal siphon contains no marked trap and the net is extended free-choice: not live (Commoner-Hack); a deadlock is not implied".to_string(),
            ),
            (Some(false), false) => inconclusive(
                "a minimal siphon contains no marked trap, but the net is not (extended) free-choice",
            ),
        }
    }
}
