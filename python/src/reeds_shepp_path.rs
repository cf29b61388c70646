//! `autopark.reeds_shepp`: the shortest Reeds-Shepp path between two poses.

use crate::error;
use pyo3::prelude::*;
use reeds_shepp::Steer;

/// The shortest path from `start` to `goal` (`(x, y, theta_rad)`) with turning radius
/// `radius` (m): `(length_m, word, [(steer, length_m)...], samples)` where steer is
/// `"L"`, `"S"` or `"R"`, a segment length is negative in reverse, and `samples` is
/// `[[x, y, theta, kappa, s]...]` every `step` m (none when `step` is None).
#[pyfunction]
#[pyo3(signature = (start, goal, radius, step=None))]
#[allow(clippy::type_complexity)]
fn rs_shortest(
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    radius: f64,
    step: Option<f64>,
) -> PyResult<(f64, String, Vec<(String, f64)>, Vec<[f64; 5]>)> {
    let path = reeds_shepp::solve(start, goal, radius).map_err(error)?;
    let segments = path
        .segments
        .iter()
        .map(|s| {
            let k = match s.kind {
                Steer::Left => "L",
                Steer::Straight => "S",
                Steer::Right => "R",
            };
            (k.to_string(), s.length)
        })
        .collect();
    let samples = match step {
        None => Vec::new(),
        Some(h) => path
            .sample(start, radius, h)
            .map_err(error)?
            .iter()
            .map(|q| [q.x, q.y, q.theta, q.kappa, q.s])
            .collect(),
    };
    Ok((path.length, path.word(), segments, samples))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rs_shortest, m)?)?;
    Ok(())
}
