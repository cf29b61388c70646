//! The self-contained HTML report: one file, no network, no external scripts.
//!
//! The page is a template with the run's data inlined as JSON; its script draws the lot,
//! every plan (replaced ones greyed), the car along its path with play/pause and a time
//! slider, the kernel's marking at the current time, the events and the GA convergence.
//! It reports its own state in `#status` (`data-state`, `data-error`) so a headless
//! browser test can check that it ran and drew the car.

use anyhow::Result;
use autopark::io::run_record::RunRecord;
use autopark::model::limits::Limits;
use autopark::model::scenario::Scenario;
use autopark::planning::trajectory::Trajectory;
use autopark::sim::tpcap_score::Score;
use serde_json::json;

const TEMPLATE: &str = include_str!("assets/report.html");

/// The lot's drawing, shared with the live page (`live_page.rs`).
pub const LOT_VIEW_JS: &str = include_str!("assets/lot_view.js");

/// A page template with the shared drawing and `data` inlined (`</` escaped, so no
/// string in the data can end the script).
pub fn inline(template: &str, data: &serde_json::Value) -> Result<String> {
    let blob = serde_json::to_string(data)?.replace("</", "<\\/");
    Ok(template
        .replace("/*LOT_VIEW*/", LOT_VIEW_JS)
        .replace("/*RUN_DATA*/null", &blob))
}

/// The scenario's lot as the drawing takes it (`lot_view.js`): bounds, drivable area,
/// obstacles, spaces (id, corners, taken at the start) and the vehicle.
pub fn lot_json(sc: &Scenario) -> serde_json::Value {
    let lo = sc.drivable.aabb_min();
    let hi = sc.drivable.aabb_max();
    json!({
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
        })).collect::<Vec<_>>(),
        "vehicle": autopark::io::run_record::VehicleRecord::from(&sc.vehicle),
    })
}

/// Renders the report page for a run.
pub fn render(sc: &Scenario, r: &RunRecord) -> Result<String> {
    let mut data = lot_json(sc);
    if let Some(spaces) = data["spaces"].as_array_mut() {
        for s in spaces {
            let at = r
                .spaces
                .iter()
                .find(|x| Some(x.id.as_str()) == s["id"].as_str())
                .and_then(|x| x.occupied_at_s);
            s["occupied_at_s"] = json!(at);
        }
    }
    data["run"] = serde_json::to_value(r)?;
    inline(TEMPLATE, &data)
}

/// Renders the report page for a TPCAP run (local frame): the case's obstacles and goal,
/// the planned trajectory (the submission, which the page animates) with its speed and
/// steering over time against the limits, the closed-loop drive beside it, and the score.
pub fn render_tpcap(
    r: &RunRecord,
    traj: &Trajectory,
    score: &Score,
    limits: &Limits,
    origin: [f64; 2],
) -> Result<String> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut grow = |x: f64, y: f64| {
        lo = [lo[0].min(x), lo[1].min(y)];
        hi = [hi[0].max(x), hi[1].max(y)];
    };
    for o in &r.world.obstacles {
        for [x, y] in o {
            grow(*x, *y);
        }
    }
    for p in &traj.points {
        grow(p.x_m, p.y_m);
    }
    for st in &r.steps {
        grow(st.x, st.y);
    }
    let pad = 3.0;
    let (lo, hi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
    let data = json!({
        "scenario": r.scenario,
        "description": format!(
            "TPCAP case, local frame (origin {:.3}, {:.3} in the case's coordinates); the car plays the planned trajectory, the submission",
            origin[0], origin[1]
        ),
        "bounds": [lo[0], lo[1], hi[0], hi[1]],
        "drivable": [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]],
        "obstacles": r.world.obstacles.iter().enumerate().map(|(i, o)| json!({
            "name": format!("obstacle {}", i + 1),
            "kind": "other",
            "polygon": o,
        })).collect::<Vec<_>>(),
        "spaces": r.spaces.iter().map(|s| json!({
            "id": s.id,
            "corners": s.corners,
            "occupied_at_start": false,
            "occupied_at_s": null,
        })).collect::<Vec<_>>(),
        "run": r,
        "trajectory": {
            "rows": traj.points.iter().map(|p| [p.t_s, p.x_m, p.y_m, p.theta_rad, p.v_mps, p.steer_rad]).collect::<Vec<_>>(),
            "limits": limits,
            "score": score,
        },
    });
    inline(TEMPLATE, &data)
}
