//! Enabling and firing: single transitions and firing vectors (step semantics).

use crate::error::FireError;
use crate::marking::Marking;
use crate::net::{Net, PlaceId, Transition, TransitionId};

/// Why a transition is blocked, by index, so that the hot search loop never
/// builds strings; turned into a [`FireError`] only when reported.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Block {
    Tokens {
        place: usize,
        needed: u64,
        available: u32,
    },
    Capacity {
        place: usize,
        capacity: u32,
        would_hold: u64,
    },
    Overflow {
        place: usize,
    },
}

impl Net {
    fn place_id_str(&self, place: usize) -> String {
        self.place(PlaceId(place))
            .map(|p| p.id().to_string())
            .unwrap_or_default()
    }

    pub(crate) fn block_to_error(&self, transition: &str, block: Block) -> FireError {
        match block {
            Block::Tokens {
                place,
                needed,
                available,
            } => FireError::NotEnabled {
                transition: transition.to_string(),
                place: self.place_id_str(place),
                needed,
                available,
            },
            Block::Capacity {
                place,
                capacity,
                would_hold,
            } => FireError::CapacityExceeded {
                transition: transition.to_string(),
                place: self.place_id_str(place),
                capacity,
                would_hold,
            },
            Block::Overflow { place } => FireError::TokenOverflow {
                transition: transition.to_string(),
                place: self.place_id_str(place),
            },
        }
    }

    /// The reason `t` cannot fire from `m` (whose length was checked), if any.
    pub(crate) fn block_of(&self, m: &[u32], t: &Transition) -> Option<Block> {
        for &(p, w) in &t.pre {
            let available = m.get(p.0).copied().unwrap_or(0);
            if available < w {
                return Some(Block::Tokens {
                    place: p.0,
                    needed: u64::from(w),
                    available,
                });
            }
        }
        for &(p, w) in &t.post {
            let before = u64::from(m.get(p.0).copied().unwrap_or(0));
            let consumed = t
                .pre
                .iter()
                .find(|&&(q, _)| q == p)
                .map(|&(_, v)| u64::from(v))
                .unwrap_or(0);
            let after = before - consumed + u64::from(w);
            if after > u64::from(u32::MAX) {
                return Some(Block::Overflow { place: p.0 });
            }
            if let Some(capacity) = self.place(p).and_then(|pl| pl.capacity()) {
                if after > u64::from(capacity) {
                    return Some(Block::Capacity {
                        place: p.0,
                        capacity,
                        would_hold: after,
                    });
                }
            }
        }
        None
    }

    /// Write M' = M - W-(., t) + W+(., t) into `out`; only call when not blocked.
    pub(crate) fn apply_into(m: &[u32], t: &Transition, out: &mut Vec<u32>) {
        out.clear();
        out.extend_from_slice(m);
        for &(p, w) in &t.pre {
            if let Some(slot) = out.get_mut(p.0) {
                *slot -= w;
            }
        }
        for &(p, w) in &t.post {
            if let Some(slot) = out.get_mut(p.0) {
                *slot += w;
            }
        }
    }

    fn check_size(&self, marking: &Marking) -> Result<(), FireError> {
        if marking.len() != self.place_count() {
            return Err(FireError::MarkingSize {
                expected: self.place_count(),
                found: marking.len(),
            });
        }
        Ok(())
    }

    fn transition_or_err(&self, t: TransitionId) -> Result<&Transition, FireError> {
        self.transition(t)
            .ok_or(FireError::UnknownTransition { index: t.index() })
    }

    /// Whether `t` may fire from `marking`: every input place holds at least the
    /// arc weight, and no output place would exceed its capacity.
    pub fn is_enabled(&self, marking: &Marking, t: TransitionId) -> Result<bool, FireError> {
        self.check_size(marking)?;
        let tr = self.transition_or_err(t)?;
        Ok(self.block_of(marking.as_slice(), tr).is_none())
    }

