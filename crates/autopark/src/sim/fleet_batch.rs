//! Seeded random fleet lots and their batch (issue #15, "Many cars"), in one of two
//! layouts ([`FleetLayout`]): one straight two-way aisle 6 m wide with a row of parallel
//! spaces on each side (4, 8, 12 or 20 a row: 8 to 40 spaces), or a ring garage of
//! two-way aisles with perpendicular bays ([`RING_SIZES`]: 24 to 60 spaces); a share of
//! the spaces taken, 2 to 10 cars of which some leave their space and the others arrive
//! at the gate, all within 60 s. Each run's draw comes
//! from its own generator seeded by `(batch seed, run index)`, so the results do not
//! depend on threads or order. Reported: cars parked per hour, waiting p50/p95,
//! deadlocks and contacts.
//!
//! The per-space manoeuvre caches are computed once per lot size, with every other
//! space taken (the most obstacles a run can meet), so every cached manoeuvre is clear
//! in every run; a space's own occupancy does not enter its cache.

use crate::io::fleet_record::{quantile, CarOutcome, FleetRecord};
use crate::kernel::reservation::Policy;
use crate::manoeuvre::cache::{space_caches, SpaceCache};
use crate::model::fleet::{CarKind, CarTask};
use crate::model::scenario::Scenario;
use crate::model::vehicle::Pose;
use crate::sim::fleet::{simulate_fleet_with_caches, FleetError, FleetOptions};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Spaces a row in the generated lots.
pub const ROW_SIZES: [usize; 4] = [4, 8, 12, 20];
/// Most runs of one batch (as `autopark batch`).
pub const MAX_FLEET_RUNS: usize = 10_000_000;
/// (rows, spaces a row) of the generated ring garages: two or three parking aisles.
pub const RING_SIZES: [(usize, usize); 3] = [(4, 6), (4, 10), (6, 8)];
/// The gate where arriving cars enter the one-aisle lots (the lot's start).
pub const GATE: Pose = Pose::new(-6.0, 4.0, 0.0);
/// Where leaving cars leave (heading west).
pub const EXIT: Pose = Pose::new(-3.0, 7.0, std::f64::consts::PI);

/// Which lots a batch draws from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FleetLayout {
    /// One straight two-way aisle, parallel spaces on both sides ([`lot`]).
    #[default]
    Aisle,
    /// A ring garage of two-way aisles, perpendicular bays ([`ring_lot`]).
    Ring,
}

/// One run of a fleet batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FleetRow {
    /// Run index.
    pub index: usize,
    /// Spaces in the lot.
    pub spaces: usize,
    /// Cars.
    pub cars: usize,
    /// Cars parked.
    pub parked: usize,
    /// Cars that left.
    pub left: usize,
    /// Cars that failed, timed out or were stuck.
    pub not_done: usize,
    /// Deadlocks.
    pub deadlocks: usize,
    /// Contact steps.
    pub collisions: usize,
    /// From the first arrival to the last car done, s.
    pub span_s: f64,
    /// Cars parked per hour in this run.
    pub throughput_per_h: f64,
    /// Waiting time p95 of this run, s.
    pub waited_p95_s: f64,
    /// Wall time, ms.
    pub wall_ms: f64,
}

/// The batch's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FleetSummary {
    /// Runs.
    pub runs: usize,
    /// The lots drawn from.
    #[serde(default)]
    pub layout: FleetLayout,
    /// The policy.
    pub policy: Policy,
    /// Cars over all runs.
    pub cars: usize,
    /// Parked.
    pub parked: usize,
    /// Left.
    pub left: usize,
    /// Not done (failed, timeout, deadlock).
    pub not_done: usize,
    /// Runs with a deadlock.
    pub deadlocks: usize,
    /// Contact steps over all runs.
    pub collisions: usize,
    /// Cars parked per hour: all parked cars over the sum of the runs' spans.
    pub throughput_per_h: f64,
    /// Waiting time p50 over every car, s.
    pub waited_p50_s: f64,
    /// p95.
    pub waited_p95_s: f64,
    /// Leaving cars that went out through the lot net's cells (hybrid A* found no way
    /// out): counted, since it is the planner's fallback.
    #[serde(default)]
    pub left_through_cells: usize,
    /// Why cars were not done, counted.
    pub reasons: std::collections::BTreeMap<String, usize>,
}

