//! `autopark track-bench SCENARIO`: steering laws compared on the same plans and cars
//! (`autopark::sim::track_bench`); prints the table, writes `track_bench.csv`,
//! `summary.json` and `tracking.png`.

use crate::plot::{init_font, pe};
use anyhow::{bail, Context, Result};
use autopark::control::{SteeringLaw, BENCH_LAWS};
use autopark::sim::track_bench::{run_bench, summarise_bench, BenchConfig, BenchRun, LawSummary};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Arguments of `autopark track-bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// The car: `ideal`, `realistic` or `harsh` (default: the scenario's [plant]).
    #[arg(long)]
    plant: Option<String>,
    /// Steering laws, comma-separated (default: all six).
    #[arg(
        long,
        default_value = "fuzzy-ff,fuzzy,ff,pure-pursuit,stanley,rear-wheel"
    )]
    controllers: String,
    /// Variations (each planned once and driven by every law).
    #[arg(long, default_value_t = 100)]
    runs: usize,
    /// Seed; variation i is drawn from (seed, i) as in `batch`.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Keep the scenario's start (default: a random start in the aisle per variation).
    #[arg(long)]
    scenario_start: bool,
    /// Occupy each space with this probability (default: the scenario's occupancy).
    #[arg(long)]
    random_occupancy: Option<f64>,
    /// Share of the largest curvature the planner leaves to the controller.
    #[arg(long)]
    curvature_reserve: Option<f64>,
    /// Fuzzy controller FLL file (default: the scenario's, else the shipped one).
    #[arg(long)]
    controller: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out/track-bench")]
    out: PathBuf,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let mut sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("loading {}", args.scenario.display()))?;
    let plant_args = crate::common::PlantArgs {
        plant: args.plant.clone(),
        no_guard: true,
        curvature_reserve: args.curvature_reserve,
    };
    plant_args.apply(&mut sc)?;
    let mut laws: Vec<SteeringLaw> = Vec::new();
    for name in args
        .controllers
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
    {
        let law: SteeringLaw = name
            .parse()
            .map_err(|e: String| anyhow::anyhow!("argument `--controllers`: {e}"))?;
        if law == SteeringLaw::FuzzyPursuit {
            bail!("argument `--controllers`: `fuzzy-pursuit` runs the paper's own loop, not the bench's; use `fuzzy`");
        }
        if !laws.contains(&law) {
            laws.push(law);
        }
    }
    let cfg = BenchConfig {
        runs: args.runs,
        seed: args.seed,
        plant: sc.plant,
        laws: if laws.is_empty() {
            BENCH_LAWS.to_vec()
        } else {
            laws
        },
        random_start: !args.scenario_start,
        random_occupancy: args.random_occupancy,
    };
    cfg.validate().map_err(|e| anyhow::anyhow!("{e}"))?;
    let ctrl = crate::files::controller(args.controller.as_deref(), Some(&sc))?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let wall = std::time::Instant::now();
    let rows = run_bench(&sc, &cfg, &ctrl, &|| ()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let table = summarise_bench(&rows, &cfg.laws);
    print_table(&table, &cfg, wall.elapsed().as_secs_f64());
    write_csv(&args.out.join("track_bench.csv"), &table)?;
    write_runs(&args.out.join("runs.csv"), &rows)?;
    let json = args.out.join("summary.json");
    std::fs::write(&json, serde_json::to_string_pretty(&table)?)
        .with_context(|| format!("writing {}", json.display()))?;
    draw(&args.out.join("tracking.png"), &sc, &cfg, &rows, &table)?;
    println!(
        "wrote        {}/track_bench.csv, runs.csv, summary.json, tracking.png",
        args.out.display()
    );
    Ok(())
}

fn print_table(table: &[LawSummary], cfg: &BenchConfig, wall_s: f64) {
    println!(
        "{} variations, each planned once and driven by every law; guard off; {:.1} s",
        cfg.runs, wall_s
    );
    println!(
        "{:<13} {:>7} {:>15} {:>6} {:>22} {:>15} {:>13} {:>7}",
        "law",
        "parked",
        "95% Wilson",
        "guard",
        "lateral p50/p95/max m",
        "final p50/p95 m",
        "deg p50/p95",
        "time s"
    );
    for r in table {
        println!(
            "{:<13} {:>3}/{:<3} {:>6.1}-{:<6.1}% {:>6} {:>7.3}/{:.3}/{:.3} {:>8.3}/{:.3} {:>6.2}/{:.2} {:>7.1}",
            r.law.name(),
            r.parked,
            r.runs,
            100.0 * r.parked_95[0],
            100.0 * r.parked_95[1],
            r.guard_stops,
            r.lateral_m[0],
            r.lateral_m[1],
            r.lateral_m[2],
            r.final_m[0],
            r.final_m[1],
            r.final_deg[0],
            r.final_deg[1],
            r.time_s_p50
        );
    }
}

fn write_csv(path: &Path, table: &[LawSummary]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record([
        "law",
        "runs",
        "parked",
        "parked_lo",
        "parked_hi",
        "guard_stops",
        "lateral_p50_m",
        "lateral_p95_m",
        "lateral_max_m",
        "final_p50_m",
        "final_p95_m",
        "final_p50_deg",
        "final_p95_deg",
        "time_p50_s",
    ])?;
    for r in table {
        let f = |v: f64| format!("{v:.4}");
        w.write_record([
            r.law.name().to_string(),
            r.runs.to_string(),
            r.parked.to_string(),
            f(r.parked_95[0]),
            f(r.parked_95[1]),
            r.guard_stops.to_string(),
            f(r.lateral_m[0]),
            f(r.lateral_m[1]),
            f(r.lateral_m[2]),
            f(r.final_m[0]),
            f(r.final_m[1]),
            f(r.final_deg[0]),
            f(r.final_deg[1]),
            f(r.time_s_p50),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// One row per variation and law.
fn write_runs(path: &Path, rows: &[BenchRun]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record([
        "variation",
        "law",
        "planned",
        "parked",
        "touching_motions",
        "lateral_p95_m",
        "lateral_max_m",
        "final_error_m",
        "final_error_deg",
        "time_s",
    ])?;
    for r in rows {
        let p95 = autopark::sim::batch::percentile(&r.lateral_m, 95.0).unwrap_or(f64::NAN);
        let max = r.lateral_m.iter().copied().fold(f64::NAN, f64::max);
        w.write_record([
            r.index.to_string(),
            r.law.name().to_string(),
            r.planned.to_string(),
            r.parked.to_string(),
            r.touching_motions.to_string(),
            format!("{p95:.4}"),
            format!("{max:.4}"),
            format!("{:.4}", r.final_error.0),
            format!("{:.3}", r.final_error.1),
            format!("{:.2}", r.time_s),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// Left: variation 0's reference and every law's true rear-axle track on the lot.
/// Right: the share of steps within each lateral deviation, per law.
fn draw(
    file: &Path,
    sc: &autopark::model::scenario::Scenario,
    cfg: &BenchConfig,
    rows: &[BenchRun],
    table: &[LawSummary],
) -> Result<()> {
    init_font();
    let colours = [
        RGBColor(200, 30, 30),
        RGBColor(30, 120, 200),
        RGBColor(40, 160, 60),
        RGBColor(200, 120, 20),
        RGBColor(140, 60, 180),
        RGBColor(80, 80, 80),
    ];
    let root = BitMapBackend::new(file, (1500, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (left, right) = root.split_horizontally(850);
    let b = crate::plot::bounds(sc);
    let mut chart = ChartBuilder::on(&left)
        .caption(
            "variation 0: reference (black) and each law's true path",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(b.0..b.1, b.2..b.3)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .x_desc("x, m")
        .y_desc("y, m")
        .draw()
        .map_err(pe)?;
    let first: Vec<&BenchRun> = rows.iter().filter(|r| r.index == 0).collect();
    // Variation 0's lot: its occupancy, drawn again from the same seed.
    let batch = autopark::sim::batch::BatchConfig {
        runs: cfg.runs,
        seed: cfg.seed,
        random_start: cfg.random_start,
        random_occupancy: cfg.random_occupancy,
        ..Default::default()
    };
    let kernel = autopark::kernel::Kernel::new(sc).ok();
    let v = autopark::sim::batch::variation(sc, &batch, 0, kernel.as_ref());
    let sc0 = autopark::sim::batch::apply(sc, &v, None);
    let lot = autopark::model::lot_state::LotState::new(&sc0);
    crate::plot::draw_lot(&mut chart, &sc0, &lot.world(&sc0))?;
    if let Some(r) = first.iter().find(|r| !r.reference_xy.is_empty()) {
        chart
            .draw_series(std::iter::once(PathElement::new(
                r.reference_xy
                    .iter()
                    .map(|p| (p[0], p[1]))
                    .collect::<Vec<_>>(),
                BLACK.stroke_width(3),
            )))
            .map_err(pe)?;
    }
    for (k, r) in first.iter().enumerate() {
        let c = colours[k % colours.len()];
        chart
            .draw_series(std::iter::once(PathElement::new(
                r.xy.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                c.stroke_width(1),
            )))
            .map_err(pe)?
            .label(r.law.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(pe)?;
    let top = table
        .iter()
        .map(|t| t.lateral_m[1])
        .filter(|v| v.is_finite())
        .fold(0.05f64, f64::max)
        * 1.5;
    let mut cdf = ChartBuilder::on(&right)
        .caption(
            "lateral deviation, all steps of all variations",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..top, 0.0..1.0)
        .map_err(pe)?;
    cdf.configure_mesh()
        .x_desc("lateral deviation, m")
        .y_desc("share of steps within")
        .draw()
        .map_err(pe)?;
    for (k, t) in table.iter().enumerate() {
        let mut v: Vec<f64> = rows
            .iter()
            .filter(|r| r.law == t.law)
            .flat_map(|r| r.lateral_m.iter().copied())
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        let n = v.len().max(1) as f64;
        let step = (v.len() / 400).max(1);
        let pts: Vec<(f64, f64)> = v
            .iter()
            .enumerate()
            .step_by(step)
            .map(|(i, &x)| (x.min(top), (i + 1) as f64 / n))
            .collect();
        let c = colours[k % colours.len()];
        cdf.draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(2))))
            .map_err(pe)?
            .label(format!("{} (p95 {:.3} m)", t.law.name(), t.lateral_m[1]))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    cdf.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}
