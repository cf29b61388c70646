//! The fleet's `report.html`: the lot, every car with its id at the current time, the
//! resources each car holds then (tinted in its colour), who waits, and the marking of
//! the resource places over time (resources held per car), with play/pause and a time
//! slider. One self-contained file, as `report.rs` writes for one car.

use anyhow::{Context, Result};
use autopark::io::fleet_record::FleetRecord;
use autopark::kernel::resources::ResourceMap;
use autopark::kernel::routes::KernelRoutes;
use autopark::model::scenario::Scenario;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

const TEMPLATE: &str = include_str!("assets/fleet_report.html");

/// The page for a fleet run of `sc`.
pub fn render(sc: &Scenario, r: &FleetRecord) -> Result<String> {
    // The resources as the simulator cut them: from the lot with every space free.
    let mut all_free = sc.clone();
    for s in &mut all_free.spaces {
        s.occupied = false;
    }
    all_free.cars.clear();
    let kernel = KernelRoutes::new(&all_free).context("the lot's aisle grid")?;
    let map = ResourceMap::for_network(sc, kernel.kernel().lot().grid());
    let resources: BTreeMap<String, Vec<[f64; 2]>> = map
        .resources()
        .iter()
        .map(|res| {
            (
                res.name.clone(),
                res.rect.corners().iter().map(|c| [c.x, c.y]).collect(),
            )
        })
        .collect();
    let (lo, hi) = (sc.drivable.aabb_min(), sc.drivable.aabb_max());
    let v = &sc.vehicle;
    let data = json!({
        "bounds": [lo.x, lo.y, hi.x, hi.y],
        "drivable": sc.drivable.vertices().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        "obstacles": sc.obstacles.iter().map(|o| json!({
            "polygon": o.polygon.vertices().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "spaces": sc.spaces.iter().map(|s| json!({
            "id": s.id,
            "corners": s.corners().iter().map(|c| [c.x, c.y]).collect::<Vec<_>>(),
            "occupied_at_start": s.occupied,
        })).collect::<Vec<_>>(),
        "vehicle": {
            "width": v.width, "wheelbase": v.wheelbase,
            "front_overhang": v.front_overhang, "rear_overhang": v.rear_overhang,
        },
        "resources": resources,
        "record": r,
    });
    let blob = serde_json::to_string(&data)?.replace("</", "<\\/");
    Ok(TEMPLATE.replace("/*FLEET_DATA*/null", &blob))
}

/// Writes `report.html` into `out`.
pub fn write(sc: &Scenario, r: &FleetRecord, out: &Path) -> Result<()> {
    let path = out.join("report.html");
    std::fs::write(&path, render(sc, r)?).with_context(|| format!("writing {}", path.display()))
}
