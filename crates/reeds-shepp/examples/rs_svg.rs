//! Draws a few Reeds-Shepp paths to an SVG, forward runs blue and reverse runs red, with
//! the start (green) and goal (black) poses as arrows and the word and length as a
//! caption. Plain string formatting, no drawing library.
//!
//! Usage: `cargo run -p reeds_shepp --example rs_svg -- [OUT.svg]` (default
//! `rs_paths.svg` in the current directory).

use reeds_shepp::{shortest_path, RsPath};
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt::Write as _;

/// Panel size in pixels and metres shown per panel.
const PANEL_PX: f64 = 300.0;
const PANEL_M: f64 = 16.0;
const COLUMNS: usize = 3;

type Pose = (f64, f64, f64);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "rs_paths.svg".into());
    let r = 2.5;
    let cases: [(&str, Pose); 6] = [
        ("parallel shift", (0.0, 2.5, 0.0)),
        ("back into a bay", (-3.0, -5.0, FRAC_PI_2)),
        ("u-turn", (0.0, 5.0, PI)),
        ("turn on the spot", (0.0, 0.0, FRAC_PI_2)),
        ("behind, reversed", (-6.0, 1.0, PI)),
        ("ahead and across", (5.5, -4.0, -0.6)),
    ];
    let rows = cases.len().div_ceil(COLUMNS);
    let (w, h) = (PANEL_PX * COLUMNS as f64, PANEL_PX * rows as f64);
    let mut svg = String::new();
    writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    )?;
    writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#)?;
    for (i, (name, goal)) in cases.iter().enumerate() {
        let (ox, oy) = (
            PANEL_PX * (i % COLUMNS) as f64,
            PANEL_PX * (i / COLUMNS) as f64,
        );
        // Metres to pixels: start at the panel centre, y up.
        let px = |x: f64, y: f64| {
            let k = PANEL_PX / PANEL_M;
            (ox + PANEL_PX / 2.0 + k * x, oy + PANEL_PX / 2.0 - k * y)
        };
        writeln!(
            svg,
            r##"<rect x="{ox}" y="{oy}" width="{PANEL_PX}" height="{PANEL_PX}" fill="none" stroke="#ccc"/>"##
        )?;
        let start = (0.0, 0.0, 0.0);
        let Some(path) = shortest_path(start, *goal, r) else {
            continue;
        };
        draw_path(&mut svg, &path, start, r, &px)?;
        arrow(&mut svg, start, "green", &px)?;
        arrow(&mut svg, *goal, "black", &px)?;
        writeln!(
            svg,
            r#"<text x="{}" y="{}">{name}, r = {r} m</text><text x="{}" y="{}">{}: {:.2} m</text>"#,
            ox + 8.0,
            oy + 18.0,
            ox + 8.0,
            oy + 34.0,
            path.word(),
            path.length
        )?;
    }
    writeln!(svg, "</svg>")?;
    std::fs::write(&out, svg)?;
    println!("wrote {out}");
    Ok(())
}

fn draw_path(
    svg: &mut String,
    path: &RsPath,
    start: Pose,
    r: f64,
    px: &impl Fn(f64, f64) -> (f64, f64),
) -> Result<(), Box<dyn std::error::Error>> {
    for run in path.gear_runs(start, r, 0.05)? {
        let colour = if run.forward { "#1f5fbf" } else { "#c8321e" };
        let points: Vec<String> = run
            .samples
            .iter()
            .map(|s| {
                let (x, y) = px(s.x, s.y);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
            points.join(" ")
        )?;
    }
    Ok(())
}

fn arrow(
    svg: &mut String,
    pose: Pose,
    colour: &str,
    px: &impl Fn(f64, f64) -> (f64, f64),
) -> std::fmt::Result {
    let (x0, y0) = px(pose.0, pose.1);
    let (x1, y1) = px(pose.0 + 1.2 * pose.2.cos(), pose.1 + 1.2 * pose.2.sin());
    writeln!(
        svg,
        r#"<line x1="{x0:.1}" y1="{y0:.1}" x2="{x1:.1}" y2="{y1:.1}" stroke="{colour}" stroke-width="3"/><circle cx="{x0:.1}" cy="{y0:.1}" r="3" fill="{colour}"/>"#
    )
}
