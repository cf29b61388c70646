//! TPCAP cases from Python: read a case, solve it as `autopark tpcap` does, score a
//! solution as `autopark tpcap-score` does.

use crate::run::{controller, plant_preset};
use crate::{error, to_json};
use autopark::collision::Margins;
use autopark::io::tpcap_csv::TpcapCase;
use autopark::model::limits::Limits;
use autopark::model::path::Gear;
use autopark::sim::tpcap::{solve, tpcap_vehicle, SolveOptions};
use pyo3::prelude::*;

fn case_of(obj: &Bound<'_, PyAny>) -> PyResult<TpcapCase> {
    pythonize::depythonize(obj).map_err(|e| error(format!("argument `case`: {e}")))
}

fn limits(v_max: f64, a_max: f64, phi_max: f64, omega_max: f64) -> PyResult<Limits> {
    let l = Limits {
        v_mps: v_max,
        a_mps2: a_max,
        phi_rad: phi_max,
        omega_rad_s: omega_max,
    };
    l.check().map_err(error)?;
    Ok(l)
}

/// Parses a TPCAP case file's text; errors name `name`, the token and the line. Returns
/// the case's fields as a dict.
#[pyfunction]
fn tpcap_parse<'py>(py: Python<'py>, name: &str, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let case = autopark::io::tpcap_csv::parse(name, text).map_err(error)?;
    pythonize::pythonize(py, &case).map_err(error)
}

/// Solves a case: hybrid A*, smoothing, timing and the time-optimal refinement (`refine`;
/// off with `smooth` too, as `autopark tpcap --no-smooth`), then the drive on the plant. Returns
/// `{"record": <run.json>, "trajectory": [[t, x, y, theta, v, phi, a, omega, gear (+1 forward, -1 reverse)]...],
/// "solution_csv": <solution.csv text>}` as JSON text.
#[pyfunction]
#[pyo3(signature = (case, margin=0.1, max_time_s=10.0, plant="realistic", seed=0, smooth=true,
    v_max=2.5, a_max=1.0, phi_max=0.7, omega_max=0.5, refine=true))]
#[allow(clippy::too_many_arguments)]
fn tpcap_solve(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    margin: f64,
    max_time_s: f64,
    plant: &str,
    seed: u64,
    smooth: bool,
    v_max: f64,
    a_max: f64,
    phi_max: f64,
    omega_max: f64,
    refine: bool,
) -> PyResult<String> {
    let case = case_of(case)?;
    if !(margin.is_finite() && (0.0..=5.0).contains(&margin)) {
        return Err(error(format!(
            "argument `margin` = {margin}: must lie in [0, 5] m"
        )));
    }
    if !(max_time_s.is_finite() && max_time_s > 0.0) {
        return Err(error(format!(
            "argument `max_time_s` = {max_time_s}: must be finite and > 0"
        )));
    }
    let mut opts = SolveOptions {
        margins: Margins::uniform(margin),
        ..SolveOptions::default()
    };
    opts.search.max_time_s = max_time_s;
    opts.plant = plant_preset(plant)?;
    opts.plant_seed = seed;
    opts.timing.limits = limits(v_max, a_max, phi_max, omega_max)?;
    opts.timing.smooth = smooth;
    if !(smooth && refine) {
        opts.timing.time_optimal = None;
    }
    let mut ctrl = controller(None, "")?;
    let solved = py
        .detach(|| solve(&case, &tpcap_vehicle(), &mut ctrl, &opts))
        .map_err(|e| error(format!("solving {}: {e}", case.name)))?;
    let trajectory: Vec<[f64; 9]> = solved
        .planned
        .trajectory
        .points
        .iter()
        .map(|r| {
            let p = solved.planned.local.to_case(r.pose());
            // +1 forward, -1 reverse.
            let gear = if r.gear == Gear::Forward { 1.0 } else { -1.0 };
            [
                r.t_s,
                p.x,
                p.y,
                r.theta_rad,
                r.v_mps,
                r.steer_rad,
                r.accel_mps2,
                r.steer_rate_rad_s,
                gear,
            ]
        })
        .collect();
    // As `autopark tpcap` writes solution.csv.
    let csv = autopark::io::tpcap_solution::to_text(&solved.solution_rows());
    to_json(&SolveOut {
        record: &solved.record,
        trajectory,
        solution_csv: csv,
    })
}

/// What `tpcap_solve` returns (a struct, so that the keys keep the records' field order).
#[derive(serde::Serialize)]
struct SolveOut<'a> {
    record: &'a autopark::io::run_record::RunRecord,
    trajectory: Vec<[f64; 9]>,
    solution_csv: String,
}

/// Scores a solution (the text of a `t,x,y,theta` CSV; errors name `file` and the line)
/// as TPCAP does; returns `score.json` as text.
#[pyfunction]
#[pyo3(signature = (case, text, file="solution", v_max=2.5, a_max=1.0, phi_max=0.7, omega_max=0.5))]
#[allow(clippy::too_many_arguments)]
fn tpcap_score(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    text: &str,
    file: &str,
    v_max: f64,
    a_max: f64,
    phi_max: f64,
    omega_max: f64,
) -> PyResult<String> {
    let case = case_of(case)?;
    let limits = limits(v_max, a_max, phi_max, omega_max)?;
    let rows = autopark::io::tpcap_solution::parse(text, file).map_err(error)?;
    let score =
        py.detach(|| autopark::sim::tpcap_score::score(&case, &tpcap_vehicle(), &rows, &limits));
    to_json(&score)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(tpcap_parse, m)?)?;
    m.add_function(wrap_pyfunction!(tpcap_solve, m)?)?;
    m.add_function(wrap_pyfunction!(tpcap_score, m)?)?;
    Ok(())
}
