//! Scenarios from Python: TOML text as `autopark run` reads it, or a dict with the same
//! fields (`Scenario.from_dict`), checked by the library's one scenario check.

use crate::error;
use autopark::io::scenario_toml::{check, parse_raw, ScenarioFile};
use autopark::model::scenario::Scenario;
use pyo3::prelude::*;

/// The unchecked fields of a Python `autopark.Scenario`: its TOML text (`_toml`) when
/// it came from TOML, else its dict (`_data`); `_file` names it in errors.
pub(crate) fn raw(obj: &Bound<'_, PyAny>) -> PyResult<(ScenarioFile, String)> {
    let file: String = obj.getattr("_file")?.extract()?;
    let toml = obj.getattr("_toml")?;
    if !toml.is_none() {
        let text: String = toml.extract()?;
        return Ok((parse_raw(&text, &file).map_err(error)?, file));
    }
    let data = obj.getattr("_data")?;
    let mut de = pythonize::Depythonizer::from_object(&data);
    match serde_path_to_error::deserialize::<_, ScenarioFile>(&mut de) {
        Ok(raw) => Ok((raw, file)),
        Err(e) => {
            let path = e.path().to_string();
            Err(error(format!(
                "{file}: field `{path}`: {}",
                e.into_inner().to_string().trim_end()
            )))
        }
    }
}

/// The checked scenario of a Python `autopark.Scenario` (single-car: `[[cars]]` are
/// refused here, the fleet has no Python entry yet).
pub(crate) fn checked(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    let (raw, file) = raw(obj)?;
    let sc = check(raw, &file).map_err(error)?;
    if !sc.cars.is_empty() {
        return Err(error(format!(
            "{file}: field `cars`: {} cars: fleet scenarios are run by `autopark run`, not from Python yet",
            sc.cars.len()
        )));
    }
    Ok(sc)
}

/// Checks a scenario and returns its fields as a dict (what `Scenario.from_dict`
/// takes back). Raises `AutoparkError` naming the field, the value and the rule.
#[pyfunction]
fn scenario_to_dict<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (raw, file) = raw(scenario)?;
    check(raw.clone(), &file).map_err(error)?;
    pythonize::pythonize(py, &raw).map_err(error)
}

/// The checked scenario's summary: name, space ids, start pose `(x, y, theta_rad)`.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn scenario_summary(
    scenario: &Bound<'_, PyAny>,
) -> PyResult<(String, Vec<String>, (f64, f64, f64))> {
    let sc = checked(scenario)?;
    let ids = sc.spaces.iter().map(|s| s.id.clone()).collect();
    Ok((sc.name, ids, (sc.start.x, sc.start.y, sc.start.theta)))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(scenario_to_dict, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_summary, m)?)?;
    Ok(())
}
