//! One plan from the scenario's start, as `autopark plan` makes it: the kernel's routes,
//! hybrid A* connections where they cannot reach, the GA over them. The CLI and the
//! Python package both call this, so that their `plan.json` and `plan(...).to_dict()`
//! are the same.

use crate::collision::World;
use crate::kernel::routes::KernelRoutes;
use crate::kernel::KernelError;
use crate::manoeuvre::cache::LazyCaches;
use crate::model::lot_state::LotState;
use crate::model::scenario::Scenario;
use crate::planning::optimiser::{OptimiserConfig, Plan, PlanError};

/// A plan from the start, with what was offered and built on the way.
#[derive(Debug, Clone)]
pub struct StartPlan {
    /// The plan chosen.
    pub plan: Plan,
    /// Routes the GA chose among.
    pub routes_offered: usize,
    /// The obstacles the plan avoided (occupied spaces included).
    pub world: World,
    /// Manoeuvre caches computed, and moved from a space that shares its key.
    pub caches_computed_and_moved: (usize, usize),
}

/// Why no plan came out of [`plan_from_start`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StartPlanError {
    /// The lot's net could not be built.
    #[error("building the Petri net kernel: {0}")]
    Kernel(#[from] KernelError),
    /// The GA found nothing.
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// Plans from `sc.start` with the GA settings `cfg` (see
/// [`OptimiserConfig::from_scenario`]).
pub fn plan_from_start(sc: &Scenario, cfg: &OptimiserConfig) -> Result<StartPlan, StartPlanError> {
    let lot = LotState::new(sc);
    let mut source = KernelRoutes::new(sc)?;
    // Built for the spaces the kernel's routes lead to, when the plan first needs them.
    let caches = LazyCaches::new();
    let world = lot.world(sc);
    let (routes, planned) = crate::planning::plan(
        &mut source,
        sc,
        &world,
        &caches,
        sc.start,
        lot.occupancy(),
        cfg,
    );
    let plan = planned?;
    Ok(StartPlan {
        plan,
        routes_offered: routes.len(),
        world,
        caches_computed_and_moved: caches.computed_and_moved(),
    })
}
