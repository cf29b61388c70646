//! `autopark batch`: many randomised runs of one scenario, their table, statistics and
//! histograms.

use crate::plot::init_font;
use anyhow::{bail, Context, Result};
use autopark::model::plant::Noise;
use autopark::sim::batch::{
    run_batch, summarise, BatchConfig, BatchError, BatchRow, BatchSummary, CacheStrategy,
};
use plotters::prelude::*;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `autopark batch`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Number of runs.
    #[arg(long)]
    runs: usize,
    /// Batch seed; run i is seeded from (seed, i), whatever the thread count.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Faults: `pose_m=..,heading_deg=..,steer_deg=..,steer_rate_deg_s=..` (any subset).
    #[arg(long, default_value = "")]
    noise: String,
    /// Draw each start pose in the aisle, heading along it within 5 degrees.
    #[arg(long)]
    random_start: bool,
    /// Occupy each space with this probability (default: the scenario's occupancy).
    #[arg(long)]
    random_occupancy: Option<f64>,
    /// Probability that a run gets one occupancy event (a random free space taken at a
    /// random time while driving).
    #[arg(long, default_value_t = 0.0)]
    events_rate: f64,
    /// Cache sharing: `neighbours` (each space's cache keyed by its neighbours'
    /// occupancy) or `all-free` (one set for the empty lot).
    #[arg(long, default_value = "neighbours")]
    cache: String,
    /// Stop starting runs after this many seconds; the summary covers the runs done
    /// (always runs 0..k, whatever the thread count).
    #[arg(long)]
    time_limit_s: Option<f64>,
    /// Controller FLL file (default: the scenario's, else the shipped one).
    #[arg(long)]
    controller: Option<PathBuf>,
    #[command(flatten)]
    plant: crate::common::PlantArgs,
    /// Steering law: fuzzy-ff (the simulator's), fuzzy, ff, pure-pursuit, stanley,
    /// rear-wheel.
    #[arg(long, default_value = "fuzzy-ff")]
    law: String,
    /// Output directory.
    #[arg(long, default_value = "out/batch")]
    out: PathBuf,
}

/// Reads `--noise pose_m=0.05,heading_deg=1,steer_deg=0.5,steer_rate_deg_s=30` (any
/// subset, any order; angles in degrees as people write them).
fn parse_noise(text: &str) -> Result<Noise> {
    let mut n = Noise::default();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((k, v)) = item.split_once('=') else {
            bail!("--noise `{item}`: expected key=value");
        };
        let (k, v) = (k.trim(), v.trim());
        let Ok(x) = v.parse::<f64>() else {
            bail!("--noise {k} = `{v}`: not a number");
        };
        if !(x.is_finite() && x >= 0.0) {
            bail!("--noise {k} = `{v}`: must be finite and >= 0");
        }
        match k {
            "pose_m" => n.pose_m = x,
            "heading_deg" => n.heading_rad = x.to_radians(),
            "steer_deg" => n.steer_rad = x.to_radians(),
            "steer_rate_deg_s" if x > 0.0 => n.steer_rate_limit_rad_s = Some(x.to_radians()),
            "steer_rate_deg_s" => bail!("--noise steer_rate_deg_s = `{v}`: must be > 0"),
            _ => bail!(
                "--noise `{k}`: unknown key (pose_m, heading_deg, steer_deg, steer_rate_deg_s)"
            ),
        }
    }
    Ok(n)
}

/// A batch setting out of range, named by the flag that set it.
fn flag_error(e: BatchError) -> anyhow::Error {
    let BatchError::Invalid { field, value, rule } = e;
    let flag = match field.split_once('.') {
        Some(("noise", _)) => "--noise".to_string(),
        Some(("cache", _)) => "--cache".to_string(),
        _ => format!("--{}", field.replace('_', "-")),
    };
    anyhow::anyhow!("{flag} ({field}) = {value}: {rule}")
}

