//! `autopark paper`: every experiment of the paper (docs/design.md §4.11), each written as a figure,
//! with an index page that links them and tabulates their numbers.
//!
//! The figures come from the same subcommands a user runs (`paths`, `regions`, `net`,
//! `tune`, `plan`, `run`), called with the arguments written on the index page, plus the
//! Fig. 22 and Figs. 23-24 figures drawn here. The shipped scenarios are built in and
//! written to `DIR/scenarios/` first, so the command runs from any directory.

use crate::plot::{bounds, draw_lot, init_font, size_for};
use anyhow::{anyhow, Context, Result};
use autopark::control::{seek_goal, DriveOptions, TwoStageController};
use autopark::manoeuvre::regions::{region_map, world_for_space, Grid, Manoeuvre};
use autopark::model::path::Gear;
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::model::settings::Family;
use autopark::model::vehicle::{Pose, Vehicle};
use clap::Parser;
use glam::DVec2;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const SCENARIOS: &[(&str, &str)] = &[
    (
        "paper-single-space.toml",
        include_str!("../../../scenarios/paper-single-space.toml"),
    ),
    (
        "paper-lot.toml",
        include_str!("../../../scenarios/paper-lot.toml"),
    ),
    (
        "movie1-no-obstacle.toml",
        include_str!("../../../scenarios/movie1-no-obstacle.toml"),
    ),
    (
        "movie2-space-occupied-at-start.toml",
        include_str!("../../../scenarios/movie2-space-occupied-at-start.toml"),
    ),
    (
        "movie3-space-taken-while-driving.toml",
        include_str!("../../../scenarios/movie3-space-taken-while-driving.toml"),
    ),
];

/// Arguments of `autopark paper`.
#[derive(clap::Args)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// GA generations for the tuning experiment (paper: 50; fewer for a quick look).
    #[arg(long, default_value_t = 50)]
    tune_generations: usize,
}

/// Parses a subcommand's arguments from words, as the shell would.
fn sub<A: clap::Args>(words: &[String]) -> Result<A> {
    #[derive(Parser)]
    struct Wrap<B: clap::Args> {
        #[command(flatten)]
        inner: B,
    }
    Wrap::<A>::try_parse_from(std::iter::once("autopark".to_string()).chain(words.iter().cloned()))
        .map(|w| w.inner)
        .map_err(|e| anyhow!("internal arguments {words:?}: {e}"))
}

fn words(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|s| s.to_string()).collect()
}

pub(crate) struct Entry {
    pub(crate) paper: &'static str,
    pub(crate) what: &'static str,
    pub(crate) command: String,
    pub(crate) images: Vec<String>,
    pub(crate) links: Vec<String>,
    pub(crate) numbers: String,
}

/// The output folder and the scenario copies every experiment reads.
pub(crate) struct Paper {
    pub(crate) out: PathBuf,
    sc_dir: PathBuf,
}

impl Paper {
    fn scen(&self, n: &str) -> String {
        self.sc_dir.join(n).display().to_string()
    }
    fn dir(&self, n: &str) -> String {
        self.out.join(n).display().to_string()
    }
    fn load(&self, n: &str) -> Result<Scenario> {
        crate::files::scenario(&self.sc_dir.join(n)).with_context(|| format!("loading {n}"))
    }
}

/// Runs every experiment.
pub fn run(args: Args) -> Result<()> {
    let out = &args.out;
    let sc_dir = out.join("scenarios");
    std::fs::create_dir_all(&sc_dir).with_context(|| format!("creating {}", sc_dir.display()))?;
    for (name, text) in SCENARIOS {
        std::fs::write(sc_dir.join(name), text).with_context(|| format!("writing {name}"))?;
    }
    let p = Paper {
        out: out.clone(),
        sc_dir,
    };
    let entries = vec![
        fig02_paths(&p)?,
        fig06_regions(&p)?,
        fig09_nets(&p)?,
        fig19_tuning(&p, args.tune_generations)?,
        crate::paper_real_car::fig19_realistic(&p)?,
        fig22_tracking(&p)?,
        fig23_both_sides(&p)?,
        fig25_plans(&p)?,
        movies(&p)?,
    ];

    let index = out.join("index.html");
    std::fs::write(&index, index_page(&entries))
        .with_context(|| format!("writing {}", index.display()))?;
    println!("wrote {}", index.display());
    Ok(())
}

