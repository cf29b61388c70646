//! Batch evaluation: many randomised variations of one scenario, run in parallel, and
//! their statistics.
//!
//! A single run says little about reliability; a success rate with its confidence
//! interval over thousands of varied runs does. Each run's variation (start pose, which
//! spaces are taken, a space taken while driving, the seed of the planner and of the
//! faults) is drawn from its own generator seeded by `(batch seed, run index)` only, so
//! the results do not depend on the number of threads or on the order runs finish in.
//!
//! The per-space manoeuvre caches dominate a run's cost (~0.2 s a space), so they are
//! shared between runs ([`CacheStrategy`]). A cache computed with fewer obstacles than a
//! run meets stays safe: the optimiser re-checks every decoded path against the world as
//! it stands, so a shared cache can only cost plans, never contact.

mod cache_store;
mod config;
mod summary;
mod variation;

pub use crate::io::batch_row::BatchRow;
pub use cache_store::CacheStore;
pub use config::{BatchConfig, BatchError, CacheStrategy, MAX_RUNS};
pub use summary::{percentile, reason_class, summarise, wilson_95, BatchSummary, Percentiles};
pub use variation::{
    apply, event_for, random_start, run_seed, variation, Variation, EVENT_CLEARANCE_M,
    START_CLEARANCE_M, START_HEADING_SPREAD_DEG,
};

use crate::control::TwoStageController;
use crate::io::run_record::{Outcome, RunRecord};
use crate::kernel::routes::KernelRoutes;
use crate::kernel::Kernel;
use crate::model::scenario::Scenario;
use crate::sim::{simulate_with_caches, SimOptions};

/// Runs one variation: builds its kernel and simulates with the shared caches. A run
/// with an event is driven twice: once without, to learn the first plan's target and
/// timeline ([`event_for`]), then with the event (the same seed gives the same first
/// plan and the same drive up to the event).
pub fn run_one(
    base: &Scenario,
    cfg: &BatchConfig,
    index: u64,
    controller: &TwoStageController,
    store: &CacheStore,
    kernel: Option<&Kernel>,
) -> BatchRow {
    let v = variation(base, cfg, index, kernel);
    let sc = apply(base, &v, None);
    let first = match simulate_variation(&sc, &v, cfg, controller, store) {
        Ok(r) => r,
        Err(row) => return *row,
    };
    let event = v.event_u.and_then(|u| event_for(&sc, &first, u));
    let record = match &event {
        None => first,
        Some(e) => {
            let with = apply(base, &v, Some(e));
            match simulate_variation(&with, &v, cfg, controller, store) {
                Ok(r) => r,
                Err(row) => return *row,
            }
        }
    };
    BatchRow::from_record(v.seed, &record)
}

fn simulate_variation(
    sc: &Scenario,
    v: &Variation,
    cfg: &BatchConfig,
    controller: &TwoStageController,
    store: &CacheStore,
) -> Result<RunRecord, Box<BatchRow>> {
    let mut opts = SimOptions::from_scenario(sc);
    opts.set_plant(cfg.plant.unwrap_or(sc.plant).with_noise(&cfg.noise));
    opts.plant_seed = v.seed;
    opts.guard = cfg.guard;
    if let Some(law) = cfg.law {
        opts.track.law = law;
    }
    let mut ctrl = controller.clone();
    match KernelRoutes::new(sc) {
        Ok(mut source) => Ok(simulate_with_caches(
            sc,
            &mut ctrl,
            &mut source,
            &opts,
            store,
        )),
        Err(e) => Err(Box::new(BatchRow {
            seed: v.seed,
            outcome: Outcome::Failed,
            reason: format!("kernel: {e}"),
            space: String::new(),
            replans: 0,
            gear_changes: 0,
            length_m: 0.0,
            collisions: 0,
            guard_stops: 0,
            touching_motions: 0,
            rest_caps: 0,
            final_error_m: f64::NAN,
            final_error_deg: f64::NAN,
            plan_ms: 0.0,
        })),
    }
}

/// Runs the batch in parallel (rayon); `on_done` is called once a run finishes (for a
/// progress bar). Rows come back in run order: all `cfg.runs` of them, or under a time
/// limit the first `k`.
pub fn run_batch(
    base: &Scenario,
    cfg: &BatchConfig,
    controller: &TwoStageController,
    on_done: &(dyn Fn() + Sync),
) -> Result<(Vec<BatchRow>, CacheStore), BatchError> {
    use rayon::prelude::*;
    cfg.validate()?;
    let wall = std::time::Instant::now();
    let store = CacheStore::new(base, cfg.cache);
    let kernel = Kernel::new(base).ok();
    let chunk = 64 * rayon::current_num_threads().max(1);
    // Grown chunk by chunk: a batch cut short by its time limit never holds room for
    // every run it was asked for.
    let mut rows = Vec::new();
    let mut next = 0usize;
    while next < cfg.runs {
        if cfg
            .time_limit_s
            .is_some_and(|t| wall.elapsed().as_secs_f64() >= t)
        {
            break;
        }
        let end = (next + chunk).min(cfg.runs);
        let done: Vec<BatchRow> = (next as u64..end as u64)
            .into_par_iter()
            .map(|i| {
                let r = run_one(base, cfg, i, controller, &store, kernel.as_ref());
                on_done();
                r
            })
            .collect();
        rows.extend(done);
        next = end;
    }
    Ok((rows, store))
}

