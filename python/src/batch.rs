//! `autopark.batch`: the rows of `autopark batch`, for a whole batch (the local engine)
//! or for a chunk of run indices (what one Ray task computes).

use crate::run::{apply_plant, controller};
use crate::{error, scenario, to_json};
use autopark::model::plant::Noise;
use autopark::sim::batch::{run_batch, run_range, BatchConfig, BatchError, CacheStrategy};
use pyo3::prelude::*;
use std::collections::BTreeMap;

/// `noise` as `--noise` takes it: `pose_m`, `heading_deg`, `steer_deg`,
/// `steer_rate_deg_s`, each finite and >= 0 (the rate > 0).
fn noise(items: &BTreeMap<String, f64>) -> PyResult<Noise> {
    let mut n = Noise::default();
    for (k, &x) in items {
        if !(x.is_finite() && x >= 0.0) {
            return Err(error(format!(
                "argument `noise[{k:?}]` = {x}: must be finite and >= 0"
            )));
        }
        match k.as_str() {
            "pose_m" => n.pose_m = x,
            "heading_deg" => n.heading_rad = x.to_radians(),
            "steer_deg" => n.steer_rad = x.to_radians(),
            "steer_rate_deg_s" if x > 0.0 => n.steer_rate_limit_rad_s = Some(x.to_radians()),
            "steer_rate_deg_s" => {
                return Err(error(format!("argument `noise[{k:?}]` = {x}: must be > 0")))
            }
            _ => {
                return Err(error(format!(
                    "argument `noise`: unknown key {k:?} (pose_m, heading_deg, steer_deg, steer_rate_deg_s)"
                )))
            }
        }
    }
    Ok(n)
}

fn batch_error(e: BatchError) -> PyErr {
    let BatchError::Invalid { field, value, rule } = e;
    error(format!("argument `{field}` = {value}: {rule}"))
}

/// The batch's rows (`batch.csv`'s fields, `plan_ms` included) as JSON text. With
/// `start`/`end` only the runs `start..end` of the batch of `runs` are run (a chunk);
/// `threads` bounds the worker threads (default: one per core).
#[pyfunction]
#[pyo3(signature = (scenario, runs, seed=0, noise_items=BTreeMap::new(), random_start=false,
    random_occupancy=None, events_rate=0.0, cache="neighbours", time_limit_s=None,
    plant=None, guard=true, law="fuzzy-ff", curvature_reserve=None, controller_fll=None,
    controller_name="", start=None, end=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn batch_rows(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    runs: usize,
    seed: u64,
    noise_items: BTreeMap<String, f64>,
    random_start: bool,
    random_occupancy: Option<f64>,
    events_rate: f64,
    cache: &str,
    time_limit_s: Option<f64>,
    plant: Option<&str>,
    guard: bool,
    law: &str,
    curvature_reserve: Option<f64>,
    controller_fll: Option<&str>,
    controller_name: &str,
    start: Option<u64>,
    end: Option<u64>,
    threads: Option<usize>,
) -> PyResult<String> {
    let mut sc = scenario::checked(scenario)?;
    apply_plant(&mut sc, plant, curvature_reserve)?;
    let cache = match cache {
        "neighbours" => CacheStrategy::default(),
        "all-free" => CacheStrategy::AllFree,
        other => {
            return Err(error(format!(
                "argument `cache` = `{other}`: expected `neighbours` or `all-free`"
            )))
        }
    };
    let cfg = BatchConfig {
        runs,
        seed,
        noise: noise(&noise_items)?,
        plant: Some(sc.plant),
        guard,
        law: Some(
            law.parse()
                .map_err(|e: String| error(format!("argument `law`: {e}")))?,
        ),
        random_start,
        random_occupancy,
        events_rate,
        cache,
        time_limit_s,
    };
    cfg.validate().map_err(batch_error)?;
    if threads == Some(0) {
        return Err(error("argument `threads` = 0: must be at least 1"));
    }
    let ctrl = controller(controller_fll, controller_name)?;
    let work = || -> Result<Vec<autopark::sim::batch::BatchRow>, BatchError> {
        match (start, end) {
            (None, None) => run_batch(&sc, &cfg, &ctrl, &|| {}).map(|(rows, _)| rows),
            (s, e) => run_range(&sc, &cfg, s.unwrap_or(0)..e.unwrap_or(runs as u64), &ctrl),
        }
    };
    let rows = py.detach(|| match threads {
        None => work(),
        Some(n) => match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
            Ok(pool) => pool.install(work),
            Err(e) => Err(BatchError::Invalid {
                field: "threads".into(),
                value: n.to_string(),
                rule: format!("no thread pool: {e}"),
            }),
        },
    });
    to_json(&rows.map_err(batch_error)?)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(batch_rows, m)?)?;
    Ok(())
}