/// Fig. 2: the family of Eq. 6 reference paths.
fn fig02_paths(p: &Paper) -> Result<Entry> {
    let dir = |n: &str| p.dir(n);
    println!("[1/8] Fig. 2: reference paths");
    crate::paths::run(sub(&words(&["--out", &dir("fig02-paths")]))?)?;
    Ok(Entry {
        paper: "Fig. 2",
        what: "reference paths of Eq. 6 (dashed: above kappa_max)",
        command: format!("autopark paths --out {}", dir("fig02-paths")),
        images: vec!["fig02-paths/paths.png".into()],
        links: vec![],
        numbers: format!("kappa_max = {:.4} 1/m", Vehicle::camry().kappa_max()),
    })
}

/// Figs. 6-7: ready-for-parking regions of one space per family, and of every space of the lot.
fn fig06_regions(p: &Paper) -> Result<Entry> {
    let scen = |n: &str| p.scen(n);
    let dir = |n: &str| p.dir(n);
    println!("[2/8] Figs. 6-7: ready-for-parking regions");
    let single = p.load("paper-single-space.toml")?;
    let mut nums = String::new();
    for fam in ["arcs", "quintic"] {
        let d = dir(&format!("fig06-regions-{fam}"));
        crate::regions::run(sub(&words(&[
            &scen("paper-single-space.toml"),
            "--space",
            "S2",
            "--family",
            fam,
            "--out",
            &d,
        ]))?)?;
        let family: Family = fam.parse().map_err(|e: String| anyhow!(e))?;
        let space = single.space("S2").ok_or_else(|| anyhow!("S2 missing"))?;
        let c = region_map(&single, space, family, &Grid::default()).counts();
        let _ = write!(
            nums,
            "{fam}: region 1/2/3/4 = {}/{}/{}/{} cells; ",
            c[1], c[2], c[3], c[4]
        );
    }
    crate::regions::run(sub(&words(&[
        &scen("paper-lot.toml"),
        "--family",
        "arcs",
        "--step",
        "0.25",
        "--out",
        &dir("fig07-lot-regions"),
    ]))?)?;
    Ok(Entry {
        paper: "Figs. 6-7",
        what: "regions 1-4 of the 6.5 m space S2 between parked cars, per family; region 1 of every space of paper-lot",
        command: format!("autopark regions {} --space S2 --family arcs|quintic; autopark regions {} --step 0.25", scen("paper-single-space.toml"), scen("paper-lot.toml")),
        images: vec!["fig06-regions-arcs/regions.png".into(), "fig06-regions-quintic/regions.png".into(), "fig07-lot-regions/regions.png".into()],
        links: vec!["fig06-regions-arcs/regions.csv".into()],
        numbers: nums,
    })
}

/// Figs. 9-12: the demonstrative 3 x 3 net and its routes, and the lot's net.
fn fig09_nets(p: &Paper) -> Result<Entry> {
    let scen = |n: &str| p.scen(n);
    let dir = |n: &str| p.dir(n);
    println!("[3/8] Figs. 9-12: the demonstrative Petri net");
    crate::net::run(sub(&words(&[
        "--demo-case",
        "--out",
        &dir("fig09-net-demo"),
    ]))?)?;
    crate::net::run(sub(&words(&[
        &scen("paper-lot.toml"),
        "--out",
        &dir("fig09-net-lot"),
    ]))?)?;
    let local = autopark::kernel::LocalNet::new().map_err(|e| anyhow!("{e}"))?;
    let m0 = local.marking(
        autopark::kernel::Region::from_number(8).ok_or_else(|| anyhow!("P8"))?,
        true,
    );
    let routes = local
        .routes(
            &m0,
            autopark::kernel::Goal::Region(autopark::kernel::Region::READY),
            2,
        )
        .map_err(|e| anyhow!("{e}"))?;
    Ok(Entry {
        paper: "Figs. 9-12",
        what: "3 x 3 net around a space, routes from P8 to P5; the lot's net",
        command: format!(
            "autopark net --demo-case --out {}; autopark net {}",
            dir("fig09-net-demo"),
            scen("paper-lot.toml")
        ),
        images: vec![],
        links: vec![
            "fig09-net-demo/net.pnml".into(),
            "fig09-net-demo/net.dot".into(),
            "fig09-net-demo/routes.json".into(),
            "fig09-net-lot/net.pnml".into(),
            "fig09-net-lot/routes.json".into(),
        ],
        numbers: routes
            .iter()
            .map(|r| r.describe())
            .collect::<Vec<_>>()
            .join("; "),
    })
}