/// The lot with `per_row` parallel spaces a row, none taken, as a scenario.
pub fn lot(per_row: usize) -> Result<Scenario, crate::model::scenario::ScenarioError> {
    let east = 6.5 * per_row as f64 + 8.0;
    let mut t = format!(
        "name = \"fleet-lot-{n}\"\ndrivable = [[-8.0, -1.0], [{east}, -1.0], [{east}, 12.0], [-8.0, 12.0]]\n\
         [start]\nx = {gx:?}\ny = {gy:?}\ntheta_deg = 0.0\n[planner]\nfamily = \"arcs\"\n\
         [controller]\nmax_time_s = 600.0\n\
         [[obstacles]]\nname = \"south kerb\"\nkind = \"kerb\"\npolygon = [[-8.0, -1.0], [{east}, -1.0], [{east}, 0.0], [-8.0, 0.0]]\n\
         [[obstacles]]\nname = \"north kerb\"\nkind = \"kerb\"\npolygon = [[-8.0, 11.0], [{east}, 11.0], [{east}, 12.0], [-8.0, 12.0]]\n",
        n = 2 * per_row,
        gx = GATE.x,
        gy = GATE.y
    );
    for k in 0..per_row {
        let x = 3.25 + 6.5 * k as f64;
        t += &format!(
            "[[spaces]]\nid = \"S{}\"\nkind = \"parallel\"\ncenter = [{x}, 1.25]\n",
            k + 1
        );
        t += &format!(
            "[[spaces]]\nid = \"N{}\"\nkind = \"parallel\"\ncenter = [{x}, 9.75]\naisle_side = \"right\"\n",
            k + 1
        );
    }
    crate::io::scenario_toml::parse(&t, &format!("fleet-lot-{}", 2 * per_row))
}

/// A ring garage of `rows` rows of `per_row` perpendicular bays, every aisle two-way,
/// set up as the shipped `garage-ring-fleet.toml` is (`lot-gen --two-way --real-car`),
/// none taken; its gate is its start, the foot of the west aisle heading north.
pub fn ring_lot(rows: usize, per_row: usize) -> Result<Scenario, FleetError> {
    use crate::sim::lot_gen::{for_real_car, garage, two_way, GarageSpec};
    let spec = GarageSpec {
        rows,
        spaces_per_row: per_row,
        kind: crate::model::space::SpaceKind::Perpendicular,
        occupancy: 0.0,
        ..GarageSpec::default()
    };
    let lot_error = |e: String| FleetError::Lot(e);
    let mut file = garage(&spec).map_err(|e| lot_error(e.to_string()))?;
    two_way(&mut file);
    for_real_car(&mut file);
    file.controller.max_time_s = 600.0;
    let name = format!("fleet-ring-{rows}x{per_row}");
    let text = crate::io::scenario_toml::to_text(&file).map_err(|e| lot_error(e.to_string()))?;
    crate::io::scenario_toml::parse(&text, &name).map_err(|e| lot_error(e.to_string()))
}

/// The lots of a layout, none taken.
pub fn lots(layout: FleetLayout) -> Result<Vec<Scenario>, FleetError> {
    match layout {
        FleetLayout::Aisle => ROW_SIZES
            .iter()
            .map(|&n| lot(n).map_err(|e| FleetError::Lot(e.to_string())))
            .collect(),
        FleetLayout::Ring => RING_SIZES.iter().map(|&(r, n)| ring_lot(r, n)).collect(),
    }
}

/// Where a lot's leaving cars leave: [`EXIT`], west of the one-aisle lots; in a ring
/// garage down the two-way west aisle, beside the gate, heading south.
pub fn exit_of(lot: &Scenario) -> Pose {
    if lot.aisles.is_empty() {
        return EXIT;
    }
    Pose::new(
        lot.start.x - 1.5,
        lot.start.y - 1.2,
        -std::f64::consts::FRAC_PI_2,
    )
}

/// The caches of a generated lot: every other space taken.
pub fn lot_caches(base: &Scenario) -> Vec<SpaceCache> {
    let mut full = base.clone();
    full.spaces.iter_mut().for_each(|s| s.occupied = true);
    space_caches(&full)
}

/// Run `index` of a batch seeded `seed`: the lot size (index into [`ROW_SIZES`]) and the
/// scenario with its taken spaces and cars.
pub fn variation(lots: &[Scenario], seed: u64, index: usize) -> (usize, Scenario) {
    let mut rng =
        ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ index as u64);
    let which = rng.random_range(0..lots.len());
    let mut sc = lots[which].clone();
    sc.seed = rng.random();
    let share = rng.random_range(0.3..0.6);
    for s in sc.spaces.iter_mut() {
        s.occupied = rng.random_bool(share);
    }
    let n_cars = rng.random_range(2..=10usize);
    let taken: Vec<String> = sc
        .spaces
        .iter()
        .filter(|s| s.occupied)
        .map(|s| s.id.clone())
        .collect();
    let free = sc.spaces.len() - taken.len();
    let n_leave = rng.random_range(0..=n_cars.min(taken.len()).min(5));
    let n_park = (n_cars - n_leave).min(free + n_leave);
    let mut leaving = taken;
    // A seeded shuffle: the first n_leave of the taken spaces leave.
    for k in (1..leaving.len()).rev() {
        leaving.swap(k, rng.random_range(0..=k));
    }
    let mut cars = Vec::new();
    for (k, space) in leaving.into_iter().take(n_leave).enumerate() {
        cars.push(CarTask {
            id: format!("L{}", k + 1),
            arrive_s: rng.random_range(0.0..60.0),
            kind: CarKind::Leave {
                space,
                exit: exit_of(&lots[which]),
            },
        });
    }
    for k in 0..n_park {
        cars.push(CarTask {
            id: format!("A{}", k + 1),
            arrive_s: rng.random_range(0.0..60.0),
            kind: CarKind::Park {
                start: lots[which].start,
            },
        });
    }
    sc.name = format!("fleet-batch-{index}");
    sc.cars = cars;
    (which, sc)
}

