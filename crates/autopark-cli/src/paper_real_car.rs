//! `autopark paper`'s figures that are drawn on both cars: Fig. 22's reverse tracking,
//! and Figs. 19 and 21's goal seeking on the realistic car.

use crate::paper::{Entry, Paper};
use crate::plot::init_font;
use anyhow::{anyhow, Context, Result};
use autopark::control::{DriveOptions, TrackOptions, TwoStageController};
use autopark::manoeuvre::quintic::Quintic;
use autopark::model::path::{Gear, Path as RefPath};
use autopark::model::plant::PlantParams;
use autopark::model::vehicle::{Pose, Vehicle};
use autopark::sim::car::SimulatedCar;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Figs. 19 and 21 on the realistic car: the paper's case driven by the unoptimised and
/// the tuned controller (tuned on the ideal car, as in the paper) on a car with
/// rate-limited, lagging steering, weaker steering, a longer wheelbase and noisy,
/// biased localisation (seed 0).
pub fn fig19_realistic(p: &Paper) -> Result<Entry> {
    println!("[4/8] Figs. 19 and 21 on the realistic car");
    let (start, goal) = crate::tune::paper_case();
    let setup = crate::common::setup(None, None, None, false, Some((start, goal)))?;
    let tuned_text = std::fs::read_to_string(p.out.join("fig19-tune/controller.fll"))
        .context("reading the tuned controller")?;
    let plant = PlantParams::realistic();
    let mut runs = Vec::new();
    for mut ctrl in [
        TwoStageController::paper_unoptimised(),
        TwoStageController::from_fll(&tuned_text).map_err(|e| anyhow!("{e}"))?,
    ] {
        let run = autopark::control::seek_goal_on(
            &mut ctrl,
            &setup.vehicle,
            start,
            goal,
            Gear::Forward,
            &DriveOptions::default(),
            &mut SimulatedCar::new(plant, 0),
        )
        .map_err(|e| anyhow!("{e}"))?;
        runs.push(run);
    }
    let dir = p.out.join("fig19-realistic");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let before_c = RGBColor(200, 80, 30);
    let after_c = RGBColor(30, 80, 200);
    let panels = [
        (
            "before tuning, realistic car",
            runs[0].steps.as_slice(),
            before_c,
        ),
        (
            "after tuning, realistic car",
            runs[1].steps.as_slice(),
            after_c,
        ),
    ];
    crate::drive::draw_trajectories(&dir.join("trajectories.png"), &setup, &panels)?;
    crate::drive::draw_responses(
        &dir.join("responses.png"),
        "d_e, u1, u2 on the realistic car (Fig. 21)",
        &panels,
    )?;
    let num = |r: &autopark::control::Run| {
        format!(
            "E {:.1}, final {:.3} m / {:.2} deg{}",
            r.objective_e,
            r.final_distance_m,
            r.final_heading_error_rad.to_degrees(),
            if r.reached { "" } else { " (not reached)" }
        )
    };
    Ok(Entry {
        paper: "Figs. 19, 21 (realistic car)",
        what: "the same case and controllers on the realistic car: trajectories and d_e/u1/u2 (Fig. 20, the membership functions, does not depend on the car)",
        command: "autopark paper (drawn here)".into(),
        images: vec![
            "fig19-realistic/trajectories.png".into(),
            "fig19-realistic/responses.png".into(),
        ],
        links: vec![],
        numbers: format!(
            "before tuning: {}; after: {}",
            num(&runs[0]),
            num(&runs[1])
        ),
    })
}

/// Fig. 22: the Eq. 6 quintic from two starts to (0, 0, 0), tracked in reverse by the
/// paper's fuzzy tracker (with its end corrections) and by our feed-forward tracker, on
/// the car `plant` (noise seed 0; each tracker on its own copy of the car).
pub fn fig22(path: &Path, plant: &PlantParams) -> Result<String> {
    init_font();
    let car = Vehicle::camry();
    let goal = Pose::new(0.0, 0.0, 0.0);
    let root = BitMapBackend::new(path, (1200, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let panels = root.split_evenly((1, 2));
    let mut nums = String::new();
    for (panel, (x, y, th)) in panels.iter().zip([(10.0, 4.0, -10.0f64), (8.0, 6.5, 60.0)]) {
        let start = Pose::new(x, y, th.to_radians());
        let reference = RefPath::new(vec![Quintic { x_e: x, y_e: y }.segment(&goal, 0.05)]);
        // The trackers as the simulator sets them up for this car (its actuators' data).
        let mut sim = autopark::sim::SimOptions {
            track: TrackOptions::feed_forward(),
            max_time_s: 300.0,
            max_replans: 0,
            plant: *plant,
            plant_seed: 0,
            guard: false,
        };
        sim.set_plant(*plant);
        let pursuit = TrackOptions {
            actuator: sim.track.actuator,
            ..TrackOptions::default()
        };
        let mut c1 = TwoStageController::paper_unoptimised();
        let fuzzy = autopark::control::track_path(
            &mut c1,
            &car,
            start,
            &reference,
            &pursuit,
            &mut SimulatedCar::new(*plant, 0),
        )
        .map_err(|e| anyhow!("{e}"))?;
        let mut c2 = TwoStageController::paper_unoptimised();
        let ff = autopark::control::track_path(
            &mut c2,
            &car,
            start,
            &reference,
            &sim.track,
            &mut SimulatedCar::new(*plant, 0),
        )
        .map_err(|e| anyhow!("{e}"))?;
        let _ = write!(
            nums,
            "from ({x}, {y}, {th} deg): fuzzy tracker final {:.3} m / {:.2} deg after {} correction(s), max deviation {:.3} m; feed-forward + fuzzy final {:.3} m / {:.2} deg; ",
            fuzzy.final_distance_m,
            fuzzy.final_heading_error_rad.to_degrees(),
            fuzzy.corrections,
            fuzzy.max_deviation_m,
            ff.final_distance_m,
            ff.final_heading_error_rad.to_degrees()
        );
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!(
                    "from ({x}, {y}, {th} deg) in reverse, {} car",
                    if plant == &PlantParams::ideal() {
                        "ideal"
                    } else {
                        "realistic"
                    }
                ),
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-6.0f64..13.0, -1.5f64..8.5)
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let refpts: Vec<(f64, f64)> = reference.poses().map(|p| (p.x, p.y)).collect();
        chart
            .draw_series(LineSeries::new(refpts, BLACK.stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?
            .label("reference (Eq. 6)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        let f: Vec<(f64, f64)> = fuzzy.steps().map(|s| (s.pose.x, s.pose.y)).collect();
        chart
            .draw_series(LineSeries::new(f, RED.stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?
            .label("fuzzy tracker (with end corrections)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
        let g: Vec<(f64, f64)> = ff.steps().map(|s| (s.pose.x, s.pose.y)).collect();
        chart
            .draw_series(LineSeries::new(g, BLUE.stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?
            .label("feed-forward + fuzzy feedback")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        for p in [start, goal] {
            let c: Vec<(f64, f64)> = car.corners(p).iter().map(|v| (v.x, v.y)).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    c,
                    RGBColor(120, 120, 120).mix(0.3).filled(),
                )))
                .map_err(|e| anyhow!("{e}"))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }
    root.present().map_err(|e| anyhow!("{e}"))?;
    Ok(nums)
}
