//! Where the time of a garage run goes, phase by phase: the generated garage
//! (`sim::lot_gen`, two rows of parallel spaces, 70 % taken), its lot net, the first
//! plan (the kernel's routes, the candidate spaces' caches, the GA) and the drive.
//!
//! `cargo run --release -p autopark --example garage_phases -- 500 [ideal|realistic]`

use autopark::control::TwoStageController;
use autopark::io::scenario_toml;
use autopark::kernel::routes::KernelRoutes;
use autopark::manoeuvre::cache::LazyCaches;
use autopark::model::plant::PlantParams;
use autopark::sim::lot_gen::{garage, GarageSpec};
use autopark::sim::{simulate_with_caches, SimOptions};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let per_row: usize = std::env::args().nth(1).unwrap_or("500".into()).parse()?;
    let ideal = std::env::args().nth(2).is_none_or(|p| p == "ideal");
    let t = Instant::now();
    let spec = GarageSpec {
        spaces_per_row: per_row,
        ..GarageSpec::default()
    };
    let text = scenario_toml::to_text(&garage(&spec)?)?;
    let sc = scenario_toml::parse(&text, "generated")?;
    let t_gen = t.elapsed();
    let t = Instant::now();
    let mut source = KernelRoutes::new(&sc)?;
    let t_net = t.elapsed();
    let mut opts = SimOptions::from_scenario(&sc);
    if ideal {
        opts.set_plant(PlantParams::ideal());
    }
    let t = Instant::now();
    let one = autopark::manoeuvre::cache::SpaceCache::for_space(&sc, &sc.spaces[1]);
    println!(
        "one cache: {:.0} ms, {} entries",
        t.elapsed().as_secs_f64() * 1e3,
        one.entries.len()
    );
    let caches = LazyCaches::new();
    let mut ctrl = TwoStageController::paper_unoptimised();
    let t = Instant::now();
    let r = simulate_with_caches(&sc, &mut ctrl, &mut source, &opts, &caches);
    let t_sim = t.elapsed();
    let plan_ms: Vec<String> = r
        .plans
        .iter()
        .map(|p| format!("{:.0}", p.plan_ms))
        .collect();
    println!(
        "{} spaces: generate+parse {:.0} ms, lot net {:.0} ms, simulate {:.0} ms (plans {} ms; caches computed/moved {:?}), {:?} in {:?}",
        sc.spaces.len(),
        t_gen.as_secs_f64() * 1e3,
        t_net.as_secs_f64() * 1e3,
        t_sim.as_secs_f64() * 1e3,
        plan_ms.join(", "),
        caches.computed_and_moved(),
        r.outcome,
        r.space
    );
    Ok(())
}
