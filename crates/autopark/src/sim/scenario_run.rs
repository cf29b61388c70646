//! A single-car scenario run as `autopark run` does it: the lot's Petri-net kernel as the
//! route source, the scenario's own simulation options, the guard on or off. The CLI and
//! the Python package both call this, so that a `run.json` and a Python `simulate(...)`
//! of the same scenario and seed are the same record.

use crate::control::TwoStageController;
use crate::io::run_record::RunRecord;
use crate::kernel::routes::KernelRoutes;
use crate::kernel::KernelError;
use crate::model::scenario::Scenario;
use crate::sim::{simulate, SimOptions};

/// Plans, drives and re-plans `sc` with `ctrl`; `guard` is the safety stop before a
/// motion that would touch (the CLI's default; `--no-guard` turns it off).
pub fn run_scenario(
    sc: &Scenario,
    ctrl: &mut TwoStageController,
    guard: bool,
) -> Result<RunRecord, KernelError> {
    let mut source = KernelRoutes::new(sc)?;
    let mut opts = SimOptions::from_scenario(sc);
    opts.guard = guard;
    Ok(simulate(sc, ctrl, &mut source, &opts))
}
