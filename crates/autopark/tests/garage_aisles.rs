//! Garages of several aisles (issue #15): declared one-way aisles joined at junctions by
//! forward turns, one lot net over the whole network, and a car that re-plans round
//! the ring when its space is taken; two-way aisles cut for both headings. Many cars in
//! such a garage: `fleet_garage.rs`.

use autopark::control::TwoStageController;
use autopark::io::run_record::Outcome;
use autopark::io::scenario_toml;
use autopark::kernel::routes::KernelRoutes;
use autopark::kernel::{LotGeometry, LotNet, MoveKind, Node};
use autopark::model::path::Gear;
use autopark::model::plant::PlantParams;
use autopark::model::scenario::Scenario;
use autopark::model::space::SpaceKind;
use autopark::sim::lot_gen::{for_real_car, garage, GarageSpec};
use autopark::sim::{simulate, SimOptions};
use std::collections::BTreeSet;

fn ring(kind: SpaceKind, occupancy: f64) -> Scenario {
    let spec = GarageSpec {
        rows: 4,
        spaces_per_row: 10,
        kind,
        occupancy,
        ..GarageSpec::default()
    };
    let text = scenario_toml::to_text(&garage(&spec).expect("spec")).expect("toml");
    scenario_toml::parse(&text, "ring.toml").expect("generated garage parses")
}

fn aisle_id(sc: &Scenario, g: &LotGeometry, node: Node) -> String {
    let Node::Cell(i) = node else {
        return String::new();
    };
    let k = g.grid.cells[i].aisle;
    match g.grid.aisles[k - 1].reverse_of {
        Some(of) => format!("{}~", sc.aisles[of - 1].id),
        None => sc.aisles[k - 1].id.clone(),
    }
}

fn two_way(sc: &Scenario) -> Scenario {
    let mut s = sc.clone();
    s.aisles.iter_mut().for_each(|a| a.one_way = false);
    s
}

fn turns(sc: &Scenario, g: &LotGeometry) -> BTreeSet<(String, String)> {
    g.moves
        .iter()
        .filter(|m| m.kind == MoveKind::Turn)
        .map(|m| (aisle_id(sc, g, m.from), aisle_id(sc, g, m.to)))
        .collect()
}

