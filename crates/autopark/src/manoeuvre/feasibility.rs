//! The paper's lot check, Eq. 7, per space:
//!
//! `h + 2d + eps_safe >= sqrt(L^2 + W^2) sin(phi_max + atan(W / L))` and
//! `d + eps_safe >= W / sqrt(2)`,
//!
//! with h the space's depth and d the distance from the aisle's centre line to the wall.
//! We measure the aisle by casting a ray from the middle of the space's entrance straight
//! across the aisle to the first obstacle, boundary or other space, and take d as half of it.

use crate::model::scenario::Scenario;
use crate::model::space::Space;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Eq. 7's numbers for one space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Eq7Report {
    /// Space id.
    pub space: String,
    /// Depth h, m.
    pub h_m: f64,
    /// Aisle width measured across from the entrance, m.
    pub aisle_width_m: f64,
    /// d = aisle width / 2, m.
    pub d_m: f64,
    /// eps_safe, m.
    pub eps_safe_m: f64,
    /// Left side of the first inequality, h + 2d + eps_safe.
    pub first_lhs_m: f64,
    /// Right side of the first inequality.
    pub first_rhs_m: f64,
    /// Left side of the second inequality, d + eps_safe.
    pub second_lhs_m: f64,
    /// Right side of the second inequality, W / sqrt 2.
    pub second_rhs_m: f64,
}

impl Eq7Report {
    /// Whether both inequalities hold.
    pub fn passes(&self) -> bool {
        self.first_lhs_m >= self.first_rhs_m && self.second_lhs_m >= self.second_rhs_m
    }
}

/// Eq. 7 for every space, in file order.
pub fn eq7(scenario: &Scenario) -> Vec<Eq7Report> {
    let v = &scenario.vehicle;
    let eps = scenario.planner.eps_safe_m;
    let diag = (v.length * v.length + v.width * v.width).sqrt();
    let first_rhs = diag * (v.phi_max_rad + (v.width / v.length).atan()).sin();
    let second_rhs = v.width / 2f64.sqrt();
    scenario
        .spaces
        .iter()
        .map(|s| {
            let aisle = aisle_width(scenario, s);
            let d = 0.5 * aisle;
            Eq7Report {
                space: s.id.clone(),
                h_m: s.depth_m(),
                aisle_width_m: aisle,
                d_m: d,
                eps_safe_m: eps,
                first_lhs_m: s.depth_m() + 2.0 * d + eps,
                first_rhs_m: first_rhs,
                second_lhs_m: d + eps,
                second_rhs_m: second_rhs,
            }
        })
        .collect()
}

/// Distance from the space's entrance midpoint across the aisle to the first obstacle,
/// boundary edge or other space.
pub fn aisle_width(scenario: &Scenario, space: &Space) -> f64 {
    let (origin, dir) = space.entrance();
    let start = origin + dir * 1e-6;
    let mut best = f64::INFINITY;
    let mut edge = |a: DVec2, b: DVec2| {
        if let Some(t) = ray_segment(start, dir, a, b) {
            best = best.min(t);
        }
    };
    for (a, b) in scenario.drivable.edges() {
        edge(a, b);
    }
    for o in &scenario.obstacles {
        for (a, b) in o.polygon.edges() {
            edge(a, b);
        }
    }
    for other in scenario.spaces.iter().filter(|o| o.id != space.id) {
        if let Some(p) = other.polygon() {
            for (a, b) in p.edges() {
                edge(a, b);
            }
        }
    }
    best
}

/// Distance along the ray `o + t d` (t > 0) to the segment `ab`, if it is hit.
fn ray_segment(o: DVec2, d: DVec2, a: DVec2, b: DVec2) -> Option<f64> {
    let e = b - a;
    let den = d.perp_dot(e);
    if den.abs() < 1e-12 {
        return None;
    }
    let w = a - o;
    let t = w.perp_dot(e) / den;
    let u = w.perp_dot(d) / den;
    (t > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&u)).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq7_right_sides_for_the_camry() {
        let text = r#"
drivable = [[-6.0, -1.0], [32.0, -1.0], [32.0, 8.5], [-6.0, 8.5]]
[start]
x = 20.0
y = 4.2
theta_deg = 0.0
[[spaces]]
id = "S1"
kind = "parallel"
center = [9.75, 1.25]
"#;
        let sc = crate::io::scenario_toml::parse(text, "inline.toml").unwrap();
        let r = &eq7(&sc)[0];
        // sqrt(4.825^2 + 1.82^2) sin(45 deg + atan(1.82/4.825)) = 5.156840 * 0.911170 = 4.698725.
        assert!((r.first_rhs_m - 4.698725).abs() < 1e-6, "{}", r.first_rhs_m);
        assert!((r.second_rhs_m - 1.286934).abs() < 1e-6);
        // The aisle runs from the space's entrance at y = 2.5 to the boundary at y = 8.5.
        assert!((r.aisle_width_m - 6.0).abs() < 1e-5);
        assert!(r.passes());
    }
}