    /// All transitions enabled in `marking`, in transition order.
    pub fn enabled(&self, marking: &Marking) -> Result<Vec<TransitionId>, FireError> {
        self.check_size(marking)?;
        Ok(self
            .transitions()
            .filter(|(_, tr)| self.block_of(marking.as_slice(), tr).is_none())
            .map(|(t, _)| t)
            .collect())
    }

    /// Fire one transition: M' = M + W(., t). Refused, with the first offending
    /// place, when `t` is not enabled or a capacity would be exceeded.
    ///
    /// ```
    /// use petri::{FireError, Net};
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 0)?;
    /// let t = net.add_transition("t")?;
    /// net.add_arc_in(p, t, 1)?;
    /// let err = net.fire(&net.initial_marking(), t).unwrap_err();
    /// assert!(matches!(err, FireError::NotEnabled { needed: 1, available: 0, .. }));
    /// # Ok::<(), petri::NetError>(())
    /// ```
    pub fn fire(&self, marking: &Marking, t: TransitionId) -> Result<Marking, FireError> {
        self.check_size(marking)?;
        let tr = self.transition_or_err(t)?;
        if let Some(block) = self.block_of(marking.as_slice(), tr) {
            return Err(self.block_to_error(tr.id(), block));
        }
        let mut out = Vec::with_capacity(marking.len());
        Self::apply_into(marking.as_slice(), tr, &mut out);
        Ok(Marking::new(out))
    }

    /// Fire a firing vector sigma (how many times each transition fires) as one
    /// step: M' = M + W sigma, refused when M < W- sigma (the transitions cannot
    /// all take their tokens at once), when a capacity would be exceeded by M', or
    /// when sigma's length is not the number of transitions.
    ///
    /// Step semantics is stricter than firing the same transitions one after the
    /// other: a token produced by one transition of the step cannot be consumed by
    /// another transition of the same step.
    pub fn fire_vector(&self, marking: &Marking, sigma: &[u32]) -> Result<Marking, FireError> {
        self.check_size(marking)?;
        if sigma.len() != self.transition_count() {
            return Err(FireError::VectorSize {
                expected: self.transition_count(),
                found: sigma.len(),
            });
        }
        let n = self.place_count();
        let mut need = vec![0u64; n];
        let mut gain = vec![0u64; n];
        for ((_, tr), &times) in self.transitions().zip(sigma) {
            let times = u64::from(times);
            if times == 0 {
                continue;
            }
            for &(p, w) in tr.inputs() {
                if let Some(slot) = need.get_mut(p.index()) {
                    *slot = slot.saturating_add(u64::from(w).saturating_mul(times));
                }
            }
            for &(p, w) in tr.outputs() {
                if let Some(slot) = gain.get_mut(p.index()) {
                    *slot = slot.saturating_add(u64::from(w).saturating_mul(times));
                }
            }
        }
        let m = marking.as_slice();
        for (p, (&have, &needed)) in m.iter().zip(&need).enumerate() {
            if u64::from(have) < needed {
                return Err(self.block_to_error(
                    "step",
                    Block::Tokens {
                        place: p,
                        needed,
                        available: have,
                    },
                ));
            }
        }
        let mut out = Vec::with_capacity(n);
        for (p, ((&have, &needed), &gained)) in m.iter().zip(&need).zip(&gain).enumerate() {
            let after = (u64::from(have) - needed).saturating_add(gained);
            if after > u64::from(u32::MAX) {
                return Err(self.block_to_error("step", Block::Overflow { place: p }));
            }
            if let Some(capacity) = self.place(PlaceId(p)).and_then(|pl| pl.capacity()) {
                if after > u64::from(capacity) {
                    return Err(self.block_to_error(
                        "step",
                        Block::Capacity {
                            place: p,
                            capacity,
                            would_hold: after,
                        },
                    ));
                }
            }
            // `after` fits in u32: checked just above.
            out.push(u32::try_from(after).unwrap_or(u32::MAX));
        }
        Ok(Marking::new(out))
    }
}