/// `autopark batch`.
pub fn run(args: Args) -> Result<()> {
    let mut sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("loading {}", args.scenario.display()))?;
    args.plant.apply(&mut sc)?;
    let cache = match args.cache.as_str() {
        "neighbours" => CacheStrategy::default(),
        "all-free" => CacheStrategy::AllFree,
        other => bail!("argument `cache` = `{other}`: expected `neighbours` or `all-free`"),
    };
    let cfg = BatchConfig {
        runs: args.runs,
        seed: args.seed,
        noise: parse_noise(&args.noise)?,
        plant: Some(args.plant.plant_or(sc.plant)?),
        guard: !args.plant.no_guard,
        law: Some(
            args.law
                .parse()
                .map_err(|e: String| anyhow::anyhow!("argument `--law`: {e}"))?,
        ),
        random_start: args.random_start,
        random_occupancy: args.random_occupancy,
        events_rate: args.events_rate,
        cache,
        time_limit_s: args.time_limit_s,
    };
    cfg.validate().map_err(flag_error)?;
    let ctrl = crate::files::controller(args.controller.as_deref(), Some(&sc))?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;

    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(cfg.runs as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}",
        ) {
            b.set_style(style);
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let t0 = std::time::Instant::now();
    let (rows, store) = run_batch(&sc, &cfg, &ctrl, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let mut summary = summarise(&rows, t0.elapsed().as_secs_f64(), store.builds());
    summary.runs_requested = cfg.runs;

    write_csv(&args.out.join("batch.csv"), &rows)?;
    let json = args.out.join("summary.json");
    std::fs::write(&json, serde_json::to_string_pretty(&summary)?)
        .with_context(|| format!("writing {}", json.display()))?;
    let png = args.out.join("distributions.png");
    draw_distributions(&png, &rows).with_context(|| format!("drawing {}", png.display()))?;
    print_summary(&summary, cfg.runs, &args.out);
    Ok(())
}

fn write_csv(path: &Path, rows: &[BatchRow]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record([
        "seed",
        "outcome",
        "reason",
        "space",
        "replans",
        "gear_changes",
        "length_m",
        "collisions",
        "guard_stops",
        "touching_motions",
        "rest_caps",
        "final_error_m",
        "final_error_deg",
        "plan_ms",
    ])?;
    for r in rows {
        let outcome = serde_json::to_value(r.outcome)?
            .as_str()
            .unwrap_or_default()
            .to_string();
        w.write_record([
            r.seed.to_string(),
            outcome,
            r.reason.clone(),
            r.space.clone(),
            r.replans.to_string(),
            r.gear_changes.to_string(),
            format!("{:.3}", r.length_m),
            r.collisions.to_string(),
            r.guard_stops.to_string(),
            r.touching_motions.to_string(),
            r.rest_caps.to_string(),
            format!("{:.4}", r.final_error_m),
            format!("{:.3}", r.final_error_deg),
            format!("{:.1}", r.plan_ms),
        ])?;
    }
    w.flush()?;
    Ok(())
}

fn print_summary(s: &BatchSummary, requested: usize, out: &Path) {
    if s.runs < requested {
        println!(
            "runs         {} of {requested} requested (time limit reached)",
            s.runs
        );
    } else {
        println!("runs         {}", s.runs);
    }
    println!(
        "parked       {} ({:.2}%, 95% Wilson interval {:.2}%-{:.2}%)",
        s.parked,
        100.0 * s.success_rate,
        100.0 * s.success_rate_95[0],
        100.0 * s.success_rate_95[1]
    );
    println!(
        "collisions   {} steps in {} runs",
        s.collisions, s.runs_with_collisions
    );
    println!(
        "guard stops  {} in {} runs (motions that touched: {})",
        s.guard_stops, s.runs_with_guard_stops, s.touching_motions
    );
    println!(
        "rest caps    {} (stops or steering at standstill cut at 20 s)",
        s.rest_caps
    );
    let p = |name: &str, q: &autopark::sim::batch::Percentiles, unit: &str| {
        println!(
            "{name:<12} p5 {:.2}  p50 {:.2}  p95 {:.2} {unit}",
            q.p5, q.p50, q.p95
        );
    };
    p("length", &s.length_m, "m (parked runs)");
    p("gear runs", &s.gear_changes, "(parked runs)");
    p("planning", &s.plan_ms, "ms (all runs)");
    p("final error", &s.final_error_m, "m (parked runs)");
    if !s.failure_reasons.is_empty() {
        println!("failures:");
        let mut v: Vec<_> = s.failure_reasons.iter().collect();
        v.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        for (why, n) in v {
            println!("  {n:>6}  {why}");
        }
    }
    println!(
        "wall time    {:.1} s ({:.2} runs/s, {} cache builds)",
        s.wall_s, s.runs_per_s, s.cache_builds
    );
    println!(
        "wrote        {}/batch.csv, summary.json, distributions.png",
        out.display()
    );
}

fn pe<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("{e:?}")
}

