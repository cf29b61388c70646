//! `autopark.petri.Net`: the general place/transition engine: PNML, firing, the
//! reachability graph, and the structural analysis (invariants, siphons, traps,
//! Commoner's condition).

use crate::error;
use petri::{Marking, Net, PlaceId, TransitionId, DEFAULT_MAX_ROWS};
use pyo3::prelude::*;

/// Largest reachability graph asked for from Python: its markings are held in memory
/// (`places` integers each) and copied to a NumPy array.
const MAX_MARKINGS: usize = 10_000_000;

/// A place/transition net.
#[pyclass(module = "autopark._native", name = "PetriNet")]
pub struct PetriNet {
    net: Net,
}

impl PetriNet {
    fn marking(&self, tokens: Vec<u32>) -> PyResult<Marking> {
        if tokens.len() != self.net.place_count() {
            return Err(error(format!(
                "marking: {} entries, the net has {} places",
                tokens.len(),
                self.net.place_count()
            )));
        }
        Ok(Marking::new(tokens))
    }

    fn transition(&self, id: &str) -> PyResult<TransitionId> {
        self.net
            .transition_id(id)
            .ok_or_else(|| error(format!("transition `{id}`: no such transition in the net")))
    }

    fn names(&self, sets: &[Vec<PlaceId>]) -> Vec<Vec<String>> {
        sets.iter()
            .map(|s| {
                s.iter()
                    .filter_map(|p| self.net.place(*p).map(|pl| pl.id().to_string()))
                    .collect()
            })
            .collect()
    }
}

#[pymethods]
impl PetriNet {
    /// Reads PNML (ISO/IEC 15909-2) text; errors name the element and the rule.
    #[staticmethod]
    fn from_pnml(xml: &str) -> PyResult<PetriNet> {
        Ok(PetriNet {
            net: Net::from_pnml(xml).map_err(error)?,
        })
    }

    /// The net as PNML text.
    fn to_pnml(&self) -> String {
        self.net.to_pnml()
    }

    /// Place ids, in marking order.
    fn places(&self) -> Vec<String> {
        self.net.places().map(|(_, p)| p.id().to_string()).collect()
    }

    /// Transition ids.
    fn transitions(&self) -> Vec<String> {
        self.net
            .transitions()
            .map(|(_, t)| t.id().to_string())
            .collect()
    }

    /// The initial marking, tokens per place.
    fn initial_marking(&self) -> Vec<u32> {
        self.net.initial_marking().into_vec()
    }

    /// Transitions enabled at `marking`.
    fn enabled(&self, marking: Vec<u32>) -> PyResult<Vec<String>> {
        let m = self.marking(marking)?;
        let ts = self.net.enabled(&m).map_err(error)?;
        Ok(ts
            .into_iter()
            .filter_map(|t| self.net.transition(t).map(|x| x.id().to_string()))
            .collect())
    }

    /// The marking after firing `transition` at `marking`; raises when it is not
    /// enabled there (or a capacity would be exceeded).
    fn fire(&self, marking: Vec<u32>, transition: &str) -> PyResult<Vec<u32>> {
        let m = self.marking(marking)?;
        let t = self.transition(transition)?;
        Ok(self.net.fire(&m, t).map_err(error)?.into_vec())
    }

    /// The reachability graph from `marking` (default the initial one), breadth first,
    /// at most `max_markings`: `(markings, edges, complete)` with `edges` as
    /// `(from, transition, to)` indices into `markings`.
    #[pyo3(signature = (marking=None, max_markings=100_000))]
    #[allow(clippy::type_complexity)]
    fn reachability(
        &self,
        py: Python<'_>,
        marking: Option<Vec<u32>>,
        max_markings: usize,
    ) -> PyResult<(Vec<Vec<u32>>, Vec<(usize, String, usize)>, bool)> {
        if max_markings > MAX_MARKINGS {
            return Err(error(format!(
                "argument `max_markings` = {max_markings}: must be at most {MAX_MARKINGS}"
            )));
        }
        let m0 = match marking {
            Some(t) => self.marking(t)?,
            None => self.net.initial_marking(),
        };
        let net = &self.net;
        let g = py
            .detach(|| net.reachability(&m0, max_markings))
            .map_err(error)?;
        let markings = g.markings().iter().map(|m| m.as_slice().to_vec()).collect();
        let edges = g
            .edges()
            .iter()
            .map(|e| {
                let id = net
                    .transition(e.transition)
                    .map_or(String::new(), |t| t.id().to_string());
                (e.from, id, e.to)
            })
            .collect();
        Ok((markings, edges, g.is_complete()))
    }

    /// Minimal-support P-invariants (Farkas), as weights per place.
    fn p_invariants(&self) -> PyResult<Vec<Vec<u64>>> {
        let inv = self
            .net
            .p_invariants_bounded(DEFAULT_MAX_ROWS)
            .map_err(error)?;
        Ok(inv.iter().map(|i| i.weights().to_vec()).collect())
    }

    /// Minimal-support T-invariants (Farkas), as counts per transition.
    fn t_invariants(&self) -> PyResult<Vec<Vec<u64>>> {
        let inv = self
            .net
            .t_invariants_bounded(DEFAULT_MAX_ROWS)
            .map_err(error)?;
        Ok(inv.iter().map(|i| i.weights().to_vec()).collect())
    }

    /// The minimal siphons by place id, and whether the list is complete.
    fn minimal_siphons(&self) -> (Vec<Vec<String>>, bool) {
        let f = self.net.minimal_siphons();
        (self.names(&f.value), f.exact)
    }

    /// The minimal traps by place id, and whether the list is complete.
    fn minimal_traps(&self) -> (Vec<Vec<String>>, bool) {
        let f = self.net.minimal_traps();
        (self.names(&f.value), f.exact)
    }

    /// Commoner's condition: `(holds, counterexample siphon)`; `holds` is None when the
    /// siphon search stopped at its bound before deciding.
    fn commoner(&self) -> (Option<bool>, Option<Vec<String>>) {
        let r = self.net.commoner();
        let cx = r
            .counterexample
            .and_then(|s| self.names(&[s]).into_iter().next());
        (r.holds, cx)
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PetriNet>()?;
    Ok(())
}
