//! `autopark regions`: the paper's Fig. 6 for a space and Fig. 7 for the lot.

use crate::plot::{bounds, draw_lot, init_font, size_for};
use anyhow::{Context, Result};
use autopark::manoeuvre::regions::{region_map, Grid, RegionMap, StartRegion};
use autopark::model::scenario::Scenario;
use autopark::model::settings::Family;
use plotters::prelude::*;
use std::path::PathBuf;

/// Arguments of `autopark regions`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Only this space (default: every space).
    #[arg(long)]
    space: Option<String>,
    /// Manoeuvre family: quintic or arcs (default: the scenario's).
    #[arg(long)]
    family: Option<Family>,
    /// Grid step, metres.
    #[arg(long, default_value_t = 0.1)]
    step: f64,
    /// Output directory.
    #[arg(long, default_value = "out/regions")]
    out: PathBuf,
}

/// The paper's colours: region 1 green, 2 red, 3 yellow, 4 blue.
fn colour(r: StartRegion) -> RGBColor {
    match r {
        StartRegion::Feasible => RGBColor(60, 170, 80),
        StartRegion::Collision => RGBColor(220, 70, 60),
        StartRegion::Curvature => RGBColor(240, 200, 60),
        StartRegion::TooClose => RGBColor(80, 120, 220),
    }
}

/// Runs the classification and writes `regions.csv` and `regions.png`.
pub fn run(args: Args) -> Result<()> {
    if !(args.step.is_finite() && args.step >= 0.01 && args.step <= 2.0) {
        anyhow::bail!("--step {}: must be a grid step in [0.01, 2] m", args.step);
    }
    let sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("loading {}", args.scenario.display()))?;
    let family = args.family.unwrap_or(sc.planner.family);
    let spaces: Vec<_> = match &args.space {
        Some(id) => vec![sc.space(id).with_context(|| {
            format!(
                "--space {id}: no such space in {} (it has {})",
                args.scenario.display(),
                sc.spaces
                    .iter()
                    .map(|s| s.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?],
        None => sc.spaces.iter().collect(),
    };
    let grid = Grid {
        step_m: args.step,
        ..Grid::default()
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let maps: Vec<RegionMap> = spaces
        .iter()
        .map(|s| region_map(&sc, s, family, &grid))
        .collect();

    let csv_path = args.out.join("regions.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .with_context(|| format!("writing {}", csv_path.display()))?;
    w.write_record(["space", "family", "x", "y", "region"])?;
    for m in &maps {
        for c in &m.cells {
            w.write_record([
                m.space.clone(),
                m.family.to_string(),
                format!("{:.3}", c.world.x),
                format!("{:.3}", c.world.y),
                c.region.number().to_string(),
            ])?;
        }
    }
    w.flush()?;
    println!(
        "family {family}, grid {} m, {} x {} m per space",
        args.step,
        grid.x_max - grid.x_min,
        grid.y_max - grid.y_min
    );
    for m in &maps {
        let c = m.counts();
        println!(
            "{}: region 1 (ready for parking) {} cells, 2 (collision) {}, 3 (curvature) {}, 4 (too close) {}{}",
            m.space,
            c[1],
            c[2],
            c[3],
            c[4],
            if c[1] == 0 { "  -> no start position parks in one manoeuvre" } else { "" }
        );
    }
    let png = args.out.join("regions.png");
    draw(&sc, &maps, family, args.step, &png)?;
    println!("wrote {} and {}", csv_path.display(), png.display());
    Ok(())
}

fn draw(
    sc: &Scenario,
    maps: &[RegionMap],
    family: Family,
    step: f64,
    path: &std::path::Path,
) -> Result<()> {
    init_font();
    let b = bounds(sc);
    let size = size_for(b, 40.0);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let title = if maps.len() == 1 {
        format!(
            "Regions of {} ({family}): 1 green, 2 red, 3 yellow, 4 blue",
            maps[0].space
        )
    } else {
        format!("Ready-for-parking regions (region 1, {family}) of every space")
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(b.0..b.1, b.2..b.3)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let h = step * 0.5;
    for m in maps {
        let only_feasible = maps.len() > 1;
        chart
            .draw_series(
                m.cells
                    .iter()
                    .filter(|c| !only_feasible || c.region == StartRegion::Feasible)
                    .map(|c| {
                        Rectangle::new(
                            [
                                (c.world.x - h, c.world.y - h),
                                (c.world.x + h, c.world.y + h),
                            ],
                            colour(c.region).mix(0.55).filled(),
                        )
                    }),
            )
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    let world = sc.world();
    draw_lot(&mut chart, sc, &world)?;
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}
