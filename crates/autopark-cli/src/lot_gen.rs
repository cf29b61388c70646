//! `autopark lot-gen`: a seeded garage written as a scenario file, for `autopark run`,
//! `check` and the scaling bench.

use anyhow::{Context, Result};
use autopark::model::space::SpaceKind;
use autopark::sim::lot_gen::{garage, GarageSpec};
use std::path::PathBuf;

/// Arguments of `autopark lot-gen`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario file to write.
    #[arg(long, default_value = "out/garage.toml")]
    out: PathBuf,
    /// Rows of spaces: 1 (south of the aisle) or 2 (both sides) along one aisle; 3 to 200 in a ring of one-way aisles, two rows per aisle.
    #[arg(long, default_value_t = 2)]
    rows: usize,
    /// Spaces per row (rows x spaces at most 100000).
    #[arg(long, default_value_t = 16)]
    spaces_per_row: usize,
    /// parallel, perpendicular or angled.
    #[arg(long, default_value = "parallel", value_parser = parse_kind)]
    kind: SpaceKind,
    /// Bay angle of angled spaces, degrees (15 to 89).
    #[arg(long, default_value_t = 60.0)]
    angle_deg: f64,
    /// Aisle width, metres (3 to 30).
    #[arg(long, default_value_t = 6.0)]
    aisle_width_m: f64,
    /// Share of spaces taken at the start (0 to 1).
    #[arg(long, default_value_t = 0.7)]
    occupancy: f64,
    /// Seed of the occupancy draw.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Set the garage up for the realistic car, as `paper-lot-park-sensors.toml` is:
    /// curvature reserve 0.2, 0.2 m from parked cars, park sensors within 5 m
    /// (`sim::lot_gen::for_real_car`; without it the file plans as the ideal car drives).
    #[arg(long)]
    real_car: bool,
    /// Make every aisle of a ring garage (`--rows 3` or more) two-way: cars may drive
    /// and turn into each aisle heading either way (`sim::lot_gen::two_way`).
    #[arg(long)]
    two_way: bool,
}

fn parse_kind(s: &str) -> Result<SpaceKind, String> {
    match s {
        "parallel" => Ok(SpaceKind::Parallel),
        "perpendicular" => Ok(SpaceKind::Perpendicular),
        "angled" => Ok(SpaceKind::Angled),
        _ => Err(format!(
            "`{s}` is not a space kind: parallel, perpendicular or angled"
        )),
    }
}

/// Runs the command.
pub fn run(a: Args) -> Result<()> {
    let spec = GarageSpec {
        rows: a.rows,
        spaces_per_row: a.spaces_per_row,
        kind: a.kind,
        angle_deg: a.angle_deg,
        aisle_width_m: a.aisle_width_m,
        occupancy: a.occupancy,
        seed: a.seed,
    };
    if a.two_way && a.rows < 3 {
        anyhow::bail!(
            "argument --two-way: --rows {} writes one aisle, which is two-way already; \
             --two-way needs a ring garage (--rows 3 or more)",
            a.rows
        );
    }
    let mut file = garage(&spec).context("argument")?;
    if a.two_way {
        autopark::sim::lot_gen::two_way(&mut file);
    }
    if a.real_car {
        autopark::sim::lot_gen::for_real_car(&mut file);
    }
    let free = file.spaces.iter().filter(|s| !s.occupied).count();
    let text =
        autopark::io::scenario_toml::to_text(&file).context("writing the scenario as TOML")?;
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(&a.out, text).with_context(|| format!("writing {}", a.out.display()))?;
    println!(
        "wrote         {} ({} spaces, {} free)",
        a.out.display(),
        file.spaces.len(),
        free
    );
    Ok(())
}
