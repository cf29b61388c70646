//! `report.html` of a fleet run: one self-contained file (no network) that draws the lot,
//! the fleet net's resource boxes filled in the colour of the car that holds each at the
//! current time, and every car with its id where it stands, with play/pause and a time
//! slider; a table of the cars. Reports its state in `#status` as the run report does.

use anyhow::{Context, Result};
use autopark::io::fleet_record::FleetRecord;
use autopark::kernel::resources::ResourceMap;
use autopark::kernel::routes::KernelRoutes;
use autopark::model::fleet::CarKind;
use autopark::model::scenario::Scenario;
use serde_json::json;

const TEMPLATE: &str = include_str!("assets/fleet_report.html");

/// Renders the page.
pub fn render(sc: &Scenario, r: &FleetRecord) -> Result<String> {
    let mut free = sc.clone();
    free.spaces.iter_mut().for_each(|s| s.occupied = false);
    free.cars.clear();
    let kernel = KernelRoutes::new(&free).context("building the lot's grid for the report")?;
    let map = ResourceMap::new(sc, kernel.kernel().lot().grid());
    let homes: serde_json::Map<String, serde_json::Value> = sc
        .cars
        .iter()
        .filter_map(|c| match &c.kind {
            CarKind::Leave { space, .. } => sc.space(space).map(|s| {
                let p = s.goal_pose(&sc.vehicle);
                (c.id.clone(), json!({"x": p.x, "y": p.y, "theta": p.theta}))
            }),
            CarKind::Park { .. } => None,
        })
        .collect();
    let leaving: Vec<&str> = sc
        .cars
        .iter()
        .filter_map(|c| match &c.kind {
            CarKind::Leave { space, .. } => Some(space.as_str()),
            CarKind::Park { .. } => None,
        })
        .collect();
    let lo = sc.drivable.aabb_min();
    let hi = sc.drivable.aabb_max();
    let v = &sc.vehicle;
    let data = json!({
        "scenario": sc.name,
        "bounds": [lo.x, lo.y, hi.x, hi.y],
        "drivable": sc.drivable.vertices().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        "obstacles": sc.obstacles.iter().map(|o| json!({
            "polygon": o.polygon.vertices().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "fixed": sc.spaces.iter().filter(|s| s.occupied && !leaving.contains(&s.id.as_str())).map(|s| json!({
            "corners": s.corners().iter().map(|c| [c.x, c.y]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "resources": map.resources().iter().map(|b| json!({
            "name": b.name,
            "corners": b.rect.corners().iter().map(|c| [c.x, c.y]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "vehicle": {"width": v.width, "front": v.wheelbase + v.front_overhang, "rear": v.rear_overhang},
        "homes": homes,
        "run": r,
    });
    let blob = serde_json::to_string(&data)?.replace("</", "<\\/");
    Ok(TEMPLATE.replace("/*FLEET_DATA*/null", &blob))
}
