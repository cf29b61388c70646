//! `autopark.fuzzy.Engine`: the general Mamdani engine, evaluated over NumPy arrays with
//! the interpreter's lock released and the points split over the cores.

use crate::error;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use rayon::prelude::*;

/// Points per parallel chunk: each chunk clones the engine's scratch space once.
const CHUNK: usize = 4096;

/// A fuzzy engine read from FLL text.
#[pyclass(module = "autopark._native", name = "FuzzyEngine")]
pub struct FuzzyEngine {
    engine: fuzzy::Engine,
}

#[pymethods]
impl FuzzyEngine {
    /// Reads FLL text (fuzzylite's format); errors name the line and the rule.
    #[staticmethod]
    fn from_fll(text: &str) -> PyResult<FuzzyEngine> {
        Ok(FuzzyEngine {
            engine: fuzzy::fll::from_fll(text).map_err(error)?,
        })
    }

    /// The engine as FLL text.
    fn to_fll(&self) -> String {
        fuzzy::fll::to_fll(&self.engine)
    }

    /// Input names, in the order `evaluate_arrays` takes them, with their ranges.
    fn inputs(&self) -> Vec<(String, f64, f64)> {
        self.engine
            .inputs()
            .iter()
            .map(|v| (v.name.clone(), v.min, v.max))
            .collect()
    }

    /// Output names, in the order `evaluate_arrays` returns them, with their ranges.
    fn outputs(&self) -> Vec<(String, f64, f64)> {
        self.engine
            .outputs()
            .iter()
            .map(|v| (v.name.clone(), v.min, v.max))
            .collect()
    }

    /// Evaluates the engine at every point: `inputs` holds one 1-D float64 array per
    /// input (in `inputs()` order, all the same length); returns one array per output.
    /// A non-finite input raises `AutoparkError` naming the variable, the value and
    /// the point's index.
    fn evaluate_arrays<'py>(
        &self,
        py: Python<'py>,
        inputs: Vec<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
        let names: Vec<String> = self
            .engine
            .inputs()
            .iter()
            .map(|v| v.name.clone())
            .collect();
        if inputs.len() != names.len() {
            return Err(error(format!(
                "{} input arrays given: the engine has {} inputs ({})",
                inputs.len(),
                names.len(),
                names.join(", ")
            )));
        }
        let cols: Vec<Vec<f64>> = inputs
            .iter()
            .map(|a| a.as_array().iter().copied().collect())
            .collect();
        let n = cols.first().map_or(0, Vec::len);
        if let Some((i, c)) = cols.iter().enumerate().find(|(_, c)| c.len() != n) {
            return Err(error(format!(
                "input `{}`: {} points, the others {n}: every input array must have the same length",
                names.get(i).map_or("?", String::as_str),
                c.len()
            )));
        }
        let outs = self.engine.outputs().len();
        let engine = &self.engine;
        let result = py.detach(|| evaluate_all(engine, &cols, n, outs));
        let flat = result.map_err(error)?;
        Ok(flat.into_iter().map(|v| v.into_pyarray(py)).collect())
    }
}

/// Every point in parallel chunks; the first error (by point index) wins.
fn evaluate_all(
    engine: &fuzzy::Engine,
    cols: &[Vec<f64>],
    n: usize,
    outs: usize,
) -> Result<Vec<Vec<f64>>, String> {
    let starts: Vec<usize> = (0..n).step_by(CHUNK).collect();
    let parts: Vec<Result<Vec<Vec<f64>>, String>> = starts
        .par_iter()
        .map(|&s0| {
            let mut e = engine.clone();
            let end = (s0 + CHUNK).min(n);
            let mut out = vec![Vec::with_capacity(end - s0); outs];
            let mut x = vec![0.0; cols.len()];
            for i in s0..end {
                for (slot, c) in x.iter_mut().zip(cols) {
                    *slot = c.get(i).copied().unwrap_or(f64::NAN);
                }
                let r = e.evaluate(&x).map_err(|err| format!("point {i}: {err}"))?;
                for (o, v) in out.iter_mut().zip(r) {
                    o.push(v.value);
                }
            }
            Ok(out)
        })
        .collect();
    let mut all = vec![Vec::with_capacity(n); outs];
    for p in parts {
        for (a, b) in all.iter_mut().zip(p?) {
            a.extend(b);
        }
    }
    Ok(all)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FuzzyEngine>()?;
    Ok(())
}