/// Runs the batch's runs `indices` only (a chunk of a batch split across processes or
/// machines, as the Python package's Ray engine does). A run depends on the batch seed
/// and its index alone, so the rows are those [`run_batch`] gives for the same indices.
/// `cfg.runs` is the whole batch's size and bounds `indices`; `cfg.time_limit_s` is not
/// applied (the caller bounds a chunk).
pub fn run_range(
    base: &Scenario,
    cfg: &BatchConfig,
    indices: std::ops::Range<u64>,
    controller: &TwoStageController,
) -> Result<Vec<BatchRow>, BatchError> {
    use rayon::prelude::*;
    cfg.validate()?;
    if indices.start > indices.end || indices.end > cfg.runs as u64 {
        return Err(BatchError::Invalid {
            field: "indices".into(),
            value: format!("{}..{}", indices.start, indices.end),
            rule: format!("must be a range within 0..{} (the batch's runs)", cfg.runs),
        });
    }
    let store = CacheStore::new(base, cfg.cache);
    let kernel = Kernel::new(base).ok();
    Ok(indices
        .into_par_iter()
        .map(|i| run_one(base, cfg, i, controller, &store, kernel.as_ref()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Margins;
    use crate::model::plant::Noise;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    fn lot() -> Scenario {
        let text = include_str!("../../../../../scenarios/paper-lot.toml");
        crate::io::scenario_toml::parse(text, "paper-lot.toml").expect("shipped scenario")
    }

    #[test]
    fn run_seeds_differ_and_repeat() {
        assert_eq!(run_seed(1, 2), run_seed(1, 2));
        let seeds: std::collections::BTreeSet<u64> = (0..1000).map(|i| run_seed(42, i)).collect();
        assert_eq!(seeds.len(), 1000);
    }

    #[test]
    fn variations_depend_only_on_seed_and_index() {
        let sc = lot();
        let cfg = BatchConfig {
            runs: 10,
            seed: 3,
            noise: Noise::default(),
            plant: None,
            law: None,
            guard: true,
            random_start: true,
            random_occupancy: Some(0.5),
            events_rate: 1.0,
            cache: CacheStrategy::default(),
            time_limit_s: None,
        };
        let k = Kernel::new(&sc).ok();
        let a = variation(&sc, &cfg, 7, k.as_ref());
        let b = variation(&sc, &cfg, 7, k.as_ref());
        assert_eq!(a, b);
        assert_ne!(a, variation(&sc, &cfg, 8, k.as_ref()));
        // events_rate 1: every run draws an event position.
        assert!((0..20).all(|i| variation(&sc, &cfg, i, k.as_ref()).event_u.is_some()));
    }

    #[test]
    fn random_starts_are_clear_and_along_the_aisle() {
        let sc = lot();
        let k = Kernel::new(&sc).ok();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let w = sc.world();
        for _ in 0..200 {
            let p = random_start(&sc, &mut rng, k.as_ref()).expect("the aisle has room");
            assert!(p.theta.abs() <= START_HEADING_SPREAD_DEG.to_radians());
            let fp = sc.vehicle.footprint(p);
            assert!(w.slack(&fp, &Margins::ZERO).distance_m > START_CLEARANCE_M);
            // The footprint's centre between the rows (y 2.5..8.5): inside the aisle.
            let c = sc.vehicle.footprint(p).center;
            assert!(c.y > 2.5 && c.y < 8.5, "{p:?}");
        }
    }

    #[test]
    fn neighbours_are_the_adjacent_spaces_of_a_row() {
        let sc = lot();
        let store = CacheStore::new(&sc, CacheStrategy::default());
        // S1 (index 0) has S2; S2 has S1 and S3; S5 (index 4) has S6.
        assert_eq!(store.neighbours[0], vec![1]);
        assert_eq!(store.neighbours[1], vec![0, 2]);
        assert_eq!(store.neighbours[4], vec![5]);
    }

    #[test]
    fn bad_arguments_name_themselves() {
        let mut cfg = BatchConfig {
            random_occupancy: Some(1.5),
            ..BatchConfig::default()
        };
        let e = cfg.validate().unwrap_err().to_string();
        assert!(e.contains("random_occupancy") && e.contains("1.5"), "{e}");
        cfg.random_occupancy = None;
        cfg.events_rate = f64::NAN;
        let e = cfg.validate().unwrap_err().to_string();
        assert!(e.contains("events_rate") && e.contains("NaN"), "{e}");
    }

    #[test]
    fn summary_counts_by_hand() {
        let row = |outcome, reason: &str, len, coll| BatchRow {
            seed: 0,
            outcome,
            reason: reason.into(),
            space: "S2".into(),
            replans: 0,
            gear_changes: 3,
            length_m: len,
            collisions: coll,
            guard_stops: 0,
            touching_motions: 0,
            rest_caps: 0,
            final_error_m: 0.01,
            final_error_deg: 0.1,
            plan_ms: 10.0,
        };
        let rows = vec![
            row(Outcome::Parked, "", 20.0, 0),
            row(Outcome::Parked, "", 30.0, 0),
            row(Outcome::Failed, "tracking stopped 0.5 m", 5.0, 0),
            row(Outcome::Failed, "tracking stopped 0.7 m", 6.0, 0),
            row(Outcome::Timeout, "simulated time exceeded 60 s", 9.0, 2),
        ];
        let s = summarise(&rows, 2.0, 4);
        assert_eq!(
            (s.runs, s.parked, s.collisions, s.runs_with_collisions),
            (5, 2, 2, 1)
        );
        assert_eq!(s.success_rate, 0.4);
        assert_eq!(s.failure_reasons.get("tracking stopped # m"), Some(&2));
        assert_eq!(
            s.failure_reasons
                .get("timeout: simulated time exceeded # s"),
            Some(&1)
        );
        // Parked lengths 20 and 30: p50 = 25, p5 = 20 + 0.05 * 10.
        assert_eq!(s.length_m.p50, 25.0);
        assert!((s.length_m.p5 - 20.5).abs() < 1e-12);
        assert_eq!(s.runs_per_s, 2.5);
    }
}