/// A two-way aisle is its band cut twice, the second time heading the other way (named
/// `id~` here), and the junctions join both headings: a car can drive every aisle of a
/// two-way ring either way and turn at each end of it.
#[test]
fn a_two_way_aisle_is_cut_for_both_headings_and_joined_both_ways() {
    let sc = two_way(&ring(SpaceKind::Perpendicular, 0.3));
    let g = LotGeometry::compute(&sc).expect("geometry");
    assert_eq!(g.grid.aisles.len(), 10);
    for (j, twin) in g.grid.aisles[5..].iter().enumerate() {
        assert_eq!(twin.reverse_of, Some(j + 1));
        let of = &g.grid.aisles[j];
        let turned = autopark::model::angle::wrap_pi(twin.frame.theta - of.frame.theta);
        assert!((turned.abs() - std::f64::consts::PI).abs() < 1e-9);
        // The same band: the twin's origin is the far end of the declared left edge.
        let far_left =
            autopark::model::vehicle::Pose::new(of.length_m, of.width_m, 0.0).to_world(&of.frame);
        assert!((twin.frame.position() - far_left.position()).length() < 1e-9);
        assert_eq!((twin.cols, twin.length_m), (of.cols, of.length_m));
    }
    let joined = turns(&sc, &g);
    // By hand from the ring's layout: at each end of a parking aisle both headings of
    // the cross aisle turn into it, and it turns into both; at the two corners of the
    // return aisle each heading turns the one way the corner allows. The one turn
    // missing, P2 into the east aisle heading north, is a left turn at the top corner,
    // where the east aisle's band ends 8.8 m past P2's centreline, against the top wall:
    // no free cell after the crossing leaves room for the fillet.
    let want: BTreeSet<(String, String)> = [
        ("west", "P1"),
        ("west~", "P1"),
        ("P1~", "west"),
        ("P1~", "west~"),
        ("west", "P2"),
        ("west~", "P2"),
        ("P2~", "west"),
        ("P2~", "west~"),
        ("P1", "east"),
        ("P1", "east~"),
        ("east", "P1~"),
        ("east~", "P1~"),
        ("P2", "east"),
        ("east", "P2~"),
        ("east~", "P2~"),
        ("east", "return"),
        ("return~", "east~"),
        ("return", "west"),
        ("west~", "return~"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(joined, want);
}

/// A car standing at the east end of P1 facing west, with the one free space in P2:
/// in the two-way ring it drives P1 westwards, turns north up the west aisle and east
/// into P2, and parks without the guard; the one-way ring has no cell heading west in
/// P1, so its kernel has no route and the plan is a direct connection.
#[test]
fn a_car_drives_a_two_way_aisle_against_its_declared_heading() {
    let mut sc = ring(SpaceKind::Perpendicular, 1.0);
    for s in &mut sc.spaces {
        s.occupied = s.id != "R3S6";
    }
    sc.start = autopark::model::vehicle::Pose::new(26.0, 3.0, std::f64::consts::PI);
    let sc2 = two_way(&sc);
    let r = run(&sc2, PlantParams::ideal());
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.space.as_deref(), Some("R3S6"));
    assert_eq!((r.collisions, r.touching_motions), (0, 0));
    let route = &r.plans[0].route;
    // P1 heading west is network aisle 7 (the second twin); west is 1, P2 is 3.
    assert!(route[0].starts_with("T5_A7_"), "{route:?}");
    let turns: Vec<&String> = route.iter().filter(|t| t.starts_with("turn_")).collect();
    assert_eq!(turns.len(), 2, "{route:?}");
    assert!(turns[0].starts_with("turn_A7_") && turns[0].contains("_A1_"));
    assert!(turns[1].starts_with("turn_A1_") && turns[1].contains("_A3_"));
    let one = run(&sc, PlantParams::ideal());
    assert!(
        !one.plans[0]
            .route
            .iter()
            .any(|t| t.starts_with("T5_") || t.starts_with("turn_")),
        "{:?}",
        one.plans[0].route
    );
}

#[test]
fn the_ring_is_joined_at_every_junction_and_nowhere_else() {
    for kind in [SpaceKind::Perpendicular, SpaceKind::Parallel] {
        let sc = ring(kind, 0.3);
        let g = LotGeometry::compute(&sc).expect("geometry");
        assert_eq!(
            g.grid.aisles.len(),
            5,
            "{kind:?}: west, P1, P2, east, return"
        );
        let joined: BTreeSet<(String, String)> = g
            .moves
            .iter()
            .filter(|m| m.kind == MoveKind::Turn)
            .map(|m| (aisle_id(&sc, &g, m.from), aisle_id(&sc, &g, m.to)))
            .collect();
        let want: BTreeSet<(String, String)> = [
            ("west", "P1"),
            ("west", "P2"),
            ("P1", "east"),
            ("P2", "east"),
            ("east", "return"),
            ("return", "west"),
        ]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
        assert_eq!(joined, want, "{kind:?}");
        // Every turn is forward, within the smallest turning radius and ends at its
        // cell's centre pose.
        let r_min = 1.0 / sc.vehicle.kappa_max();
        for m in g.moves.iter().filter(|m| m.kind == MoveKind::Turn) {
            assert_eq!(m.gear, Gear::Forward);
            let seg = m.segment(0.05).expect("a turn has a path");
            assert!(seg.max_abs_kappa() <= 1.0 / r_min + 1e-9);
            let end = seg.end().expect("end");
            assert!((end.position() - m.end.position()).length() < 1e-6);
        }
    }
}

#[test]
fn one_way_aisles_are_never_driven_backwards() {
    let sc = ring(SpaceKind::Perpendicular, 0.3);
    let g = LotGeometry::compute(&sc).expect("geometry");
    let backwards = |g: &LotGeometry| {
        g.moves
            .iter()
            .filter(|m| matches!(m.kind, MoveKind::Move(_)) && m.gear == Gear::Reverse)
            .count()
    };
    assert_eq!(backwards(&g), 0);
    // The same garage with two-way aisles has reverse moves along them.
    let mut two_way = sc.clone();
    two_way.aisles.iter_mut().for_each(|a| a.one_way = false);
    let g2 = LotGeometry::compute(&two_way).expect("geometry");
    assert!(backwards(&g2) > 10, "{} reverse moves", backwards(&g2));
}

#[test]
fn the_net_reaches_every_aisle_from_the_entrance() {
    // Every space taken: the car's token can only move between cells, so the reachable
    // markings are the cells it can drive to.
    let sc = ring(SpaceKind::Perpendicular, 1.0);
    let lot = LotNet::build(&sc).expect("lot net");
    let g = lot
        .net()
        .reachability(&lot.net().initial_marking(), 100_000);
    let g = g.expect("reachability");
    assert!(g.is_complete());
    let mut reached = BTreeSet::new();
    for m in g.markings() {
        for (i, c) in lot.grid().cells.iter().enumerate() {
            if lot.cell_place(i).is_some_and(|p| m.tokens(p) > 0) {
                reached.insert(c.aisle);
            }
        }
    }
    assert_eq!(reached, (1..=5).collect::<BTreeSet<usize>>());
    // Round the ring and back: the entrance cell is reached again from the return aisle.
    let start = lot.grid().locate(sc.start).expect("start cell");
    let turns_in = lot
        .transitions()
        .iter()
        .filter(|t| t.step.kind == MoveKind::Turn)
        .filter(|t| aisle_id(&sc, lot.geometry(), t.step.from) == "return")
        .count();
    assert!(turns_in > 0);
    assert!(
        lot.grid().cells[start].aisle == 1,
        "the car enters in the west aisle"
    );
}

fn run(sc: &Scenario, plant: PlantParams) -> autopark::io::run_record::RunRecord {
    let mut source = KernelRoutes::new(sc).expect("lot net");
    let mut opts = SimOptions::from_scenario(sc);
    opts.set_plant(plant);
    opts.guard = false;
    let mut ctrl = TwoStageController::paper_unoptimised();
    simulate(sc, &mut ctrl, &mut source, &opts)
}

#[test]
fn a_car_parks_across_a_junction_without_the_guard() {
    let sc = ring(SpaceKind::Perpendicular, 0.7);
    let r = run(&sc, PlantParams::ideal());
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!((r.collisions, r.touching_motions), (0, 0));
    let first = &r.plans[0];
    assert!(
        first.route.iter().any(|t| t.starts_with("turn_")),
        "{:?}",
        first.route
    );
}

/// A 1,000-space ring garage (ten rows of 100 bays, five parking aisles) set up for the
/// realistic car parks it with the guard off in one plan, without contact; the same
/// garage as generated for the ideal car touches a parked car on the realistic one.
#[test]
fn a_ring_garage_set_up_for_the_real_car_parks_it_without_the_guard() {
    let spec = GarageSpec {
        rows: 10,
        spaces_per_row: 100,
        kind: SpaceKind::Perpendicular,
        ..GarageSpec::default()
    };
    let parse = |real: bool| {
        let mut file = garage(&spec).expect("spec");
        if real {
            for_real_car(&mut file);
        }
        let text = scenario_toml::to_text(&file).expect("toml");
        scenario_toml::parse(&text, "ring1000.toml").expect("generated garage parses")
    };
    let sc = parse(true);
    assert_eq!(sc.spaces.len(), 1000);
    assert!(sc.plant.slot_range_m > 0.0);
    let r = run(&sc, sc.plant);
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!((r.collisions, r.touching_motions, r.replans), (0, 0, 0));
    let plain = parse(false);
    let r = run(&plain, PlantParams::realistic());
    assert!(r.collisions > 0, "{:?} {}", r.outcome, r.reason);
}

#[test]
fn a_taken_space_sends_the_car_round_the_ring() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/garage-ring-space-taken.toml"
    ))
    .expect("shipped scenario");
    let sc = scenario_toml::parse(&text, "garage-ring-space-taken.toml").expect("parses");
    let r = run(&sc, PlantParams::ideal());
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!(r.space.as_deref(), Some("R4S9"));
    assert_eq!((r.collisions, r.touching_motions), (0, 0));
    assert_eq!(r.replans, 1);
    // The re-plan leaves the first parking aisle (A2) by the east aisle, the return
    // aisle and the west aisle: four turns, all forward, no connection.
    let second = &r.plans[1].route;
    let turns: Vec<&String> = second.iter().filter(|t| t.starts_with("turn_")).collect();
    assert_eq!(turns.len(), 4, "{second:?}");
    assert!(turns[0].starts_with("turn_A2_") && turns[3].contains("_A3_C"));
    assert!(!second.iter().any(|t| t.starts_with("connect_")));
    // The realistic car parks too (it stops still in the west aisle, so its re-plan is
    // the shorter way on to the second aisle).
    let r = run(&sc, PlantParams::realistic());
    assert_eq!(r.outcome, Outcome::Parked, "{}", r.reason);
    assert_eq!((r.collisions, r.touching_motions), (0, 0));
}

#[test]
fn bad_aisles_are_named() {
    let sc = ring(SpaceKind::Perpendicular, 0.7);
    let spec = GarageSpec {
        rows: 4,
        spaces_per_row: 10,
        kind: SpaceKind::Perpendicular,
        ..GarageSpec::default()
    };
    let mut file = garage(&spec).expect("spec");
    file.aisles[2].width_m = 0.5;
    let text = scenario_toml::to_text(&file).expect("toml");
    let e = scenario_toml::parse(&text, "g.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("g.toml") && e.contains("aisles[2].width_m` = 0.5"),
        "{e}"
    );
    let e = garage(&GarageSpec {
        rows: 201,
        ..spec.clone()
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("`rows` = 201"), "{e}");
    assert_eq!(sc.aisles.len(), 5);
}