/// Figs. 19-21: goal seeking before and after GA tuning.
fn fig19_tuning(p: &Paper, tune_generations: usize) -> Result<Entry> {
    let dir = |n: &str| p.dir(n);
    println!(
        "[4/8] Figs. 19-21: goal seeking, before and after GA tuning ({} generations)",
        tune_generations
    );
    let gens = tune_generations.to_string();
    crate::tune::run(sub(&words(&[
        "--generations",
        &gens,
        "--out",
        &dir("fig19-tune"),
    ]))?)?;
    let car = Vehicle::camry();
    let start = Pose::new(20.0, 30.0, (-50f64).to_radians());
    let goal = Pose::new(50.0, 70.0, 60f64.to_radians());
    let mut before = TwoStageController::paper_unoptimised();
    let rb = seek_goal(
        &mut before,
        &car,
        start,
        goal,
        Gear::Forward,
        &DriveOptions::default(),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let tuned_text = std::fs::read_to_string(p.out.join("fig19-tune/controller.fll"))
        .context("reading the tuned controller")?;
    let mut after = TwoStageController::from_fll(&tuned_text).map_err(|e| anyhow!("{e}"))?;
    let ra = seek_goal(
        &mut after,
        &car,
        start,
        goal,
        Gear::Forward,
        &DriveOptions::default(),
    )
    .map_err(|e| anyhow!("{e}"))?;
    Ok(Entry {
        paper: "Figs. 19-21",
        what: "(20, 30, -50 deg) to (50, 70, 60 deg): trajectories, membership functions, d_e/u1/u2, before and after tuning",
        command: format!("autopark tune --generations {gens} --out {}", dir("fig19-tune")),
        images: vec!["fig19-tune/trajectories.png".into(), "fig19-tune/membership.png".into(), "fig19-tune/responses.png".into()],
        links: vec!["fig19-tune/controller.fll".into(), "fig19-tune/tuning.csv".into()],
        numbers: format!(
            "E before {:.1}, after {:.1}; final error before {:.3} m / {:.2} deg, after {:.3} m / {:.2} deg",
            rb.objective_e,
            ra.objective_e,
            rb.final_distance_m,
            rb.final_heading_error_rad.to_degrees(),
            ra.final_distance_m,
            ra.final_heading_error_rad.to_degrees()
        ),
    })
}

/// Fig. 22: reverse tracking of the quintic.
fn fig22_tracking(p: &Paper) -> Result<Entry> {
    println!("[5/8] Fig. 22: reverse tracking of the quintic");
    let ideal = PlantParams::ideal();
    let nums22 = crate::paper_real_car::fig22(&p.out.join("fig22-tracking.png"), &ideal)?;
    let real = PlantParams::realistic();
    let nums_real =
        crate::paper_real_car::fig22(&p.out.join("fig22-tracking-realistic.png"), &real)?;
    Ok(Entry {
        paper: "Fig. 22",
        what: "parallel parking from (10, 4, -10 deg) and (8, 6.5, 60 deg) to (0, 0, 0): tracked vs reference, on the ideal car (left image) and on the realistic car (right image: rate-limited, lagging steering, weaker steering, longer wheelbase, noisy biased localisation; seed 0)",
        command: "autopark paper (drawn here)".into(),
        images: vec!["fig22-tracking.png".into(), "fig22-tracking-realistic.png".into()],
        links: vec![],
        numbers: format!("ideal car: {nums22}realistic car: {nums_real}"),
    })
}

/// Figs. 23-24: entering a space on either side of the aisle.
fn fig23_both_sides(p: &Paper) -> Result<Entry> {
    println!("[6/8] Figs. 23-24: entering from either side");
    let lot = p.load("paper-lot.toml")?;
    let nums23 = fig23(&lot, &p.out.join("fig23-both-sides.png"))?;
    Ok(Entry {
        paper: "Figs. 23-24",
        what: "the car in P5 of a space on its right (S4) and of one on its left (S7, mirrored manoeuvre)",
        command: "autopark paper (drawn here)".into(),
        images: vec!["fig23-both-sides.png".into()],
        links: vec![],
        numbers: nums23,
    })
}

/// Figs. 25-28: GA path planning on the lot, with equal weights and with N_g emphasised.
fn fig25_plans(p: &Paper) -> Result<Entry> {
    let scen = |n: &str| p.scen(n);
    let dir = |n: &str| p.dir(n);
    println!("[7/8] Figs. 25-28: GA path planning on the lot (20 x 50)");
    let mut nums25 = String::new();
    for (tag, weights) in [("equal", "1,1,1"), ("gears", "1,10,1")] {
        let d = dir(&format!("fig25-plan-{tag}"));
        crate::plan::run(sub(&words(&[
            &scen("paper-lot.toml"),
            "--weights",
            weights,
            "--population",
            "20",
            "--generations",
            "50",
            "--out",
            &d,
        ]))?)?;
        let pj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(
            p.out.join(format!("fig25-plan-{tag}/plan.json")),
        )?)?;
        let _ = write!(
            nums25,
            "weights {weights}: space {}, D {:.2} m, N_g {}, sum|phi| {:.2} rad; ",
            pj["space"].as_str().unwrap_or("?"),
            pj["length_m"].as_f64().unwrap_or(f64::NAN),
            pj["gear_changes"],
            pj["steer_sum_rad"].as_f64().unwrap_or(f64::NAN)
        );
    }
    Ok(Entry {
        paper: "Figs. 25-28",
        what: "the chosen path on the lot and fitness / D / N_g / phi per generation (equal weights, and N_g emphasised as Fig. 26)",
        command: format!("autopark plan {} --weights 1,1,1 | 1,10,1", scen("paper-lot.toml")),
        images: vec!["fig25-plan-equal/plan.png".into(), "fig25-plan-equal/convergence.png".into(), "fig25-plan-gears/plan.png".into(), "fig25-plan-gears/convergence.png".into()],
        links: vec!["fig25-plan-equal/plan.json".into(), "fig25-plan-equal/history.csv".into()],
        numbers: nums25,
    })
}

