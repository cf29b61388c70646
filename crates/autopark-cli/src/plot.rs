//! Drawing helpers shared by the figures: the bundled font, the lot, the car, the view and
//! the picture size, and plotters errors as anyhow errors.

use autopark::collision::{ObstacleKind, World};
use autopark::model::scenario::Scenario;
use autopark::model::vehicle::{Pose, Vehicle};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::sync::Once;

/// DejaVu Sans, bundled so figures look the same on every machine.
static FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Registers the bundled font as "sans-serif" (once).
pub fn init_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A chart in world coordinates.
pub type WorldChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// World bounds of a scenario's drivable area with a small border.
pub fn bounds(sc: &Scenario) -> (f64, f64, f64, f64) {
    let lo = sc.drivable.aabb_min();
    let hi = sc.drivable.aabb_max();
    (lo.x - 0.5, hi.x + 0.5, lo.y - 0.5, hi.y + 0.5)
}

/// Pixel size for a world box at `px_per_m`, capped to a sensible image.
pub fn size_for(b: (f64, f64, f64, f64), px_per_m: f64) -> (u32, u32) {
    let w = ((b.1 - b.0) * px_per_m).clamp(300.0, 2400.0);
    let h = ((b.3 - b.2) * w / (b.1 - b.0)).clamp(150.0, 2400.0);
    (w as u32 + 80, h as u32 + 70)
}

/// Draws obstacles and spaces (ids labelled, occupied ones as parked cars).
pub fn draw_lot<DB: DrawingBackend>(
    chart: &mut WorldChart<'_, DB>,
    sc: &Scenario,
    world: &World,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let poly = |p: &autopark::geometry::Polygon| {
        p.vertices().iter().map(|v| (v.x, v.y)).collect::<Vec<_>>()
    };
    let ring = |p: &autopark::geometry::Polygon| {
        let mut v = poly(p);
        if let Some(f) = v.first().copied() {
            v.push(f);
        }
        v
    };
    chart
        .draw_series(std::iter::once(PathElement::new(
            ring(&sc.drivable),
            BLACK.stroke_width(2),
        )))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    for s in &sc.spaces {
        let c: Vec<(f64, f64)> = s.corners().iter().map(|v| (v.x, v.y)).collect();
        let mut r = c.clone();
        r.push(c[0]);
        chart
            .draw_series(std::iter::once(PathElement::new(
                r,
                RGBColor(90, 90, 200).stroke_width(1),
            )))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        chart
            .draw_series(std::iter::once(Text::new(
                s.id.clone(),
                (s.center.x - 0.3, s.center.y + 0.3),
                ("sans-serif", 14).into_font().color(&RGBColor(40, 40, 140)),
            )))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    for o in &world.obstacles {
        let color = match o.kind {
            ObstacleKind::ParkedCar => RGBColor(150, 150, 150),
            ObstacleKind::Kerb => RGBColor(120, 100, 80),
            ObstacleKind::Wall => RGBColor(60, 60, 60),
            ObstacleKind::Other => RGBColor(200, 60, 60),
        };
        chart
            .draw_series(std::iter::once(Polygon::new(
                poly(&o.polygon),
                color.mix(0.6).filled(),
            )))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(())
}

/// Converts a plotters error (not `Send`/`Sync`) into an anyhow error.
pub fn pe<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing: {e}")
}

/// The closed outline of the car's footprint at `pose`.
pub fn car_outline(vehicle: &Vehicle, pose: Pose) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = vehicle.corners(pose).iter().map(|c| (c.x, c.y)).collect();
    if let Some(f) = v.first().copied() {
        v.push(f);
    }
    v
}

/// The world box that holds `poses` with their footprints (and the lot, if any),
/// with the sides stretched to make a pleasant picture.
pub fn view_bounds(
    sc: Option<&Scenario>,
    vehicle: &Vehicle,
    poses: impl IntoIterator<Item = Pose>,
) -> (f64, f64, f64, f64) {
    let r = vehicle.half_diagonal() + 1.0;
    let mut b = sc.map(bounds).unwrap_or((
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ));
    for p in poses {
        b = (
            b.0.min(p.x - r),
            b.1.max(p.x + r),
            b.2.min(p.y - r),
            b.3.max(p.y + r),
        );
    }
    if !(b.0.is_finite() && b.1.is_finite() && b.2.is_finite() && b.3.is_finite()) {
        return (-10.0, 10.0, -10.0, 10.0);
    }
    b
}

/// Pixel size for `b` with the long side near `long_px`, equal scale on both axes.
pub fn size_long(b: (f64, f64, f64, f64), long_px: f64) -> (u32, u32) {
    let span = (b.1 - b.0).max(b.3 - b.2).max(1e-6);
    size_for(b, long_px / span)
}