/// Four histograms: length, gear runs, planning time (all runs) and final error
/// (parked runs).
fn draw_distributions(file: &Path, rows: &[BatchRow]) -> Result<()> {
    init_font();
    let parked: Vec<&BatchRow> = rows
        .iter()
        .filter(|r| r.outcome == autopark::io::run_record::Outcome::Parked)
        .collect();
    let panels: [(&str, Vec<f64>); 4] = [
        (
            "distance driven, m (parked)",
            parked.iter().map(|r| r.length_m).collect(),
        ),
        (
            "gear runs (parked)",
            parked.iter().map(|r| r.gear_changes as f64).collect(),
        ),
        (
            "planning time, ms (all runs)",
            rows.iter().map(|r| r.plan_ms).collect(),
        ),
        (
            "final position error, m (parked)",
            parked.iter().map(|r| r.final_error_m).collect(),
        ),
    ];
    let root = BitMapBackend::new(file, (1200, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (top, rest) = root.split_vertically(30);
    top.titled(
        &format!(
            "autopark batch: {} runs, {} parked",
            rows.len(),
            parked.len()
        ),
        ("sans-serif", 20),
    )
    .map_err(pe)?;
    for (area, (title, values)) in rest.split_evenly((2, 2)).iter().zip(panels.iter()) {
        let (edges, counts) = histogram(values, 30);
        let (lo, hi) = (
            edges.first().copied().unwrap_or(0.0),
            edges.last().copied().unwrap_or(1.0),
        );
        let top_count = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
        let mut chart = ChartBuilder::on(area)
            .caption(*title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(lo..hi, 0.0..top_count * 1.1)
            .map_err(pe)?;
        chart.configure_mesh().y_desc("runs").draw().map_err(pe)?;
        chart
            .draw_series(counts.iter().enumerate().filter_map(|(i, &c)| {
                let (a, b) = (*edges.get(i)?, *edges.get(i + 1)?);
                Some(Rectangle::new(
                    [(a, 0.0), (b, c as f64)],
                    BLUE.mix(0.6).filled(),
                ))
            }))
            .map_err(pe)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

/// Equal-width bins over the finite values (one unit-wide bin when all are equal).
fn histogram(values: &[f64], bins: usize) -> (Vec<f64>, Vec<usize>) {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if v.is_empty() {
        return (vec![0.0, 1.0], vec![0]);
    }
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let w = (hi - lo) / bins as f64;
    let edges = (0..=bins).map(|i| lo + w * i as f64).collect();
    let mut counts = vec![0; bins];
    for x in v {
        let i = (((x - lo) / w) as usize).min(bins - 1);
        if let Some(c) = counts.get_mut(i) {
            *c += 1;
        }
    }
    (edges, counts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_read_in_degrees_and_bad_items_are_named() {
        let n = parse_noise("pose_m=0.05, heading_deg=2").unwrap();
        assert_eq!(n.pose_m, 0.05);
        assert!((n.heading_rad - 2f64.to_radians()).abs() < 1e-15);
        assert_eq!(n.steer_rad, 0.0);
        let e = parse_noise("pose_m=-1").unwrap_err().to_string();
        assert!(e.contains("pose_m") && e.contains("-1"), "{e}");
        assert!(parse_noise("colour=3")
            .unwrap_err()
            .to_string()
            .contains("colour"));
        assert!(parse_noise("pose_m=abc")
            .unwrap_err()
            .to_string()
            .contains("abc"));
        let e = parse_noise("steer_rate_deg_s=0").unwrap_err().to_string();
        assert!(e.contains("must be > 0"), "{e}");
    }

    #[test]
    fn settings_out_of_range_name_their_flag() {
        let cfg = BatchConfig {
            random_occupancy: Some(1.5),
            ..BatchConfig::default()
        };
        let e = flag_error(cfg.validate().unwrap_err()).to_string();
        assert!(
            e.starts_with("--random-occupancy") && e.contains("1.5"),
            "{e}"
        );
    }

    #[test]
    fn histogram_bins_by_hand() {
        // 0..=9 in 5 bins of width 1.8: [0,1.8) holds 0,1; ... the last holds 8 and 9.
        let v: Vec<f64> = (0..10).map(f64::from).collect();
        let (edges, counts) = histogram(&v, 5);
        assert_eq!(edges.len(), 6);
        assert_eq!(counts, vec![2, 2, 2, 2, 2]);
        assert_eq!(counts.iter().sum::<usize>(), 10);
        let (_, c) = histogram(&[3.0, 3.0, f64::NAN], 4);
        assert_eq!(c.iter().sum::<usize>(), 2);
    }
}
