//! `plan` and `simulate`: the same library calls as `autopark plan` and `autopark run`,
//! with the interpreter's lock released while they work.

use crate::{error, scenario, to_json};
use autopark::control::TwoStageController;
use autopark::io::plan_file::PlanFile;
use autopark::model::plant::{PlantParams, PRESETS};
use autopark::model::scenario::Scenario;
use autopark::planning::optimiser::{OptimiserConfig, MAX_GA_EVALUATIONS};
use autopark::sim::start_plan::plan_from_start;
use pyo3::prelude::*;

/// The plant preset named `name` (`ideal`, `realistic`, `harsh`).
pub(crate) fn plant_preset(name: &str) -> PyResult<PlantParams> {
    PlantParams::preset(name).ok_or_else(|| {
        error(format!(
            "argument `plant` = `{name}`: expected one of {}",
            PRESETS.join(", ")
        ))
    })
}

/// The controller: FLL text given, else the paper's unoptimised one.
pub(crate) fn controller(fll: Option<&str>, what: &str) -> PyResult<TwoStageController> {
    match fll {
        Some(text) => TwoStageController::from_fll(text).map_err(|e| {
            error(format!(
                "loading controller {what}: not a two-stage controller: {e}"
            ))
        }),
        None => Ok(TwoStageController::paper_unoptimised()),
    }
}

/// Applies `plant` and `curvature_reserve` as `--plant` and `--curvature-reserve` do.
pub(crate) fn apply_plant(
    sc: &mut Scenario,
    plant: Option<&str>,
    curvature_reserve: Option<f64>,
) -> PyResult<()> {
    if let Some(name) = plant {
        sc.plant = plant_preset(name)?;
    }
    if let Some(r) = curvature_reserve {
        if !(r.is_finite() && (0.0..0.5).contains(&r)) {
            return Err(error(format!(
                "argument `curvature_reserve` = {r}: must lie in [0, 0.5)"
            )));
        }
        sc.set_curvature_reserve(r);
    }
    Ok(())
}

/// Plans, drives and re-plans the scenario as `autopark run` does; returns `run.json`
/// as text.
#[pyfunction]
#[pyo3(signature = (scenario, seed=None, plant=None, controller_fll=None, controller_name="", guard=true, curvature_reserve=None))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    seed: Option<u64>,
    plant: Option<&str>,
    controller_fll: Option<&str>,
    controller_name: &str,
    guard: bool,
    curvature_reserve: Option<f64>,
) -> PyResult<String> {
    let mut sc = scenario::checked(scenario)?;
    if let Some(s) = seed {
        sc.seed = s;
    }
    apply_plant(&mut sc, plant, curvature_reserve)?;
    let mut ctrl = controller(controller_fll, controller_name)?;
    let record = py
        .detach(|| autopark::sim::run_scenario(&sc, &mut ctrl, guard))
        .map_err(|e| error(format!("building the Petri net kernel of {}: {e}", sc.name)))?;
    to_json(&record)
}

/// One GA plan from the start as `autopark plan` makes it; returns
/// `{"plan": <plan.json>, "history": [...], "routes_offered": n}` as text.
#[pyfunction]
#[pyo3(signature = (scenario, seed=None, population=None, generations=None, weights=None, time_limit_s=None))]
fn plan(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    seed: Option<u64>,
    population: Option<usize>,
    generations: Option<usize>,
    weights: Option<[f64; 3]>,
    time_limit_s: Option<f64>,
) -> PyResult<String> {
    let sc = scenario::checked(scenario)?;
    let mut cfg = OptimiserConfig::from_scenario(&sc);
    if let Some(s) = seed {
        cfg.seed = s;
    }
    if let Some(p) = population {
        cfg.population = p;
    }
    if let Some(g) = generations {
        cfg.generations = g;
    }
    if let Some(w) = weights {
        if w.iter().any(|x| !(x.is_finite() && *x >= 0.0)) || w.iter().all(|&x| x == 0.0) {
            return Err(error(format!(
                "argument `weights` = {w:?}: three finite numbers >= 0, at least one positive"
            )));
        }
        cfg.weights = w;
    }
    cfg.time_limit_s = time_limit_s;
    check_ga_size(&cfg)?;
    let started = py
        .detach(|| plan_from_start(&sc, &cfg))
        .map_err(|e| error(format!("planning {}: {e}", sc.name)))?;
    let file = PlanFile::new(&started.plan, &sc, &started.world);
    to_json(&PlanOut {
        plan: &file,
        history: &started.plan.history,
        routes_offered: started.routes_offered,
    })
}

/// What `plan` returns (a struct, so that the keys keep the records' field order).
#[derive(serde::Serialize)]
struct PlanOut<'a> {
    plan: &'a PlanFile,
    history: &'a [autopark::planning::optimiser::GenerationRecord],
    routes_offered: usize,
}

/// The GA's size bounds, as `autopark plan` checks them.
fn check_ga_size(cfg: &OptimiserConfig) -> PyResult<()> {
    let (p, g) = (cfg.population, cfg.generations);
    if p < 2 {
        return Err(error(format!(
            "argument `population` = {p}: must be at least 2"
        )));
    }
    if g < 1 {
        return Err(error(format!(
            "argument `generations` = {g}: must be at least 1"
        )));
    }
    if let Some(t) = cfg.time_limit_s {
        if !(t.is_finite() && t > 0.0) {
            return Err(error(format!(
                "argument `time_limit_s` = {t}: must be finite and > 0"
            )));
        }
    }
    let n = p.saturating_mul(g);
    if n > MAX_GA_EVALUATIONS && cfg.time_limit_s.is_none() {
        return Err(error(format!(
            "population {p} x generations {g} = {n} evaluations: must be at most {MAX_GA_EVALUATIONS} (or give time_limit_s)"
        )));
    }
    Ok(())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    Ok(())
}