/// Movies 1-3: the whole loop.
fn movies(p: &Paper) -> Result<Entry> {
    println!("[8/8] movies 1-3: the whole loop");
    let mut nums_m = String::new();
    let mut links = Vec::new();
    for (i, name) in [
        "movie1-no-obstacle.toml",
        "movie2-space-occupied-at-start.toml",
        "movie3-space-taken-while-driving.toml",
    ]
    .iter()
    .enumerate()
    {
        let sc = p.load(name)?;
        let mut ctrl = TwoStageController::paper_unoptimised();
        let d = p.out.join(format!("movie{}", i + 1));
        let r = crate::run::run_scenario(&sc, &mut ctrl, &d, true)?;
        let _ = write!(
            nums_m,
            "movie {}: {:?} in {} after {} re-plan(s), {} gear runs, {:.1} m, {} collisions, final {:.3} m / {:.2} deg; ",
            i + 1,
            r.outcome,
            r.space.as_deref().unwrap_or("-"),
            r.replans,
            r.gear_changes,
            r.length_m,
            r.collisions,
            r.final_error_m,
            r.final_error_deg
        );
        links.push(format!("movie{}/report.html", i + 1));
    }
    Ok(Entry {
        paper: "movies 1-3",
        what: "no event; the first space occupied at the start; the planned space taken while driving (animated reports with the net's marking)",
        command: "autopark run <scenario> (each movie)".into(),
        images: vec![],
        links,
        numbers: nums_m,
    })
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn index_page(entries: &[Entry]) -> String {
    let mut h = String::from(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>autopark: the paper's experiments</title>\
         <style>body{font-family:system-ui,sans-serif;margin:20px;max-width:1200px}td,th{border-bottom:1px solid #ddd;padding:4px 8px;vertical-align:top;text-align:left}\
         img{max-width:100%;border:1px solid #ccc;margin:4px 0}code{font-size:12px}</style></head><body>\
         <h1>autopark: the experiments of Lee, Lin &amp; Shiu (2009)</h1><table><tr><th>paper</th><th>what</th><th>numbers</th><th>files</th></tr>",
    );
    for e in entries {
        let files: Vec<String> = e
            .images
            .iter()
            .chain(&e.links)
            .map(|f| format!("<a href=\"{f}\">{f}</a>"))
            .collect();
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}<br><code>{}</code></td><td>{}</td><td>{}</td></tr>",
            esc(e.paper),
            esc(e.what),
            esc(&e.command),
            esc(&e.numbers),
            files.join("<br>")
        );
    }
    h.push_str("</table>");
    for e in entries.iter().filter(|e| !e.images.is_empty()) {
        let _ = write!(h, "<h2>{}: {}</h2>", esc(e.paper), esc(e.what));
        for i in &e.images {
            let _ = write!(h, "<div><img src=\"{i}\" alt=\"{i}\"></div>");
        }
    }
    h.push_str("</body></html>");
    h
}