/// Runs `runs` seeded variations of `layout`'s lots in parallel with `policy`; rows in
/// index order.
pub fn run_batch(
    runs: usize,
    seed: u64,
    policy: Policy,
    layout: FleetLayout,
) -> Result<(Vec<FleetRow>, FleetSummary), FleetError> {
    use rayon::prelude::*;
    let lots = lots(layout)?;
    let caches: Vec<Vec<SpaceCache>> = lots.iter().map(lot_caches).collect();
    let results: Vec<Result<(FleetRow, FleetRecord), FleetError>> = (0..runs.min(MAX_FLEET_RUNS))
        .into_par_iter()
        .map(|i| {
            let (which, sc) = variation(&lots, seed, i);
            let mut opts = FleetOptions::from_scenario(&sc);
            opts.policy = policy;
            let r = simulate_fleet_with_caches(&sc, &opts, &caches[which])?;
            Ok((row(i, &sc, &r), r))
        })
        .collect();
    let mut rows = Vec::new();
    let mut records = Vec::new();
    for r in results {
        let (row, rec) = r?;
        rows.push(row);
        records.push(rec);
    }
    let mut summary = summarise(&rows, &records, policy);
    summary.layout = layout;
    Ok((rows, summary))
}

fn row(index: usize, sc: &Scenario, r: &FleetRecord) -> FleetRow {
    let count = |o: CarOutcome| r.cars.iter().filter(|c| c.outcome == o).count();
    let (parked, left) = (count(CarOutcome::Parked), count(CarOutcome::Left));
    let first = r
        .cars
        .iter()
        .map(|c| c.arrive_s)
        .fold(f64::INFINITY, f64::min);
    let last = r.cars.iter().filter_map(|c| c.done_s).fold(first, f64::max);
    FleetRow {
        index,
        spaces: sc.spaces.len(),
        cars: r.cars.len(),
        parked,
        left,
        not_done: r.cars.len() - parked - left,
        deadlocks: r.deadlocks,
        collisions: r.collisions,
        span_s: (last - first).max(0.0),
        throughput_per_h: r.throughput_per_h,
        waited_p95_s: r.waited_p95_s,
        wall_ms: r.wall_ms,
    }
}

fn summarise(rows: &[FleetRow], records: &[FleetRecord], policy: Policy) -> FleetSummary {
    let waits: Vec<f64> = records
        .iter()
        .flat_map(|r| r.cars.iter().map(|c| c.waited_s))
        .collect();
    let mut reasons = std::collections::BTreeMap::new();
    for c in records.iter().flat_map(|r| r.cars.iter()) {
        if !matches!(c.outcome, CarOutcome::Parked | CarOutcome::Left) {
            let key = format!("{:?}", c.outcome).to_lowercase();
            *reasons.entry(format!("{key}: {}", c.reason)).or_insert(0) += 1;
        }
    }
    let parked: usize = rows.iter().map(|r| r.parked).sum();
    let span_h: f64 = rows.iter().map(|r| r.span_s).sum::<f64>() / 3600.0;
    FleetSummary {
        runs: rows.len(),
        layout: FleetLayout::default(),
        policy,
        cars: rows.iter().map(|r| r.cars).sum(),
        parked,
        left: rows.iter().map(|r| r.left).sum(),
        not_done: rows.iter().map(|r| r.not_done).sum(),
        deadlocks: rows.iter().filter(|r| r.deadlocks > 0).count(),
        collisions: rows.iter().map(|r| r.collisions).sum(),
        throughput_per_h: if span_h > 0.0 {
            parked as f64 / span_h
        } else {
            0.0
        },
        waited_p50_s: quantile(&waits, 0.5),
        waited_p95_s: quantile(&waits, 0.95),
        left_through_cells: records
            .iter()
            .flat_map(|r| r.cars.iter())
            .filter(|c| c.out_through_cells && c.outcome == CarOutcome::Left)
            .count(),
        reasons,
    }
}
