//! Per-space manoeuvre caches shared across the runs of a batch (see
//! [`CacheStrategy`]).

use super::config::CacheStrategy;
use crate::manoeuvre::cache::{CacheSource, SpaceCache};
use crate::model::scenario::Scenario;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};

/// A cache built at most once: concurrent runs that need it wait for the first.
type CacheCell = Arc<OnceLock<Arc<SpaceCache>>>;

/// Per-space caches shared across runs, built on first use under the strategy.
pub struct CacheStore {
    strategy: CacheStrategy,
    pub(super) neighbours: Vec<Vec<usize>>,
    built: Mutex<BTreeMap<(usize, Vec<bool>), CacheCell>>,
}

impl CacheStore {
    /// A store for a lot.
    pub fn new(base: &Scenario, strategy: CacheStrategy) -> CacheStore {
        let neighbours = base
            .spaces
            .iter()
            .enumerate()
            .map(|(i, s)| match strategy {
                CacheStrategy::AllFree => Vec::new(),
                CacheStrategy::Neighbours { radius_m } => base
                    .spaces
                    .iter()
                    .enumerate()
                    .filter(|(j, o)| *j != i && (o.center - s.center).length() <= radius_m)
                    .map(|(j, _)| j)
                    .collect(),
            })
            .collect();
        CacheStore {
            strategy,
            neighbours,
            built: Mutex::new(BTreeMap::new()),
        }
    }

    /// The strategy.
    pub fn strategy(&self) -> CacheStrategy {
        self.strategy
    }

    /// Cache builds so far.
    pub fn builds(&self) -> usize {
        self.built
            .lock()
            .map(|m| m.values().filter(|c| c.get().is_some()).count())
            .unwrap_or(0)
    }

    fn cache(&self, sc: &Scenario, i: usize) -> Option<Arc<SpaceCache>> {
        let space = sc.spaces.get(i)?;
        let near = self.neighbours.get(i)?;
        let key_occ: Vec<bool> = near
            .iter()
            .map(|&j| sc.spaces.get(j).is_some_and(|s| s.occupied))
            .collect();
        let cell = {
            let mut m = self.built.lock().ok()?;
            m.entry((i, key_occ.clone())).or_default().clone()
        };
        let c = cell.get_or_init(|| {
            let mut lot = sc.clone();
            for (j, s) in lot.spaces.iter_mut().enumerate() {
                s.occupied = near
                    .iter()
                    .position(|&n| n == j)
                    .and_then(|k| key_occ.get(k).copied())
                    .unwrap_or(false);
            }
            Arc::new(SpaceCache::for_space(&lot, space))
        });
        Some(c.clone())
    }
}

/// Built on first use, for the spaces a plan considers: each space's cache built with its
/// neighbours as the variation `scenario` has them at the start and every other space
/// free.
impl CacheSource for CacheStore {
    fn caches(&self, scenario: &Scenario, ids: &[String]) -> Vec<SpaceCache> {
        ids.iter()
            .filter_map(|id| scenario.spaces.iter().position(|s| &s.id == id))
            .filter_map(|i| self.cache(scenario, i))
            .map(|c| (*c).clone())
            .collect()
    }
}
