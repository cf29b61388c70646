//! `autopark paths`: the family of Eq. 6 reference paths, the paper's Fig. 2.

use crate::plot::init_font;
use anyhow::{Context, Result};
use autopark::manoeuvre::quintic::Quintic;
use autopark::model::vehicle::{Pose, Vehicle};
use plotters::prelude::*;
use std::path::PathBuf;

/// Arguments of `autopark paths`.
#[derive(clap::Args)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "out/paths")]
    out: PathBuf,
}

/// Draws quintics from several starts to the origin, marking those over kappa_max.
pub fn run(args: Args) -> Result<()> {
    init_font();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let path = args.out.join("paths.png");
    let car = Vehicle::camry();
    let root = BitMapBackend::new(&path, (900, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Eq. 6 reference paths to (0, 0, 0); dashed: curvature above kappa_max (Camry)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(-0.5f64..12.5, -0.3f64..4.5)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let goal = Pose::new(0.0, 0.0, 0.0);
    let mut rows = Vec::new();
    for (i, x_e) in [4.0, 6.0, 8.0, 10.0, 12.0].iter().enumerate() {
        for y_e in [1.0, 2.0, 3.0, 4.0] {
            let q = Quintic { x_e: *x_e, y_e };
            let seg = q.segment(&goal, 0.05);
            let pts: Vec<(f64, f64)> = seg.points.iter().map(|p| (p.pose.x, p.pose.y)).collect();
            let ok = q.is_feasible(car.kappa_max());
            let color = Palette99::pick(i).to_rgba();
            if ok {
                chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            } else {
                chart
                    .draw_series(
                        pts.chunks(6)
                            .step_by(2)
                            .map(|c| PathElement::new(c.to_vec(), color.stroke_width(1))),
                    )
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            }
            rows.push((*x_e, y_e, q.max_abs_kappa(), ok));
        }
    }
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    println!("kappa_max = {:.4} 1/m (Camry)", car.kappa_max());
    println!(
        "{:>6} {:>6} {:>12} {:>9}",
        "x_e", "y_e", "max|kappa|", "feasible"
    );
    for (x, y, k, ok) in rows {
        println!(
            "{x:>6.1} {y:>6.1} {k:>12.4} {:>9}",
            if ok { "yes" } else { "no" }
        );
    }
    println!("wrote {}", path.display());
    Ok(())
}
