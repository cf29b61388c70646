//! The Python package's native module, `autopark._native`. The Python modules in
//! `python/autopark/` wrap it; each function here is a thin call into the library, and
//! every error becomes a Python exception carrying the library's message (the field,
//! the value and the rule), never a panic across the interpreter.

use pyo3::create_exception;
use pyo3::prelude::*;

mod batch;
mod fuzzy_engine;
mod petri_net;
mod reeds_shepp_path;
mod run;
mod scenario;
mod tpcap;

create_exception!(
    _native,
    AutoparkError,
    pyo3::exceptions::PyValueError,
    "An input autopark refuses: the message names the file or field, the value and the rule."
);

/// The library's error as a Python `AutoparkError` (a `ValueError`).
pub(crate) fn error(e: impl std::fmt::Display) -> PyErr {
    AutoparkError::new_err(e.to_string())
}

/// A library record as JSON text, as the CLI writes it (NaN as null); the Python side
/// reads it with `json.loads`, so that `to_dict()` equals the CLI's file.
pub(crate) fn to_json(value: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(error)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("AutoparkError", m.py().get_type::<AutoparkError>())?;
    scenario::register(m)?;
    run::register(m)?;
    batch::register(m)?;
    tpcap::register(m)?;
    fuzzy_engine::register(m)?;
    petri_net::register(m)?;
    reeds_shepp_path::register(m)?;
    Ok(())
}