/// Figs. 23-24: the manoeuvre from P5 (region 1) of a space on the car's right and of one
/// on its left, on the paper-lot geometry.
fn fig23(sc: &Scenario, path: &Path) -> Result<String> {
    init_font();
    let b = bounds(sc);
    let root = BitMapBackend::new(path, size_for(b, 30.0)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Entering from either side: S4 (space on the right), S7 (on the left, mirrored)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(b.0..b.1, b.2..b.3)
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    draw_lot(&mut chart, sc, &sc.world())?;
    let mut nums = String::new();
    for id in ["S4", "S7"] {
        let space = sc.space(id).ok_or_else(|| anyhow!("{id} missing"))?;
        let world = world_for_space(sc, space);
        let m = Manoeuvre::new(&sc.vehicle, &sc.margins, &world, space, Family::Arcs);
        // The first feasible start on the aisle's centre band, nearest the space.
        let mut found = None;
        'search: for y in [2.9, 3.2, 2.6, 3.5] {
            for k in 0..60 {
                let x = 5.0 + 0.25 * k as f64;
                if let Ok(p) = m.try_from(DVec2::new(x, y)) {
                    found = Some(p);
                    break 'search;
                }
            }
        }
        let Some(p) = found else {
            let _ = write!(nums, "{id}: no start in region 1 on the searched band; ");
            continue;
        };
        for seg in &p.segments {
            let pts: Vec<(f64, f64)> = seg.points.iter().map(|q| (q.pose.x, q.pose.y)).collect();
            let col = if seg.gear == Gear::Forward {
                RGBColor(31, 111, 209)
            } else {
                RGBColor(224, 123, 0)
            };
            chart
                .draw_series(LineSeries::new(pts, col.stroke_width(2)))
                .map_err(|e| anyhow!("{e}"))?;
        }
        for q in [p.start(), p.end()].into_iter().flatten() {
            let c: Vec<(f64, f64)> = sc.vehicle.corners(q).iter().map(|v| (v.x, v.y)).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    c,
                    RGBColor(30, 160, 60).mix(0.35).filled(),
                )))
                .map_err(|e| anyhow!("{e}"))?;
        }
        let _ = write!(
            nums,
            "{id}: {} gear runs, {:.2} m; ",
            p.gear_runs(),
            p.length_m()
        );
    }
    root.present().map_err(|e| anyhow!("{e}"))?;
    Ok(nums)
}
