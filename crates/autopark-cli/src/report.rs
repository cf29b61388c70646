//! The self-contained HTML report: one file, no network, no external scripts.
//!
//! The page is a template with the run's data inlined as JSON; its script draws the lot,
//! every plan (replaced ones greyed), the car along its path with play/pause and a time
//! slider, the kernel's marking at the current time, the events and the GA convergence.
//! It reports its own state in `#status` (`data-state`, `data-error`) so a headless
//! browser test can check that it ran and drew the car.

use anyhow::Result;
use autopark::io::run_record::RunRecord;
use autopark::model::scenario::Scenario;
use serde_json::json;

const TEMPLATE: &str = include_str!("assets/report.html");

/// Renders the report page for a run.
pub fn render(sc: &Scenario, r: &RunRecord) -> Result<String> {
    let lo = sc.drivable.aabb_min();
    let hi = sc.drivable.aabb_max();
    let data = json!({
        "scenario": sc.name,
        "description": sc.description,
        "bounds": [lo.x, lo.y, hi.x, hi.y],
        "drivable": sc.drivable.vertices().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
        "obstacles": sc.obstacles.iter().map(|o| json!({
            "name": o.id.to_string(),
            "kind": o.kind,
            "polygon": o.polygon.vertices().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "spaces": sc.spaces.iter().map(|s| json!({
            "id": s.id,
            "corners": s.corners().iter().map(|c| [c.x, c.y]).collect::<Vec<_>>(),
            "occupied_at_start": s.occupied,
            "occupied_at_s": r.spaces.iter().find(|x| x.id == s.id).and_then(|x| x.occupied_at_s),
        })).collect::<Vec<_>>(),
        "run": r,
    });
    let blob = serde_json::to_string(&data)?.replace("</", "<\\/");
    Ok(TEMPLATE.replace("/*RUN_DATA*/null", &blob))
}
