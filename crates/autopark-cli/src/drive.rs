//! `autopark drive`: one closed-loop goal-seeking run of the two-stage fuzzy
//! controller on the kinematic model (Eq. 1), with the paper's Fig. 19 (the
//! path) and Fig. 21 (d_e, u1, u2 over time).
//!
//! With a scenario the car starts at the scenario's start and seeks the goal
//! pose of the scenario's first free space, in a straight goal-seeking run:
//! this is the controller of §4 on its own, without the planner, so it does not
//! avoid obstacles. The lot is drawn and the steps whose footprint touches an
//! obstacle are counted and reported, so a run through a parked car is visible
//! rather than hidden. `autopark run` drives the planned, collision-free path.

use crate::common::{setup, show, GoalArgs, Setup};
use crate::plot::{car_outline, draw_lot, init_font, pe, size_long, view_bounds};
use anyhow::{bail, Context, Result};
use autopark::collision::Margins;
use autopark::control::{seek_goal, DriveOptions, Run, StepRecord, TwoStageController};
use autopark::model::path::Gear;
use autopark::model::vehicle::{Pose, Vehicle};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Arguments of `autopark drive`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    goal: GoalArgs,
    /// Output directory: trajectory.csv (t [s], x, y [m], theta, phi [rad], v [m/s]),
    /// trajectory.png, responses.png.
    #[arg(long, default_value = "out/drive")]
    out: PathBuf,
}

/// Draws one run: its rear-axle path, car outlines every `every_s` seconds and at
/// the stop, and the start and goal.
pub fn draw_run<DB: DrawingBackend>(
    chart: &mut crate::plot::WorldChart<'_, DB>,
    vehicle: &Vehicle,
    steps: &[StepRecord],
    goal: Pose,
    colour: RGBColor,
    label: &str,
    every_s: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(std::iter::once(PathElement::new(
            steps
                .iter()
                .map(|s| (s.pose.x, s.pose.y))
                .collect::<Vec<_>>(),
            colour.stroke_width(2),
        )))
        .map_err(pe)?
        .label(label.to_string())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    let mut next_t = 0.0;
    for (i, s) in steps.iter().enumerate() {
        if s.t + 1e-9 >= next_t || i + 1 == steps.len() {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    car_outline(vehicle, s.pose),
                    colour.mix(0.7).stroke_width(1),
                )))
                .map_err(pe)?;
            next_t += every_s;
        }
    }
    if let Some(first) = steps.first() {
        draw_marker(chart, first.pose, RGBColor(20, 140, 40), "start")?;
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            car_outline(vehicle, goal),
            RGBColor(200, 30, 30).stroke_width(2),
        )))
        .map_err(pe)?;
    draw_marker(chart, goal, RGBColor(200, 30, 30), "goal")?;
    Ok(())
}

/// A dot with a heading tick and a caption.
fn draw_marker<DB: DrawingBackend>(
    chart: &mut crate::plot::WorldChart<'_, DB>,
    pose: Pose,
    colour: RGBColor,
    caption: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let tip = (
        pose.x + 2.0 * pose.theta.cos(),
        pose.y + 2.0 * pose.theta.sin(),
    );
    chart
        .draw_series(std::iter::once(Circle::new(
            (pose.x, pose.y),
            5,
            colour.filled(),
        )))
        .map_err(pe)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(pose.x, pose.y), tip],
            colour.stroke_width(3),
        )))
        .map_err(pe)?;
    chart
        .draw_series(std::iter::once(Text::new(
            caption.to_string(),
            (
                pose.x - 1.5 * pose.theta.cos() - 0.5,
                pose.y - 1.5 * pose.theta.sin() + 0.3,
            ),
            ("sans-serif", 16).into_font().color(&colour),
        )))
        .map_err(pe)?;
    Ok(())
}

