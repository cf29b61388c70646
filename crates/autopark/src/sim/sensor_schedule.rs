//! What the sensors of a lot report over time, as RFID readers at the spaces would: the
//! occupancy at the start, then seeded random arrivals (a free space taken) and
//! departures (a taken space freed). `autopark sensor-sim` publishes it; here it is
//! plain data, so a seed gives the same reports everywhere.

use crate::model::scenario::Scenario;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Most reports a schedule holds: at one report per second, over a day.
pub const MAX_REPORTS: usize = 100_000;

/// One sensor report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// When, simulated s from the start.
    pub t_s: f64,
    /// Space id.
    pub space: String,
    /// Occupied after it.
    pub occupied: bool,
}

/// How often cars come and go.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Traffic {
    /// Mean changes per minute over the whole lot (a Poisson process).
    pub changes_per_min: f64,
    /// Share of changes that are arrivals while both a free and a taken space exist.
    pub arrival_share: f64,
    /// Length of the schedule, simulated s.
    pub duration_s: f64,
}

/// The reports of `scenario`'s sensors: every space at `t_s` 0 as the scenario has it,
/// then seeded changes up to `traffic.duration_s` (at most [`MAX_REPORTS`] in all).
pub fn sensor_schedule(scenario: &Scenario, traffic: &Traffic, seed: u64) -> Vec<Report> {
    let mut occupied: Vec<(String, bool)> = scenario
        .spaces
        .iter()
        .map(|s| (s.id.clone(), s.occupied))
        .collect();
    let mut out: Vec<Report> = occupied
        .iter()
        .map(|(id, o)| Report {
            t_s: 0.0,
            space: id.clone(),
            occupied: *o,
        })
        .collect();
    if occupied.is_empty() || traffic.changes_per_min.is_nan() || traffic.changes_per_min <= 0.0 {
        return out;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rate_per_s = traffic.changes_per_min / 60.0;
    let mut t = 0.0;
    while out.len() < MAX_REPORTS {
        // Exponential gaps: u in (0, 1].
        let u: f64 = 1.0 - rng.random_range(0.0..1.0);
        t += -u.ln() / rate_per_s;
        if t.is_nan() || t > traffic.duration_s {
            break;
        }
        let free: Vec<usize> = (0..occupied.len()).filter(|&i| !occupied[i].1).collect();
        let taken: Vec<usize> = (0..occupied.len()).filter(|&i| occupied[i].1).collect();
        let arrive = match (free.is_empty(), taken.is_empty()) {
            (false, true) => true,
            (true, false) => false,
            _ => rng.random_range(0.0..1.0) < traffic.arrival_share,
        };
        let pool = if arrive { &free } else { &taken };
        let i = pool[rng.random_range(0..pool.len())];
        occupied[i].1 = arrive;
        out.push(Report {
            t_s: t,
            space: occupied[i].0.clone(),
            occupied: arrive,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lot() -> Scenario {
        crate::io::scenario_toml::parse(
            include_str!("../../../../scenarios/paper-lot.toml"),
            "paper-lot.toml",
        )
        .expect("paper-lot parses")
    }

    #[test]
    fn the_start_is_the_scenarios_occupancy_and_changes_flip_one_space_each() {
        let sc = lot();
        let traffic = Traffic {
            changes_per_min: 30.0,
            arrival_share: 0.5,
            duration_s: 600.0,
        };
        let r = sensor_schedule(&sc, &traffic, 3);
        let n = sc.spaces.len();
        for (rep, s) in r.iter().zip(&sc.spaces) {
            assert_eq!(
                (rep.t_s, rep.space.as_str(), rep.occupied),
                (0.0, s.id.as_str(), s.occupied)
            );
        }
        // Each change is a real flip of the space's last state, in time order.
        let mut state: std::collections::BTreeMap<&str, bool> = sc
            .spaces
            .iter()
            .map(|s| (s.id.as_str(), s.occupied))
            .collect();
        let mut last_t = 0.0;
        for rep in &r[n..] {
            assert!(rep.t_s > last_t && rep.t_s <= 600.0);
            last_t = rep.t_s;
            let was = state
                .insert(rep.space.as_str(), rep.occupied)
                .expect("a known space");
            assert_ne!(was, rep.occupied, "{rep:?} repeats");
        }
        // A Poisson process of 30 per minute over 10 minutes: 300 expected, and a
        // count outside 300 +- 5 sigma (sqrt 300 = 17.3) is a broken rate.
        let changes = (r.len() - n) as f64;
        assert!((changes - 300.0).abs() < 87.0, "{changes} changes");
        assert_eq!(
            r,
            sensor_schedule(&sc, &traffic, 3),
            "same seed, same reports"
        );
        assert_ne!(r, sensor_schedule(&sc, &traffic, 4));
    }
}