/// Draws a trajectory figure: one panel per `(title, steps, colour)`, the lot
/// (if any) in every panel, all panels on the same scale.
pub fn draw_trajectories(
    file: &Path,
    setup: &Setup,
    panels: &[(&str, &[StepRecord], RGBColor)],
) -> Result<()> {
    init_font();
    let poses = panels
        .iter()
        .flat_map(|(_, s, _)| s.iter().map(|r| r.pose))
        .chain([setup.start, setup.goal]);
    let b = view_bounds(setup.scenario.as_ref(), &setup.vehicle, poses);
    let (w, h) = size_long(b, 800.0);
    let n = panels.len().max(1) as u32;
    // Side by side for a tall box (the paper's Fig. 19), stacked for a wide lot.
    let (size, grid) = if w > h {
        ((w, (h + 20) * n), (n as usize, 1))
    } else {
        ((w * n, h + 20), (1, n as usize))
    };
    let root = BitMapBackend::new(file, size).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let areas = root.split_evenly(grid);
    for (area, (title, steps, colour)) in areas.iter().zip(panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(*title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(b.0..b.1, b.2..b.3)
            .map_err(pe)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .draw()
            .map_err(pe)?;
        if let Some(sc) = &setup.scenario {
            draw_lot(&mut chart, sc, &sc.world())?;
        }
        draw_run(
            &mut chart,
            &setup.vehicle,
            steps,
            setup.goal,
            *colour,
            "rear axle",
            2.0,
        )?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

/// Draws Fig. 21: d_e, u1 and u2 over time, one line per run.
pub fn draw_responses(
    file: &Path,
    title: &str,
    runs: &[(&str, &[StepRecord], RGBColor)],
) -> Result<()> {
    init_font();
    let root = BitMapBackend::new(file, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (top, rest) = root.split_vertically(30);
    top.titled(title, ("sans-serif", 20)).map_err(pe)?;
    let panels = rest.split_evenly((3, 1));
    type Getter = fn(&StepRecord) -> f64;
    let quantities: [(&str, Getter); 3] = [
        ("d_e [m]", |s| s.d_e_m),
        ("u1 [deg]", |s| s.u1_rad.to_degrees()),
        ("u2 [deg]", |s| s.u2_rad.to_degrees()),
    ];
    let t_max = runs
        .iter()
        .filter_map(|(_, s, _)| s.last().map(|r| r.t))
        .fold(0.0_f64, f64::max)
        .max(0.1);
    for (area, (name, get)) in panels.iter().zip(quantities) {
        draw_response_panel(area, name, get, runs, t_max)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

fn draw_response_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    name: &str,
    get: fn(&StepRecord) -> f64,
    runs: &[(&str, &[StepRecord], RGBColor)],
    t_max: f64,
) -> Result<()> {
    let values = runs.iter().flat_map(|(_, s, _)| s.iter().map(get));
    let (lo, hi) = values.fold((0.0_f64, 0.0_f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = ((hi - lo) * 0.05).max(0.5);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..t_max, (lo - pad)..(hi + pad))
        .map_err(pe)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(name)
        .draw()
        .map_err(pe)?;
    for (label, steps, colour) in runs {
        let c = *colour;
        chart
            .draw_series(LineSeries::new(
                steps.iter().map(|s| (s.t, get(s))),
                c.stroke_width(2),
            ))
            .map_err(pe)?
            .label(label.to_string())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(pe)?;
    Ok(())
}

/// Writes `trajectory.csv` (t, x, y, theta [rad], phi [rad], v [m/s]).
pub fn write_trajectory_csv(file: &Path, steps: &[StepRecord]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(file).with_context(|| format!("writing {}", file.display()))?;
    w.write_record(["t", "x", "y", "theta", "phi", "v"])?;
    for s in steps {
        w.write_record([
            format!("{:.3}", s.t),
            format!("{:.6}", s.pose.x),
            format!("{:.6}", s.pose.y),
            format!("{:.6}", s.pose.theta),
            format!("{:.6}", s.phi_rad),
            format!("{:.4}", s.v_mps),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// Steps whose footprint touches an obstacle of the scenario (0 without one).
pub fn contact_steps(setup: &Setup, run: &Run) -> usize {
    let Some(sc) = &setup.scenario else {
        return 0;
    };
    let world = sc.world();
    run.steps
        .iter()
        .filter(|s| {
            world
                .slack(&setup.vehicle.footprint(s.pose), &Margins::ZERO)
                .distance_m
                <= 0.0
        })
        .count()
}

/// Drives `setup` with `ctrl`.
pub fn drive_run(ctrl: &mut TwoStageController, setup: &Setup) -> Result<Run> {
    let opts = DriveOptions {
        dt_secs: setup.dt_secs,
        ..DriveOptions::default()
    };
    seek_goal(
        ctrl,
        &setup.vehicle,
        setup.start,
        setup.goal,
        setup.gear,
        &opts,
    )
    .context("closed-loop run")
}

/// `autopark drive`.
pub fn run(args: Args) -> Result<()> {
    let g = &args.goal;
    let setup = setup(g.scenario.as_deref(), g.start, g.goal, g.reverse, None)?;
    let mut ctrl = crate::files::controller(g.controller.as_deref(), setup.scenario.as_ref())?;
    let run = drive_run(&mut ctrl, &setup)?;
    // A result that is not a number is an error, not a figure: nothing is written.
    if !(run.final_distance_m.is_finite() && run.objective_e.is_finite()) {
        bail!(
            "the run's final error {} m and E {} are not finite numbers",
            run.final_distance_m,
            run.objective_e
        );
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let csv_path = args.out.join("trajectory.csv");
    write_trajectory_csv(&csv_path, &run.steps)?;
    let gear = match setup.gear {
        Gear::Forward => "forward",
        Gear::Reverse => "reverse",
    };
    let title = format!(
        "Goal seeking {gear}: {} -> {}",
        show(setup.start),
        show(setup.goal)
    );
    draw_trajectories(
        &args.out.join("trajectory.png"),
        &setup,
        &[(title.as_str(), &run.steps, RGBColor(30, 80, 200))],
    )?;
    draw_responses(
        &args.out.join("responses.png"),
        &format!("Responses d_e, u1, u2 ({gear})"),
        &[("controller", &run.steps, RGBColor(30, 80, 200))],
    )?;
    println!("start        {}", show(setup.start));
    println!("goal         {}", show(setup.goal));
    println!("gear         {gear}");
    println!(
        "reached      {} after {:.2} s ({} steps)",
        if run.reached { "yes" } else { "NO" },
        run.steps.last().map_or(0.0, |s| s.t),
        run.steps.len().saturating_sub(1)
    );
    println!("final pose   {}", show(run.final_pose));
    println!(
        "final error  {:.3} m, {:.2} deg",
        run.final_distance_m,
        run.final_heading_error_rad.to_degrees()
    );
    println!("E (Eq. 17)   {:.3}", run.objective_e);
    if setup.scenario.is_some() {
        println!(
            "contacts     {} steps touch an obstacle (goal seeking does not avoid obstacles)",
            contact_steps(&setup, &run)
        );
    }
    println!(
        "wrote        {}/trajectory.csv, trajectory.png, responses.png",
        args.out.display()
    );
    Ok(())
}
